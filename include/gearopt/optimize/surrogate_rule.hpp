// When a Kriging pre-selection pays (the pipeline's measured rule; docs/optimizer.md, "The surrogate: where it
// pays"). A pre-selected generation spends `exact_per_generation` exact evaluations and one model cost: a fit
// (hyperparameters every refit_period generations, a plain refit otherwise) on the training points plus the
// predictions of the candidates it ranks. Pre-selection saves exact evaluations, never wall time per
// generation, so it pays at equal wall time only if the model's cost is small against the exact evaluations
// of a generation:
//   ratio = model seconds per generation / (exact_per_generation x seconds per exact evaluation) <= threshold,
// the threshold being the ratio at which `gearopt bench --extra-cost-ms` measured the break-even. Both
// seconds are measured in the run (the exact ones from its first evaluations, the model's on synthetic data
// of the size the phase will fit), so an automatic decision depends on the machine: the run reports it, and
// `[optimizer] surrogate = "on"` or `"off"` with the same seed reproduces the run exactly.
#pragma once

#include <gearopt/optimize/kriging.hpp>

#include <cstddef>
#include <string>

namespace gearopt::opt {

enum class SurrogateMode { automatic, on, off };
[[nodiscard]] std::string to_string(SurrogateMode mode);  ///< "auto", "on", "off"

/// The size of one pre-selected generation's model work.
struct SurrogateModelSize {
    std::size_t training_points = 0;  ///< points of the fit (the phase's training cap)
    std::size_t refit_period = 5;     ///< hyperparameters re-optimised every this many generations, >= 1
    std::size_t predictions = 0;      ///< candidates ranked per generation
    KrigingOptions kriging;           ///< the phase's model settings (max_points, hyperparameter_points, ...)
};

/// Wall time [s] of one generation's model work of size `size` in `dimension` dimensions, measured now on
/// synthetic data (seeded points in the unit box, a smooth function): (one warm-started refit of the
/// hyperparameters + (refit_period - 1) fits without) / refit_period + the predictions (the first fit's
/// multistart, once per run, runs before the clock). The data do not depend on the run; only the time does.
[[nodiscard]] double measure_model_seconds(std::size_t dimension, const SurrogateModelSize& size);

/// One phase's decision and what it rests on (reported by the run).
struct SurrogateDecision {
    std::string phase;  ///< "surrogate GA" or "CMA-ES pre-selection"
    SurrogateMode mode = SurrogateMode::automatic;
    bool on = false;
    bool measured = false;       ///< automatic: the seconds below were measured
    double exact_seconds = 0.0;  ///< one exact evaluation, the run's mean so far [s]
    std::size_t exact_per_generation = 0;
    double model_seconds = 0.0;  ///< the model's work per generation [s]
    double ratio = 0.0;          ///< model_seconds / (exact_per_generation x exact_seconds)
    double threshold = 0.0;
    std::string why;  ///< one sentence with the figures
};

/// The rule: on iff mode is on, or mode is automatic and ratio <= threshold (seconds measured by the caller).
[[nodiscard]] SurrogateDecision decide_surrogate(const std::string& phase, SurrogateMode mode, double exact_seconds,
                                                 std::size_t exact_per_generation, double model_seconds,
                                                 double threshold);

}  // namespace gearopt::opt
