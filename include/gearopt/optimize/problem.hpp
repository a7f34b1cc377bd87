// The generic optimisation problem and its exact-evaluation bookkeeping (pagmo2-style split: a Problem
// knows its box and its objective; algorithms in this folder work on any Problem).
//
// - Problem: dimension, finite box bounds, a thread-safe const evaluate(x) to MINIMISE. An exact
//   evaluation may fail (e.g. the contact solver does not converge): it returns std::nullopt, a
//   non-finite value or throws gearopt::NumericalError. All three are recorded as a failure
//   (Evaluation::ok = false, value = +inf so it ranks last); no NaN ever leaves this layer.
// - EvaluationRecorder: wraps a Problem for one run; after every exact evaluation it appends the
//   best-so-far exact value and the wall time since the run started (all optimizer and surrogate
//   overhead included), for error-vs-evaluations and error-vs-time plots.
// - Batch evaluation through the library's parallel loop (common/parallel.hpp): results by index, so
//   results (and the trace order) do not depend on the thread count.
#pragma once

#include <limits>

#include <cmath>

#include <chrono>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace gearopt::opt {

/// Finite box, problem units. lower.size() == upper.size() == dimension, lower < upper.
struct Bounds {
    std::vector<double> lower;
    std::vector<double> upper;
};

/// One exact evaluation with its curve (see Problem::evaluate_curve).
struct CurveEvaluation {
    double value = 0.0;         ///< exactly what Problem::evaluate returns at the same x
    std::vector<double> curve;  ///< r(x): max - min equals value up to rounding
    /// Optional (empty, or one per entry): which entry of another evaluation is "the same" entry. Two
    /// entries match if they have the same group and the nearest position within it (e.g. a located
    /// extreme of the curve that moves a little as x changes). Empty: entries match by index.
    std::vector<int> group;
    std::vector<double> position;
};

class Problem {
public:
    virtual ~Problem() = default;
    [[nodiscard]] virtual std::size_t dimension() const = 0;
    [[nodiscard]] virtual Bounds bounds() const = 0;
    /// Exact objective at x (#dimension, problem units), to be minimised. Must be thread-safe.
    /// std::nullopt (or a non-finite value, or a NumericalError) = the evaluation failed.
    [[nodiscard]] virtual std::optional<double> evaluate(std::span<const double> x) const = 0;
    [[nodiscard]] virtual std::string name() const { return "problem"; }

    /// Minimax structure (docs/theory.md §11): true if the objective is the
    /// peak-to-peak of a curve, F(x) = max_k r_k(x) - min_k r_k(x), and evaluate_curve() returns it.
    [[nodiscard]] virtual bool has_curve() const { return false; }
    /// The objective and the curve values r(x) (same units as the objective) of one exact evaluation,
    /// max - min of the curve = the value up to rounding; nullopt (or a NumericalError) = the evaluation
    /// failed. A minimax polish differentiates the entries one by one, matching them between evaluations
    /// by index or by (group, position). Default: not available (throws std::logic_error).
    [[nodiscard]] virtual std::optional<CurveEvaluation> evaluate_curve(std::span<const double> x) const;

    /// Designs that do nearly the job of x in another way, which no local method reaches from x (structure
    /// the problem knows; docs/theory.md §11): e.g. a gear pair's relief moved onto the mating
    /// gear, which acts on the same part of the path of contact. Starting points for a polish, not claims:
    /// each is evaluated exactly like any other point. Inside the bounds. Default: none.
    [[nodiscard]] virtual std::vector<std::vector<double>> alternative_designs(std::span<const double> x) const;

    /// Starting points the problem's structure suggests before anything is evaluated (e.g. a gear pair's
    /// classical long and short reliefs), best guesses first; evaluated exactly like any other point.
    /// Inside the bounds. Default: none.
    [[nodiscard]] virtual std::vector<std::vector<double>> initial_designs() const;

    /// Coordinates that act together, as one group id per coordinate (e.g. the two reliefs at one end of
    /// a gear pair's path of contact): a recombination of two designs takes whole groups from either
    /// parent. Empty (the default): no such structure.
    [[nodiscard]] virtual std::vector<int> parameter_groups() const;

    /// The representative of the designs that act exactly like x (e.g. a gear relief of zero magnitude has
    /// no start: any start is the same design): a multi-start measures the distance between basins on these.
    /// Default: x itself.
    [[nodiscard]] virtual std::vector<double> canonical(std::span<const double> x) const;
};

/// Throws InputError unless the bounds are finite, ordered and of size dimension() >= 1.
void validate_problem(const Problem& problem);

/// One exact evaluation. Failure: ok = false and value = +inf (ranks last, never NaN).
struct Evaluation {
    double value = 0.0;
    bool ok = false;
    [[nodiscard]] static Evaluation failure();
};

/// Strict order used by every algorithm here: a success beats a failure, then smaller value.
[[nodiscard]] bool better(const Evaluation& a, const Evaluation& b);

/// One row per exact evaluation, in evaluation-index order.
struct TraceEntry {
    std::size_t evaluation = 0;  ///< 1-based count of exact evaluations so far
    double value = 0.0;          ///< this evaluation (+inf if it failed)
    bool ok = false;
    double best_so_far = 0.0;  ///< best exact value so far; +inf until the first success
    double seconds = 0.0;      ///< wall time since the recorder was created [s]
};

class EvaluationRecorder {
public:
    /// The run clock starts here. `problem` must outlive the recorder.
    explicit EvaluationRecorder(const Problem& problem);

    [[nodiscard]] const Problem& problem() const { return problem_; }

    /// One exact evaluation (calling thread), recorded.
    Evaluation evaluate(std::span<const double> x);
    /// One exact evaluation of the curve (Problem::evaluate_curve), recorded as one evaluation whose
    /// value is the problem's objective. `curve` is emptied on failure.
    Evaluation evaluate_curve(std::span<const double> x, CurveEvaluation& curve);

    /// Exact evaluation of a batch (#points x dimension) on `threads` worker threads (0 = hardware).
    /// Results by index; recorded in index order. Each entry's time is its completion time, made
    /// monotone along the index order (an entry is "known" only once all earlier ones are).
    /// Exceptions other than NumericalError are rethrown (the lowest index first) after all joined.
    std::vector<Evaluation> evaluate_batch(const std::vector<std::vector<double>>& points, unsigned threads);
    /// The same for curves (Problem::evaluate_curve): curves[i] is point i's curve (emptied on failure).
    std::vector<Evaluation> evaluate_curve_batch(const std::vector<std::vector<double>>& points, unsigned threads,
                                                 std::vector<CurveEvaluation>& curves);

    [[nodiscard]] const std::vector<TraceEntry>& trace() const { return trace_; }
    /// Keep the point of every later exact evaluation (off by default: memory); points()[i] belongs
    /// to the i-th evaluation since the call (a multi-start picks distinct designs from them).
    void keep_points() { keep_points_ = true; }
    [[nodiscard]] const std::vector<std::vector<double>>& points() const { return points_; }
    [[nodiscard]] const std::vector<double>& point_values() const { return point_values_; }
    [[nodiscard]] std::size_t evaluations() const { return trace_.size(); }
    [[nodiscard]] std::size_t failures() const { return failures_; }
    [[nodiscard]] bool has_best() const { return !best_x_.empty(); }
    [[nodiscard]] double best_value() const { return best_value_; }              ///< +inf if none
    [[nodiscard]] const std::vector<double>& best_x() const { return best_x_; }  ///< empty if none
    [[nodiscard]] double seconds() const;                                        ///< wall time since construction [s]

private:
    void record(const std::vector<double>& x, const Evaluation& e, double seconds);

    const Problem& problem_;
    std::chrono::steady_clock::time_point start_;
    std::vector<TraceEntry> trace_;
    std::size_t failures_ = 0;
    double best_value_;
    std::vector<double> best_x_;
    double last_seconds_ = 0.0;
    bool keep_points_ = false;
    std::vector<std::vector<double>> points_;
    std::vector<double> point_values_;
};

/// Why a run stopped. Every result starts as not_run.
enum class RunStatus {
    not_run,
    completed,         ///< the planned generations / budget were used
    no_feasible_point  ///< every exact evaluation failed; best_x is empty
};
[[nodiscard]] std::string to_string(RunStatus status);

/// Ends a run's result (any result type with best_x, best_value and status): completed with the best point
/// when one was evaluated (finite value), else no_feasible_point with value +inf and no point.
template <class Result>
void set_run_best(Result& r, const std::vector<double>& best_x, double best_value) {
    if (std::isfinite(best_value) && !best_x.empty()) {
        r.best_x = best_x;
        r.best_value = best_value;
        r.status = RunStatus::completed;
    } else {
        r.best_value = std::numeric_limits<double>::infinity();
        r.status = RunStatus::no_feasible_point;
    }
}

}  // namespace gearopt::opt
