// gearopt optimize as a library call (gear_optimize.hpp): baseline, the case's objective, opt::optimize and
// the certification with the curve.
#include <gearopt/design/gear_optimize.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <gearopt/common/error.hpp>
#include <gearopt/common/units.hpp>
#include <gearopt/optimize/pipeline.hpp>

namespace gearopt::design {

namespace {
bool same_design(const ReliefDesign& a, const ReliefDesign& b);

/// The problems of `options`' objective for relief shape `shape`.
CaseProblem make_targets(const std::shared_ptr<const contact::MeshModel>& model, ReliefShape shape,
                         const GearOptimizeOptions& options) {
    return make_case_problem(model, {options.objective, shape, options.max_magnitude_um, options.torque_Nmm,
                                     options.robust, options.load_range, options.design_space});
}

/// The case's objective of design `d`, whose exact evaluation is `e`: what objective_value is for the optimum
/// (the robust statistic on the same error samples, the load-range statistic on the same levels).
double objective_of_design(const CaseProblem& t, const ReliefDesign& d, const contact::SteEvaluation& e) {
    const std::vector<double> x = t.nominal->parameters(d);
    if (t.robust) {
        const auto v = t.robust->statistics(x);
        if (!v) throw NumericalError("the robust objective of the reference design failed");
        return t.robust->objective_of(*v);
    }
    if (t.load_range) {
        const auto pp = t.load_range->per_level(x);
        if (!pp) throw NumericalError("the load-range objective of the reference design failed");
        return t.load_range->combine(*pp);
    }
    return t.nominal->objective_of(e);
}

/// Step 1's reference: the case's relief (options.reference) or the unmodified pair, on the case's objective.
void evaluate_reference(const std::shared_ptr<const contact::MeshModel>& model, const PairGeometry& geometry,
                        const GearOptimizeOptions& options, GearOptimizeSummary& s) {
    s.reference_source = options.reference ? "config" : "unmodified";
    s.reference_design = options.reference.value_or(no_relief(geometry));
    if (options.reference) {
        validate_relief(s.reference_design, geometry, "reference");
        s.reference = model->evaluate(s.reference_design, options.torque_Nmm);
        if (!s.reference.ok()) throw NumericalError("the load sharing of the case's relief did not converge");
        s.reference_ste = contact::summarize(*model, s.reference);
    } else {
        s.reference = s.baseline;
        s.reference_ste = s.baseline_ste;
    }
    // Its own shape: a case's linear relief is a linear design even when the optimiser searches parabolic ones.
    const CaseProblem t = make_targets(model, s.reference_design.shape, options);
    s.reference_objective_value = objective_of_design(t, s.reference_design, s.reference);
    // In the search space: its nearest point there is the reference itself (a few ulps aside).
    const ReliefDesign back = t.nominal->design(t.nominal->parameters(s.reference_design));
    const auto close = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); };
    const auto close_flank = [&](const FlankRelief& p, const FlankRelief& q) {
        return close(p.tip_mag_um, q.tip_mag_um) && close(p.root_mag_um, q.root_mag_um) &&
               (p.tip_mag_um == 0 || close(p.tip_start_roll, q.tip_start_roll)) &&
               (p.root_mag_um == 0 || close(p.root_start_roll, q.root_start_roll));
    };
    s.reference_in_search_range =
        close_flank(back.pinion, s.reference_design.pinion) && close_flank(back.gear, s.reference_design.gear);
}

std::string exact_digits(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

/// `inner` with some coordinates held at the values of `base`: the problem of the others (a polish of the
/// parameters left free when magnitudes below the resolution are made 0 or the resolution).
class HeldProblem final : public opt::Problem {
public:
    HeldProblem(const opt::Problem& inner, std::vector<double> base, const std::vector<std::size_t>& held)
        : inner_(inner), base_(std::move(base)) {
        for (std::size_t k = 0; k < base_.size(); ++k)
            if (std::find(held.begin(), held.end(), k) == held.end()) free_.push_back(k);
    }
    [[nodiscard]] std::size_t dimension() const override { return free_.size(); }
    [[nodiscard]] opt::Bounds bounds() const override {
        const opt::Bounds b = inner_.bounds();
        opt::Bounds r;
        for (std::size_t k : free_) r.lower.push_back(b.lower[k]), r.upper.push_back(b.upper[k]);
        return r;
    }
    [[nodiscard]] std::optional<double> evaluate(std::span<const double> x) const override {
        return inner_.evaluate(full(x));
    }
    [[nodiscard]] std::string name() const override { return inner_.name() + " (magnitudes held)"; }
    [[nodiscard]] bool has_curve() const override { return inner_.has_curve(); }
    [[nodiscard]] std::optional<opt::CurveEvaluation> evaluate_curve(std::span<const double> x) const override {
        return inner_.evaluate_curve(full(x));
    }
    [[nodiscard]] std::vector<double> reduced(std::span<const double> x) const {
        std::vector<double> r;
        for (std::size_t k : free_) r.push_back(x[k]);
        return r;
    }
    [[nodiscard]] std::vector<double> full(std::span<const double> x) const {
        std::vector<double> f = base_;
        for (std::size_t i = 0; i < free_.size(); ++i) f[free_[i]] = x[i];
        return f;
    }

private:
    const opt::Problem& inner_;
    std::vector<double> base_;
    std::vector<std::size_t> free_;
};

// Step 4: the reported curve and values come from an exact evaluation of the reported design.
// `polish`: the case's pipeline settings, whose polish (kind and options) the manufacturable designs get.
void certify(const CaseProblem& t, const contact::MeshModel& model, const PairGeometry& geometry, double torque,
             const opt::PipelineOptions& polish, GearOptimizeSummary& s) {
    const opt::OptimizeSummary& r = s.run;
    if (r.status != opt::OptimizeStatus::completed) throw NumericalError(r.message);
    // The reported design: the search's best, unless it has magnitudes below the resolution; then the best
    // manufacturable design near it: each such magnitude 0 or the resolution (its neighbours), and from each
    // neighbour the case's polish of the other parameters with those magnitudes held (a design the polish ends
    // on with magnitudes below the resolution gets its own neighbours, unpolished). Every design is evaluated
    // exactly and counted, and the reported figures are the reported design's own exact evaluation (else they
    // must be the run's). Setting them all to 0 alone lost 15 % on a pair (0.4255 -> 0.4905 um); the neighbours alone
    // lost 4.9 % on FZG C (p01: 1.437291 -> 1.507785 um, where a design without that relief has 1.437817 um).
    s.search_best_value = r.best_value;
    s.resolution_applied = !same_design(t.nominal->reported_design(r.best_x), t.nominal->design(r.best_x));
    std::vector<double> chosen = r.best_x;
    const std::vector<std::vector<double>> choices = t.nominal->resolution_choices(r.best_x);
    if (choices.size() > 1) {  // else at most the start of a relief of no magnitude moves: the same design
        double best = kInf;
        const auto consider = [&](const std::vector<double>& y, std::optional<double> v) {
            if (!v) {
                v = t.target().evaluate(y);
                ++s.resolution_evaluations;
            }
            if (v && *v < best) best = *v, chosen = y;
        };
        // Each neighbour is the start of its polish, on at most 300 evaluations and 5 % of the search's (an
        // expensive objective's run of 1000 gets 50 per neighbour); the polish's first evaluation is its value.
        const std::size_t polish_budget = std::clamp<std::size_t>(r.evaluations / 20, 20, 300);
        std::vector<std::size_t> held;
        for (std::size_t k = 0; k < r.best_x.size(); ++k)
            if (choices[0][k] != r.best_x[k]) held.push_back(k);
        for (const std::vector<double>& y : choices) {
            const HeldProblem sub(t.target(), y, held);
            opt::EvaluationRecorder rec(sub);
            const opt::PolishResult p = opt::polish_from(rec, sub.reduced(y), polish, polish_budget);
            s.resolution_evaluations += rec.evaluations();
            if (p.status == opt::RunStatus::not_run) {  // no polish in this case: the neighbour alone
                consider(y, std::nullopt);
                continue;
            }
            if (std::isfinite(p.start_value)) consider(y, p.start_value);
            if (p.best_x.empty()) continue;
            const std::vector<double> z = sub.full(p.best_x);
            const std::vector<std::vector<double>> again = t.nominal->resolution_choices(z);
            if (again.size() == 1)
                consider(z, p.best_value);
            else
                for (const std::vector<double>& w : again) consider(w, std::nullopt);
        }
        if (!std::isfinite(best))
            throw NumericalError(
                "none of the optimum's designs without its reliefs below the resolution could be "
                "evaluated");
    }
    s.design = t.nominal->reported_design(chosen);
    const std::vector<double> x = s.resolution_applied ? t.nominal->parameters(s.design) : r.best_x;
    validate_relief(s.design, geometry, "optimum");
    s.eval = model.evaluate(s.design, torque);
    if (!s.eval.ok()) throw NumericalError("the optimum's load sharing did not converge on re-evaluation");
    s.ste = contact::summarize(model, s.eval);
    s.objective_value = t.nominal->objective_of(s.eval);
    if (t.robust) {
        s.robust_value = t.robust->statistics(x);
        if (!s.robust_value) throw NumericalError("the robust objective of the optimum failed on re-evaluation");
        s.objective_value = t.robust->objective_of(*s.robust_value);
    }
    if (t.load_range) {
        s.level_pp = t.load_range->per_level(x);
        if (!s.level_pp) throw NumericalError("the load-range objective of the optimum failed on re-evaluation");
        s.objective_value = t.load_range->combine(*s.level_pp);
        s.level_torques_Nmm = t.load_range->torques_Nmm();
    }
    // Certified: the reported figures are this exact evaluation of the reported design; when it is the search's
    // best design it must give the run's very value.
    if (!s.resolution_applied && s.objective_value != r.best_value)
        throw NumericalError("certification failed: re-evaluation gave " + exact_digits(s.objective_value) +
                             " instead of " + exact_digits(r.best_value));
}

bool same_design(const ReliefDesign& a, const ReliefDesign& b) {
    auto same = [](const FlankRelief& p, const FlankRelief& q) {
        return p.tip_start_roll == q.tip_start_roll && p.tip_mag_um == q.tip_mag_um &&
               p.root_start_roll == q.root_start_roll && p.root_mag_um == q.root_mag_um;
    };
    return a.shape == b.shape && same(a.pinion, b.pinion) && same(a.gear, b.gear);
}
}  // namespace

void fit_ga_coding(opt::OptimizeOptions& o, const GearReliefProblem& problem, unsigned roll_bits,
                   unsigned magnitude_bits) {
    o.ga.bits_per_variable = problem.ga_bits(roll_bits, magnitude_bits);
    o.ga.string_order = problem.ga_string_order();
}

GearOptimizeSummary optimize_gear(const std::shared_ptr<const contact::MeshModel>& model, const PairGeometry& geometry,
                                  const GearOptimizeOptions& options) {
    if (!model) throw std::logic_error("optimize_gear: null mesh model (a bug in the caller)");
    const double torque = options.torque_Nmm;
    const CaseProblem t = make_targets(model, options.shape, options);

    const std::size_t ste_evaluations_before = model->evaluations();
    GearOptimizeSummary s;
    // 1. Baseline: the unmodified pair (one exact evaluation).
    s.baseline = model->evaluate(no_relief(geometry), torque);
    if (!s.baseline.ok()) throw NumericalError("the unmodified pair's load sharing did not converge");
    s.baseline_ste = contact::summarize(*model, s.baseline);
    evaluate_reference(model, geometry, options, s);
    s.objective_name = t.objective_name();
    if (options.on_start) options.on_start(s.objective_name, s.baseline_ste.peak_to_peak_um);

    // 2-3. The optimisation; its own re-evaluation would repeat step 4 without the curve.
    opt::OptimizeOptions o = options.optimize;
    o.certify = false;
    fit_ga_coding(o, *t.nominal, options.roll_angle_bits, options.magnitude_bits);
    s.seed = o.seed.value_or(o.ga.seed);
    s.run = opt::optimize(t.target(), o);
    certify(t, *model, geometry, torque, options.optimize.pipeline, s);
    // The budget covers the search; the baseline, the reference (a case's relief, and its robust or load-range
    // statistic) and the certification come on top and are counted as such.
    const std::size_t per_design = t.ste_per_design();
    s.search_evaluations = s.run.evaluations;
    s.bookkeeping_evaluations = 2 + (options.reference ? 1 : 0) + (per_design > 1 ? 1 : 0) + s.resolution_evaluations;
    s.exact_evaluations = s.search_evaluations + s.bookkeeping_evaluations;
    // Counted, not computed: the robust and load-range certifications re-evaluate their samples or levels too.
    s.ste_evaluations = model->evaluations() - ste_evaluations_before;
    s.reduction_percent = 100.0 * (1.0 - s.ste.peak_to_peak_um / s.baseline_ste.peak_to_peak_um);
    s.reduction_vs_reference_percent = 100.0 * (1.0 - s.ste.peak_to_peak_um / s.reference_ste.peak_to_peak_um);
    s.objective_reduction_vs_reference_percent = 100.0 * (1.0 - s.objective_value / s.reference_objective_value);
    return s;
}

}  // namespace gearopt::design
