// The [optimizer], [surrogate] and [polish] sections of a case file (gearopt optimize), and the options of
// design::optimize_gear they make.
#pragma once

#include <gearopt/design/gear_optimize.hpp>
#include <gearopt/design/gear_problem.hpp>
#include <gearopt/design/load_range_problem.hpp>
#include <gearopt/design/robust_problem.hpp>
#include <gearopt/geometry/relief.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/optimize/binary_ga.hpp>
#include <gearopt/optimize/run.hpp>

#include <optional>

#include <string>

namespace gearopt::io {

/// The case's optimisation settings. `optimize` is the one opt::OptimizeOptions every front end starts
/// from (gearopt optimize overrides strategy, polish, seed and threads from its command line; gearopt bench
/// runs each method from it): one GaOptions for every GA, one SurrogateGaOptions for every prescreening.
/// [optimizer] strategy: ga (the paper's GA), surrogate (the Kriging-prescreened GA) or pipeline (CMA-ES with
/// Kriging pre-selection by the measured rule, the basin search and the structure-aware polish,
/// opt::run_pipeline; the default).
struct OptimizeSettings {
    /// [optimizer] polish = false also sets optimize.pipeline.polish to none; the pipeline's BOBYQA polish
    /// (optimize.pipeline.bobyqa) is [polish] (copied when read), its seed and threads the GA's.
    opt::OptimizeOptions optimize;
    design::GearObjective objective = design::GearObjective::peak_to_peak;
    ReliefShape shape = ReliefShape::linear;
    double max_magnitude_um = 40.0;
    /// [robust]: optimise mean + k·std of the peak-to-peak under the tolerance model (common random
    /// numbers, M samples per design) instead of the nominal objective.
    std::optional<design::RobustSettings> robust;
    /// [optimizer] objective = "load_range" with [load_range]: the peak-to-peak over a range of loads.
    std::optional<design::LoadRangeSettings> load_range;
};

/// Reads [load_range] (from, to, levels, statistic, weights); nullopt without the section.
std::optional<design::LoadRangeSettings> read_load_range_settings(const CaseConfig& config,
                                                                  Problems* problems = nullptr);

/// Reads and validates the sections; absent keys keep their defaults. Errors name the file, key,
/// value and rule (InputError).
OptimizeSettings read_optimize_settings(const CaseConfig& config, Problems* problems = nullptr);

/// The options of design::optimize_gear for the case: its optimisation settings (read_optimize_settings)
/// at the pair's torque. `gearopt optimize` starts from them and applies its command line; a library user
/// can pass them on as they are (examples/consumer/). Errors as read_optimize_settings.
design::GearOptimizeOptions read_gear_optimize_options(const CaseConfig& config);

/// Reads [design_space] (design/design_space.hpp; absent: the defaults). With `problems` every problem is
/// recorded there, else the first one throws.
design::DesignSpaceSettings read_design_space(const CaseConfig& config, Problems* problems = nullptr);

}  // namespace gearopt::io
