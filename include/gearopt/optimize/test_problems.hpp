// Analytic minimisation problems with known optima, for the optimizer tests and benchmarks.
//   Branin (2-D, x1 in [-5,10], x2 in [0,15]): global minimum 5/(4 pi) = 0.397887... at (-pi, 12.275),
//     (pi, 2.275), (3 pi, 2.475) (Dixon & Szego 1978 parameters).
//   Rosenbrock (d-D, [-2.048, 2.048]^d): sum 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2, minimum 0 at (1,...,1).
//   Rastrigin (d-D, [-5.12, 5.12]^d): 10 d + sum (x_i^2 - 10 cos 2 pi x_i), minimum 0 at 0.
//   Sphere (d-D, [-5, 5]^d): sum x_i^2, minimum 0 at 0.
// Minimax (Chebyshev) problems with a curve (Problem::has_curve), docs/theory.md: the best uniform
// polynomial approximation of f(t) on [-1, 1], as the peak-to-peak of the curve {e_k, -e_k}, e_k =
// f(t_k) - p(t_k) on a grid t_k (so the value is 2 max_k |e_k|):
//   ChebyshevExpLine: f = e^t, p = a + b t, (a, b) in [0, 3] x [-1, 3]. Equioscillation at -1, ln(sinh 1)
//     and 1 (all on the grid): b = sinh 1, a = (1/e + 2b - b ln b)/2, error E = 1/e - a + b = 0.27880...
//   ChebyshevAbsQuadratic: f = |t|, p = a + b t + c t^2 in [-1, 1] x [-1, 1] x [-1, 2]: p = t^2 + 1/8,
//     error 1/8 (extremes at 0, +-1/2, +-1).
#pragma once

#include <gearopt/optimize/problem.hpp>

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

/// Best uniform approximation of f on [-1, 1] by a polynomial of degree dimension() - 1 (see above).
class ChebyshevApproximation : public AnalyticProblem {
public:
    enum class Target { exp_line, abs_quadratic };
    explicit ChebyshevApproximation(Target target);
    std::size_t dimension() const override { return target_ == Target::exp_line ? 2 : 3; }
    Bounds bounds() const override;
    std::optional<double> evaluate(std::span<const double> x) const override;
    bool has_curve() const override { return true; }
    std::optional<CurveEvaluation> evaluate_curve(std::span<const double> x) const override;
    std::string name() const override {
        return target_ == Target::exp_line ? "chebyshev e^t line" : "chebyshev |t| quadratic";
    }
    double minimum_value() const override;  ///< 2 E (the peak-to-peak of {e, -e})
    double distance_to_minimiser(std::span<const double> x) const override;
    std::vector<double> minimiser() const;

private:
    Target target_;
    std::vector<double> t_;  // grid: 401 uniform points, plus ln(sinh 1) for e^t
};

/// A multi-basin minimax problem whose best basin is small, with the structure of a gear relief problem
/// (two groups of coordinates acting apart, like the two ends of the path of contact): on [0, 1]^6,
/// F(x) = f(x0..x2) + f(x3..x5), each f(y) = min(A(y), S(y)) of a broad bowl A(y) = 0.3 + |y - a|^2 / 0.64
/// (the attractor: minimum 0.3 at a = (0.25, 0.25, 0.25)) and a small well S(y) = |y - s|^2 / 0.04 (minimum
/// 0 at s = (0.8, 0.75, 0.85); it is below the bowl within about 0.26 of s, some 4 % of the cube). The global minimum
/// is 0 at (s, s) (closed form); every other local minimum is worth 0.3 (one group in its bowl) or 0.6. The curve is
/// {F, 0}, so F is its peak-to-peak: a minimax problem.
class TwoWellsMinimax final : public AnalyticProblem {
public:
    std::size_t dimension() const override { return 6; }
    Bounds bounds() const override;
    std::optional<double> evaluate(std::span<const double> x) const override;
    bool has_curve() const override { return true; }
    std::optional<CurveEvaluation> evaluate_curve(std::span<const double> x) const override;
    std::vector<int> parameter_groups() const override { return {0, 0, 0, 1, 1, 1}; }
    std::string name() const override { return "two wells (minimax)"; }
    double minimum_value() const override { return 0.0; }
    double distance_to_minimiser(std::span<const double> x) const override;
    static constexpr double kAttractorValue = 0.3;  ///< one group in its bowl, the other in its well
};

}  // namespace gearopt::opt
