// Regression: the default polish (minimax trust region, with the pipeline's default polish share of the
// default budget) improves a fixed GA champion of paper case D by a stated margin, and does better
// than BOBYQA with the same budget there. Every number here is recorded, none derived (see the comments).
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <gearopt/design/gear_problem.hpp>
#include <gearopt/io/optimize_config.hpp>
#include <gearopt/optimize/minimax.hpp>
#include <gearopt/optimize/pipeline.hpp>

using namespace gearopt;

TEST_CASE("minimax polish improves the surrogate GA champion of case D by >= 0.02 um", "[regression][slow]") {
    const io::Case c = io::load_case(test::source_path("configs/paper_case_d.toml"));
    const io::OptimizeSettings s = io::read_optimize_settings(c.config);
    const design::GearReliefProblem problem(test::model_of(c, 1.0), s.shape, s.objective, c.config.pair.torque_Nmm,
                                            s.max_magnitude_um);
    // A fixed start, recorded (commit c0ca40a, 2026-12-17) from the champion of `gearopt optimize
    // configs/paper_case_d.toml --strategy surrogate --no-polish --seed 1` (1000 exact evaluations) as the
    // surrogate GA then was. Today's surrogate GA ends elsewhere, so the command no longer reproduces it; the
    // point stays as it is. Its p-p at the default FE mesh is a regression check of the exact evaluator
    // there, recorded from this test's own evaluation after the flank compliance was extended to the form
    // circle (2026-12-24; it was 1.5338208518778582 um with the table starting one load half-width above it),
    // trusted as the same evaluator every other test checks.
    const std::vector<double> champion{31.001605710824457, 14.375, 24.19212524817192,  11.25,
                                       29.78310318352925,  8.75,   22.892712845325896, 3.75};
    const double start = *problem.evaluate(champion);
    CHECK(start == Approx(1.5282383613).epsilon(1e-9));
    const opt::PipelineOptions defaults;
    opt::MinimaxPolishOptions m = defaults.minimax;
    m.max_evaluations = 150;  // the share the pipeline gave its polish when the test was written (0.15 of 1000)
    const opt::PolishResult r = opt::minimax_polish(problem, champion, m);
    opt::PolishOptions b = s.optimize.polish_options;
    b.max_evaluations = m.max_evaluations;
    const opt::PolishResult rb = opt::polish(problem, champion, b);
    INFO("start " << start << " um; minimax " << r.best_value << " um in " << r.evaluations << " evaluations ("
                  << r.stop_reason << "); BOBYQA " << rb.best_value << " um in " << rb.evaluations);
    CHECK(r.evaluations <= m.max_evaluations);
    // A regression threshold: the INFO of `build/release/gearopt_tests "minimax polish improves*" -s` gives
    // 1.52824 -> 1.49292 um in 133 evaluations, BOBYQA 1.52297 in 133 (2026-12-24, after the form-circle
    // change of the evaluator; 1.50795 in 85 when the test was added), so >= 0.02 um guards the polish's gain
    // against unintended change.
    CHECK(start - r.best_value >= 0.02);
    CHECK(r.best_value < rb.best_value);
    // Certified: the returned value is the exact evaluation of the returned design.
    CHECK(*problem.evaluate(r.best_x) == r.best_value);
}
