// Optimizer benchmark (gearopt bench): every method runs on the same exact evaluator for several seeds;
// each run is the recorder's trace (best-so-far exact value and wall time after every exact
// evaluation, all optimizer and surrogate overhead included). From the traces this file computes the
// statistics of docs/theory.md §10: relative error against a best-known value at evaluation
// budgets and at wall times (median and quartiles over seeds), evaluations and seconds to reach a
// target, and the break-even exact-evaluation cost of the surrogate GA against the paper's GA.
//
// Conventions (stated once, used everywhere):
//   - relative error = (best_so_far - best_known) / |best_known|; +inf before the first success;
//   - at evaluation budget n, a run that planned a budget >= n but stopped earlier (GA cache hits,
//     an NLopt stop) keeps its final value; a run whose planned budget is < n has no value (null);
//   - at wall time t, a run that ended before t has no value (null): it did not run that long
//     (carry_final = true instead keeps its final value: "what the budget gave by time t");
//   - a median / quartile over seeds is defined only if every seed has a value and it is finite;
//   - time / evaluations to a target: first trace entry with error <= target; the median is over
//     the successful seeds only, reported with the success rate (successes / seeds).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <gearopt/bench/methods.hpp>
#include <gearopt/optimize/problem.hpp>
#include <gearopt/optimize/run.hpp>

namespace gearopt::bench {

// ---- statistics on traces (pure functions) ----

[[nodiscard]] double relative_error(double value, double best_known);
/// Moré–Wild data profile of one method over the problem set formed by its seeded runs: for each κ, the
/// fraction of runs whose best-so-far passes the convergence test f <= f_L + τ (f_0 − f_L) within
/// κ (d + 1) exact evaluations (d the dimension; f_L = best_known; f_0 = the run's first exact value,
/// since population methods have no common start point).
[[nodiscard]] std::vector<double> data_profile(const std::vector<BenchRun>& runs, double tau, double best_known,
                                               std::size_t dimension, const std::vector<double>& kappas);
/// Best-so-far after `n` exact evaluations (convention above); nullopt if the run's budget is < n.
[[nodiscard]] std::optional<double> best_at_evaluations(const BenchRun& run, std::size_t n);
/// Best-so-far at wall time t [s] (+inf if no success yet); nullopt if the run ended before t, unless
/// carry_final (then its final value).
[[nodiscard]] std::optional<double> best_at_seconds(const BenchRun& run, double t, bool carry_final = false);

/// Median and quartiles (linear interpolation between order statistics, "type 7").
struct Quartiles {
    double q25 = 0.0, median = 0.0, q75 = 0.0;
};
/// nullopt if `values` is empty or one of them is nullopt or non-finite.
[[nodiscard]] std::optional<Quartiles> quartiles(std::span<const std::optional<double>> values);

/// Relative-error quartiles over runs at a budget / a wall time.
[[nodiscard]] std::optional<Quartiles> error_at_evaluations(std::span<const BenchRun> runs, std::size_t n,
                                                            double best_known);
[[nodiscard]] std::optional<Quartiles> error_at_seconds(std::span<const BenchRun> runs, double t, double best_known,
                                                        bool carry_final = false);

/// The first trace entry whose relative error is <= target.
struct TargetHit {
    std::size_t evaluations = 0;
    double seconds = 0.0;
};
[[nodiscard]] std::optional<TargetHit> first_hit(const BenchRun& run, double target, double best_known);

struct TargetStats {
    std::optional<double> median_evaluations;  ///< over successful runs; nullopt if none
    std::optional<double> median_seconds;
    double success_rate = 0.0;  ///< successes / runs
};
[[nodiscard]] TargetStats target_stats(std::span<const BenchRun> runs, double target, double best_known);

// ---- break-even of the surrogate GA against the paper's GA ----

/// Wall time of a run beyond its exact evaluations: seconds - evaluations * eval_seconds (>= 0).
[[nodiscard]] double overhead_seconds(const BenchRun& run, double eval_seconds);

struct BreakEven {
    double target = 0.0;                                          ///< relative error used
    std::string target_rule;                                      ///< "1 %" or why another level was used
    std::optional<double> surrogate_evaluations, ga_evaluations;  ///< medians to the target
    std::optional<double> surrogate_overhead_s, ga_overhead_s;    ///< median overhead up to the target
    std::optional<double> surrogate_overhead_per_generation_ms;   ///< whole runs
    std::optional<double> eval_ms;  ///< the exact-evaluation cost above which the surrogate wins
    std::string note;               ///< why eval_ms is null, or how it was derived
};
/// Model: time to target = E * c + O, with E evaluations and O overhead up to the target (medians over
/// successful seeds), c the cost of one exact evaluation. The surrogate wins for
/// c > (O_s - O_g) / (E_g - E_s) when E_s < E_g; 0 if it also has less overhead; null if E_s >= E_g.
/// Target: 1 % if both methods reach it in at least half their seeds, else the larger of the two final
/// median errors (both reach it in median).
[[nodiscard]] BreakEven break_even(std::span<const BenchRun> surrogate, std::span<const BenchRun> ga, double best_known,
                                   double eval_seconds);

// ---- the whole benchmark (gearopt bench): one call, one summary ----

/// Mean wall time of one exact evaluation at random points (at most 200 evaluations or about 2 s).
[[nodiscard]] double measure_eval_seconds(const opt::Problem& problem);

struct BenchOptions {
    std::vector<std::string> methods;  ///< registry names (benchmark_methods()); empty = all built here
    std::uint64_t first_seed = 1;      ///< seeds first_seed .. first_seed + seeds - 1 per method
    std::size_t seeds = 15;
    std::size_t budget = 5000;  ///< exact evaluations per run
    /// Reference of the relative errors (makes tables of separate runs comparable); a lower value found
    /// here replaces it. Default: the best of this run, refined by a long BOBYQA polish from its point.
    std::optional<double> best_known;
    BenchSettings settings;
    std::vector<std::size_t> report_evaluations = {100, 250, 500, 1000, 2500, 5000};  ///< error tables
    std::vector<double> report_seconds = {0.1, 0.3, 1.0, 3.0, 10.0};
    std::vector<double> report_targets = {0.01, 0.05};    ///< evaluations / seconds to these relative errors
    std::function<void(double eval_seconds)> on_start;    ///< progress: after measuring one evaluation
    std::function<void(const BenchRun&)> on_run;          ///< progress: after every run
    std::function<void(const BenchRun& best)> on_refine;  ///< progress: before the best-known refinement

    void validate() const;  ///< InputError "BenchOptions: KEY = VALUE violates RULE"
};

struct BenchErrorAtEvaluations {
    std::size_t evaluations = 0;
    std::optional<Quartiles> error;
};
struct BenchErrorAtSeconds {
    double seconds = 0.0;
    std::optional<Quartiles> error;                ///< runs that ended earlier have no value
    std::optional<Quartiles> error_final_carried;  ///< their final value carried
};
struct BenchTarget {
    double target = 0.0;
    TargetStats stats;
};
struct DataProfile {
    double tau = 0.0;
    std::vector<double> kappas, fraction;
};

struct BenchMethodSummary {
    std::string name;
    std::vector<BenchRun> runs;  ///< one per seed, in seed order
    std::vector<BenchErrorAtEvaluations> at_evaluations;
    std::vector<BenchErrorAtSeconds> at_seconds;
    std::vector<BenchTarget> targets;
    std::vector<DataProfile> data_profiles;  ///< Moré–Wild, tau 1e-1, 1e-2, 1e-3 (seeds as the problem set)
    double median_final_value = 0.0;         ///< upper median of the runs' best values
    double median_run_seconds = 0.0;
};

struct BenchBestKnown {
    double value = 0.0;      ///< the reference of the relative errors
    double over_runs = 0.0;  ///< the best exact value over all runs
    double found = 0.0;      ///< the best found here (runs and refinement)
    std::string method;      ///< the run that found over_runs
    std::uint64_t seed = 0;
    opt::PolishResult refined;    ///< the BOBYQA refinement from that run's best point
    std::vector<double> x;        ///< the point of `found`
    std::optional<double> given;  ///< BenchOptions::best_known
};

/// The break-even prediction checked at this run's evaluation cost.
struct BreakEvenCheck {
    std::optional<double> surrogate_seconds, ga_seconds;  ///< median seconds to the break-even target
    std::string predicted_faster = "undefined", observed_faster = "undefined";
};

struct BenchSummary {
    double eval_seconds = 0.0;  ///< measured cost of one exact evaluation
    std::uint64_t first_seed = 1;
    std::size_t seeds = 0, budget = 0;
    BenchBestKnown best_known;
    std::vector<BenchMethodSummary> methods;  ///< in the order asked
    std::optional<BreakEven> break_even;      ///< if both surrogate-ga and paper-ga ran
    std::optional<BreakEvenCheck> break_even_check;
    std::vector<std::pair<std::string, std::string>> skipped;  ///< skipped_methods()
};

/// Every method x seed on `problem`, then the statistics above: run_benchmark_runs, then summarize_benchmark
/// (which a merge of runs made elsewhere calls alone). The best-known refinement runs on `reference` (the
/// same objective without a simulated extra cost: its value does not depend on it). Throws InputError for
/// bad options or an unknown method, NumericalError if no run found a design.
[[nodiscard]] BenchSummary run_benchmark(const opt::Problem& problem, const opt::Problem& reference,
                                         const BenchOptions& options);
/// The runs alone: every method of options (canonical order if empty), each with every seed; with `keep`,
/// only the runs i it keeps, i indexing that method-major list (method k, seed first_seed + s is run
/// k * seeds + s): a shard of a campaign (bench/shard.hpp).
[[nodiscard]] std::vector<BenchRun> run_benchmark_runs(const opt::Problem& problem, const BenchOptions& options,
                                                       const std::function<bool(std::size_t run)>& keep = {});
/// The statistics of a complete set of runs (every method x seed of options, in any order; InputError
/// naming a missing one); `eval_seconds` the measured cost of one exact evaluation.
[[nodiscard]] BenchSummary summarize_benchmark(std::vector<BenchRun> runs, const opt::Problem& reference,
                                               const BenchOptions& options, double eval_seconds);

// ---- a panel of pairs: one benchmark per pair, then profiles across the panel ----

/// Data profile of one method across a panel (Moré & Wild 2009, with the pair x seed runs as the problem
/// set): the fraction of runs whose best-so-far is within `target` (relative error against its pair's
/// best-known value) after n exact evaluations, and after t seconds (a run that ended earlier keeps its
/// final value: what its budget gave by then).
struct PanelProfile {
    std::string method;
    std::size_t runs = 0;  ///< pair x seed runs
    std::vector<std::size_t> evaluations;
    std::vector<double> at_evaluations;  ///< fraction within target, per evaluation count
    std::vector<double> seconds;
    std::vector<double> at_seconds;  ///< fraction within target, per wall time
};
/// The profiles of every method of the pairs' summaries (all pairs ran the same methods, in the same order).
[[nodiscard]] std::vector<PanelProfile> panel_profiles(const std::vector<const BenchSummary*>& pairs, double target,
                                                       const std::vector<std::size_t>& evaluations,
                                                       const std::vector<double>& seconds);

}  // namespace gearopt::bench
