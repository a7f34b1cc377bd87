// gearopt's default optimizer (docs/theory.md §11: continuous global phase, basin hopping and minimax
// polish): phases on one exact-evaluation budget and one recorder (every exact evaluation counts, probes
// included):
//   1. global screening: the surrogate GA (Kriging-prescreened GA operators) for ga_fraction of the
//      budget; its best distinct designs (mutual scaled distance >= start_separation) become starts;
//      ga_fraction = 0 skips it (CMA-ES then starts from random means);
//   2. continuous global phase: CMA-ES with multi-start from those designs, then IPOP restarts from
//      random means (cmaes.hpp), on what the GA and the phases after it (tail_fraction) leave;
//   3. with basin hopping (hop_fraction > 0; automatic for a problem with a curve): hops from the best
//      design, its Problem::alternative_designs first, then the fine polish of the best (hop_and_polish);
//   3'. without it: polish of the best design and the next best distinct ones: the minimax trust-region
//      polish (minimax.hpp) if the problem exposes its curve (a peak-to-peak), else NLopt BOBYQA (a smooth
//      objective such as the harmonics average, or a robust statistic); or none. Budget the polish leaves
//      unused goes back to CMA-ES restarts, and the polish runs again on the new best if it moved.
// Every value is exact; the result is the best exactly evaluated point.
#pragma once

#include <string>

#include <gearopt/optimize/cmaes.hpp>
#include <gearopt/optimize/minimax.hpp>
#include <gearopt/optimize/polish.hpp>
#include <gearopt/optimize/surrogate_ga.hpp>

namespace gearopt::opt {

enum class PolishKind { automatic, minimax, bobyqa, none };  ///< automatic: minimax if has_curve(), else bobyqa
[[nodiscard]] std::string to_string(PolishKind kind);

/// The pipeline's CMA-ES settings: CmaesOptions with lambda = 20.
[[nodiscard]] inline CmaesOptions pipeline_cmaes_defaults() {
    CmaesOptions c;
    c.lambda = 20;
    return c;
}

/// The automatic hop_fraction of a problem with a curve (tuned on case D, seeds 1-60; README).
inline constexpr double kAutoHopFraction = 0.54;

struct PipelineOptions {
    std::size_t budget = 1000;  ///< exact evaluations in all
    /// Share of the surrogate GA phase, [0, 0.9] (0 = none), or -1 = automatic: none if the problem has a
    /// curve (peak-to-peak, minimax polish), 0.25 otherwise — the better of the two on the tuning seeds
    /// of case D (no GA) and case E (GA) at 1000 evaluations.
    double ga_fraction = -1.0;
    std::size_t starts = 3;         ///< GA designs used as CMA-ES starts (0 = random starts only)
    double start_separation = 0.1;  ///< minimum scaled Euclidean distance between two starts
    double polish_fraction = 0.15;  ///< share reserved for the polish, [0, 0.9]
    PolishKind polish = PolishKind::automatic;
    std::size_t polish_starts = 3;  ///< designs polished after phase 2: the best, then the next best
                                    ///< distinct ones (start_separation apart), each to convergence
    double bound_snap = 0.0;        ///< before each polish, coordinates within this scaled distance of a
                                    ///< bound are tried on it (greedy, <= d exact evaluations); 0 = off
    /// Basin hopping after the CMA-ES phase (docs/theory.md §11): the share of the budget spent
    /// perturbing the best design and polishing it (a coarse polish that stops at hop_min_radius), again
    /// and again, keeping a result only if it is better (monotonic basin hopping); then final_fraction of
    /// the budget polishes the best to convergence. The CMA-ES phase gets what the GA, the hops and the
    /// final polish leave. 0 = off (CMA-ES, then polish_fraction for the polish, as before); -1 =
    /// automatic: kAutoHopFraction for a problem with a curve (minimax polish), off otherwise.
    double hop_fraction = -1.0;
    double hop_step = 0.15;             ///< perturbation: uniform in +-hop_step (scaled units) per coordinate
    std::size_t hop_coordinates = 8;    ///< coordinates perturbed per hop (a random subset), >= 1
    double hop_min_radius = 1e-3;       ///< the coarse polish of a hop stops below this trust radius
    std::size_t hop_evaluations = 200;  ///< at most this many exact evaluations per hop
    double final_fraction = 0.06;       ///< share kept for the fine polish of the best (with basin hopping)
    bool hop_alternatives = true;       ///< hops start from Problem::alternative_designs first (false: random only)
    /// max_evaluations, starts, seed and threads set here. The pipeline's CMA-ES population is 20 (not
    /// CMA-ES's 4 + 3 ln d = 10): better on case D at 1000 evaluations, seeds 1-15 and 101-115 (README).
    CmaesOptions cmaes = pipeline_cmaes_defaults();
    MinimaxPolishOptions minimax;  ///< max_evaluations set from the budget
    PolishOptions bobyqa;          ///< max_evaluations set from the budget
    std::uint64_t seed = 1;
    unsigned threads = 1;

    void validate(std::size_t dimension) const;  ///< InputError "PipelineOptions: KEY = VALUE violates RULE"
};

struct PipelineResult {
    RunStatus status = RunStatus::not_run;
    std::vector<double> best_x;
    double best_value = 0.0;
    std::size_t evaluations = 0, failures = 0;
    std::size_t ga_evaluations = 0, global_evaluations = 0, polish_evaluations = 0;
    double ga_best = 0.0, global_best = 0.0;  ///< best after the GA / the CMA-ES phase
    std::size_t cmaes_runs = 0;
    std::size_t hops = 0, hops_improved = 0;  ///< basin-hopping starts, and those that found a better design
    std::size_t hops_alternative = 0;         ///< of the hops: started from Problem::alternative_designs
    std::size_t hop_evaluations = 0;
    std::string polish_used;  ///< "minimax", "bobyqa" or "none"
    std::string polish_stop_reason;
    GaResult ga;  ///< the surrogate GA's run (empty history if skipped)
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

/// Phase 3 alone: polishes the recorder's best point with options.polish (automatic: minimax if the
/// problem has a curve, else BOBYQA), then, if options.polish_starts > 1, the next best distinct designs
/// among the points the recorder kept (keep_points) from index first_point on, each with what is left of
/// `budget` exact evaluations; returns the polish evaluations (0 if nothing was polished). `result`
/// (optional) receives the polish used and its last stop reason.
std::size_t polish_designs(EvaluationRecorder& recorder, const PipelineOptions& options, std::size_t budget,
                           std::size_t first_point = 0, PipelineResult* result = nullptr);

/// Phase 3 with basin hopping alone (what run_pipeline does after CMA-ES when hop_fraction > 0): hops from
/// the recorder's best design until options.final_fraction of options.budget is left of `budget`, the fine
/// polish of the best, then hops with what is left; at most `budget` exact evaluations. `result`
/// (optional) receives the hop counts, the polish used and its evaluations. Returns the evaluations.
std::size_t hop_and_polish(EvaluationRecorder& recorder, const PipelineOptions& options, std::size_t budget,
                           PipelineResult* result = nullptr);

/// The share of the budget the phases after CMA-ES reserve: hop_fraction + final_fraction with basin
/// hopping (hop_fraction resolved for `problem`), else polish_fraction; 0 without a polish.
[[nodiscard]] double tail_fraction(const PipelineOptions& options, const Problem& problem);

/// The best designs of `values`/`points` (problem units), best first, each at scaled Euclidean
/// distance >= separation from those already chosen; at most `count`.
[[nodiscard]] std::vector<std::vector<double>> distinct_best(const std::vector<std::vector<double>>& points,
                                                             const std::vector<double>& values, const Bounds& bounds,
                                                             std::size_t count, double separation);

}  // namespace gearopt::opt
