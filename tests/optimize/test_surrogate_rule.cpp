// The measured rule of the surrogate pre-selection (surrogate_rule.hpp) and the pipeline's use of it: the
// decision on stated costs, on a problem whose exact evaluation costs a stated time (bench::DelayedProblem), the
// reproduction of an automatic run by the recorded decision, and the pipeline's history rows per phase.
#include <catch2/catch.hpp>

#include <gearopt/bench/delayed_problem.hpp>
#include <gearopt/common/units.hpp>
#include <gearopt/optimize/pipeline.hpp>
#include <gearopt/optimize/surrogate_rule.hpp>
#include <gearopt/optimize/test_problems.hpp>

#include <string>

using namespace gearopt::opt;

TEST_CASE("surrogate rule: on iff the model's work per generation is at most the break-even times the exact work",
          "[optimize][surrogate]") {
    // 20 exact evaluations of 10 ms = 200 ms per generation against a model of 5 ms: ratio 0.025.
    const SurrogateDecision on =
        decide_surrogate("CMA-ES pre-selection", SurrogateMode::automatic, 0.010, 20, 0.005, 1.0);
    CHECK(on.on);
    CHECK(on.measured);
    CHECK(on.ratio == Approx(0.025));
    CHECK(on.why.find("<=") != std::string::npos);
    // Case D's figures: 20 evaluations of 0.3 ms = 6 ms against a model of 18 ms: ratio 3, off.
    const SurrogateDecision off =
        decide_surrogate("CMA-ES pre-selection", SurrogateMode::automatic, 0.0003, 20, 0.018, 1.0);
    CHECK_FALSE(off.on);
    CHECK(off.ratio == Approx(3.0));
    // The shipped break-even on the figures it was derived from (docs/optimizer.md): case D's 0.2 ms per evaluation
    // against a 0.74 ms model generation is off, the robust case's 9.9 ms and the load range's 1.8 ms are on.
    const double shipped = PipelineOptions{}.surrogate_break_even;
    CHECK_FALSE(decide_surrogate("x", SurrogateMode::automatic, 0.000201, 20, 0.000741, shipped).on);
    CHECK(decide_surrogate("x", SurrogateMode::automatic, 0.00994, 20, 0.000844, shipped).on);
    CHECK(decide_surrogate("x", SurrogateMode::automatic, 0.0018, 20, 0.00075, shipped).on);
    // The break-even itself is on; just above it, off.
    CHECK(decide_surrogate("x", SurrogateMode::automatic, 0.001, 10, 0.010, 1.0).on);
    CHECK_FALSE(decide_surrogate("x", SurrogateMode::automatic, 0.001, 10, 0.0101, 1.0).on);
    // A stated mode wins over any figure and measures nothing.
    const SurrogateDecision forced = decide_surrogate("x", SurrogateMode::on, 1e-9, 1, 1.0, 1.0);
    CHECK(forced.on);
    CHECK_FALSE(forced.measured);
    CHECK_FALSE(decide_surrogate("x", SurrogateMode::off, 1.0, 100, 1e-9, 1.0).on);
}

TEST_CASE("surrogate rule: the model's cost grows with its training points", "[optimize][surrogate]") {
    SurrogateModelSize small, large;
    small.training_points = 20, small.predictions = 20;
    large.training_points = 300, large.predictions = 200;
    const double a = measure_model_seconds(8, small), b = measure_model_seconds(8, large);
    CHECK(a > 0.0);
    CHECK(b > a);
}

TEST_CASE("the pipeline decides by the stated cost of an exact evaluation, and the decision reproduces the run",
          "[optimize][surrogate][determinism]") {
    const Sphere sphere(4);
    PipelineOptions o;
    o.budget = 80;
    o.max_seconds = 0.0;
    o.seed = 5;
    o.ga_fraction = 0.0;     // the CMA-ES gate alone
    o.cmaes_fraction = 0.5;  // 40 evaluations: the gate after the first generation, one pre-selected one
    SECTION("an exact evaluation of 10 ms (a generation 200 ms): pre-selection on") {
        const gearopt::bench::DelayedProblem slow(sphere, 10.0);
        EvaluationRecorder rec(slow);
        const PipelineResult r = run_pipeline(rec, o);
        REQUIRE(r.surrogate_decisions.size() == 1);
        const SurrogateDecision& d = r.surrogate_decisions.back();
        CHECK(d.phase == "CMA-ES pre-selection");
        CHECK(d.measured);
        CHECK(d.exact_seconds >= 0.010);
        CHECK(d.on);
        CHECK(r.surrogate_predictions > 0);
        // Every reported value is exact: the best is its own evaluation, the trace holds only exact values.
        CHECK(*sphere.evaluate(r.best_x) == r.best_value);
        // The recorded decision with the same seed reproduces the run (on the undelayed problem: the same values).
        PipelineOptions same = o;
        same.surrogate = SurrogateMode::on;
        EvaluationRecorder again(sphere);
        const PipelineResult r2 = run_pipeline(again, same);
        CHECK(r2.best_x == r.best_x);
        REQUIRE(again.trace().size() == rec.trace().size());
        for (std::size_t i = 0; i < rec.trace().size(); ++i) CHECK(again.trace()[i].value == rec.trace()[i].value);
    }
    SECTION("an exact evaluation of a microsecond: pre-selection off, no prediction") {
        EvaluationRecorder rec(sphere);
        const PipelineResult r = run_pipeline(rec, o);
        const SurrogateDecision& d = r.surrogate_decisions.back();
        CHECK(d.measured);
        CHECK_FALSE(d.on);
        CHECK(d.ratio > 1.0);
        CHECK(r.surrogate_predictions == 0);
        PipelineOptions same = o;
        same.surrogate = SurrogateMode::off;
        EvaluationRecorder again(sphere);
        const PipelineResult r2 = run_pipeline(again, same);
        CHECK(r2.best_x == r.best_x);
        CHECK(again.evaluations() == rec.evaluations());
    }
}

TEST_CASE("the pipeline's history: a row per CMA-ES generation, basin-search start and polish, counts that add up",
          "[optimize][surrogate]") {
    const TwoWellsMinimax p;
    PipelineOptions o;
    o.budget = 1500;
    o.max_seconds = 0.0;
    EvaluationRecorder rec(p);
    const PipelineResult r = run_pipeline(rec, o);
    std::size_t cmaes = 0, starts = 0, polish = 0;
    std::size_t last = 0;
    double best = gearopt::kInf;
    for (const PipelineHistoryRow& h : r.history) {
        cmaes += h.phase == "CMA-ES", starts += h.phase == "basin search", polish += h.phase == "polish";
        CHECK(h.evaluations >= last);  // cumulative
        CHECK(h.best <= best);         // best so far
        last = h.evaluations, best = h.best;
    }
    CHECK(cmaes == r.cmaes_generations);
    CHECK(cmaes >= r.cmaes_evaluations / 40);  // lambda 20, 40 after an IPOP restart
    CHECK(starts == r.basins.starts);
    CHECK(polish == (r.polish_evaluations > 0 ? 1u : 0u));
    REQUIRE(!r.history.empty());
    CHECK(r.history.back().evaluations == r.evaluations);
    CHECK(r.history.back().best == r.best_value);
    CHECK(r.surrogate_predictions == 0);  // a cheap problem: the rule turned the pre-selection off
}
