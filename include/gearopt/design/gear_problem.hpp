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
#include <gearopt/optimize/problem.hpp>

#include <memory>
#include <string>
#include <vector>

namespace gearopt::design {

enum class GearObjective { peak_to_peak, harmonics };
std::string to_string(GearObjective o);

class GearReliefProblem : public opt::Problem {
public:
    GearReliefProblem(std::shared_ptr<const contact::MeshModel> model, ReliefShape shape, GearObjective objective,
                      double torque_Nmm, double max_magnitude_um = 40.0);

    std::size_t dimension() const override { return 8; }
    opt::Bounds bounds() const override { return bounds_; }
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

    /// The relief design of parameter vector `x` (8 values, problem units).
    ReliefDesign design(std::span<const double> x) const;
    /// Parameter vector of `d`.
    std::vector<double> parameters(const ReliefDesign& d) const;
    /// Objective of an evaluation (µm).
    double objective_of(const contact::SteEvaluation& e) const;

    const contact::MeshModel& model() const { return *model_; }
    GearObjective objective() const { return objective_; }
    ReliefShape shape() const { return shape_; }
    double torque() const { return torque_; }
    static const std::vector<std::string>& parameter_names();
    /// Bits per variable of the paper's coding: 11 per roll angle, 6 per magnitude (68 bits).
    static std::vector<unsigned> paper_bits();
    /// String order keeping the correlated groups apart (see gear_problem.cpp).
    static std::vector<std::size_t> paper_string_order();

private:
    std::shared_ptr<const contact::MeshModel> model_;
    ReliefShape shape_;
    GearObjective objective_;
    double torque_;
    opt::Bounds bounds_;
    /// The harmonic objective's transform, planned once for the model's N positions (planning per call
    /// cost about 4.6 µs, several per cent of an evaluation); shared, so copies of the problem reuse it.
    std::shared_ptr<const RealDft> dft_;
};

}  // namespace gearopt::design
