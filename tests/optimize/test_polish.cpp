// NLopt polish: known optima from GA champions and from perturbed starts, own best kept, bounds,
// budget, stop reasons and exceptions from the objective.
#include <catch2/catch.hpp>
#include <stdexcept>

#include <gearopt/optimize/binary_ga.hpp>
#include <gearopt/optimize/polish.hpp>
#include <gearopt/optimize/test_problems.hpp>

using namespace gearopt::opt;

namespace {
GaOptions ga_options(std::uint64_t seed) {
    GaOptions o;
    o.seed = seed;
    o.bits_per_variable = {16};
    o.threads = 1;
    return o;
}
}  // namespace

// The minima are closed forms. The targets (1e-10, 1e-9) are the accuracy asked of a local method started in
// the minimum's basin, orders of magnitude above what it reaches (measured: the INFO of
// `build/release/gearopt_tests "polish from the GA champion*" -s`), not recorded values.
TEST_CASE("polish from the GA champion reaches Branin and Rosenbrock-4 minima", "[known-optimum]") {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const Branin br;
        EvaluationRecorder rec(br);  // GA and polish in one trace
        const GaResult g = run_ga(rec, ga_options(seed));
        PolishOptions po;
        po.max_evaluations = 400;
        const PolishResult p = polish(rec, g.best_x, po);
        INFO("Branin seed " << seed << " gap " << p.best_value - br.minimum_value() << " evals " << p.evaluations << " "
                            << p.stop_reason);
        CHECK(p.best_value - br.minimum_value() < 1e-10);  // measured <= 4e-14 in <= 32 evaluations
        CHECK(br.distance_to_minimiser(p.best_x) < 1e-5);
        CHECK(p.evaluations <= 400);
        CHECK(rec.trace().size() == g.evaluations + p.evaluations);
        CHECK(rec.trace().back().best_so_far == p.best_value);

        const Rosenbrock ro(4);
        const GaResult g4 = run_ga(ro, ga_options(seed));
        const PolishResult p4 = polish(ro, g4.best_x, po);
        INFO("Rosenbrock-4 seed " << seed << " gap " << p4.best_value << " evals " << p4.evaluations << " "
                                  << p4.stop_reason);
        CHECK(p4.best_value < 1e-9);  // measured <= 3e-12 in <= 260 evaluations
        CHECK(ro.distance_to_minimiser(p4.best_x) < 1e-4);
        CHECK(p4.best_value <= p4.start_value);
    }
}

TEST_CASE("polish on Rosenbrock-8 and Rastrigin-8 near the minimum, all three algorithms",
          "[known-optimum][regression]") {
    const Rosenbrock ro(8);
    const Rastrigin ra(8);
    std::vector<double> start(8);
    for (std::size_t k = 0; k < 8; ++k) start[k] = 1.0 + 0.05 * (k % 2 ? 1.0 : -1.0);
    std::vector<double> start_ra(8);
    for (std::size_t k = 0; k < 8; ++k) start_ra[k] = 0.2 * (k % 2 ? 1.0 : -1.0);  // inside the central basin
    struct Case {
        LocalAlgorithm a;
        std::size_t budget;
        double ro_target, ra_target;
    };
    // Measured (Rosenbrock-8 / Rastrigin-8; the WARN lines of `build/release/gearopt_tests "polish on
    // Rosenbrock-8*"`, unchanged on 2026-12-24): BOBYQA 7.1e-12 in 296 / 4.5e-12, SBPLX 4.7e-3 after 4000
    // (it stalls for 3 < n < 12, docs/theory.md §11) / 4.9e-12, Nelder-Mead 1.6e-13 / 1.6e-10. The targets
    // 1e-8 and 1e-6 are convergence to the known minimum; SBPLX's 1e-2 on Rosenbrock-8 is a regression
    // threshold (its measured stall, doubled).
    for (const Case c : {Case{LocalAlgorithm::bobyqa, 2000, 1e-8, 1e-8}, Case{LocalAlgorithm::sbplx, 4000, 1e-2, 1e-8},
                         Case{LocalAlgorithm::nelder_mead, 4000, 1e-6, 1e-6}}) {
        PolishOptions po;
        po.algorithm = c.a;
        po.max_evaluations = c.budget;
        po.initial_step = 0.02;
        const PolishResult p = polish(ro, start, po);
        const PolishResult q = polish(ra, start_ra, po);
        INFO(to_string(c.a) << ": Rosenbrock-8 " << p.best_value << " (" << p.evaluations << ", " << p.stop_reason
                            << "), Rastrigin-8 " << q.best_value << " (" << q.evaluations << ", " << q.stop_reason
                            << ")");
        CHECK(p.best_value < c.ro_target);
        CHECK(q.best_value < c.ra_target);
        CHECK(p.evaluations <= c.budget);
        CHECK_FALSE(p.stop_reason.empty());
        WARN("polish " << to_string(c.a) << ": Rosenbrock-8 " << p.best_value << " in " << p.evaluations << " ("
                       << p.stop_reason << "), Rastrigin-8 " << q.best_value << " in " << q.evaluations);
    }
}

TEST_CASE("polish keeps the result inside the bounds and respects the budget", "[exact]") {
    // Minimum outside the box: the best point lies on the upper bounds, never beyond.
    class Corner final : public Problem {
    public:
        std::size_t dimension() const override { return 3; }
        Bounds bounds() const override { return Bounds{{-1, -1, -1}, {1, 1, 1}}; }
        std::optional<double> evaluate(std::span<const double> x) const override {
            double s = 0.0;
            for (double v : x) s += (v - 2.0) * (v - 2.0);
            return s;
        }
    };
    const Corner c;
    PolishOptions po;
    po.max_evaluations = 150;
    const PolishResult p = polish(c, std::vector<double>{0.0, 0.0, 0.0}, po);
    for (double v : p.best_x) {
        CHECK(v <= 1.0);
        CHECK(v >= -1.0);
    }
    CHECK(p.best_value == Approx(3.0).epsilon(1e-6));
    CHECK(p.evaluations <= 150);
    po.max_evaluations = 7;
    const PolishResult q = polish(c, std::vector<double>{0.0, 0.0, 0.0}, po);
    CHECK(q.evaluations == 7);
    CHECK(q.stop_reason == "maximum evaluations reached");
}

TEST_CASE("an exception in the objective does not cross NLopt and is rethrown", "[exact]") {
    class Throws final : public Problem {
    public:
        std::size_t dimension() const override { return 2; }
        Bounds bounds() const override { return Bounds{{-1, -1}, {1, 1}}; }
        std::optional<double> evaluate(std::span<const double> x) const override {
            if (++calls_ > 5) throw std::domain_error("objective broke");
            return x[0] * x[0] + x[1] * x[1] + 1.0;
        }
        mutable int calls_ = 0;  // test only: single-threaded
    };
    const Throws t;
    CHECK_THROWS_WITH(polish(t, std::vector<double>{0.5, 0.5}, PolishOptions{}), "objective broke");
}

TEST_CASE("polish counts failed evaluations and never returns a failed point", "[exact]") {
    class Holes final : public Problem {  // fails in a ring around the start
    public:
        std::size_t dimension() const override { return 2; }
        Bounds bounds() const override { return Bounds{{-2, -2}, {2, 2}}; }
        std::optional<double> evaluate(std::span<const double> x) const override {
            if (x[0] > 0.55 && x[0] < 0.6) return std::nullopt;
            return (x[0] - 1.0) * (x[0] - 1.0) + x[1] * x[1];
        }
    };
    PolishOptions po;
    po.max_evaluations = 300;
    po.initial_step = 0.01;
    const Holes holes;
    EvaluationRecorder rec(holes);
    const PolishResult p = polish(rec, std::vector<double>{0.5, 0.3}, po);
    CHECK(p.status == RunStatus::completed);
    CHECK_FALSE((p.best_x[0] > 0.55 && p.best_x[0] < 0.6));
    CHECK(p.best_value <= p.start_value);
    std::size_t failed = 0;
    for (const auto& e : rec.trace()) failed += !e.ok;
    CHECK(p.failures == failed);
}
