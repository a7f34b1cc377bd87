// The objective a case asks for, as one optimisation problem: the nominal STE objective of the relief
// (peak-to-peak or harmonics, gear_problem.hpp), or its robust form (mean + k std under the tolerance
// model, robust_problem.hpp), or its load-range form (the peak-to-peak over several torques,
// load_range_problem.hpp). gearopt optimize and gearopt bench build it with the same call, so a benchmark
// measures the optimizers on the very objective `optimize` would optimise.
#pragma once

#include <gearopt/contact/ltca.hpp>
#include <gearopt/design/design_space.hpp>
#include <gearopt/design/gear_problem.hpp>
#include <gearopt/design/load_range_problem.hpp>
#include <gearopt/design/robust_problem.hpp>

#include <memory>
#include <optional>
#include <string>

namespace gearopt::design {

/// What defines the objective, besides the mesh model.
struct CaseObjective {
    GearObjective objective = GearObjective::peak_to_peak;
    ReliefShape shape = ReliefShape::linear;
    double max_magnitude_um = 40.0;
    double torque_Nmm = 0.0;
    std::optional<RobustSettings> robust;         ///< the robust statistic instead of the nominal objective
    std::optional<LoadRangeSettings> load_range;  ///< the load-range statistic instead
    /// The design space ([design_space], with its manufacturing limits); absent: the paper's Table 1 space.
    std::optional<DesignSpaceSettings> design_space;
};

struct CaseProblem {
    std::shared_ptr<const GearReliefProblem> nominal;  ///< always: the relief parameters and the STE
    std::shared_ptr<const RobustReliefProblem> robust;
    std::shared_ptr<const LoadRangeProblem> load_range;

    /// The problem optimised: robust, else load range, else nominal.
    [[nodiscard]] const opt::Problem& target() const;
    /// peak_to_peak, harmonics, robust_mean_plus_k_std, load_range_max or load_range_mean.
    [[nodiscard]] std::string objective_name() const;
    /// Exact STE evaluations per design: the robust samples, the load levels, or 1.
    [[nodiscard]] std::size_t ste_per_design() const;
};

/// Builds the case's problem on `model` (InputError for settings that break their rules).
[[nodiscard]] CaseProblem make_case_problem(std::shared_ptr<const contact::MeshModel> model, const CaseObjective& o);

}  // namespace gearopt::design
