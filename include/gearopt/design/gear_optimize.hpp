// One library call for `gearopt optimize` on a gear pair (Ceres style): GearOptimizeOptions ->
// optimize_gear(model, geometry, options) -> GearOptimizeSummary, every figure the command prints or writes.
//   1. the baseline: the unmodified pair, one exact STE evaluation; and the reference the optimum is
//      measured against: the case's own relief (a drawing's) when it has one, else the unmodified pair,
//      evaluated on the case's objective too;
//   2. the objective the case asks for: the nominal STE objective (peak-to-peak or harmonics), the robust
//      mean + k std (robust_problem.hpp) or the load-range statistic (load_range_problem.hpp);
//   3. opt::optimize (optimize/run.hpp) on it: the same call the benchmark's methods make;
//   4. certification: the reported design is evaluated once more with its curve (and its robust or
//      load-range statistics), and must give the very value the run reported (NumericalError otherwise).
// The top of the design room: the generic optimizer of optimize/ on the gear design problems of design/.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gearopt/contact/ltca.hpp>
#include <gearopt/design/case_problem.hpp>
#include <gearopt/design/gear_problem.hpp>
#include <gearopt/design/load_range_problem.hpp>
#include <gearopt/design/robust_problem.hpp>
#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/relief.hpp>
#include <gearopt/optimize/run.hpp>

namespace gearopt::design {

struct GearOptimizeOptions {
    /// The optimiser (strategy, GA, surrogate, polish, pipeline, seed, threads, callbacks). Its certify
    /// flag is not used: step 4 re-evaluates the design with its curve, which is the certification.
    opt::OptimizeOptions optimize;
    GearObjective objective = GearObjective::peak_to_peak;
    ReliefShape shape = ReliefShape::linear;
    double max_magnitude_um = 40.0;
    double torque_Nmm = 0.0;
    std::optional<design::RobustSettings> robust;  ///< optimise the robust statistic instead
    std::optional<LoadRangeSettings> load_range;   ///< optimise the load-range statistic instead
    /// What may vary, within what, and the manufacturing limits ([design_space]); max_magnitude_um is the
    /// default upper magnitude.
    DesignSpaceSettings design_space;
    unsigned roll_angle_bits = 11, magnitude_bits = 6;  ///< the GA's coding of a start and of a magnitude
    /// The case's own design (its [relief], e.g. a drawing's): the reference of the reduction. Without it the
    /// reference is the unmodified pair.
    std::optional<ReliefDesign> reference;
    /// Called once the baseline is known, before the optimisation (progress lines).
    std::function<void(const std::string& objective_name, double baseline_peak_to_peak_um)> on_start;
};

struct GearOptimizeSummary {
    opt::OptimizeSummary run;    ///< the optimiser's summary (trace, GA history, pipeline phases)
    std::string objective_name;  ///< peak_to_peak, harmonics, robust_mean_plus_k_std, load_range_max, ...
    std::uint64_t seed = 0;      ///< the seed the run used
    ReliefDesign design;         ///< the certified optimum (magnitudes below the resolution reported as 0)
    /// The search's best had magnitudes below the resolution: the reported design is the best of its
    /// neighbours with each of them 0 or the resolution (GearReliefProblem::resolution_choices) and of the
    /// polishes of the other parameters from each neighbour with those magnitudes held.
    bool resolution_applied = false;
    std::size_t resolution_evaluations = 0;  ///< exact evaluations of those designs (in the bookkeeping)
    double search_best_value = 0.0;          ///< the search's best value (objective_value unless resolution_applied)
    contact::SteEvaluation eval;             ///< its exact STE evaluation
    contact::SteSummary ste;
    double objective_value = 0.0;                     ///< == run.best_value (certified)
    std::optional<design::RobustValue> robust_value;  ///< robust objective: its statistics
    std::optional<std::vector<double>> level_pp;      ///< load-range objective: p-p per level [um]
    std::vector<double> level_torques_Nmm;            ///< load-range objective: the levels
    contact::SteEvaluation baseline;                  ///< the unmodified pair
    contact::SteSummary baseline_ste;
    double reduction_percent = 0.0;  ///< of the peak-to-peak against the baseline
    /// The reference: "config" (options.reference) or "unmodified" (then the baseline's evaluation).
    std::string reference_source = "unmodified";
    ReliefDesign reference_design;
    contact::SteEvaluation reference;
    contact::SteSummary reference_ste;
    /// The reference on the case's objective: its p-p or harmonics objective, its robust mean + k std (the
    /// same samples of errors as the optimum's), or its load-range statistic [µm].
    double reference_objective_value = 0.0;
    /// Whether the reference lies inside the optimiser's search box (magnitudes <= max_magnitude_um); if not,
    /// the optimum need not beat it.
    bool reference_in_search_range = true;
    double reduction_vs_reference_percent = 0.0;            ///< of the peak-to-peak against the reference
    double objective_reduction_vs_reference_percent = 0.0;  ///< of the objective against the reference's
    /// Exact evaluations of the objective: the search's (what a budget covers: run.evaluations) and the
    /// bookkeeping on top of it: the baseline, the reference (a case's relief, and its robust or load-range
    /// statistic) and the certification of the optimum.
    std::size_t search_evaluations = 0;
    std::size_t bookkeeping_evaluations = 0;
    std::size_t exact_evaluations = 0;  ///< all that ran: search_evaluations + bookkeeping_evaluations
    /// Exact STE evaluations of the call, counted by the model (MeshModel::evaluations; evaluations of the
    /// same model by other threads meanwhile would count too): a robust evaluation is M of them, a
    /// load-range one L; the certification adds the optimum's curve and, for those objectives, its M or L.
    std::size_t ste_evaluations = 0;
};

/// The GA's coding (bits per variable, string order) of `problem`'s free parameters: `roll_bits` per start,
/// `magnitude_bits` per magnitude, the paper's order restricted to them.
void fit_ga_coding(opt::OptimizeOptions& o, const GearReliefProblem& problem, unsigned roll_bits,
                   unsigned magnitude_bits);

/// Throws NumericalError if the baseline or the optimum's load sharing does not converge, if no design
/// could be evaluated, or if certification fails; InputError for options that violate their rules.
[[nodiscard]] GearOptimizeSummary optimize_gear(const std::shared_ptr<const contact::MeshModel>& model,
                                                const PairGeometry& geometry, const GearOptimizeOptions& options);

}  // namespace gearopt::design
