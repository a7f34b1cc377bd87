// One library call for gearopt's optimisation (Ceres style): OptimizeOptions (validated) ->
// optimize(problem, options) -> OptimizeSummary. The command `gearopt optimize` and the benchmark's
// "paper-ga[+polish]", "surrogate-ga[+polish]" and "pipeline*" methods run this very function, so a second
// front end does not re-implement GA -> polish -> certify.
//   strategy ga / surrogate: the paper's binary GA or the Kriging-prescreened GA, then (if polish) an
//     NLopt polish from the GA champion; pipeline: opt::run_pipeline (its own polish, PipelineOptions).
//   certification: the best design is evaluated once more, outside the recorder, and must give the very
//     value the run reported (status certification_failed otherwise).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <gearopt/optimize/binary_ga.hpp>
#include <gearopt/optimize/pipeline.hpp>
#include <gearopt/optimize/polish.hpp>
#include <gearopt/optimize/problem.hpp>
#include <gearopt/optimize/surrogate_ga.hpp>

namespace gearopt::opt {

enum class OptimizeStrategy { ga, surrogate, pipeline };
[[nodiscard]] std::string to_string(OptimizeStrategy strategy);  ///< "ga", "surrogate", "pipeline"

// Each concept once: `ga` is the one GA (the paper's GA of strategy ga, the GA operators of strategy
// surrogate and of the pipeline's screening phase; its on_generation reports every GA's progress),
// `surrogate` the one Kriging prescreening (strategy surrogate and the pipeline's screening GA).
struct OptimizeOptions {
    OptimizeStrategy strategy = OptimizeStrategy::pipeline;
    bool polish = true;            ///< ga / surrogate only (the pipeline's polish is pipeline.polish)
    GaOptions ga;                  ///< every GA (n_iter: strategies ga / surrogate; the pipeline sizes its own)
    SurrogateGaOptions surrogate;  ///< strategy surrogate and the pipeline's screening GA
    PolishOptions polish_options;  ///< ga / surrogate polish
    PipelineOptions pipeline;      ///< strategy pipeline (its phases; the GA settings are the two above)
    /// If set, written into ga and pipeline: one place to set what every strategy shares.
    std::optional<std::uint64_t> seed;
    std::optional<unsigned> threads;
    std::function<void()> on_polish_start;  ///< ga / surrogate: before the polish
    /// ga / surrogate polish: if set, the polish may use only what is left of this many exact evaluations
    /// (overrides polish_options.max_evaluations; no polish if nothing is left). The benchmark's budget.
    std::optional<std::size_t> total_budget;
    bool certify = true;  ///< re-evaluate the best design (one exact evaluation, not recorded)

    void validate(std::size_t dimension) const;  ///< InputError "OptimizeOptions: KEY = VALUE violates RULE"
};

enum class OptimizeStatus { completed, no_feasible_point, certification_failed };
[[nodiscard]] std::string to_string(OptimizeStatus status);

struct OptimizeSummary {
    OptimizeStatus status = OptimizeStatus::no_feasible_point;
    std::string message;                    ///< why, if status != completed
    std::vector<double> best_x;             ///< problem units; empty if no feasible point
    double best_value = 0.0;                ///< best exact value of the run
    std::optional<double> certified_value;  ///< the re-evaluation (== best_value when completed and certify)
    double before_polish = 0.0;             ///< best before the polish (GA best, or the pipeline's CMA-ES best)
    bool polished = false;
    std::string polish_used;  ///< "" if none (ga / surrogate), else the algorithm's name
    std::string polish_stop_reason;
    std::size_t evaluations = 0, failures = 0;  ///< exact evaluations of the run (recorder)
    std::size_t global_evaluations = 0;         ///< GA (ga / surrogate) or the pipeline's GA + CMA-ES phases
    std::size_t polish_evaluations = 0;
    std::size_t surrogate_predictions = 0;   ///< Kriging predictions (GA pool members; the pipeline's CMA-ES too)
    GaResult ga;                             ///< the GA's run (the pipeline's screening GA; empty history if none)
    std::optional<PipelineResult> pipeline;  ///< strategy pipeline
    std::vector<TraceEntry> trace;           ///< every exact evaluation in order
    double seconds = 0.0, global_seconds = 0.0, polish_seconds = 0.0, certify_seconds = 0.0;
};

/// Runs the strategy on `recorder` (which counts every exact evaluation; it may already hold some).
[[nodiscard]] OptimizeSummary optimize(EvaluationRecorder& recorder, const OptimizeOptions& options);
[[nodiscard]] OptimizeSummary optimize(const Problem& problem, const OptimizeOptions& options);

}  // namespace gearopt::opt
