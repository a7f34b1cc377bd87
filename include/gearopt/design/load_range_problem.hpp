// Load-range objective (beyond the paper): a relief is exact for one load only (the Harris map,
// docs/theory.md §3.4), so for a gearbox that runs over a load spectrum
// the objective combines the STE peak-to-peak (of the curve) at several torques — the worst ("max") or a
// weighted mean ("mean") over `levels` torques equally spaced from `from` to `to` times the design torque.
// A meta-problem around a GearReliefProblem (same 8 parameters and bounds); each evaluation costs `levels`
// exact evaluations on the one compliance. A level whose load sharing fails makes the design a failure.
#pragma once

#include <gearopt/design/gear_problem.hpp>

#include <memory>
#include <string>
#include <vector>

namespace gearopt::design {

enum class LoadRangeStatistic { max, mean };
std::string to_string(LoadRangeStatistic s);

struct LoadRangeSettings {
    double from = 0.5, to = 1.0;  ///< fractions of the design torque, 0 < from < to
    int levels = 6;               ///< >= 2
    LoadRangeStatistic statistic = LoadRangeStatistic::max;
    std::vector<double> weights;  ///< empty (equal) or one >= 0 per level, not all zero; with "mean" only
    /// Throws InputError naming `where` and the key.
    void validate(const std::string& where) const;
};

class LoadRangeProblem : public opt::Problem {
public:
    LoadRangeProblem(std::shared_ptr<const GearReliefProblem> nominal, const LoadRangeSettings& settings);

    std::size_t dimension() const override { return nominal_->dimension(); }
    opt::Bounds bounds() const override { return nominal_->bounds(); }
    std::optional<double> evaluate(std::span<const double> x) const override;
    std::string name() const override { return "gear relief (load range, " + to_string(settings_.statistic) + ")"; }

    /// Peak-to-peak [µm] at every level of design `x`; nullopt if a level fails.
    std::optional<std::vector<double>> per_level(std::span<const double> x) const;
    /// The objective of per-level values (what evaluate returns for them).
    double combine(const std::vector<double>& pp_um) const;
    const std::vector<double>& torques_Nmm() const { return torques_; }
    const LoadRangeSettings& settings() const { return settings_; }
    /// The nominal problem's mate transfers (the same parameters and bounds).
    std::vector<std::vector<double>> alternative_designs(std::span<const double> x) const override {
        return nominal_->alternative_designs(x);
    }
    std::vector<std::vector<double>> initial_designs() const override { return nominal_->initial_designs(); }
    std::vector<int> parameter_groups() const override { return nominal_->parameter_groups(); }
    std::vector<double> canonical(std::span<const double> x) const override { return nominal_->canonical(x); }
    const GearReliefProblem& nominal() const { return *nominal_; }

private:
    std::shared_ptr<const GearReliefProblem> nominal_;
    LoadRangeSettings settings_;
    std::vector<double> torques_, weights_;  ///< weights normalised to sum 1
};

}  // namespace gearopt::design
