// The [optimizer], [surrogate] and [polish] sections of a case file (gearopt optimize).
#pragma once

#include <gearopt/geometry/relief.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/optimize/binary_ga.hpp>
#include <gearopt/optimize/gear_problem.hpp>
#include <gearopt/optimize/load_range_problem.hpp>
#include <gearopt/optimize/pipeline.hpp>
#include <gearopt/optimize/polish.hpp>
#include <gearopt/optimize/surrogate_ga.hpp>
#include <gearopt/reliability/robust.hpp>

#include <optional>

#include <string>

namespace gearopt::io {

/// ga: the paper's GA; surrogate: the Kriging-prescreened GA; pipeline: surrogate GA screening, CMA-ES
/// multi-start and the structure-aware polish (opt::run_pipeline), the default.
enum class Strategy { ga, surrogate, pipeline };
std::string to_string(Strategy s);

struct OptimizeSettings {
    Strategy strategy = Strategy::pipeline;    ///< default for a config without [optimizer]
    bool polish = true;
    opt::GearObjective objective = opt::GearObjective::peak_to_peak;
    ReliefShape shape = ReliefShape::linear;
    double max_magnitude_um = 40.0;
    opt::GaOptions ga;                          ///< the paper's GA (also the surrogate GA's operators)
    opt::SurrogateGaOptions surrogate;          ///< its .ga is copied from `ga` when read
    opt::PolishOptions polish_options;
    /// [pipeline]; its surrogate GA is `surrogate`, its BOBYQA polish `polish_options` (copied when read);
    /// [optimizer] polish = false sets its polish to none.
    opt::PipelineOptions pipeline;
    /// [robust]: optimise mean + k·std of the peak-to-peak under the tolerance model (common random
    /// numbers, M samples per design) instead of the nominal objective.
    std::optional<reliability::RobustSettings> robust;
    /// [optimizer] objective = "load_range" with [load_range]: the peak-to-peak over a range of loads.
    std::optional<opt::LoadRangeSettings> load_range;
};

/// Reads [load_range] (from, to, levels, statistic, weights); nullopt without the section.
std::optional<opt::LoadRangeSettings> read_load_range_settings(const CaseConfig& config);

/// Reads and validates the sections; absent keys keep their defaults. Errors name the file, key,
/// value and rule (InputError).
OptimizeSettings read_optimize_settings(const CaseConfig& config);

}  // namespace gearopt::io
