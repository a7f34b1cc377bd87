// Analytic test problems with known optima (formulas and minimisers in test_problems.hpp).
#include <gearopt/optimize/test_problems.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gearopt/common/error.hpp>

namespace gearopt::opt {

namespace {
double distance(std::span<const double> x, std::span<const double> y) {
    double s = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) s += (x[i] - y[i]) * (x[i] - y[i]);
    return std::sqrt(s);
}
Bounds box(std::size_t d, double lo, double hi) {
    return Bounds{std::vector<double>(d, lo), std::vector<double>(d, hi)};
}
void check_size(std::span<const double> x, std::size_t d, const char* where) {
    require(x.size() == d, where, "x.size()", x.size(), "size == dimension");
}
}  // namespace

Bounds Branin::bounds() const { return Bounds{{-5.0, 0.0}, {10.0, 15.0}}; }

std::optional<double> Branin::evaluate(std::span<const double> x) const {
    check_size(x, 2, "Branin");
    constexpr double pi = std::numbers::pi;
    const double b = 5.1 / (4.0 * pi * pi), c = 5.0 / pi, t = 1.0 / (8.0 * pi);
    const double u = x[1] - b * x[0] * x[0] + c * x[0] - 6.0;
    return u * u + 10.0 * (1.0 - t) * std::cos(x[0]) + 10.0;
}

double Branin::minimum_value() const { return 5.0 / (4.0 * std::numbers::pi); }

double Branin::distance_to_minimiser(std::span<const double> x) const {
    constexpr double pi = std::numbers::pi;
    const double m[3][2] = {{-pi, 12.275}, {pi, 2.275}, {3.0 * pi, 2.475}};
    double best = distance(x, m[0]);
    for (const auto& p : m) best = std::min(best, distance(x, p));
    return best;
}

Rosenbrock::Rosenbrock(std::size_t dimension) : dimension_(dimension) {
    require(dimension >= 2, "Rosenbrock", "dimension", dimension, "dimension >= 2");
}
Bounds Rosenbrock::bounds() const { return box(dimension_, -2.048, 2.048); }
std::optional<double> Rosenbrock::evaluate(std::span<const double> x) const {
    check_size(x, dimension_, "Rosenbrock");
    double s = 0.0;
    for (std::size_t i = 0; i + 1 < x.size(); ++i) {
        const double a = x[i + 1] - x[i] * x[i], b = 1.0 - x[i];
        s += 100.0 * a * a + b * b;
    }
    return s;
}
double Rosenbrock::distance_to_minimiser(std::span<const double> x) const {
    return distance(x, std::vector<double>(dimension_, 1.0));
}

Rastrigin::Rastrigin(std::size_t dimension) : dimension_(dimension) {
    require(dimension >= 1, "Rastrigin", "dimension", dimension, "dimension >= 1");
}
Bounds Rastrigin::bounds() const { return box(dimension_, -5.12, 5.12); }
std::optional<double> Rastrigin::evaluate(std::span<const double> x) const {
    check_size(x, dimension_, "Rastrigin");
    double s = 10.0 * static_cast<double>(x.size());
    for (double xi : x) s += xi * xi - 10.0 * std::cos(2.0 * std::numbers::pi * xi);
    return s;
}
double Rastrigin::distance_to_minimiser(std::span<const double> x) const {
    return distance(x, std::vector<double>(dimension_, 0.0));
}

Sphere::Sphere(std::size_t dimension) : dimension_(dimension) {
    require(dimension >= 1, "Sphere", "dimension", dimension, "dimension >= 1");
}
Bounds Sphere::bounds() const { return box(dimension_, -5.0, 5.0); }
std::optional<double> Sphere::evaluate(std::span<const double> x) const {
    check_size(x, dimension_, "Sphere");
    double s = 0.0;
    for (double xi : x) s += xi * xi;
    return s;
}
double Sphere::distance_to_minimiser(std::span<const double> x) const {
    return distance(x, std::vector<double>(dimension_, 0.0));
}

ChebyshevApproximation::ChebyshevApproximation(Target target) : target_(target) {
    for (int i = 0; i <= 400; ++i) t_.push_back(-1.0 + i / 200.0);
    if (target_ == Target::exp_line) t_.push_back(std::log(std::sinh(1.0)));
}

Bounds ChebyshevApproximation::bounds() const {
    if (target_ == Target::exp_line) return Bounds{{0.0, -1.0}, {3.0, 3.0}};
    return Bounds{{-1.0, -1.0, -1.0}, {1.0, 1.0, 2.0}};
}

std::optional<CurveEvaluation> ChebyshevApproximation::evaluate_curve(std::span<const double> x) const {
    check_size(x, dimension(), "ChebyshevApproximation");
    CurveEvaluation c;
    double worst = 0.0;
    for (double t : t_) {
        const double f = target_ == Target::exp_line ? std::exp(t) : std::abs(t);
        const double p = target_ == Target::exp_line ? x[0] + x[1] * t : x[0] + x[1] * t + x[2] * t * t;
        c.curve.push_back(f - p);
        worst = std::max(worst, std::abs(f - p));
    }
    for (std::size_t k = 0, n = c.curve.size(); k < n; ++k) c.curve.push_back(-c.curve[k]);
    c.value = 2.0 * worst;
    return c;
}

std::optional<double> ChebyshevApproximation::evaluate(std::span<const double> x) const {
    return evaluate_curve(x)->value;
}

std::vector<double> ChebyshevApproximation::minimiser() const {
    if (target_ == Target::abs_quadratic) return {0.125, 0.0, 1.0};
    const double b = std::sinh(1.0);
    return {(std::exp(-1.0) + 2.0 * b - b * std::log(b)) / 2.0, b};
}

double ChebyshevApproximation::minimum_value() const {
    if (target_ == Target::abs_quadratic) return 0.25;
    const std::vector<double> m = minimiser();
    return 2.0 * (std::exp(-1.0) - m[0] + m[1]);
}

double ChebyshevApproximation::distance_to_minimiser(std::span<const double> x) const {
    return distance(x, minimiser());
}

namespace {
constexpr double kWellA[3] = {0.25, 0.25, 0.25}, kWellS[3] = {0.8, 0.75, 0.85};
double two_wells_group(std::span<const double> y) {
    double da = 0.0, ds = 0.0;
    for (std::size_t k = 0; k < 3; ++k)
        da += (y[k] - kWellA[k]) * (y[k] - kWellA[k]), ds += (y[k] - kWellS[k]) * (y[k] - kWellS[k]);
    return std::min(TwoWellsMinimax::kAttractorValue + da / 0.64, ds / 0.04);
}
}  // namespace

Bounds TwoWellsMinimax::bounds() const { return box(6, 0.0, 1.0); }
std::optional<double> TwoWellsMinimax::evaluate(std::span<const double> x) const {
    check_size(x, 6, "TwoWellsMinimax");
    return two_wells_group(x.subspan(0, 3)) + two_wells_group(x.subspan(3, 3));
}
std::optional<CurveEvaluation> TwoWellsMinimax::evaluate_curve(std::span<const double> x) const {
    CurveEvaluation c;
    c.value = *evaluate(x);
    c.curve = {c.value, 0.0};
    return c;
}
double TwoWellsMinimax::distance_to_minimiser(std::span<const double> x) const {
    return distance(x, std::vector<double>{kWellS[0], kWellS[1], kWellS[2], kWellS[0], kWellS[1], kWellS[2]});
}

}  // namespace gearopt::opt
