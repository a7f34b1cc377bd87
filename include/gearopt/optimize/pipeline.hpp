// gearopt's default optimizer (docs/optimizer.md; docs/theory.md §11): phases on one exact-evaluation budget,
// one wall-time limit and one recorder (every exact evaluation counts, probes included):
//   1. screening: a short CMA-ES phase (cmaes_fraction; automatic: cmaes_evaluations or 40 % of the budget),
//      preceded, if ga_fraction > 0, by the surrogate GA on that share (automatic: none, measured). Kriging
//      pre-selection in these phases (the GA's prescreening, CMA-ES's offspring pre-selected by
//      cmaes.prescreen_factor) follows `surrogate`: automatic = the measured rule of surrogate_rule.hpp, asked
//      per phase after its first exact evaluations (which pre-selection does not change), on, or off;
//   2. the basin search (basin_search.hpp): starts from the recorder's best, the problem's initial designs,
//      random points, perturbations and recombinations of the best basins and their alternative designs, each
//      polished coarsely (the minimax trust region for a peak-to-peak, BOBYQA otherwise), the results grouped
//      into basins; it stops at its share of the limits or when the best basin has been confirmed;
//   3. the fine polish of the best design on what is left (at least final_fraction of the budget).
// Every reported value is an exact evaluation (a surrogate only ranks candidates); the result is the best
// exactly evaluated point, with the basin report, the surrogate decisions and one history row per GA or
// CMA-ES generation, basin-search start and polish.
#pragma once

#include <gearopt/optimize/basin_search.hpp>
#include <gearopt/optimize/cmaes.hpp>
#include <gearopt/optimize/minimax.hpp>
#include <gearopt/optimize/polish.hpp>
#include <gearopt/optimize/surrogate_ga.hpp>
#include <gearopt/optimize/surrogate_rule.hpp>

#include <string>

namespace gearopt::opt {

enum class PolishKind { automatic, minimax, bobyqa, none };  ///< automatic: minimax if has_curve(), else bobyqa
[[nodiscard]] std::string to_string(PolishKind kind);

struct PipelineOptions {
    std::size_t budget = 60000;  ///< exact evaluations at most, everything included
    double max_seconds = 10.0;   ///< wall-time limit of the run [s]; 0 = none (the budget alone)
    /// Share of the surrogate GA phase, [0, 0.9], or -1 = automatic: 0 (measured: the phase lost at equal exact
    /// evaluations on the robust and load-range cases; docs/optimizer.md).
    double ga_fraction = -1.0;
    /// Kriging pre-selection in the screening phases: automatic (the measured rule, surrogate_rule.hpp), on,
    /// or off (no surrogate GA phase, CMA-ES without pre-selection).
    SurrogateMode surrogate = SurrogateMode::automatic;
    /// The rule's break-even: pre-selection is on when the model's work per generation takes at most this
    /// many times the wall time of the generation's exact evaluations (docs/optimizer.md, "The surrogate:
    /// where it pays", measured with gearopt bench --extra-cost-ms), > 0.
    double surrogate_break_even = 0.1;
    /// Share of a CMA-ES phase before the basin search, [0, 0.9], or -1 = automatic: cmaes_evaluations or 40 %
    /// of the budget, whichever is smaller (a good first basin quickly, which a short run then works around).
    double cmaes_fraction = -1.0;
    std::size_t cmaes_evaluations = 400;  ///< the automatic CMA-ES phase's evaluations
    bool cmaes_restarts = true;  ///< false: the CMA-ES phase is one run to its end (CmaesOptions::stop_on_convergence)
    double final_fraction = 0.02;               ///< share kept for the fine polish of the best design, [0, 0.5]
    std::size_t final_evaluations = 300;        ///< ... and at most this many exact evaluations for it
    PolishKind polish = PolishKind::automatic;  ///< the basin search's and the final polish; none: no polish
    BasinSearchOptions basins;                  ///< the global phase (its limits, seed and threads are set from these)
    /// The CMA-ES phase (max_evaluations, seed and threads set here); population 20 (not CMA-ES's own
    /// 4 + 3 ln d), as in the earlier pipeline; offspring pre-selection factor 6 where the surrogate is on.
    CmaesOptions cmaes = [] {
        CmaesOptions c;
        c.lambda = 20;
        c.prescreen_factor = 6;
        return c;
    }();
    MinimaxPolishOptions minimax;  ///< max_evaluations set per polish
    PolishOptions bobyqa;          ///< max_evaluations set per polish
    std::uint64_t seed = 1;
    unsigned threads = 1;

    void validate(std::size_t dimension) const;  ///< InputError "PipelineOptions: KEY = VALUE violates RULE"
};

/// One row of a pipeline run's history: after a GA or CMA-ES generation, a basin-search start or the polish.
struct PipelineHistoryRow {
    std::string phase;                      ///< "surrogate GA", "CMA-ES", "basin search", "polish"
    std::size_t step = 0;                   ///< generation (GA from 0: its initial design), start, or 0
    std::size_t evaluations = 0;            ///< exact evaluations of the run so far
    double best = 0.0;                      ///< best exact value so far (+inf if none)
    std::size_t surrogate_predictions = 0;  ///< Kriging predictions of the run so far
    double seconds = 0.0;                   ///< wall time of the run so far [s]
};

struct PipelineResult {
    RunStatus status = RunStatus::not_run;
    std::vector<double> best_x;
    double best_value = 0.0;
    std::size_t evaluations = 0, failures = 0;
    std::size_t ga_evaluations = 0, cmaes_evaluations = 0, basin_evaluations = 0, polish_evaluations = 0;
    double ga_best = 0.0, cmaes_best = 0.0, basin_best = 0.0;  ///< best after each phase (+inf if none)
    std::size_t cmaes_runs = 0, cmaes_generations = 0;
    BasinSearchResult basins;  ///< the basins found, the starts, why the search stopped
    std::string polish_used;   ///< "minimax", "bobyqa" or "none"
    std::string polish_stop_reason;
    std::string stop_reason;  ///< why the run ended: its limit, or the confirmation of the best basin
    double seconds = 0.0;
    GaResult ga;                                         ///< the surrogate GA's run (empty history if skipped)
    std::size_t surrogate_predictions = 0;               ///< Kriging predictions (GA pool members, CMA-ES drawn)
    std::vector<SurrogateDecision> surrogate_decisions;  ///< one per screening phase that could pre-select
    std::vector<PipelineHistoryRow> history;
};

/// `ga` and `surrogate` are the screening GA's settings (the same structs the paper's GA and the surrogate
/// GA take, so a config holds each once); its n_iter and initial design are sized from the budget, its
/// seed and threads are options.seed / options.threads.
[[nodiscard]] PipelineResult run_pipeline(EvaluationRecorder& recorder, const PipelineOptions& options,
                                          const GaOptions& ga = GaOptions{},
                                          const SurrogateGaOptions& surrogate = SurrogateGaOptions{});
[[nodiscard]] PipelineResult run_pipeline(const Problem& problem, const PipelineOptions& options,
                                          const GaOptions& ga = GaOptions{},
                                          const SurrogateGaOptions& surrogate = SurrogateGaOptions{});

/// Phase 3 alone: the polish (options.polish; automatic: minimax if the problem has a curve, else BOBYQA)
/// of the recorder's best point with at most `budget` exact evaluations; returns the evaluations. `result`
/// (optional) receives the polish used and its stop reason.
std::size_t polish_best(EvaluationRecorder& recorder, const PipelineOptions& options, std::size_t budget,
                        PipelineResult* result = nullptr);
/// The same polish from `start` (problem units); not run (status not_run, no best point) where options.polish
/// is none or `budget` < 2.
[[nodiscard]] PolishResult polish_from(EvaluationRecorder& recorder, std::span<const double> start,
                                       const PipelineOptions& options, std::size_t budget);

}  // namespace gearopt::opt
