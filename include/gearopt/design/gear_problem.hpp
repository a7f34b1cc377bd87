// The design problem of the paper (§3–4, Table 1): 8 relief parameters of a gear pair, the objective
// evaluated by the exact LTCA evaluator.
//
// Parameters (problem order = the paper's Fig. 3): pinion tip start roll [deg], pinion tip magnitude
// [µm], pinion root start roll [deg], pinion root magnitude [µm], then the same four for the gear.
// Ranges (Table 1, from the geometry): tip start from the operating pitch point to the tip, root start
// from the start of active profile to the operating pitch point, magnitudes 0..40 µm (configurable).
// Objectives: the STE peak-to-peak, or the paper's average of the first seven STE harmonics [µm].
// An evaluation whose load sharing does not converge is a failure (std::nullopt), never a number.
#pragma once

#include <gearopt/common/fourier.hpp>

#include <gearopt/contact/ltca.hpp>
#include <gearopt/design/design_space.hpp>
#include <gearopt/optimize/problem.hpp>

#include <memory>
#include <string>
#include <vector>

namespace gearopt::design {

enum class GearObjective { peak_to_peak, harmonics };
std::string to_string(GearObjective o);

class GearReliefProblem : public opt::Problem {
public:
    /// The paper's design space (Table 1, DesignSpace::table1): all 8 parameters, no manufacturing limits.
    GearReliefProblem(std::shared_ptr<const contact::MeshModel> model, ReliefShape shape, GearObjective objective,
                      double torque_Nmm, double max_magnitude_um = 40.0);
    /// On `space` (design_space.hpp): its free parameters, its limits applied to every design.
    GearReliefProblem(std::shared_ptr<const contact::MeshModel> model, ReliefShape shape, GearObjective objective,
                      double torque_Nmm, DesignSpace space);

    std::size_t dimension() const override { return space_.dimension(); }
    opt::Bounds bounds() const override { return space_.bounds(); }
    std::optional<double> evaluate(std::span<const double> x) const override;
    std::string name() const override { return "gear relief (" + to_string(objective_) + ")"; }
    /// The peak-to-peak objective is a minimax one: its curve is the N STE samples, then every located
    /// point of the continuous curve [µm], matched between evaluations by kind and position L0.
    bool has_curve() const override { return objective_ == GearObjective::peak_to_peak; }
    std::optional<opt::CurveEvaluation> evaluate_curve(std::span<const double> x) const override;
    /// Mate transfers (docs/theory.md §11): a tip relief of one gear and the root relief of the
    /// other act on the same end of the path of contact (the pinion's tip and the gear's start of active
    /// profile at E, recess; the gear's tip and the pinion's start of active profile at A, approach), with the
    /// same length on the line of action. For each end, both reliefs are moved onto one of the two gears:
    /// magnitude = the sum, length = that of the larger one; the other end is kept. Under load they differ
    /// (contact beyond the path meets a relieved root or a cut-back tip corner), which is why both forms
    /// are worth a polish. Then long and short relief: each relieved end's reliefs 1.5 times longer and 1.5
    /// times shorter on the line of action, magnitudes kept (the classic long/short relief choice). Up to
    /// eight designs, transfers first; a transfer that leaves x as it is (the end already relieved on that
    /// gear only) is left out.
    std::vector<std::vector<double>> alternative_designs(std::span<const double> x) const override;
    /// The classical reliefs (Harris 1958; docs/theory.md §11): at each end of the path of contact a
    /// linear relief of magnitude about the pair's deflection at the design load (ISO 6336-1 estimate,
    /// geometry/gear.hpp NominalLoad), long (over the whole double-contact zone, starting at the single-
    /// contact point B or D) or short (over half of it), on the tip of one gear, the root of its mate, or
    /// split between them (long on one, short on the other, half the magnitude each); the symmetric
    /// choices first, at 0.6, 1 and 1.5 times the deflection, then the mixed ones at 1 times.
    std::vector<std::vector<double>> initial_designs() const override;
    /// Two groups: the approach end (pinion root, gear tip: coordinates 2, 3, 4, 5) and the recess end
    /// (pinion tip, gear root: 0, 1, 6, 7).
    std::vector<int> parameter_groups() const override;
    /// The design with every relief of zero magnitude started at its end (its start does nothing).
    std::vector<double> canonical(std::span<const double> x) const override;

    /// The relief design of parameter vector `x` (the free parameters, problem units), the design space's
    /// limits applied.
    ReliefDesign design(std::span<const double> x) const;
    /// The design reported for `x`: design(x) with every magnitude below the design space's resolution set
    /// to 0 (no relief; its start at its end).
    ReliefDesign reported_design(std::span<const double> x) const;
    /// The designs a grinder can make nearest to `x`: each free magnitude above 0 and below the design space's
    /// resolution set either to 0 (no relief) or to the resolution (its start kept), all 2^k combinations of
    /// the k such magnitudes (the all-zero one first); {x} when there are none.
    std::vector<std::vector<double>> resolution_choices(std::span<const double> x) const;
    /// The complete design vector of `x` (8 values, design-vector order), the limits applied.
    std::vector<double> full(std::span<const double> x) const { return space_.full(x); }
    /// Parameter vector (free parameters) of `d`.
    std::vector<double> parameters(const ReliefDesign& d) const;
    /// The objective of a complete design vector (8 values) as it is, without the design space's limits:
    /// perturbed designs (robust objective, reliability) are evaluated as made.
    std::optional<double> evaluate_full(std::span<const double> full_design) const;
    const DesignSpace& space() const { return space_; }
    /// Objective of an evaluation (µm).
    double objective_of(const contact::SteEvaluation& e) const;

    const contact::MeshModel& model() const { return *model_; }
    GearObjective objective() const { return objective_; }
    ReliefShape shape() const { return shape_; }
    double torque() const { return torque_; }
    /// The names of all 8 parameters, design-vector order ("pinion.tip_start_roll_deg", ...).
    static const std::vector<std::string>& parameter_names();
    /// The names of the free parameters.
    std::vector<std::string> free_parameter_names() const;
    /// Bits per variable of the paper's coding: 11 per roll angle, 6 per magnitude (68 bits).
    static std::vector<unsigned> paper_bits();
    /// String order keeping the correlated groups apart (see gear_problem.cpp).
    static std::vector<std::size_t> paper_string_order();
    /// The GA's bits of the free parameters (`roll_bits` per start, `magnitude_bits` per magnitude) and
    /// the paper's string order restricted to them.
    std::vector<unsigned> ga_bits(unsigned roll_bits, unsigned magnitude_bits) const;
    std::vector<std::size_t> ga_string_order() const;

private:
    std::shared_ptr<const contact::MeshModel> model_;
    ReliefShape shape_;
    GearObjective objective_;
    double torque_;
    DesignSpace space_;
    /// The harmonic objective's transform, planned once for the model's N positions (planning per call
    /// cost about 4.6 µs, several per cent of an evaluation); shared, so copies of the problem reuse it.
    std::shared_ptr<const RealDft> dft_;
};

}  // namespace gearopt::design
