// The default optimizer: screening, the basin search, the fine polish (see the header).
#include <gearopt/optimize/pipeline.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/common/units.hpp>

#include <algorithm>
#include <cmath>

namespace gearopt::opt {

namespace {
// The GA phase fits the budget only if it can evaluate an initial population and one generation.
// `g` and `s` receive the caller's GA and prescreening settings, sized to the budget.
bool ga_phase(const PipelineOptions& o, std::size_t ga_budget, GaOptions& g, SurrogateGaOptions& s) {
    const std::size_t k = s.exact_per_generation;
    if (ga_budget < g.n_pop + k) return false;
    s.initial_design_size = std::max(g.n_pop, std::min(s.initial_design_size, ga_budget - k));
    g.n_iter = (ga_budget - s.initial_design_size) / k;
    g.seed = o.seed;
    g.threads = o.threads;
    return g.n_iter >= 1;
}

// The measured rule of surrogate_rule.hpp for the pipeline's phases: the seconds of one exact evaluation are
// measured once, on the run's first exact evaluations (those before the first gate: the GA's initial design
// or CMA-ES's first generation, which pre-selection leaves unchanged), the model's per phase.
class SurrogateGates {
public:
    SurrogateGates(const EvaluationRecorder& rec, const PipelineOptions& o, PipelineResult& res)
        : rec_(rec), o_(o), res_(res), eval0_(rec.evaluations()), t0_(rec.seconds()) {}

    bool decide(const std::string& phase, std::size_t exact_per_generation, const SurrogateModelSize& size) {
        double model = 0.0;
        if (o_.surrogate == SurrogateMode::automatic) {
            if (exact_seconds_ < 0.0) {
                const std::size_t n = rec_.evaluations() - eval0_;
                exact_seconds_ = n ? (rec_.seconds() - t0_) / double(n) : 0.0;
            }
            model = measure_model_seconds(rec_.problem().dimension(), size);
        }
        res_.surrogate_decisions.push_back(decide_surrogate(phase, o_.surrogate, exact_seconds_, exact_per_generation,
                                                            model, o_.surrogate_break_even));
        return res_.surrogate_decisions.back().on;
    }

private:
    const EvaluationRecorder& rec_;
    const PipelineOptions& o_;
    PipelineResult& res_;
    std::size_t eval0_;
    double t0_;
    double exact_seconds_ = -1.0;
};

PolishKind resolved_polish(const PipelineOptions& o, const Problem& problem) {
    PolishKind kind = o.polish;
    if (kind == PolishKind::automatic) kind = problem.has_curve() ? PolishKind::minimax : PolishKind::bobyqa;
    if (kind == PolishKind::minimax && !problem.has_curve())
        throw input_error("pipeline", "polish", "minimax",
                          "the rule: the minimax polish needs a peak-to-peak objective (a curve)");
    return kind;
}
}  // namespace

std::string to_string(PolishKind k) {
    switch (k) {
        case PolishKind::minimax:
            return "minimax";
        case PolishKind::bobyqa:
            return "bobyqa";
        case PolishKind::none:
            return "none";
        case PolishKind::automatic:
            break;
    }
    return "automatic";
}

void PipelineOptions::validate(std::size_t dimension) const {
    const std::string w = "PipelineOptions";
    require(budget >= 10, w, "budget", budget, "budget >= 10");
    require(max_seconds >= 0.0 && std::isfinite(max_seconds), w, "max_seconds", max_seconds,
            "max_seconds >= 0 (0: no time limit)");
    require(ga_fraction == -1.0 || (ga_fraction >= 0.0 && ga_fraction <= 0.9), w, "ga_fraction", ga_fraction,
            "ga_fraction = -1 (automatic) or 0 <= ga_fraction <= 0.9");
    require(cmaes_fraction == -1.0 || (cmaes_fraction >= 0.0 && cmaes_fraction <= 0.9), w, "cmaes_fraction",
            cmaes_fraction, "cmaes_fraction = -1 (automatic) or 0 <= cmaes_fraction <= 0.9");
    require(final_fraction >= 0.0 && final_fraction <= 0.5, w, "final_fraction", final_fraction,
            "0 <= final_fraction <= 0.5");
    const double cmaes_share = cmaes_fraction < 0.0 ? 0.4 : cmaes_fraction;
    require(std::max(ga_fraction, 0.0) + cmaes_share + final_fraction < 1.0, w,
            "ga_fraction + cmaes_fraction + final_fraction", std::max(ga_fraction, 0.0) + cmaes_share + final_fraction,
            "< 1 (the basin search needs a share; automatic ones count as 0 and 0.4)");
    require(surrogate_break_even > 0.0 && std::isfinite(surrogate_break_even), w, "surrogate_break_even",
            surrogate_break_even, "surrogate_break_even > 0");
    require(final_evaluations >= 2, w, "final_evaluations", final_evaluations, "final_evaluations >= 2");
    BasinSearchOptions b = basins;
    b.max_evaluations = std::max<std::size_t>(1, b.max_evaluations);
    b.validate(dimension);
    cmaes.validate(dimension);
    minimax.validate();
    bobyqa.validate();
}

PolishResult polish_from(EvaluationRecorder& rec, std::span<const double> start, const PipelineOptions& o,
                         std::size_t budget) {
    if (budget < 2) return {};
    const PolishKind kind = resolved_polish(o, rec.problem());
    if (kind == PolishKind::minimax) {
        MinimaxPolishOptions m = o.minimax;
        m.max_evaluations = budget;
        m.threads = o.threads;
        return minimax_polish(rec, start, m);
    }
    if (kind == PolishKind::bobyqa) {
        PolishOptions b = o.bobyqa;
        b.max_evaluations = budget;
        return polish(rec, start, b);
    }
    return {};
}

std::size_t polish_best(EvaluationRecorder& rec, const PipelineOptions& o, std::size_t budget, PipelineResult* res) {
    if (!rec.has_best()) return 0;
    const std::vector<double> start = rec.best_x();
    const PolishResult p = polish_from(rec, start, o, budget);
    if (p.status == RunStatus::not_run) return 0;
    if (res) {
        res->polish_used = to_string(resolved_polish(o, rec.problem()));
        res->polish_stop_reason = p.stop_reason;
    }
    return p.evaluations;
}

PipelineResult run_pipeline(const Problem& problem, const PipelineOptions& options, const GaOptions& ga,
                            const SurrogateGaOptions& surrogate) {
    EvaluationRecorder recorder(problem);
    return run_pipeline(recorder, options, ga, surrogate);
}

PipelineResult run_pipeline(EvaluationRecorder& rec, const PipelineOptions& o, const GaOptions& ga,
                            const SurrogateGaOptions& surrogate) {
    const Problem& problem = rec.problem();
    validate_problem(problem);
    o.validate(problem.dimension());
    const std::size_t eval0 = rec.evaluations(), fail0 = rec.failures(), end = eval0 + o.budget;
    const double t0 = rec.seconds();
    const double time_limit = o.max_seconds > 0.0 ? o.max_seconds : kInf;
    auto used = [&] { return rec.evaluations() - eval0; };
    auto share = [&](double f) { return static_cast<std::size_t>(std::round(f * double(o.budget))); };
    PipelineResult res;
    res.polish_used = "none";
    const PolishKind kind = resolved_polish(o, problem);
    SurrogateGates gates(rec, o, res);
    auto row = [&](const char* phase, std::size_t step) {
        res.history.push_back({phase, step, used(), rec.best_value(), res.surrogate_predictions, rec.seconds() - t0});
    };

    // 1. Screening: the surrogate GA, then CMA-ES (the whole budget without a polish: nothing else to do).
    GaOptions g = ga;
    SurrogateGaOptions s = surrogate;
    // Automatic: no GA phase. Measured (docs/optimizer.md, "The surrogate: where it pays"): at equal exact
    // evaluations the surrogate GA's quarter of the budget lost to CMA-ES and the basin search on the robust and
    // the load-range cases, and the peak-to-peak's minimax structure is the basin search's.
    const double ga_fraction = o.surrogate == SurrogateMode::off ? 0.0 : std::max(0.0, o.ga_fraction);
    if (ga_fraction > 0.0 && ga_phase(o, share(ga_fraction), g, s)) {
        s.gate = [&gates, &s] {
            return gates.decide("surrogate GA", s.exact_per_generation,
                                {s.kriging.max_points, s.refit_period, s.pool_size, s.kriging});
        };
        g.on_generation = [&row, &res, user = ga.on_generation](const GenerationRecord& h) {
            if (h.surrogate) res.surrogate_predictions += h.surrogate->novel_candidates;
            row("surrogate GA", h.generation);
            if (user) user(h);
        };
        res.ga = run_surrogate_ga(rec, g, s);
    }
    res.ga_evaluations = used();
    res.ga_best = rec.best_value();
    const std::size_t cmaes_budget = kind == PolishKind::none  ? end - rec.evaluations()
                                     : o.cmaes_fraction >= 0.0 ? share(o.cmaes_fraction)
                                                               : std::min(o.cmaes_evaluations, share(0.4));
    if (cmaes_budget > 0 && rec.evaluations() + cmaes_budget <= end) {
        CmaesOptions c = o.cmaes;
        c.seed = o.seed;
        c.threads = o.threads;
        c.max_evaluations = cmaes_budget;
        c.stop_on_convergence = o.cmaes_restarts;  // false: one run on the whole phase (no restart)
        if (o.surrogate == SurrogateMode::off) c.prescreen_factor = 1;
        const std::size_t lambda =
            c.lambda ? c.lambda : 4 + static_cast<std::size_t>(std::floor(3.0 * std::log(double(problem.dimension()))));
        KrigingOptions k;  // as CMA-ES's pre-selection builds it
        k.max_points = c.prescreen_points;
        k.hyperparameter_points = std::min<std::size_t>(c.prescreen_points, 100);
        c.prescreen_gate = [&gates, lambda, k, &c] {
            return gates.decide("CMA-ES pre-selection", lambda,
                                {c.prescreen_points, 5, c.prescreen_factor * lambda, k});
        };
        std::size_t generation = 0;
        c.on_generation = [&](std::size_t predictions) {
            res.surrogate_predictions += predictions;
            row("CMA-ES", ++generation);
        };
        const CmaesResult cr = run_cmaes(rec, c);
        res.cmaes_runs = cr.runs, res.cmaes_generations = cr.generations;
    }
    res.cmaes_evaluations = used() - res.ga_evaluations;
    res.cmaes_best = rec.best_value();

    // 2. The basin search, up to the fine polish's share of the evaluations and of the time.
    const std::size_t final_budget = std::min(o.final_evaluations, std::max<std::size_t>(2, share(o.final_fraction)));
    res.basin_best = rec.best_value();
    if (kind != PolishKind::none && rec.evaluations() + final_budget < end) {
        BasinSearchOptions b = o.basins;
        b.max_evaluations = end - final_budget - rec.evaluations();
        b.max_seconds = std::isfinite(time_limit)
                            ? std::max(1e-9, (1.0 - o.final_fraction) * time_limit - (rec.seconds() - t0))
                            : BasinSearchOptions::kInfSeconds;
        b.minimax = o.minimax;
        b.bobyqa = o.bobyqa;
        b.seed = o.seed;
        b.threads = o.threads;
        std::size_t start = 0;
        b.on_start_done = [&] { row("basin search", ++start); };
        const std::size_t e = rec.evaluations();
        res.basins = basin_search(rec, b);
        res.basin_evaluations = rec.evaluations() - e;
        res.basin_best = rec.best_value();
        res.stop_reason = res.basins.stop_reason;
    } else {
        res.stop_reason = kind == PolishKind::none ? "no polish: CMA-ES on the whole budget" : "budget used";
    }

    // 3. The fine polish of the best design.
    if (kind != PolishKind::none && rec.evaluations() < end) {
        res.polish_evaluations = polish_best(rec, o, std::min(end - rec.evaluations(), o.final_evaluations), &res);
        if (res.polish_evaluations > 0) row("polish", 0);
    }

    res.evaluations = used();
    res.failures = rec.failures() - fail0;
    res.seconds = rec.seconds() - t0;
    set_run_best(res, rec.best_x(), rec.best_value());
    return res;
}

}  // namespace gearopt::opt
