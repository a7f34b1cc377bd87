// Monte Carlo reliability study (see the header).
#include <gearopt/reliability/monte_carlo.hpp>

#include <gearopt/common/units.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/optimize/problem.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace gearopt::reliability {

namespace {

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
    const double n = static_cast<double>(x.size());
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < x.size(); ++i) mx += x[i] / n, my += y[i] / n;
    double sxy = 0, sxx = 0, syy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
        syy += (y[i] - my) * (y[i] - my);
    }
    return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}
}  // namespace

void ReliabilityOptions::validate(const std::string& where) const {
    tolerance.validate(where);
    require(samples >= 2 && samples <= 1000000, where, "--samples", samples,
            "the rule: 2 <= samples <= 1000000 (a standard deviation needs two samples)");
    require(threads <= 256, where, "--threads", threads, "the rule: 0 <= threads <= 256");
}

std::vector<Band> table6_bands() {
    const double edges[] = {-kInf, 0, 20, 40, 60, 80, 100, kInf};
    const char* labels[] = {"<0", "0-20", "20-40", "40-60", "60-80", "80-100", ">100"};
    std::vector<Band> bands;
    for (int i = 0; i < 7; ++i) bands.push_back({labels[i], edges[i], edges[i + 1], 0, 0, {}, {}});
    return bands;
}

bool ReliabilitySummary::reproduces(double recorded_peak_to_peak_um) const {
    return !(std::abs(recorded_peak_to_peak_um - nominal_um) > 1e-6 * std::max(1.0, nominal_um));
}

namespace {

// The drawn errors (σ-scaled) and the perturbed designs of samples first .. end - 1.
std::vector<Sample> draw_samples(const ReliabilityOptions& o, const ReliefParameters& nominal,
                                 const ReliefParameters& sigma, const PairGeometry& g, std::size_t first,
                                 std::size_t end) {
    // All randomness first, in this thread: the samples do not depend on the thread count.
    const std::vector<ReliefParameters> errors = design::draw_standard_errors(end - first, o.seed, first);
    std::vector<Sample> samples(errors.size());
    for (std::size_t k = 0; k < samples.size(); ++k) {
        samples[k].error = design::scaled(errors[k], sigma);
        samples[k].parameters = design::perturb(nominal, samples[k].error, g);
    }
    return samples;
}

// The batch of designs evaluated: nominal, unmodified pair, then per quantity (list order) the design
// at −σ and at +σ of it alone, then the samples. The indices below (kFirstOneAtATime, fixed_designs) name
// these blocks.
constexpr std::size_t kFirstOneAtATime = 2;
std::size_t fixed_designs() { return kFirstOneAtATime + 2 * relief_parameter_list().size(); }

std::vector<std::vector<double>> study_points(const ReliefParameters& nominal, const std::vector<Sample>& samples,
                                              const design::GearReliefProblem& problem, const ReliefParameters& sigma) {
    const PairGeometry& g = problem.model().geometry();
    std::vector<std::vector<double>> points;
    points.push_back(to_design_vector(nominal));
    points.push_back(problem.parameters(no_relief(g)));
    for (const ReliefParameterInfo& q : relief_parameter_list())
        for (double sgn : {-1.0, 1.0}) {
            ReliefParameters e;
            q.of(e) = sgn * q.of(sigma);
            points.push_back(to_design_vector(design::perturb(nominal, e, g).relief));
        }
    for (const Sample& s : samples) points.push_back(to_design_vector(s.parameters.relief));
    return points;
}

// Mean, std (n − 1), extremes, fractions at and below nominal of the successful samples `pp`.
void sample_statistics(ReliabilitySummary& st, const std::vector<double>& pp) {
    const double n = static_cast<double>(pp.size());
    for (double v : pp) st.mean_um += v / n;
    double ss = 0;
    for (double v : pp) ss += (v - st.mean_um) * (v - st.mean_um);
    st.std_um = std::sqrt(ss / (n - 1));
    st.sem_um = st.std_um / std::sqrt(n);
    st.min_um = *std::min_element(pp.begin(), pp.end());
    st.max_um = *std::max_element(pp.begin(), pp.end());
    st.fraction_below_nominal =
        static_cast<double>(std::count_if(pp.begin(), pp.end(), [&](double v) { return v < st.nominal_um; })) / n;
    st.fraction_at_nominal =
        static_cast<double>(std::count_if(
            pp.begin(), pp.end(), [&](double v) { return std::abs(v - st.nominal_um) <= 1e-9 * st.nominal_um; })) /
        n;
}

// Bands of the increase over the nominal [%]; the Gaussian fit is that of the increase itself.
void increase_bands(ReliabilitySummary& st, const std::vector<double>& pp) {
    const double n = static_cast<double>(pp.size());
    st.mean_increase_percent = 100.0 * (st.mean_um / st.nominal_um - 1.0);
    st.std_increase_percent = 100.0 * st.std_um / st.nominal_um;
    st.bands = table6_bands();
    for (Band& b : st.bands) {
        std::size_t in = 0;
        for (double v : pp) {
            const double inc = 100.0 * (v / st.nominal_um - 1.0);
            if (inc >= b.lower_percent && inc < b.upper_percent) ++in;
        }
        b.probability_empirical = static_cast<double>(in) / n;
        auto cdf = [&](double x) {
            return std::isinf(x) ? (x > 0 ? 1.0 : 0.0)
                                 : normal_cdf((x - st.mean_increase_percent) / st.std_increase_percent);
        };
        b.probability_gaussian = st.std_increase_percent > 0 ? cdf(b.upper_percent) - cdf(b.lower_percent) : 0.0;
        if (std::isfinite(b.upper_percent)) {
            b.max_peak_to_peak_um = st.nominal_um * (1.0 + b.upper_percent / 100.0);
            b.reduction_percent = 100.0 * (1.0 - *b.max_peak_to_peak_um / st.baseline_um);
        }
    }
}

// One-at-a-time indices and correlations per quantity, and the most sensitive one.
void sensitivities(ReliabilitySummary& st, const std::vector<std::optional<double>>& fixed_um,
                   const ReliefParameters& sigma) {
    const auto& list = relief_parameter_list();
    for (std::size_t i = 0; i < list.size(); ++i) {
        const ReliefParameterInfo& q = list[i];
        Sensitivity s;
        s.parameter = q.name;
        s.sigma = q.of(sigma);
        const std::optional<double>& em = fixed_um[kFirstOneAtATime + 2 * i];
        const std::optional<double>& ep = fixed_um[kFirstOneAtATime + 2 * i + 1];
        s.minus_um = em ? *em - st.nominal_um : std::numeric_limits<double>::quiet_NaN();
        s.plus_um = ep ? *ep - st.nominal_um : std::numeric_limits<double>::quiet_NaN();
        const double dm = em ? s.minus_um : 0.0, dp = ep ? s.plus_um : 0.0;
        s.index_um = std::sqrt(0.5 * (dm * dm + dp * dp));
        std::vector<double> x, y;
        for (const Sample& smp : st.samples)
            if (smp.peak_to_peak_um) x.push_back(q.of(smp.error)), y.push_back(*smp.peak_to_peak_um);
        s.correlation = pearson(x, y);
        st.sensitivity.push_back(s);
    }
    // Rank by the one-at-a-time index; where no single ±σ change moves the p-p (all indices equal, e.g.
    // at a flat optimum), the correlation over the joint samples decides.
    const auto corr = [](const Sensitivity& s) { return std::isfinite(s.correlation) ? std::abs(s.correlation) : 0.0; };
    st.most_sensitive = static_cast<std::size_t>(
        std::max_element(st.sensitivity.begin(), st.sensitivity.end(),
                         [&](const Sensitivity& a, const Sensitivity& b) {
                             return a.index_um < b.index_um || (a.index_um == b.index_um && corr(a) < corr(b));
                         }) -
        st.sensitivity.begin());
}
}  // namespace

namespace {
// The options and the nominal design checked against the problem (every entry point does this first).
void check_study(const design::GearReliefProblem& problem, const ReliabilityOptions& options) {
    options.validate("reliability");
    require(problem.objective() == design::GearObjective::peak_to_peak, "reliability", "objective",
            design::to_string(problem.objective()), "the rule: the study is on the STE peak to peak");
    (void)options.tolerance.check_against(problem.model().geometry(), problem.torque(), "reliability", "tol_mag_um",
                                          "tol_roll_deg", "within");
}

std::optional<double> value_if_ok(const opt::Evaluation& e) {
    return e.ok ? std::optional<double>(e.value) : std::nullopt;
}
}  // namespace

ReliabilityEvaluations evaluate_reliability(const design::GearReliefProblem& problem, const ReliefDesign& nominal,
                                            const ReliabilityOptions& options, std::size_t first, std::size_t end) {
    check_study(problem, options);
    require(first <= end && end <= options.samples, "reliability", "samples",
            std::to_string(first) + ".." + std::to_string(end), "the rule: 0 <= first <= end <= samples");
    const ReliefParameters nominal_parameters = from_design_vector(problem.parameters(nominal));
    const ReliefParameters sigma = options.tolerance.sigmas();
    const std::vector<Sample> samples =
        draw_samples(options, nominal_parameters, sigma, problem.model().geometry(), first, end);
    const std::vector<std::vector<double>> points = study_points(nominal_parameters, samples, problem, sigma);

    const auto t0 = std::chrono::steady_clock::now();
    opt::EvaluationRecorder recorder(problem);
    const std::vector<opt::Evaluation> ev = recorder.evaluate_batch(points, options.threads);
    ReliabilityEvaluations out;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.first_sample = first;
    for (std::size_t k = 0; k < ev.size(); ++k)
        (k < fixed_designs() ? out.fixed_um : out.samples_um).push_back(value_if_ok(ev[k]));
    return out;
}

ReliabilitySummary summarize_reliability(const design::GearReliefProblem& problem, const ReliefDesign& nominal,
                                         const ReliabilityOptions& options, const ReliabilityEvaluations& all) {
    check_study(problem, options);
    ensure(all.first_sample == 0 && all.samples_um.size() == options.samples && all.fixed_um.size() == fixed_designs(),
           "summarize_reliability", "evaluations", all.samples_um.size(), "the rule: every sample of the study");
    const PairGeometry& g = problem.model().geometry();
    ReliabilitySummary st;
    st.options = options;
    st.nominal = nominal;
    st.nominal_parameters = from_design_vector(problem.parameters(nominal));
    st.torque_Nmm = problem.torque();
    st.warnings = g.warnings;
    const ReliefParameters sigma = options.tolerance.sigmas();
    st.samples = draw_samples(options, st.nominal_parameters, sigma, g, 0, options.samples);
    for (const Sample& s : st.samples) {
        st.ends_clamped += s.parameters.ends_clamped;
        st.overlaps_merged += s.parameters.overlaps_merged;
        st.negative_magnitudes += s.parameters.negative_magnitudes;
    }
    st.exact_evaluations = fixed_designs() + options.samples;
    st.seconds = all.seconds;
    if (!all.fixed_um[0]) throw NumericalError("reliability: the nominal design's load sharing did not converge");
    if (!all.fixed_um[1]) throw NumericalError("reliability: the unmodified pair's load sharing did not converge");
    st.nominal_um = *all.fixed_um[0];
    st.baseline_um = *all.fixed_um[1];

    std::vector<double> pp;  // the successful samples' p-p
    for (std::size_t k = 0; k < options.samples; ++k)
        if (const auto& v = all.samples_um[k]) st.samples[k].peak_to_peak_um = *v, pp.push_back(*v);
    st.evaluated = pp.size();
    st.failed = options.samples - pp.size();
    if (pp.size() < 2)
        throw NumericalError("reliability: only " + std::to_string(pp.size()) + " of " +
                             std::to_string(options.samples) + " samples converged in the load sharing");
    sample_statistics(st, pp);
    increase_bands(st, pp);
    sensitivities(st, all.fixed_um, sigma);
    return st;
}

ReliabilitySummary run_reliability(const design::GearReliefProblem& problem, const ReliefDesign& nominal,
                                   const ReliabilityOptions& options) {
    return summarize_reliability(problem, nominal, options,
                                 evaluate_reliability(problem, nominal, options, 0, options.samples));
}

}  // namespace gearopt::reliability
