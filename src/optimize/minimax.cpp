// Trust-region sequential linear programming on the epigraph form of a peak-to-peak (see minimax.hpp).
#include <gearopt/optimize/minimax.hpp>

#include <gearopt/common/units.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include <gearopt/common/error.hpp>

namespace gearopt::opt {

namespace {

// The linear model of one iteration: entries r_k + g_k . p, k < m; z = (p_1..p_d, u, l).
struct LinearModel {
    std::size_t d = 0;
    std::vector<double> r;               // m values at the current point
    std::vector<std::vector<double>> g;  // m gradients (d each)
};

double lp_objective(unsigned n, const double* z, double* grad, void* /*data*/) {
    if (grad) {
        std::fill(grad, grad + n, 0.0);
        grad[n - 2] = 1.0;
        grad[n - 1] = -1.0;
    }
    return z[n - 2] - z[n - 1];
}

// 2m constraints <= 0: r_k + g_k.p - u and l - r_k - g_k.p.
void lp_constraints(unsigned m2, double* result, unsigned n, const double* z, double* grad, void* data) {
    const auto* lm = static_cast<const LinearModel*>(data);
    const std::size_t d = lm->d, m = m2 / 2;
    for (std::size_t k = 0; k < m; ++k) {
        double v = lm->r[k];
        for (std::size_t i = 0; i < d; ++i) v += lm->g[k][i] * z[i];
        result[2 * k] = v - z[d];
        result[2 * k + 1] = z[d + 1] - v;
        if (grad) {
            double* a = grad + 2 * k * n;
            double* b = a + n;
            for (std::size_t i = 0; i < d; ++i) a[i] = lm->g[k][i], b[i] = -lm->g[k][i];
            a[d] = -1.0, a[d + 1] = 0.0;
            b[d] = 0.0, b[d + 1] = 1.0;
        }
    }
}

// Solves the trust-region LP from p = 0 (feasible with u = max r, l = min r). Returns the step and the
// model value u - l; on a solver failure the zero step (the caller then shrinks the radius).
std::pair<std::vector<double>, double> solve_lp(const LinearModel& lm, const std::vector<double>& u0, double radius) {
    const std::size_t d = lm.d;
    const auto [lo, hi] = std::minmax_element(lm.r.begin(), lm.r.end());
    std::vector<double> z(d + 2, 0.0), zl(d + 2, -kInf), zu(d + 2, kInf);
    z[d] = *hi;
    z[d + 1] = *lo;
    for (std::size_t i = 0; i < d; ++i) {
        zl[i] = std::max(-radius, -u0[i]);
        zu[i] = std::min(radius, 1.0 - u0[i]);
    }
    nlopt::opt lp(nlopt::LD_SLSQP, static_cast<unsigned>(d + 2));
    lp.set_lower_bounds(zl);
    lp.set_upper_bounds(zu);
    lp.set_min_objective(lp_objective, nullptr);
    lp.add_inequality_mconstraint(lp_constraints, const_cast<LinearModel*>(&lm),
                                  std::vector<double>(2 * lm.r.size(), 1e-12));
    lp.set_xtol_abs(1e-12);
    lp.set_ftol_abs(1e-14);
    lp.set_maxeval(500);
    const double f0 = z[d] - z[d + 1];
    double f = f0;
    try {
        (void)lp.optimize(z, f);
    } catch (const std::exception&) {
        return {std::vector<double>(d, 0.0), f0};
    }
    // SLSQP may end slightly infeasible: the model value is recomputed at the returned step.
    std::vector<double> p(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(d));
    for (std::size_t i = 0; i < d; ++i) p[i] = std::clamp(p[i], zl[i], zu[i]);
    double mx = -kInf, mn = kInf;
    for (std::size_t k = 0; k < lm.r.size(); ++k) {
        double v = lm.r[k];
        for (std::size_t i = 0; i < d; ++i) v += lm.g[k][i] * p[i];
        mx = std::max(mx, v), mn = std::min(mn, v);
    }
    return {p, mx - mn};
}

std::vector<double> to_problem(const Bounds& b, const std::vector<double>& u) {
    std::vector<double> x(u.size());
    for (std::size_t k = 0; k < u.size(); ++k)
        x[k] = std::clamp(b.lower[k] + std::clamp(u[k], 0.0, 1.0) * (b.upper[k] - b.lower[k]), b.lower[k], b.upper[k]);
    return x;
}

// For each entry of `base`, the matching entry of `other` (by index, or by group and nearest position);
// -1 if none. Entries of one group at one position (the two one-sided limits at a jump of the curve, the
// two ends of a bracket) match in their order: the r-th such entry of `base` the r-th of `other` at the
// nearest position. Matching both to the first would give the second the jump divided by the difference
// step as its derivative, a model that forbids every step across it (measured on p13: a polish stopped
// 1.1 % above a point that a straight descent reaches).
std::vector<std::ptrdiff_t> match(const CurveEvaluation& base, const CurveEvaluation& other) {
    std::vector<std::ptrdiff_t> m(base.curve.size(), -1);
    if (base.group.empty() || other.group.empty()) {
        if (base.curve.size() == other.curve.size())
            for (std::size_t k = 0; k < m.size(); ++k) m[k] = static_cast<std::ptrdiff_t>(k);
        return m;
    }
    for (std::size_t k = 0; k < m.size(); ++k) {
        std::size_t rank = 0;  // earlier entries of base at the same group and position
        for (std::size_t q = 0; q < k; ++q)
            if (base.group[q] == base.group[k] && base.position[q] == base.position[k]) ++rank;
        double best = kInf;
        std::ptrdiff_t first = -1;
        for (std::size_t j = 0; j < other.curve.size(); ++j)
            if (other.group[j] == base.group[k] && std::abs(other.position[j] - base.position[k]) < best)
                best = std::abs(other.position[j] - base.position[k]), first = static_cast<std::ptrdiff_t>(j);
        if (first < 0) continue;
        // The rank-th entry of other at that position, if it has so many.
        const double at = other.position[static_cast<std::size_t>(first)];
        for (std::size_t j = static_cast<std::size_t>(first); j < other.curve.size(); ++j)
            if (other.group[j] == base.group[k] && other.position[j] == at && rank-- == 0) {
                m[k] = static_cast<std::ptrdiff_t>(j);
                break;
            }
    }
    return m;
}

struct State {
    EvaluationRecorder* recorder = nullptr;
    const Bounds* bounds = nullptr;
    std::size_t evaluations = 0, failures = 0;
    double best = kInf;
    std::vector<double> best_x;

    void count(const std::vector<double>& x, const Evaluation& e) {
        ++evaluations;
        if (!e.ok) ++failures;
        if (e.ok && e.value < best) best = e.value, best_x = x;
    }
    Evaluation eval(const std::vector<double>& u, CurveEvaluation& curve) {
        const std::vector<double> x = to_problem(*bounds, u);
        const Evaluation e = recorder->evaluate_curve(x, curve);
        count(x, e);
        return e;
    }
    /// The points `us` (scaled) on `threads` threads; results and curves by index (recorded in that order).
    std::vector<Evaluation> eval_batch(const std::vector<std::vector<double>>& us, unsigned threads,
                                       std::vector<CurveEvaluation>& curves) {
        std::vector<std::vector<double>> xs;
        for (const auto& u : us) xs.push_back(to_problem(*bounds, u));
        const std::vector<Evaluation> es = recorder->evaluate_curve_batch(xs, threads, curves);
        for (std::size_t i = 0; i < xs.size(); ++i) count(xs[i], es[i]);
        return es;
    }
};
}  // namespace

void MinimaxPolishOptions::validate() const {
    const std::string w = "MinimaxPolishOptions";
    require(max_evaluations >= 1, w, "max_evaluations", max_evaluations, "max_evaluations >= 1");
    require(initial_radius > 0.0 && initial_radius <= 0.5, w, "initial_radius", initial_radius,
            "0 < initial_radius <= 0.5");
    require(min_radius > 0.0 && min_radius < initial_radius, w, "min_radius", min_radius,
            "0 < min_radius < initial_radius");
    require(fd_step > 0.0 && fd_step <= 0.01, w, "fd_step", fd_step, "0 < fd_step <= 0.01");
}

PolishResult minimax_polish(const Problem& problem, std::span<const double> start,
                            const MinimaxPolishOptions& options) {
    EvaluationRecorder recorder(problem);
    return minimax_polish(recorder, start, options);
}

PolishResult minimax_polish(EvaluationRecorder& recorder, std::span<const double> start,
                            const MinimaxPolishOptions& options) {
    const Problem& problem = recorder.problem();
    validate_problem(problem);
    options.validate();
    require(problem.has_curve(), "minimax_polish", "problem", problem.name(),
            "the rule: a problem with a curve (a peak-to-peak objective)");
    const std::size_t d = problem.dimension();
    require(start.size() == d, "minimax_polish", "start.size()", start.size(), "size == dimension");
    const Bounds b = problem.bounds();
    std::vector<double> u(d);
    for (std::size_t k = 0; k < d; ++k) {
        require(std::isfinite(start[k]), "minimax_polish", "start[" + std::to_string(k) + "]", start[k], "finite");
        u[k] = std::clamp((start[k] - b.lower[k]) / (b.upper[k] - b.lower[k]), 0.0, 1.0);
    }
    PolishResult res;
    res.start_x = to_problem(b, u);
    State st;
    st.recorder = &recorder;
    st.bounds = &b;
    CurveEvaluation r;
    Evaluation cur = st.eval(u, r);
    res.start_value = cur.value;
    double radius = options.initial_radius;
    LinearModel lm;
    lm.d = d;
    bool need_gradient = true;
    res.stop_reason = "maximum evaluations reached";
    while (cur.ok) {
        if (radius < options.min_radius) {
            res.stop_reason = "trust region below min_radius";
            break;
        }
        if (need_gradient) {
            if (st.evaluations + d + 1 > options.max_evaluations) break;  // a gradient and one step
            lm.r = r.curve;
            lm.g.assign(r.curve.size(), std::vector<double>(d, 0.0));
            // Forward differences into the box (backward at the upper bound), the d probes as one batch.
            std::vector<std::vector<double>> ups(d, u);
            std::vector<double> hs(d);
            for (std::size_t i = 0; i < d; ++i) {
                hs[i] = u[i] + options.fd_step <= 1.0 ? options.fd_step : -options.fd_step;
                ups[i][i] += hs[i];
            }
            std::vector<CurveEvaluation> probes;
            const std::vector<Evaluation> pe = st.eval_batch(ups, options.threads, probes);
            for (std::size_t i = 0; i < d; ++i) {
                if (!pe[i].ok) continue;  // derivatives unknown: 0
                const std::vector<std::ptrdiff_t> m = match(r, probes[i]);
                for (std::size_t k = 0; k < m.size(); ++k)
                    if (m[k] >= 0) lm.g[k][i] = (probes[i].curve[static_cast<std::size_t>(m[k])] - r.curve[k]) / hs[i];
            }
            need_gradient = false;
        }
        if (st.evaluations + 1 > options.max_evaluations) break;
        const auto [p, model] = solve_lp(lm, u, radius);
        const double predicted = cur.value - model;
        double step = 0.0;
        for (double v : p) step = std::max(step, std::abs(v));
        if (!(predicted > 1e-12 * std::max(1.0, std::abs(cur.value))) || step == 0.0) {
            radius *= 0.25;  // the model sees no descent at this radius
            continue;
        }
        std::vector<double> un(d);
        for (std::size_t i = 0; i < d; ++i) un[i] = std::clamp(u[i] + p[i], 0.0, 1.0);
        CurveEvaluation rn;
        const Evaluation e = st.eval(un, rn);
        const double ratio = e.ok ? (cur.value - e.value) / predicted : -kInf;
        if (e.ok && e.value < cur.value) {
            u = un, cur = e, r = std::move(rn);
            need_gradient = true;
            if (options.stop_when && options.stop_when(to_problem(b, u), cur.value)) {
                res.stop_reason = "stopped by the caller";
                break;
            }
        }
        if (ratio > 0.75 && step > 0.9 * radius)
            radius = std::min(2.0 * radius, 0.5);
        else if (ratio < 0.25)
            radius = 0.25 * step;
    }
    res.evaluations = st.evaluations;
    res.failures = st.failures;
    set_run_best(res, st.best_x, st.best);
    return res;
}

}  // namespace gearopt::opt
