// opt::optimize (run.hpp): the one call behind `gearopt optimize` and the benchmark runs exactly the
// strategy functions it wraps, certifies its result, and refuses bad options.
#include <catch2/catch.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/optimize/run.hpp>
#include <gearopt/optimize/test_problems.hpp>

#include <atomic>

using namespace gearopt::opt;

namespace {
// Branin whose value drifts by a little on every call: a run's best cannot be reproduced.
class RunApiDriftingBranin final : public Problem {
public:
    std::size_t dimension() const override { return base_.dimension(); }
    Bounds bounds() const override { return base_.bounds(); }
    std::optional<double> evaluate(std::span<const double> x) const override {
        return *base_.evaluate(x) + 1e-9 * double(++calls_);
    }
    std::string name() const override { return "drifting-branin"; }

private:
    Branin base_;
    mutable std::atomic<long> calls_{0};
};

OptimizeOptions run_api_small_ga(OptimizeStrategy strategy) {
    OptimizeOptions o;
    o.strategy = strategy;
    o.ga.n_pop = 20;
    o.ga.n_iter = 10;
    o.polish_options.max_evaluations = 60;
    o.seed = 7;
    o.threads = 1;
    return o;
}
}  // namespace

TEST_CASE("optimize: GA then polish is the GA and the polish it wraps, certified", "[exact]") {
    const Branin p;
    const OptimizeOptions o = run_api_small_ga(OptimizeStrategy::ga);
    const OptimizeSummary s = optimize(p, o);
    REQUIRE(s.status == OptimizeStatus::completed);

    EvaluationRecorder rec(p);
    GaOptions g = o.ga;
    g.seed = 7, g.threads = 1;
    const GaResult ga = run_ga(rec, g);
    const PolishResult pol = polish(rec, ga.best_x, o.polish_options);
    CHECK(s.before_polish == ga.best_value);
    CHECK(s.best_value == std::min(ga.best_value, pol.best_value));
    CHECK(s.global_evaluations == ga.evaluations);
    CHECK(s.polish_evaluations == pol.evaluations);
    CHECK(s.evaluations == rec.evaluations());
    CHECK(s.trace.size() == s.evaluations);
    CHECK(s.polished);
    CHECK(s.polish_used == to_string(o.polish_options.algorithm));
    REQUIRE(s.certified_value);
    CHECK(*s.certified_value == s.best_value);
}

TEST_CASE("optimize: a total budget caps the polish, no polish without budget left", "[exact]") {
    const Branin p;
    OptimizeOptions o = run_api_small_ga(OptimizeStrategy::surrogate);
    const OptimizeSummary full = optimize(p, o);
    REQUIRE(full.status == OptimizeStatus::completed);
    o.total_budget = full.global_evaluations + 5;
    const OptimizeSummary capped = optimize(p, o);
    CHECK(capped.polish_evaluations <= 5);
    CHECK(capped.evaluations <= *o.total_budget);
    o.total_budget = full.global_evaluations;
    const OptimizeSummary none = optimize(p, o);
    CHECK_FALSE(none.polished);
    CHECK(none.best_value == full.before_polish);
}

TEST_CASE("optimize: the pipeline strategy is run_pipeline", "[exact]") {
    const Sphere p(3);
    OptimizeOptions o;
    o.pipeline.budget = 200;
    o.seed = 3;
    const OptimizeSummary s = optimize(p, o);
    PipelineOptions po = o.pipeline;
    po.seed = 3;
    const PipelineResult r = run_pipeline(p, po);
    REQUIRE(s.status == OptimizeStatus::completed);
    REQUIRE(s.pipeline);
    CHECK(s.best_value == r.best_value);
    CHECK(s.best_x == r.best_x);
    CHECK(s.evaluations == r.evaluations);
    CHECK(s.polish_evaluations == r.polish_evaluations);
    CHECK(s.before_polish == r.basin_best);
}

TEST_CASE("optimize: a best value the problem does not reproduce fails certification", "[exact]") {
    const RunApiDriftingBranin p;
    const OptimizeSummary s = optimize(p, run_api_small_ga(OptimizeStrategy::ga));
    CHECK(s.status == OptimizeStatus::certification_failed);
    REQUIRE(s.certified_value);
    CHECK(*s.certified_value != s.best_value);
}

TEST_CASE("OptimizeOptions: bad values are refused with the key", "[input]") {
    OptimizeOptions o = run_api_small_ga(OptimizeStrategy::ga);
    o.threads = 300;
    CHECK_THROWS_WITH(o.validate(2), Catch::Contains("threads"));
    o = run_api_small_ga(OptimizeStrategy::ga);
    o.total_budget = 0;
    CHECK_THROWS_WITH(o.validate(2), Catch::Contains("total_budget"));
    o = run_api_small_ga(OptimizeStrategy::ga);
    o.ga.n_pop = 3;  // GaOptions: even and >= 4
    CHECK_THROWS_AS(o.validate(2), gearopt::InputError);
}
