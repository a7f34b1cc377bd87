// CMA-ES with restarts on the box scaled to [0,1]^d (docs/theory.md §11):
// (mu/mu_w, lambda) weighted recombination, cumulative step-size adaptation, rank-one and rank-mu
// covariance updates (Hansen's tutorial defaults). Samples outside the box are projected onto it and the
// projected point is both evaluated and used for the update (the mean stays inside; optima on a face of
// the box, such as a zero relief magnitude, are reachable).
//
// Multi-start: the first runs start from the given designs (e.g. the surrogate GA's best distinct
// designs) with step size sigma_start; later runs start from uniform random means with sigma0 and a
// population grown by ipop_factor per restart (IPOP). A run ends when its step size collapses, its best
// values stall, or the covariance becomes ill-conditioned; then the next one starts, until the budget.
//
// Determinism: all draws come from one Rng in the calling thread (Box-Muller, written out); populations
// are evaluated with EvaluationRecorder::evaluate_batch (results by index), so a seed gives the same run
// for any thread count. Every evaluation is exact and recorded.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <gearopt/optimize/problem.hpp>

namespace gearopt::opt {

struct CmaesOptions {
    std::size_t max_evaluations = 1000;       ///< exact evaluations of this call
    double sigma0 = 0.3;                      ///< step size of a random-start run (scaled units), (0, 1]
    double sigma_start = 0.1;                 ///< step size of a run started from a given design, (0, 1]
    std::size_t lambda = 0;                   ///< population; 0 = 4 + floor(3 ln d)
    double ipop_factor = 2.0;                 ///< population growth per random restart, >= 1
    std::vector<std::vector<double>> starts;  ///< problem units; the means of the first runs
    double tol_x = 1e-6;                      ///< a run ends when sigma * sqrt(max eigenvalue) < tol_x
    double tol_fun = 1e-9;                    ///< ... or its generation-best values span < tol_fun (relative)
    std::size_t stall_generations = 0;        ///< ... or its best has not improved for this many generations;
                                              ///< 0 = 10 + ceil(30 d / lambda) (Hansen's TolStagnation-like)
    /// false: a run ends only with the budget or an ill-conditioned covariance (no tol_x, tol_fun or stall
    /// stop), so a call is one run unless its covariance breaks down
    bool stop_on_convergence = true;
    std::size_t prescreen_factor = 1;    ///< > 1: draw this many x lambda offspring, evaluate the lambda
                                         ///< best by a Kriging model of the run's latest points; 1 = off
    std::size_t prescreen_points = 120;  ///< training points of that model (the latest exact ones)
    /// If set (and prescreen_factor > 1): asked once per call, before its first pre-selected generation (after
    /// the exact evaluations of the first generations, which pre-selection does not change); false: no
    /// pre-selection in this call. The pipeline's measured rule (surrogate_rule.hpp).
    std::function<bool()> prescreen_gate;
    /// If set: after each generation's exact evaluations, with the Kriging predictions it made (0 without).
    std::function<void(std::size_t predictions)> on_generation;
    std::uint64_t seed = 1;
    unsigned threads = 1;  ///< evaluation threads (0 = hardware); results do not depend on it

    void validate(std::size_t dimension) const;  ///< InputError "CmaesOptions: KEY = VALUE violates RULE"
};

struct CmaesResult {
    RunStatus status = RunStatus::not_run;
    std::vector<double> best_x;  ///< best exactly evaluated point (problem units); empty if none
    double best_value = 0.0;     ///< +inf if none
    std::size_t evaluations = 0, failures = 0;
    std::size_t runs = 0;  ///< CMA-ES runs started (1 + restarts)
    std::size_t generations = 0;
    std::size_t predictions = 0;  ///< Kriging predictions of the pre-selection (drawn candidates ranked)
};

[[nodiscard]] CmaesResult run_cmaes(EvaluationRecorder& recorder, const CmaesOptions& options);
[[nodiscard]] CmaesResult run_cmaes(const Problem& problem, const CmaesOptions& options);

}  // namespace gearopt::opt
