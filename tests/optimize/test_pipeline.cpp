// The default optimizer (pipeline.hpp) and its parts: CMA-ES with restarts, the minimax trust-region
// polish, on analytic problems with closed-form optima (minimax and smooth), with the shipped defaults.
#include <catch2/catch.hpp>

#include <gearopt/bench/delayed_problem.hpp>
#include <gearopt/common/error.hpp>
#include <gearopt/optimize/binary_ga.hpp>
#include <gearopt/optimize/cmaes.hpp>
#include <gearopt/optimize/minimax.hpp>
#include <gearopt/optimize/pipeline.hpp>
#include <gearopt/optimize/test_problems.hpp>

#include <algorithm>
#include <cmath>

using namespace gearopt::opt;
using Target = ChebyshevApproximation::Target;

namespace {
/// Counts the curve entries within `tol` of the maximum or the minimum (equioscillation check).
std::size_t active_extremes(const ChebyshevApproximation& p, const std::vector<double>& x, double tol) {
    const CurveEvaluation c = *p.evaluate_curve(x);
    const std::size_t n = c.curve.size() / 2;  // the first half: e_k
    double hi = 0.0;
    for (std::size_t k = 0; k < n; ++k) hi = std::max(hi, std::abs(c.curve[k]));
    std::size_t count = 0;
    for (std::size_t k = 0; k < n; ++k)
        if (std::abs(c.curve[k]) >= hi - tol) ++count;
    return count;
}

/// Two runs of the same seed (e.g. on 1 and 2 threads) gave the same result and the same trace.
void check_same_run(const PipelineResult& r1, const PipelineResult& r2, const EvaluationRecorder& a,
                    const EvaluationRecorder& b) {
    CHECK(r1.best_value == r2.best_value);
    CHECK(r1.best_x == r2.best_x);
    REQUIRE(a.trace().size() == b.trace().size());
    for (std::size_t i = 0; i < a.trace().size(); ++i) CHECK(a.trace()[i].value == b.trace()[i].value);
}
}  // namespace

TEST_CASE("Chebyshev test problems: the closed-form minimiser has the closed-form value", "[exact]") {
    const ChebyshevApproximation e(Target::exp_line), a(Target::abs_quadratic);
    // E = 0.2788016 for e^t by a line on [-1, 1] (equioscillation; tests/reference/closed_forms.py); 1/4 for
    // |t| by a quadratic (p = t^2 + 1/8).
    CHECK(e.minimum_value() / 2 == Approx(0.27880).margin(5e-6));
    CHECK(*e.evaluate(e.minimiser()) == Approx(e.minimum_value()).epsilon(1e-12));
    CHECK(*a.evaluate(a.minimiser()) == Approx(0.25).epsilon(1e-12));
    // Equioscillation: degree n + 2 alternation points (3 for the line, 5 counted for |t| by a quadratic).
    CHECK(active_extremes(e, e.minimiser(), 1e-9) == 3);
    CHECK(active_extremes(a, a.minimiser(), 1e-9) == 5);
}

TEST_CASE("minimax polish reaches the best uniform approximations from a poor start", "[known-optimum]") {
    for (const Target t : {Target::exp_line, Target::abs_quadratic}) {
        const ChebyshevApproximation p(t);
        const std::vector<double> start =
            t == Target::exp_line ? std::vector<double>{2.0, 0.0} : std::vector<double>{0.5, 0.5, 0.0};
        const PolishResult r = minimax_polish(p, start, MinimaxPolishOptions{});
        INFO(p.name() << ": " << r.best_value << " after " << r.evaluations << " evaluations, " << r.stop_reason);
        CHECK(r.evaluations <= MinimaxPolishOptions{}.max_evaluations);
        CHECK(r.best_value == Approx(p.minimum_value()).epsilon(1e-6));
        CHECK(p.distance_to_minimiser(r.best_x) < 1e-4);
    }
}

TEST_CASE("BOBYQA on the same minimax problems stalls above the minimax polish", "[known-optimum]") {
    // Why the default polish is the minimax one for peak-to-peak objectives: on the kinked objective
    // BOBYQA's quadratic model does no better with the same budget.
    const ChebyshevApproximation p(Target::abs_quadratic);
    const std::vector<double> start{0.5, 0.5, 0.0};
    PolishOptions b;
    b.max_evaluations = 300;
    const PolishResult rb = polish(p, start, b);
    const PolishResult rm = minimax_polish(p, start, MinimaxPolishOptions{});
    INFO("bobyqa " << rb.best_value << ", minimax " << rm.best_value);
    CHECK(rm.best_value <= rb.best_value);
}

TEST_CASE("the default pipeline finds the closed-form minimax optima", "[known-optimum]") {
    for (const Target t : {Target::exp_line, Target::abs_quadratic}) {
        const ChebyshevApproximation p(t);
        const PipelineOptions o;  // the shipped defaults
        const PipelineResult r = run_pipeline(p, o);
        INFO(p.name() << ": " << r.best_value << ", polish " << r.polish_used << " (" << r.polish_stop_reason << "), "
                      << r.stop_reason);
        REQUIRE(r.status == RunStatus::completed);
        CHECK(r.evaluations <= o.budget);
        CHECK(r.polish_used == "minimax");
        CHECK(r.best_value == Approx(p.minimum_value()).epsilon(1e-6));
        CHECK(r.basins.converged);  // one basin: confirmed long before the limits
    }
}

TEST_CASE("the default pipeline finds smooth optima (BOBYQA polish, no curve)", "[known-optimum]") {
    const Branin branin;
    const Rosenbrock rosen(4);
    const Sphere sphere(8);
    for (const AnalyticProblem* p :
         {static_cast<const AnalyticProblem*>(&branin), static_cast<const AnalyticProblem*>(&rosen),
          static_cast<const AnalyticProblem*>(&sphere)}) {
        const PipelineResult r = run_pipeline(*p, PipelineOptions{});
        INFO(p->name() << ": " << r.best_value << ", polish " << r.polish_used << ", " << r.stop_reason);
        CHECK(r.evaluations <= PipelineOptions{}.budget);
        CHECK(r.polish_used == "bobyqa");
        CHECK(r.best_value - p->minimum_value() < 1e-6);
    }
}

TEST_CASE("CMA-ES with restarts: sphere and Rastrigin minima, budget, determinism across threads", "[known-optimum]") {
    CmaesOptions o;
    o.max_evaluations = 3000;
    o.seed = 3;
    const CmaesResult s = run_cmaes(Sphere(8), o);
    CHECK(s.evaluations == 3000);
    CHECK(s.best_value < 1e-8);
    const Rastrigin rastrigin(4);
    o.max_evaluations = 4000;
    const CmaesResult r1 = run_cmaes(rastrigin, o);
    CHECK(r1.runs > 1);                 // restarts happened
    CHECK(r1.best_value < 1.0 + 1e-6);  // the global basin or a neighbour one (value 0 or 1)
    o.threads = 2;
    const CmaesResult r2 = run_cmaes(rastrigin, o);
    CHECK(r1.best_value == r2.best_value);
    CHECK(r1.best_x == r2.best_x);
}

TEST_CASE("cmaes_restarts = false: the pipeline's CMA-ES phase is one run over its whole share", "[exact]") {
    const Rastrigin rastrigin(4);  // CMA-ES converges into a local basin early and would restart
    PipelineOptions o;
    o.max_seconds = 0.0;
    o.budget = 4000;
    o.cmaes_fraction = 0.5;
    o.surrogate = SurrogateMode::off;
    o.seed = 3;
    const PipelineResult with = run_pipeline(rastrigin, o);
    CHECK(with.cmaes_evaluations == 2000);
    CHECK(with.cmaes_runs > 1);
    o.cmaes_restarts = false;
    const PipelineResult one = run_pipeline(rastrigin, o);
    CHECK(one.cmaes_evaluations == 2000);
    CHECK(one.cmaes_runs == 1);
    CHECK(one.evaluations <= o.budget);
}

TEST_CASE("the pipeline is deterministic for any thread count and respects the budget", "[determinism]") {
    const Rastrigin p(4);
    PipelineOptions o;
    o.budget = 600;
    o.seed = 7;
    EvaluationRecorder a(p), b(p);
    const PipelineResult r1 = run_pipeline(a, o);
    // The automatic surrogate decision rests on measured wall times (surrogate_rule.hpp): the seed and the
    // recorded decision reproduce the run, for any thread count.
    o.threads = 2;
    REQUIRE(r1.surrogate_decisions.size() == 1);
    o.surrogate = r1.surrogate_decisions.front().on ? SurrogateMode::on : SurrogateMode::off;
    const PipelineResult r2 = run_pipeline(b, o);
    CHECK(a.evaluations() <= 600);
    check_same_run(r1, r2, a, b);
}

TEST_CASE("CMA-ES with Kriging pre-selection: budget, sphere minimum, determinism across threads", "[known-optimum]") {
    CmaesOptions o;
    o.max_evaluations = 400;
    o.seed = 5;
    o.prescreen_factor = 6;
    const Sphere sphere(4);
    EvaluationRecorder a(sphere), b(sphere);
    const CmaesResult r1 = run_cmaes(a, o);
    CHECK(a.evaluations() == 400);  // only the pre-selected offspring are evaluated, and all count
    CHECK(r1.best_value < 1e-6);
    o.threads = 2;
    const CmaesResult r2 = run_cmaes(b, o);
    CHECK(r1.best_x == r2.best_x);
    CHECK(r1.best_value == r2.best_value);
    o.prescreen_factor = 0;
    CHECK_THROWS(run_cmaes(sphere, o));
}

namespace {
// A multimodal minimax problem with a known optimum: the peak-to-peak of the two-entry curve
// {R(x), 0} is the Rastrigin function R >= 0 itself (global minimum 0 at the origin, a local minimum
// near every integer point), so the minimax polish alone stops in the basin it starts in.
class RastriginCurve final : public Problem {
public:
    explicit RastriginCurve(std::size_t d) : r_(d) {}
    std::size_t dimension() const override { return r_.dimension(); }
    Bounds bounds() const override { return r_.bounds(); }
    std::optional<double> evaluate(std::span<const double> x) const override { return r_.evaluate(x); }
    bool has_curve() const override { return true; }
    std::optional<CurveEvaluation> evaluate_curve(std::span<const double> x) const override {
        const double v = *r_.evaluate(x);
        CurveEvaluation c;
        c.value = v;
        c.curve = {v, 0.0};
        return c;
    }
    const Rastrigin& analytic() const { return r_; }

private:
    Rastrigin r_;
};
}  // namespace

namespace {
// A curve with a jump, as the STE has one at a profile end: two entries of one group at one position (its
// one-sided limits, 1 and 1.5, constant), a bowl 2 + (x0 - 0.8)^2 + (x1 - 0.3)^2 above them and 0 below.
// The peak-to-peak is the bowl: minimum 2 at (0.8, 0.3). Each entry of the jump must match its own side in
// the difference probes: matched both to the first, the second gets the jump / the step as a derivative, and
// the polish from (0.2, 0.1) crept to 2.31 in its 298 evaluations (measured before the fix).
class JumpCurve final : public Problem {
public:
    std::size_t dimension() const override { return 2; }
    Bounds bounds() const override { return {{0.0, 0.0}, {1.0, 1.0}}; }
    std::optional<double> evaluate(std::span<const double> x) const override { return bowl(x); }
    bool has_curve() const override { return true; }
    std::optional<CurveEvaluation> evaluate_curve(std::span<const double> x) const override {
        CurveEvaluation c;
        c.value = bowl(x);
        c.curve = {0.0, bowl(x), 1.0, 1.5};
        c.group = {0, 0, 1, 1};
        c.position = {0.0, 1.0, 0.5, 0.5};
        return c;
    }

private:
    static double bowl(std::span<const double> x) {
        return 2.0 + (x[0] - 0.8) * (x[0] - 0.8) + (x[1] - 0.3) * (x[1] - 0.3);
    }
};
}  // namespace

TEST_CASE("the minimax polish matches the one-sided limits at a jump of the curve side by side", "[known-optimum]") {
    const JumpCurve p;
    const PolishResult r = minimax_polish(p, std::vector<double>{0.2, 0.1}, MinimaxPolishOptions{});
    INFO(r.best_value << " after " << r.evaluations << " evaluations, " << r.stop_reason);
    CHECK(r.best_value == Approx(2.0).epsilon(1e-9));
    CHECK(std::abs(r.best_x[0] - 0.8) < 1e-4);
    CHECK(std::abs(r.best_x[1] - 0.3) < 1e-4);
}

TEST_CASE("the basin search leaves the local minima a polish stops in (Rastrigin as a minimax curve)",
          "[known-optimum]") {
    const RastriginCurve p(2);
    const std::vector<double> start{2.1, -1.9};
    const PolishResult alone = minimax_polish(p, start, MinimaxPolishOptions{});
    INFO("polish alone: " << alone.best_value);
    CHECK(alone.best_value > 1.0);  // a local minimum: the polish cannot leave its basin
    const PipelineOptions o;        // shipped defaults
    const PipelineResult r = run_pipeline(p, o);
    INFO("pipeline: " << r.best_value << " after " << r.basins.starts << " starts, " << r.basins.basins.size()
                      << " basins; " << r.stop_reason);
    REQUIRE(r.status == RunStatus::completed);
    CHECK(r.evaluations <= o.budget);
    CHECK(r.polish_used == "minimax");
    // The global basin: every other local minimum of Rastrigin is worth 0.99 or more. (Inside it the LP
    // polish converges only linearly: the curve {R, 0} has a double root at the optimum.)
    CHECK(r.best_value < 0.5);
    CHECK(p.analytic().distance_to_minimiser(r.best_x) < 0.01);
}

TEST_CASE("the default pipeline finds the small best basin of a multi-basin minimax problem", "[known-optimum]") {
    // The two-wells problem: every start outside two small wells (about 4 % of each group's cube) drains
    // into the attractor bowls; the global minimum 0 needs both wells, which a polish from a random point
    // rarely finds together (0.2 % of the box) but a recombination of two basins does.
    const TwoWellsMinimax p;
    for (std::uint64_t seed = 1; seed <= 7; ++seed) {
        PipelineOptions o;  // shipped defaults, but no clock: the test's result must not depend on the load
        o.max_seconds = 0.0;
        o.seed = seed;
        const PipelineResult r = run_pipeline(p, o);
        INFO("seed " << seed << ": " << r.best_value << " after " << r.evaluations << " evaluations, "
                     << r.basins.starts << " starts, " << r.basins.basins.size() << " basins; " << r.stop_reason);
        REQUIRE(r.status == RunStatus::completed);
        CHECK(r.best_value < 1e-6);  // the next local minimum is worth 0.3
        CHECK(p.distance_to_minimiser(r.best_x) < 1e-3);
    }
}

TEST_CASE("the basin report: basins by value, hits that add up, the best basin confirmed", "[known-optimum]") {
    const TwoWellsMinimax p;
    PipelineOptions o;
    o.max_seconds = 0.0;
    o.seed = 3;
    EvaluationRecorder rec(p);
    const PipelineResult r = run_pipeline(rec, o);
    const BasinSearchResult& b = r.basins;
    REQUIRE(b.basins.size() >= 3);
    std::size_t hits = 0, by_kind = 0;
    for (std::size_t i = 0; i < b.basins.size(); ++i) {
        hits += b.basins[i].hits;
        CHECK(b.basins[i].independent_hits <= b.basins[i].hits);
        if (i > 0) CHECK(b.basins[i - 1].value <= b.basins[i].value);  // best first
    }
    for (std::size_t k : b.starts_by_kind) by_kind += k;
    CHECK(by_kind == b.starts);
    CHECK(hits <= b.starts);  // a failed start joins no basin
    // The values the closed form gives: the global minimum, then one group in its bowl (0.3).
    CHECK(b.basins[0].value == Approx(0.0).margin(1e-6));
    const bool has_attractor = std::any_of(b.basins.begin(), b.basins.end(), [](const Basin& x) {
        return std::abs(x.value - TwoWellsMinimax::kAttractorValue) < 1e-4;
    });
    CHECK(has_attractor);
    CHECK(b.evaluations == r.basin_evaluations);
    CHECK(r.ga_evaluations + r.cmaes_evaluations + r.basin_evaluations + r.polish_evaluations == r.evaluations);
    CHECK(r.evaluations == rec.evaluations());
    if (b.converged) CHECK(b.basins[0].independent_hits >= o.basins.confirm);
}

TEST_CASE("restarts: a converged search begins again blind to its basins, and the report joins both",
          "[known-optimum]") {
    const TwoWellsMinimax p;
    PipelineOptions o;
    o.max_seconds = 0.0;
    o.seed = 3;
    o.basins.restarts = 0;
    const PipelineResult one = run_pipeline(p, o);
    REQUIRE(one.basins.converged);  // with evaluations left: so a restart has room
    REQUIRE(one.basins.searches == 1);
    o.basins.restarts = 1;
    const PipelineResult two = run_pipeline(p, o);
    const BasinSearchResult& b = two.basins;
    INFO(b.stop_reason);
    CHECK(b.searches == 2);
    CHECK(b.starts > one.basins.starts);  // the second search's starts come on top
    CHECK(two.evaluations <= o.budget);
    if (b.converged) CHECK(b.stop_reason.find("(2 independent searches)") != std::string::npos);
    CHECK(two.best_value <= one.best_value);
    std::size_t hits = 0;
    for (std::size_t i = 0; i < b.basins.size(); ++i) {
        hits += b.basins[i].hits;
        CHECK(b.basins[i].independent_hits <= b.basins[i].hits);
        if (i > 0) CHECK(b.basins[i - 1].value <= b.basins[i].value);
    }
    CHECK(hits <= b.starts);
    std::size_t by_kind = 0;
    for (std::size_t k : b.starts_by_kind) by_kind += k;
    CHECK(by_kind == b.starts);
}

TEST_CASE("the basin search is deterministic for any thread count and stays in the budget and the time",
          "[determinism]") {
    const RastriginCurve p(4);
    PipelineOptions o;
    o.budget = 500;
    o.seed = 11;
    o.max_seconds = 0.0;
    EvaluationRecorder a(p), b(p);
    const PipelineResult r1 = run_pipeline(a, o);
    o.threads = 2;
    REQUIRE(r1.surrogate_decisions.size() == 1);  // reproduced with the recorded decision (surrogate_rule.hpp)
    o.surrogate = r1.surrogate_decisions.front().on ? SurrogateMode::on : SurrogateMode::off;
    const PipelineResult r2 = run_pipeline(b, o);
    CHECK(r1.basins.starts > 0);
    CHECK(a.evaluations() <= 500);
    CHECK(r1.evaluations == a.evaluations());
    CHECK(r1.basins.starts == r2.basins.starts);
    check_same_run(r1, r2, a, b);
    // A time limit ends the run too, with that reason.
    o.budget = 10000000;
    o.max_seconds = 0.05;
    const PipelineResult t = run_pipeline(p, o);
    CHECK(t.stop_reason.find("time limit") != std::string::npos);
    CHECK(t.seconds < 1.0);
}

TEST_CASE("PipelineOptions: the keys are validated", "[input]") {
    auto bad = [](auto edit) {
        PipelineOptions o;
        edit(o);
        CHECK_THROWS_AS(o.validate(4), gearopt::InputError);
    };
    bad([](PipelineOptions& o) { o.cmaes_fraction = 0.95; });
    bad([](PipelineOptions& o) { o.cmaes_fraction = -0.5; });
    bad([](PipelineOptions& o) { o.final_fraction = 0.6; });
    bad([](PipelineOptions& o) { o.cmaes_fraction = 0.6, o.final_fraction = 0.45; });
    bad([](PipelineOptions& o) { o.max_seconds = -1.0; });
    bad([](PipelineOptions& o) { o.basins.perturb_step = 0.0; });
    bad([](PipelineOptions& o) { o.basins.perturb_coordinates = 0; });
    bad([](PipelineOptions& o) { o.basins.coarse_radius = 0.2; });
    bad([](PipelineOptions& o) { o.basins.start_evaluations = 5; });
    bad([](PipelineOptions& o) { o.basins.random_share = 0.9, o.basins.recombination_share = 0.2; });
    CHECK_NOTHROW(PipelineOptions{}.validate(4));
}

TEST_CASE("the bench's delayed problem keeps the curve and the structure, so the pipeline runs as without the delay",
          "[exact]") {
    const TwoWellsMinimax p;
    const gearopt::bench::DelayedProblem d(p, 0.01);
    CHECK(d.has_curve());
    const std::vector<double> x{0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
    const CurveEvaluation a = *p.evaluate_curve(x), b = *d.evaluate_curve(x);
    CHECK(a.value == b.value);
    CHECK(a.curve == b.curve);
    CHECK(d.alternative_designs(x) == p.alternative_designs(x));
    CHECK(d.initial_designs() == p.initial_designs());
    CHECK(d.parameter_groups() == p.parameter_groups());
    PipelineOptions o;
    o.budget = 200;
    o.max_seconds = 0.0;
    CHECK(run_pipeline(d, o).polish_used == "minimax");
}
