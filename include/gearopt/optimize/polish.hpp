// Local derivative-free polish of a GA champion with NLopt (BOBYQA by default, SBPLX or Nelder-Mead
// selectable), in the box scaled to [0,1]^d (docs/theory.md §11):
//   - finite bounds, initial step <= half the (unit) range, an exact-evaluation budget;
//   - NLopt's returned point is not trusted: the polish keeps its own best exactly evaluated point,
//     clipped into the bounds (results can sit an ulp outside);
//   - the stop reason is recorded as text ("maximum evaluations reached" is a normal stop);
//   - no exception crosses the NLopt C callback: it is stored, the run is force-stopped, and the
//     exception is rethrown after NLopt returns;
//   - a failed exact evaluation is counted and returned to NLopt as a penalty (the worst value seen so
//     far + max(1, |worst - best|)), never as NaN or inf, which would corrupt the quadratic model.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <gearopt/optimize/problem.hpp>

namespace gearopt::opt {

enum class LocalAlgorithm { bobyqa, sbplx, nelder_mead };
[[nodiscard]] std::string to_string(LocalAlgorithm algorithm);

struct PolishOptions {
    LocalAlgorithm algorithm = LocalAlgorithm::bobyqa;
    /// Exact evaluations, the start point included: with the surrogate GA's 1000 and the baseline and the
    /// certification, a strategy "surrogate" run makes at most 1300.
    std::size_t max_evaluations = 298;
    double initial_step = 0.1;  ///< in scaled units, 0 < step <= 0.5
    double xtol_abs = 1e-7;     ///< scaled units, 0 disables
    double ftol_rel = 0.0;      ///< 0 disables

    void validate() const;  ///< InputError "PolishOptions: KEY = VALUE violates RULE"
};

struct PolishResult {
    RunStatus status = RunStatus::not_run;
    std::vector<double> start_x;  ///< problem units (clipped into the box)
    double start_value = 0.0;     ///< exact (+inf if the start failed)
    std::vector<double> best_x;   ///< best exactly evaluated point, inside the box
    double best_value = 0.0;
    std::size_t evaluations = 0;  ///< exact evaluations of the polish
    std::size_t failures = 0;
    std::string stop_reason;  ///< NLopt's, as text
    // No copy of the trace: the recorder holds it (a multi-start polishes hundreds of times on one recorder).
};

/// Polishes from `start` (#d, problem units).
[[nodiscard]] PolishResult polish(const Problem& problem, std::span<const double> start, const PolishOptions& options);
/// Same, recording into an existing recorder (e.g. after run_ga on the same recorder).
[[nodiscard]] PolishResult polish(EvaluationRecorder& recorder, std::span<const double> start,
                                  const PolishOptions& options);

/// Seeds NLopt's process-global random generator (used by its stochastic algorithms: CRS2, ISRES, ESCH,
/// MLSL, and by nothing in the default pipeline). The only place in gearopt that calls nlopt::srand:
/// a run that needs it calls this first, and such runs must not overlap in time (the state is global).
void seed_nlopt_generator(std::uint64_t seed);

}  // namespace gearopt::opt
