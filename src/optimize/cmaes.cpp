// CMA-ES with multi-start and IPOP restarts on the unit-scaled box (see cmaes.hpp).
#include <gearopt/optimize/cmaes.hpp>

#include <gearopt/common/units.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include <gearopt/common/error.hpp>
#include <gearopt/common/random.hpp>
#include <gearopt/optimize/kriging.hpp>

namespace gearopt::opt {

namespace {

// Projection onto [0, 1]: a sample beyond a bound lands on it, so designs on the box faces (e.g. a
// relief magnitude of exactly 0, where the optimum of case D sits) are reached with positive
// probability; mirroring would keep the search strictly inside.
double project(double v) { return std::clamp(v, 0.0, 1.0); }

// Standard normal by Box-Muller from the shared Rng (written out: platform independent).
struct Normal {
    Rng& rng;
    bool has = false;
    double spare = 0.0;
    double operator()() {
        if (has) {
            has = false;
            return spare;
        }
        const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();  // u1 in (0, 1]
        const double rad = std::sqrt(-2.0 * std::log(u1)), a = 2.0 * std::numbers::pi * u2;
        spare = rad * std::sin(a);
        has = true;
        return rad * std::cos(a);
    }
};

struct Strategy {  // the constants of one run (population lambda, dimension n)
    std::size_t n = 0, lambda = 0, mu = 0;
    Eigen::VectorXd w;
    double mueff = 0, cs = 0, ds = 0, cc = 0, c1 = 0, cmu = 0, chin = 0;

    Strategy(std::size_t dim, std::size_t lam) : n(dim), lambda(lam), mu(lam / 2) {
        const double nd = static_cast<double>(n);
        w.resize(static_cast<Eigen::Index>(mu));
        for (std::size_t i = 0; i < mu; ++i)
            w[static_cast<Eigen::Index>(i)] = std::log(double(mu) + 0.5) - std::log(double(i + 1));
        w /= w.sum();
        mueff = 1.0 / w.squaredNorm();
        cs = (mueff + 2.0) / (nd + mueff + 5.0);
        ds = 1.0 + 2.0 * std::max(0.0, std::sqrt((mueff - 1.0) / (nd + 1.0)) - 1.0) + cs;
        cc = (4.0 + mueff / nd) / (nd + 4.0 + 2.0 * mueff / nd);
        c1 = 2.0 / ((nd + 1.3) * (nd + 1.3) + mueff);
        cmu = std::min(1.0 - c1, 2.0 * (mueff - 2.0 + 1.0 / mueff) / ((nd + 2.0) * (nd + 2.0) + mueff));
        chin = std::sqrt(nd) * (1.0 - 1.0 / (4.0 * nd) + 1.0 / (21.0 * nd * nd));
    }
};

std::vector<double> to_problem(const Bounds& b, const Eigen::VectorXd& u) {
    std::vector<double> x(static_cast<std::size_t>(u.size()));
    for (std::size_t k = 0; k < x.size(); ++k)
        x[k] = std::clamp(b.lower[k] + u[static_cast<Eigen::Index>(k)] * (b.upper[k] - b.lower[k]), b.lower[k],
                          b.upper[k]);
    return x;
}

// Pre-selection (surrogate-assisted CMA-ES, lq-CMA-ES-like): each generation draws prescreen_factor x
// lambda offspring, ranks them by the mean of an ordinary Kriging model of this run's latest exact
// evaluations, and evaluates exactly only the lambda best ranked; the update uses those exact values
// only. Until 2 d + 2 points exist, or if the fit fails, the first lambda drawn are kept (no screening).
class Prescreen {
public:
    Prescreen(const Bounds& b, const CmaesOptions& o, std::size_t n) : model_(b, kriging_options(o)), o_(o), n_(n) {}
    [[nodiscard]] bool active() const { return o_.prescreen_factor > 1 && y_.size() >= 2 * n_ + 2; }
    void add(const std::vector<std::vector<double>>& pts, const std::vector<Evaluation>& es) {
        for (std::size_t i = 0; i < es.size(); ++i)
            if (es[i].ok) x_.push_back(pts[i]), y_.push_back(es[i].value);
        if (x_.size() > o_.prescreen_points) {  // a local model: the latest points
            const auto cut = static_cast<std::ptrdiff_t>(x_.size() - o_.prescreen_points);
            x_.erase(x_.begin(), x_.begin() + cut);
            y_.erase(y_.begin(), y_.begin() + cut);
        }
    }
    // Keeps the `keep` best predicted of xs/pts (their order: best predicted first).
    void select(std::vector<Eigen::VectorXd>& xs, std::vector<std::vector<double>>& pts, std::size_t keep,
                std::size_t g) {
        Eigen::MatrixXd X(static_cast<Eigen::Index>(x_.size()), static_cast<Eigen::Index>(n_));
        Eigen::VectorXd y(static_cast<Eigen::Index>(y_.size()));
        for (std::size_t i = 0; i < x_.size(); ++i) {
            for (std::size_t k = 0; k < n_; ++k)
                X(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = x_[i][k];
            y[static_cast<Eigen::Index>(i)] = y_[i];
        }
        std::vector<double> pred(pts.size());
        try {
            (void)model_.fit(X, y, !model_.fitted() || g % 5 == 0);
            for (std::size_t i = 0; i < pts.size(); ++i) pred[i] = model_.predict(pts[i]).mean;
        } catch (const std::exception&) {
            xs.resize(keep), pts.resize(keep);
            return;
        }
        std::vector<std::size_t> idx(pts.size());
        std::iota(idx.begin(), idx.end(), std::size_t{0});
        std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t c) { return pred[a] < pred[c]; });
        std::vector<Eigen::VectorXd> xk;
        std::vector<std::vector<double>> pk;
        for (std::size_t i = 0; i < keep; ++i) xk.push_back(xs[idx[i]]), pk.push_back(pts[idx[i]]);
        xs = std::move(xk), pts = std::move(pk);
    }

private:
    static KrigingOptions kriging_options(const CmaesOptions& o) {
        KrigingOptions k;
        k.max_points = o.prescreen_points;
        k.hyperparameter_points = std::min<std::size_t>(o.prescreen_points, 100);
        return k;
    }
    KrigingModel model_;
    const CmaesOptions& o_;
    std::size_t n_;
    std::vector<std::vector<double>> x_;
    std::vector<double> y_;
};

// The pre-selection's gate, asked once per call (CmaesOptions::prescreen_gate), and the call's counts.
struct CallState {
    int allowed = -1;  // -1: not asked yet
    std::size_t generations = 0, predictions = 0;
    bool allowed_by(const CmaesOptions& o) {
        if (allowed < 0) allowed = !o.prescreen_gate || o.prescreen_gate() ? 1 : 0;
        return allowed == 1;
    }
};

// One CMA-ES run from mean m0 with step sigma; returns when it terminates or the budget is spent.
void one_run(EvaluationRecorder& rec, const Bounds& b, const CmaesOptions& o, Eigen::VectorXd m, double sigma,
             std::size_t lambda, std::size_t budget_end, Normal& normal, CallState& call) {
    const std::size_t n = static_cast<std::size_t>(m.size());
    const auto N = static_cast<Eigen::Index>(n);
    const Strategy s(n, lambda);
    Eigen::MatrixXd C = Eigen::MatrixXd::Identity(N, N), B = C;
    Eigen::VectorXd D = Eigen::VectorXd::Ones(N), ps = Eigen::VectorXd::Zero(N), pc = ps;
    const std::size_t stall = o.stall_generations
                                  ? o.stall_generations
                                  : 10 + static_cast<std::size_t>(std::ceil(30.0 * double(n) / double(lambda)));
    Prescreen screen(b, o, n);
    double run_best = kInf;
    std::size_t since_improvement = 0;
    std::vector<double> gen_best;
    for (std::size_t g = 0; rec.evaluations() < budget_end; ++g) {
        const std::size_t count = std::min(lambda, budget_end - rec.evaluations());
        const std::size_t drawn = screen.active() && call.allowed_by(o) ? o.prescreen_factor * lambda : count;
        std::vector<Eigen::VectorXd> xs(drawn);
        std::vector<std::vector<double>> pts(drawn);
        for (std::size_t i = 0; i < drawn; ++i) {
            Eigen::VectorXd z(N);
            for (Eigen::Index k = 0; k < N; ++k) z[k] = normal();
            xs[i] = m + sigma * (B * D.asDiagonal() * z);
            for (Eigen::Index k = 0; k < N; ++k) xs[i][k] = project(xs[i][k]);
            pts[i] = to_problem(b, xs[i]);
        }
        if (drawn > count) screen.select(xs, pts, count, g);
        const std::vector<Evaluation> es = rec.evaluate_batch(pts, o.threads);
        screen.add(pts, es);
        ++call.generations;
        if (drawn > count) call.predictions += drawn;
        if (o.on_generation) o.on_generation(drawn > count ? drawn : 0);
        if (count < lambda) return;  // budget spent mid-generation
        std::vector<std::size_t> idx(lambda);
        std::iota(idx.begin(), idx.end(), std::size_t{0});
        std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t c) { return better(es[a], es[c]); });
        const double best_g = es[idx[0]].value;
        if (best_g < run_best)
            run_best = best_g, since_improvement = 0;
        else
            ++since_improvement;
        gen_best.push_back(best_g);
        // Recombination and the evolution paths.
        const Eigen::VectorXd m_old = m;
        m.setZero();
        for (std::size_t i = 0; i < s.mu; ++i) m += s.w[static_cast<Eigen::Index>(i)] * xs[idx[i]];
        const Eigen::VectorXd yw = (m - m_old) / sigma;
        const Eigen::VectorXd c_inv_half_yw = B * (B.transpose() * yw).cwiseQuotient(D);
        ps = (1 - s.cs) * ps + std::sqrt(s.cs * (2 - s.cs) * s.mueff) * c_inv_half_yw;
        const double gen_pow = std::pow(1 - s.cs, 2.0 * double(g + 1));
        const bool hs = ps.norm() / std::sqrt(1 - gen_pow) < (1.4 + 2.0 / double(n + 1)) * s.chin;
        pc = (1 - s.cc) * pc + (hs ? std::sqrt(s.cc * (2 - s.cc) * s.mueff) : 0.0) * yw;
        Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(N, N);
        for (std::size_t i = 0; i < s.mu; ++i) {
            const Eigen::VectorXd y = (xs[idx[i]] - m_old) / sigma;
            rank_mu += s.w[static_cast<Eigen::Index>(i)] * y * y.transpose();
        }
        C = (1 - s.c1 - s.cmu) * C + s.c1 * (pc * pc.transpose() + (hs ? 0.0 : s.cc * (2 - s.cc)) * C) +
            s.cmu * rank_mu;
        sigma *= std::exp((s.cs / s.ds) * (ps.norm() / s.chin - 1.0));
        C = 0.5 * (C + C.transpose());
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C);
        if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() <= 0.0) return;  // ill-conditioned
        B = eig.eigenvectors();
        D = eig.eigenvalues().cwiseSqrt();
        // Termination of this run (the next restart follows).
        if (D.maxCoeff() > 1e7 * D.minCoeff()) return;
        if (!o.stop_on_convergence) continue;
        if (sigma * D.maxCoeff() < o.tol_x) return;
        if (since_improvement >= stall) return;
        if (gen_best.size() >= stall) {
            const auto first = gen_best.end() - static_cast<std::ptrdiff_t>(stall);
            const auto [lo, hi] = std::minmax_element(first, gen_best.end());
            if (std::isfinite(*hi) && *hi - *lo <= o.tol_fun * std::max(1.0, std::abs(*lo))) return;
        }
    }
}
}  // namespace

void CmaesOptions::validate(std::size_t dimension) const {
    const std::string w = "CmaesOptions";
    require(max_evaluations >= 1, w, "max_evaluations", max_evaluations, "max_evaluations >= 1");
    require(sigma0 > 0.0 && sigma0 <= 1.0, w, "sigma0", sigma0, "0 < sigma0 <= 1");
    require(sigma_start > 0.0 && sigma_start <= 1.0, w, "sigma_start", sigma_start, "0 < sigma_start <= 1");
    require(lambda == 0 || lambda >= 4, w, "lambda", lambda, "lambda = 0 (default) or >= 4");
    require(ipop_factor >= 1.0 && ipop_factor <= 10.0, w, "ipop_factor", ipop_factor, "1 <= ipop_factor <= 10");
    require(tol_x > 0.0, w, "tol_x", tol_x, "tol_x > 0");
    require(tol_fun >= 0.0, w, "tol_fun", tol_fun, "tol_fun >= 0");
    require(prescreen_factor >= 1 && prescreen_factor <= 100, w, "prescreen_factor", prescreen_factor,
            "1 <= prescreen_factor <= 100");
    require(prescreen_points >= 10, w, "prescreen_points", prescreen_points, "prescreen_points >= 10");
    for (const auto& s : starts) require(s.size() == dimension, w, "starts[].size()", s.size(), "size == dimension");
}

CmaesResult run_cmaes(const Problem& problem, const CmaesOptions& options) {
    EvaluationRecorder recorder(problem);
    return run_cmaes(recorder, options);
}

CmaesResult run_cmaes(EvaluationRecorder& recorder, const CmaesOptions& options) {
    const Problem& problem = recorder.problem();
    validate_problem(problem);
    const std::size_t d = problem.dimension();
    options.validate(d);
    const Bounds b = problem.bounds();
    const std::size_t eval0 = recorder.evaluations(), fail0 = recorder.failures();
    const std::size_t end = eval0 + options.max_evaluations;
    const std::size_t lambda0 =
        options.lambda ? options.lambda : 4 + static_cast<std::size_t>(std::floor(3.0 * std::log(double(d))));
    Rng rng(options.seed);
    Normal normal{rng};
    CmaesResult res;
    double best = kInf;
    std::vector<double> best_x;
    std::size_t random_runs = 0;
    CallState call;
    while (recorder.evaluations() < end) {
        Eigen::VectorXd m(static_cast<Eigen::Index>(d));
        double sigma = options.sigma0;
        std::size_t lambda = lambda0;
        if (res.runs < options.starts.size()) {
            const auto& x = options.starts[res.runs];
            for (std::size_t k = 0; k < d; ++k)
                m[static_cast<Eigen::Index>(k)] = std::clamp((x[k] - b.lower[k]) / (b.upper[k] - b.lower[k]), 0.0, 1.0);
            sigma = options.sigma_start;
        } else {
            for (std::size_t k = 0; k < d; ++k) m[static_cast<Eigen::Index>(k)] = rng.uniform();
            lambda = static_cast<std::size_t>(
                std::round(double(lambda0) * std::pow(options.ipop_factor, double(random_runs))));
            ++random_runs;
        }
        ++res.runs;
        one_run(recorder, b, options, m, sigma, lambda, end, normal, call);
        if (recorder.best_value() < best) best = recorder.best_value(), best_x = recorder.best_x();
    }
    res.evaluations = recorder.evaluations() - eval0;
    res.failures = recorder.failures() - fail0;
    res.generations = call.generations;
    res.predictions = call.predictions;
    // The recorder's best, earlier phases on the same recorder included (a pipeline's best so far).
    set_run_best(res, best_x, best);
    return res;
}

}  // namespace gearopt::opt
