// Robust-design objective (beyond the paper): mean + k·std of the STE peak to peak of a design under the
// tolerance model of tolerance.hpp, estimated from M samples. Common random numbers: the M standard
// normal error vectors are drawn once from the seed and reused for every design, so two designs are
// compared on the same manufacturing errors and the objective is a deterministic, smooth-as-possible
// function of the design (a GA or the Kriging surrogate sees no sampling noise between designs).
// The std is the sample std (M − 1); a sample whose load sharing fails makes the design a failure.
// Out-of-range perturbations follow perturb() (tolerance.hpp). A meta-problem in the pagmo2 sense: it
// wraps a GearReliefProblem (objective: peak to peak) and has its bounds; each evaluation costs M exact
// evaluations (run serially in the calling thread; the optimizers parallelise over designs).
#pragma once

#include <gearopt/design/gear_problem.hpp>
#include <gearopt/design/tolerance.hpp>

#include <memory>
#include <vector>

namespace gearopt::design {

struct RobustSettings {
    ToleranceModel tolerance;
    std::size_t samples = 32;  ///< M, >= 2 (16 overfit them on paper case D; README)
    double k = 1.0;            ///< weight of the std, >= 0
    std::uint64_t seed = 1;    ///< of the common random numbers
    void validate(const std::string& where) const;
};

/// mean and std of a robust evaluation.
struct RobustValue {
    double mean_um = 0, std_um = 0;
};

class RobustReliefProblem : public opt::Problem {
public:
    RobustReliefProblem(std::shared_ptr<const design::GearReliefProblem> nominal, const RobustSettings& settings);

    std::size_t dimension() const override { return nominal_->dimension(); }
    opt::Bounds bounds() const override { return nominal_->bounds(); }
    /// mean + k std of the p-p over the M common error vectors [µm]; nullopt if any sample fails.
    std::optional<double> evaluate(std::span<const double> x) const override;
    /// The objective mean + k std of statistics already computed (what evaluate returns for them).
    double objective_of(const RobustValue& s) const { return s.mean_um + settings_.k * s.std_um; }
    std::string name() const override { return "robust gear relief (mean + k std of the peak to peak)"; }

    /// The mean and std behind evaluate(x).
    std::optional<RobustValue> statistics(std::span<const double> x) const;
    const RobustSettings& settings() const { return settings_; }
    /// The nominal problem's mate transfers (the same parameters and bounds).
    std::vector<std::vector<double>> alternative_designs(std::span<const double> x) const override {
        return nominal_->alternative_designs(x);
    }
    std::vector<std::vector<double>> initial_designs() const override { return nominal_->initial_designs(); }
    std::vector<int> parameter_groups() const override { return nominal_->parameter_groups(); }
    std::vector<double> canonical(std::span<const double> x) const override { return nominal_->canonical(x); }
    const design::GearReliefProblem& nominal() const { return *nominal_; }

private:
    std::shared_ptr<const design::GearReliefProblem> nominal_;
    RobustSettings settings_;
    std::vector<ReliefParameters> errors_;  ///< the M common errors (deg, µm)
};

}  // namespace gearopt::design
