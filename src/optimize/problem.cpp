// Exact-evaluation recorder and parallel batch evaluation (see problem.hpp).
#include <gearopt/optimize/problem.hpp>

#include <gearopt/common/units.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include <gearopt/common/error.hpp>
#include <gearopt/common/parallel.hpp>

namespace gearopt::opt {

namespace {

// Failure modes of one exact evaluation collapse into Evaluation::failure(); anything else (a bug,
// invalid input) is not an expected numerical outcome and propagates.
Evaluation evaluate_one(const Problem& problem, std::span<const double> x) {
    try {
        const std::optional<double> v = problem.evaluate(x);
        if (!v || !std::isfinite(*v)) return Evaluation::failure();
        return Evaluation{*v, true};
    } catch (const NumericalError&) {
        return Evaluation::failure();
    }
}
}  // namespace

void validate_problem(const Problem& problem) {
    const std::string where = "Problem '" + problem.name() + "'";
    const std::size_t d = problem.dimension();
    require(d >= 1, where, "dimension", d, "dimension >= 1");
    const Bounds b = problem.bounds();
    require(b.lower.size() == d, where, "bounds.lower.size()", b.lower.size(), "size == dimension");
    require(b.upper.size() == d, where, "bounds.upper.size()", b.upper.size(), "size == dimension");
    for (std::size_t i = 0; i < d; ++i) {
        const std::string key = "bounds[" + std::to_string(i) + "]";
        require(std::isfinite(b.lower[i]) && std::isfinite(b.upper[i]), where, key + ".lower/upper",
                std::to_string(b.lower[i]) + "/" + std::to_string(b.upper[i]), "finite bounds");
        require(b.lower[i] < b.upper[i], where, key + ".lower", b.lower[i], "lower < upper");
    }
}

Evaluation Evaluation::failure() { return Evaluation{kInf, false}; }

bool better(const Evaluation& a, const Evaluation& b) {
    if (a.ok != b.ok) return a.ok;
    return a.ok && a.value < b.value;
}

std::string to_string(RunStatus status) {
    switch (status) {
        case RunStatus::not_run:
            return "not run";
        case RunStatus::completed:
            return "completed";
        case RunStatus::no_feasible_point:
            return "no feasible point: every exact evaluation failed";
    }
    return "unknown";
}

EvaluationRecorder::EvaluationRecorder(const Problem& problem)
    : problem_(problem), start_(std::chrono::steady_clock::now()), best_value_(kInf) {}

double EvaluationRecorder::seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void EvaluationRecorder::record(const std::vector<double>& x, const Evaluation& e, double seconds) {
    last_seconds_ = std::max(last_seconds_, seconds);
    if (!e.ok) ++failures_;
    if (e.ok && e.value < best_value_) {
        best_value_ = e.value;
        best_x_ = x;
    }
    trace_.push_back(TraceEntry{trace_.size() + 1, e.value, e.ok, best_value_, last_seconds_});
    if (keep_points_) {
        points_.push_back(x);
        point_values_.push_back(e.value);
    }
}

std::vector<std::vector<double>> Problem::alternative_designs(std::span<const double>) const { return {}; }
std::vector<std::vector<double>> Problem::initial_designs() const { return {}; }
std::vector<int> Problem::parameter_groups() const { return {}; }
std::vector<double> Problem::canonical(std::span<const double> x) const { return {x.begin(), x.end()}; }

std::optional<CurveEvaluation> Problem::evaluate_curve(std::span<const double> /*x*/) const {
    throw std::logic_error("Problem '" + name() + "' has no curve (has_curve() is false)");
}

namespace {
// One exact evaluation of the curve, not recorded: a failure (nullopt, non-finite, NumericalError) gives
// Evaluation::failure() and an empty curve.
Evaluation evaluate_curve_one(const Problem& problem, std::span<const double> x, CurveEvaluation& curve) {
    Evaluation e = Evaluation::failure();
    curve = CurveEvaluation{};
    try {
        if (std::optional<CurveEvaluation> c = problem.evaluate_curve(x);
            c && std::isfinite(c->value) && !c->curve.empty() &&
            std::all_of(c->curve.begin(), c->curve.end(), [](double v) { return std::isfinite(v); })) {
            require(c->group.size() == c->position.size() && (c->group.empty() || c->group.size() == c->curve.size()),
                    "Problem '" + problem.name() + "'", "curve group/position sizes", c->group.size(),
                    "empty, or one per curve entry");
            e = Evaluation{c->value, true};
            curve = std::move(*c);
        }
    } catch (const NumericalError&) {
        e = Evaluation::failure();
        curve = CurveEvaluation{};
    }
    return e;
}
}  // namespace

Evaluation EvaluationRecorder::evaluate_curve(std::span<const double> x, CurveEvaluation& curve) {
    const Evaluation e = evaluate_curve_one(problem_, x, curve);
    record(std::vector<double>(x.begin(), x.end()), e, seconds());
    return e;
}

std::vector<Evaluation> EvaluationRecorder::evaluate_curve_batch(const std::vector<std::vector<double>>& points,
                                                                 unsigned threads,
                                                                 std::vector<CurveEvaluation>& curves) {
    const std::size_t n = points.size();
    std::vector<Evaluation> results(n);
    std::vector<double> finished(n, 0.0);
    curves.assign(n, CurveEvaluation{});
    parallel_for(n, threads, [&](std::size_t i) {
        results[i] = evaluate_curve_one(problem_, points[i], curves[i]);
        finished[i] = seconds();
    });
    for (std::size_t i = 0; i < n; ++i) record(points[i], results[i], finished[i]);
    return results;
}

Evaluation EvaluationRecorder::evaluate(std::span<const double> x) {
    const Evaluation e = evaluate_one(problem_, x);
    record(std::vector<double>(x.begin(), x.end()), e, seconds());
    return e;
}

std::vector<Evaluation> EvaluationRecorder::evaluate_batch(const std::vector<std::vector<double>>& points,
                                                           unsigned threads) {
    const std::size_t n = points.size();
    std::vector<Evaluation> results(n);
    std::vector<double> finished(n, 0.0);
    // Every point is evaluated; an exception (not a failed evaluation, which evaluate_one turns into a
    // failure) is rethrown, the lowest index's, before anything is recorded (common/parallel.hpp).
    parallel_for(n, threads, [&](std::size_t i) {
        results[i] = evaluate_one(problem_, points[i]);
        finished[i] = seconds();
    });
    for (std::size_t i = 0; i < n; ++i) record(points[i], results[i], finished[i]);
    return results;
}

}  // namespace gearopt::opt
