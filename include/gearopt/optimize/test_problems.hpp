// Analytic minimisation problems with known optima, for the optimizer tests and benchmarks.
//   Branin (2-D, x1 in [-5,10], x2 in [0,15]): global minimum 5/(4 pi) = 0.397887... at (-pi, 12.275),
//     (pi, 2.275), (3 pi, 2.475) (Dixon & Szego 1978 parameters).
//   Rosenbrock (d-D, [-2.048, 2.048]^d): sum 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2, minimum 0 at (1,...,1).
//   Rastrigin (d-D, [-5.12, 5.12]^d): 10 d + sum (x_i^2 - 10 cos 2 pi x_i), minimum 0 at 0.
//   Sphere (d-D, [-5, 5]^d): sum x_i^2, minimum 0 at 0.
#pragma once

#include "gearopt/optimize/problem.hpp"

namespace gearopt::opt {

/// A problem with a known global minimum (value and one minimiser; `distance_to_minimiser` takes the
/// nearest of all minimisers).
class AnalyticProblem : public Problem {
public:
    [[nodiscard]] virtual double minimum_value() const = 0;
    /// Euclidean distance from x to the nearest global minimiser (problem units).
    [[nodiscard]] virtual double distance_to_minimiser(std::span<const double> x) const = 0;
};

class Branin final : public AnalyticProblem {
public:
    std::size_t dimension() const override { return 2; }
    Bounds bounds() const override;
    std::optional<double> evaluate(std::span<const double> x) const override;
    std::string name() const override { return "branin"; }
    double minimum_value() const override;
    double distance_to_minimiser(std::span<const double> x) const override;
};

class Rosenbrock final : public AnalyticProblem {
public:
    explicit Rosenbrock(std::size_t dimension);
    std::size_t dimension() const override { return dimension_; }
    Bounds bounds() const override;
    std::optional<double> evaluate(std::span<const double> x) const override;
    std::string name() const override { return "rosenbrock"; }
    double minimum_value() const override { return 0.0; }
    double distance_to_minimiser(std::span<const double> x) const override;

private:
    std::size_t dimension_;
};

class Rastrigin final : public AnalyticProblem {
public:
    explicit Rastrigin(std::size_t dimension);
    std::size_t dimension() const override { return dimension_; }
    Bounds bounds() const override;
    std::optional<double> evaluate(std::span<const double> x) const override;
    std::string name() const override { return "rastrigin"; }
    double minimum_value() const override { return 0.0; }
    double distance_to_minimiser(std::span<const double> x) const override;

private:
    std::size_t dimension_;
};

class Sphere final : public AnalyticProblem {
public:
    explicit Sphere(std::size_t dimension);
    std::size_t dimension() const override { return dimension_; }
    Bounds bounds() const override;
    std::optional<double> evaluate(std::span<const double> x) const override;
    std::string name() const override { return "sphere"; }
    double minimum_value() const override { return 0.0; }
    double distance_to_minimiser(std::span<const double> x) const override;

private:
    std::size_t dimension_;
};

}  // namespace gearopt::opt
