// The one optimisation call (run.hpp): strategy, polish and certification, and the summary every front
// end reports from. No printing here: progress goes to the callbacks the caller sets.
#include <gearopt/optimize/run.hpp>

#include <chrono>

#include <gearopt/common/error.hpp>

namespace gearopt::opt {

std::string to_string(OptimizeStrategy strategy) {
    switch (strategy) {
        case OptimizeStrategy::ga:
            return "ga";
        case OptimizeStrategy::surrogate:
            return "surrogate";
        case OptimizeStrategy::pipeline:
            return "pipeline";
    }
    return "pipeline";
}

std::string to_string(OptimizeStatus status) {
    switch (status) {
        case OptimizeStatus::completed:
            return "completed";
        case OptimizeStatus::no_feasible_point:
            return "no_feasible_point";
        case OptimizeStatus::certification_failed:
            return "certification_failed";
    }
    return "completed";
}

namespace {
// The options as the strategies see them: the shared seed, threads and callback written in.
OptimizeOptions resolved(const OptimizeOptions& in) {
    OptimizeOptions o = in;
    if (o.seed) o.ga.seed = o.pipeline.seed = *o.seed;
    if (o.threads) o.ga.threads = o.pipeline.threads = *o.threads;
    return o;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// GA or surrogate GA, then the NLopt polish from its champion.
void run_ga_strategy(EvaluationRecorder& recorder, const OptimizeOptions& o, OptimizeSummary& s) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t before = recorder.evaluations();
    s.ga = o.strategy == OptimizeStrategy::ga ? run_ga(recorder, o.ga) : run_surrogate_ga(recorder, o.ga, o.surrogate);
    s.global_evaluations = recorder.evaluations() - before;
    s.global_seconds = seconds_since(t0);
    if (s.ga.status != RunStatus::completed || s.ga.best_x.empty()) {
        s.message = "the GA found no design whose evaluation succeeded (" + to_string(s.ga.status) + ")";
        return;
    }
    s.status = OptimizeStatus::completed;
    s.best_x = s.ga.best_x, s.best_value = s.before_polish = s.ga.best_value;
    if (!o.polish) return;
    PolishOptions p = o.polish_options;
    if (o.total_budget) {
        if (recorder.evaluations() >= *o.total_budget) return;
        p.max_evaluations = *o.total_budget - recorder.evaluations();
    }
    if (o.on_polish_start) o.on_polish_start();
    const auto t1 = std::chrono::steady_clock::now();
    const PolishResult pol = polish(recorder, s.ga.best_x, p);
    s.polish_seconds = seconds_since(t1);
    s.polished = true;
    s.polish_used = to_string(p.algorithm);
    s.polish_stop_reason = pol.stop_reason;
    s.polish_evaluations = pol.evaluations;
    if (pol.best_value < s.best_value) s.best_value = pol.best_value, s.best_x = pol.best_x;
}

void run_pipeline_strategy(EvaluationRecorder& recorder, const OptimizeOptions& o, OptimizeSummary& s) {
    const auto t0 = std::chrono::steady_clock::now();
    s.pipeline = run_pipeline(recorder, o.pipeline, o.ga, o.surrogate);
    s.global_seconds = seconds_since(t0);  // all three phases: the pipeline does not time them apart
    const PipelineResult& pr = *s.pipeline;
    s.ga = pr.ga;
    if (pr.status != RunStatus::completed) {
        s.message = "the pipeline found no design whose evaluation succeeded (" + to_string(pr.status) + ")";
        return;
    }
    s.status = OptimizeStatus::completed;
    s.best_x = pr.best_x, s.best_value = pr.best_value, s.before_polish = pr.basin_best;
    s.global_evaluations = pr.ga_evaluations + pr.cmaes_evaluations + pr.basin_evaluations;
    s.polish_used = pr.polish_used, s.polish_stop_reason = pr.polish_stop_reason;
    s.polish_evaluations = pr.polish_evaluations;
    s.polished = pr.polish_used != "none";
}
}  // namespace

void OptimizeOptions::validate(std::size_t dimension) const {
    const std::string w = "OptimizeOptions";
    if (threads) require(*threads <= 256, w, "threads", *threads, "threads <= 256 (0 = all cores)");
    if (total_budget) require(*total_budget >= 1, w, "total_budget", *total_budget, "total_budget >= 1");
    const OptimizeOptions o = resolved(*this);
    switch (o.strategy) {
        case OptimizeStrategy::ga:
            o.ga.validate(dimension);
            break;
        case OptimizeStrategy::surrogate:
            o.surrogate.validate(dimension, o.ga);
            break;
        case OptimizeStrategy::pipeline:
            o.pipeline.validate(dimension);
            break;
    }
    if (o.strategy != OptimizeStrategy::pipeline && o.polish && !o.total_budget) o.polish_options.validate();
}

OptimizeSummary optimize(EvaluationRecorder& recorder, const OptimizeOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    const Problem& problem = recorder.problem();
    options.validate(problem.dimension());
    const OptimizeOptions o = resolved(options);
    OptimizeSummary s;
    if (o.strategy == OptimizeStrategy::pipeline)
        run_pipeline_strategy(recorder, o, s);
    else
        run_ga_strategy(recorder, o, s);
    if (s.pipeline)
        s.surrogate_predictions = s.pipeline->surrogate_predictions;  // the GA's and CMA-ES's
    else
        for (const auto& h : s.ga.history)
            if (h.surrogate) s.surrogate_predictions += h.surrogate->novel_candidates;
    if (s.status == OptimizeStatus::completed && o.certify) {
        // The reported value must be reproducible from the reported design alone.
        const auto t1 = std::chrono::steady_clock::now();
        try {
            s.certified_value = problem.evaluate(s.best_x);
        } catch (const NumericalError&) {
            s.certified_value.reset();
        }
        s.certify_seconds = seconds_since(t1);
        if (!s.certified_value || *s.certified_value != s.best_value) {
            s.status = OptimizeStatus::certification_failed;
            s.message = "certification failed: re-evaluation of the best design did not give its recorded value";
        }
    }
    s.evaluations = recorder.evaluations(), s.failures = recorder.failures();
    s.trace = recorder.trace();
    s.seconds = seconds_since(t0);
    return s;
}

OptimizeSummary optimize(const Problem& problem, const OptimizeOptions& options) {
    EvaluationRecorder recorder(problem);
    return optimize(recorder, options);
}

}  // namespace gearopt::opt
