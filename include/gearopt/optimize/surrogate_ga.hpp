// Surrogate-assisted version of the paper's GA: the GA operators of binary_ga.hpp (selection, pairing,
// crossover, mutation, scaling) breed a candidate pool larger than the population; an ordinary Kriging
// model of all exact evaluations so far (kriging.hpp) ranks the candidates never evaluated before by an
// infill criterion (predicted mean, or the lower confidence bound mean - kappa sigma, in model space);
// only the best exact_per_generation candidates are evaluated exactly.
//
// Certification: the population holds ONLY exactly evaluated individuals. The exactly evaluated
// children replace the worst members of the population (steady-state replacement), so the elite (the
// best of the old population) always survives; non-evaluated pool members are discarded. Every value
// reported (population best and mean, run best, history, trace) is exact; surrogate predictions only
// rank candidates and appear in the diagnostics (RMSE and Spearman rank correlation of prediction vs
// exact on each generation's exact re-evaluations).
// Failed exact evaluations are counted, enter the population with the worst fitness and are left out
// of the training set (so are values <= 0 when kriging.log_transform is set: log undefined).
// If the model cannot be fitted in a generation (NumericalError), that generation's pool is taken in
// breeding order and its diagnostics show compared = 0.
#pragma once

#include <functional>

#include <gearopt/optimize/binary_ga.hpp>
#include <gearopt/optimize/kriging.hpp>

namespace gearopt::opt {

enum class Infill { mean, lower_confidence_bound };
[[nodiscard]] std::string to_string(Infill infill);

// One options struct per concept: the GA itself (population, operators, coding, n_iter, seed, threads,
// the progress callback) is the GaOptions the caller passes beside these; SurrogateGaOptions holds only
// what the Kriging prescreening adds. It used to embed a copy of GaOptions that every caller (the config
// reader, both commands, the benchmark, the pipeline, tests) had to keep equal to its own GaOptions by
// hand; now a config has one GaOptions that the paper's GA, the surrogate GA and the pipeline's screening
// GA all read. The GA's evaluation cache is always on here (a Kriging model of repeated points is singular).
struct SurrogateGaOptions {
    std::size_t pool_size = 200;  ///< candidates bred per generation, >= exact_per_generation
    /// 1 .. n_pop - 1; 9 sizes the paper's 100 generations to 100 + 9 × 100 = 1000 exact evaluations.
    std::size_t exact_per_generation = 9;
    Infill infill = Infill::lower_confidence_bound;
    double kappa = 1.0;                     ///< LCB weight, >= 0
    std::size_t refit_period = 5;           ///< length scales re-optimised every refit_period generations
                                            ///< (the model is refitted with fixed ones in between)
    std::size_t initial_design_size = 100;  ///< random strings evaluated exactly first, >= n_pop; the
                                            ///< best n_pop form the initial population
    KrigingOptions kriging;                 ///< training cap: kriging.max_points
    /// If set: asked once, after the initial design's exact evaluations and before the first model; false:
    /// the run ends there (its result is the initial design's best). The pipeline's measured rule
    /// (surrogate_rule.hpp).
    std::function<bool()> gate;

    /// ga.validate(dimension), then the rules that tie these settings to the GA's population; InputError
    /// "SurrogateGaOptions: KEY = VALUE violates RULE" (or GaOptions's own message).
    void validate(std::size_t dimension, const GaOptions& ga) const;
};

/// Spearman rank correlation (average ranks for ties); none if n < 3 or a side is constant.
[[nodiscard]] std::optional<double> spearman_correlation(std::span<const double> a, std::span<const double> b);

/// history[g].surrogate holds the diagnostics of generation g >= 1.
[[nodiscard]] GaResult run_surrogate_ga(const Problem& problem, const GaOptions& ga, const SurrogateGaOptions& options);
[[nodiscard]] GaResult run_surrogate_ga(EvaluationRecorder& recorder, const GaOptions& ga,
                                        const SurrogateGaOptions& options);

}  // namespace gearopt::opt
