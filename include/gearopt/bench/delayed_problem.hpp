// A documented stand-in for an expensive external FE code (gearopt bench --extra-cost-ms): the inner
// problem with a fixed sleep before every evaluation, so the surrogate's break-even can be measured.
#pragma once

#include <gearopt/optimize/problem.hpp>

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace gearopt::bench {

/// A Problem whose every evaluation first sleeps `extra_ms` milliseconds: a documented simulation of an
/// expensive external FE code (gearopt bench --extra-cost-ms). The value is the inner problem's.
class DelayedProblem : public opt::Problem {
public:
    DelayedProblem(const opt::Problem& inner, double extra_ms) : inner_(inner), extra_ms_(extra_ms) {}
    [[nodiscard]] std::size_t dimension() const override { return inner_.dimension(); }
    [[nodiscard]] opt::Bounds bounds() const override { return inner_.bounds(); }
    [[nodiscard]] std::optional<double> evaluate(std::span<const double> x) const override;
    [[nodiscard]] std::string name() const override { return inner_.name(); }
    // The inner problem's structure, so the pipeline polishes and hops as it does without the delay.
    [[nodiscard]] bool has_curve() const override { return inner_.has_curve(); }
    [[nodiscard]] std::optional<opt::CurveEvaluation> evaluate_curve(std::span<const double> x) const override;
    [[nodiscard]] std::vector<std::vector<double>> alternative_designs(std::span<const double> x) const override {
        return inner_.alternative_designs(x);
    }
    [[nodiscard]] std::vector<std::vector<double>> initial_designs() const override { return inner_.initial_designs(); }
    [[nodiscard]] std::vector<int> parameter_groups() const override { return inner_.parameter_groups(); }
    [[nodiscard]] std::vector<double> canonical(std::span<const double> x) const override {
        return inner_.canonical(x);
    }

private:
    const opt::Problem& inner_;
    double extra_ms_;
};

}  // namespace gearopt::bench
