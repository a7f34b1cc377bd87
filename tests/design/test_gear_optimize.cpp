// design::optimize_gear (gear_optimize.hpp): the library call behind `gearopt optimize` reports the certified
// optimum with its curve, the baseline and the counts the command prints, from one opt::optimize run.
#include <catch2/catch.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/design/gear_optimize.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/optimize_config.hpp>

#include "support/designs.hpp"
#include "support/test_support.hpp"

using namespace gearopt;

TEST_CASE("optimize_gear: the certified optimum of one optimize run, with baseline and counts", "[exact]") {
    const io::Case c = io::load_case(test::source_path("configs/paper_case_a.toml"));
    const auto model = test::model_of(c, 0.5, 16);
    const io::OptimizeSettings s = io::read_optimize_settings(c.config);
    design::GearOptimizeOptions o;
    o.optimize = s.optimize;
    o.optimize.strategy = opt::OptimizeStrategy::pipeline;
    o.optimize.pipeline.budget = 60;
    // Pinned (an automatic surrogate decision rests on timing): the run whose best needs no resolution snap.
    o.optimize.pipeline.surrogate = opt::SurrogateMode::off;
    o.optimize.seed = 2;
    o.optimize.threads = 1;
    o.torque_Nmm = c.config.pair.torque_Nmm;
    std::string started;
    double baseline_reported = 0.0;
    o.on_start = [&](const std::string& objective, double baseline_pp) {
        started = objective;
        baseline_reported = baseline_pp;
    };
    const design::GearOptimizeSummary r = design::optimize_gear(model, c.geometry, o);
    CHECK(started == "peak_to_peak");
    CHECK(baseline_reported == r.baseline_ste.peak_to_peak_um);
    REQUIRE(r.run.status == opt::OptimizeStatus::completed);
    CHECK(r.seed == 2);
    CHECK(r.objective_value == r.run.best_value);  // certified with the curve
    CHECK(r.ste.peak_to_peak_um == r.objective_value);
    CHECK(r.exact_evaluations == r.run.evaluations + 2);
    // Counted by the mesh model, independently of the optimizer's own count: its designs, the baseline and
    // the certification's re-evaluation.
    CHECK(r.ste_evaluations == r.run.evaluations + 2);
    CHECK(r.reduction_percent == Approx(100.0 * (1.0 - r.ste.peak_to_peak_um / r.baseline_ste.peak_to_peak_um)));
    // Without a relief in the case the reference is the unmodified pair, on the same evaluation.
    CHECK(r.reference_source == "unmodified");
    CHECK(r.reference_ste.peak_to_peak_um == r.baseline_ste.peak_to_peak_um);
    CHECK(r.reference_objective_value == r.baseline_ste.peak_to_peak_um);
    CHECK(r.reduction_vs_reference_percent == r.reduction_percent);
    CHECK(r.ste.peak_to_peak_um < r.baseline_ste.peak_to_peak_um);

    // The very optimize call: the same options on the same problem (the case's design space) give the same run.
    const design::CaseProblem problem = design::make_case_problem(
        model, {o.objective, o.shape, o.max_magnitude_um, o.torque_Nmm, o.robust, o.load_range, o.design_space});
    opt::OptimizeOptions same = o.optimize;
    same.certify = false;
    design::fit_ga_coding(same, *problem.nominal, o.roll_angle_bits, o.magnitude_bits);
    const opt::OptimizeSummary direct = opt::optimize(problem.target(), same);
    CHECK(direct.best_value == r.run.best_value);
    CHECK(direct.best_x == r.run.best_x);
    CHECK(direct.evaluations == r.run.evaluations);

    CHECK_THROWS_AS(design::optimize_gear(nullptr, c.geometry, o), std::logic_error);
}

namespace {
design::GearOptimizeOptions short_run(const io::Case& c) {
    design::GearOptimizeOptions o;
    o.optimize = io::read_optimize_settings(c.config).optimize;
    o.optimize.strategy = opt::OptimizeStrategy::pipeline;
    o.optimize.pipeline.budget = 60;
    o.optimize.seed = 2;
    o.optimize.threads = 1;
    o.torque_Nmm = c.config.pair.torque_Nmm;
    return o;
}
}  // namespace

TEST_CASE("optimize_gear: the case's relief is the reference, on the case's objective", "[exact]") {
    const io::Case c = io::load_case(test::source_path("configs/paper_case_a.toml"));
    const auto model = test::model_of(c, 0.5, 16);
    design::GearOptimizeOptions o = short_run(c);
    const ReliefDesign drawing = test::strong_relief(c.geometry, 20.0);
    o.reference = drawing;
    const design::GearOptimizeSummary r = design::optimize_gear(model, c.geometry, o);
    CHECK(r.reference_source == "config");
    // Its figures are the exact evaluator's on that design, the optimum's against it.
    const contact::SteEvaluation e = model->evaluate(drawing, o.torque_Nmm);
    CHECK(r.reference_ste.peak_to_peak_um == e.peak_to_peak_um());
    CHECK(r.reference_objective_value == e.peak_to_peak_um());
    CHECK(r.reference_in_search_range);
    CHECK(r.reduction_vs_reference_percent ==
          Approx(100.0 * (1.0 - r.ste.peak_to_peak_um / r.reference_ste.peak_to_peak_um)).epsilon(1e-14));
    CHECK(r.exact_evaluations == r.run.evaluations + 3);  // + baseline, reference, certification
    CHECK(r.reference_ste.peak_to_peak_um < r.baseline_ste.peak_to_peak_um);

    SECTION("harmonics: the reference's harmonic objective") {
        o.objective = design::GearObjective::harmonics;
        const design::GearOptimizeSummary h = design::optimize_gear(model, c.geometry, o);
        CHECK(h.reference_objective_value ==
              Approx(*contact::summarize(*model, e).harmonic_objective_um).epsilon(1e-14));
    }
    SECTION("robust: mean + k std of the reference on the optimum's error samples") {
        design::RobustSettings rs;
        rs.samples = 4;
        o.robust = rs;
        o.optimize.pipeline.surrogate = opt::SurrogateMode::on;  // not by the measured rule: the same run anywhere
        const design::GearOptimizeSummary rb = design::optimize_gear(model, c.geometry, o);
        const auto nominal = std::make_shared<const design::GearReliefProblem>(
            model, drawing.shape, design::GearObjective::peak_to_peak, o.torque_Nmm, o.max_magnitude_um);
        const design::RobustReliefProblem robust(nominal, rs);
        CHECK(rb.reference_objective_value == *robust.evaluate(nominal->parameters(drawing)));
        // + the reference's robust statistic, + the optimum's neighbours without its reliefs below the
        // resolution when it has such reliefs (here it has: the count must show them).
        CHECK(rb.resolution_evaluations > 0);
        CHECK(rb.exact_evaluations == rb.run.evaluations + 4 + rb.resolution_evaluations);
        // Counted by the model: 4 per design of the run and of the neighbours; the baseline, the reference's curve
        // and its 4 samples; the certification's curve and its 4 samples.
        CHECK(rb.ste_evaluations == (rb.run.evaluations + rb.resolution_evaluations) * 4 + 1 + (1 + 4) + (1 + 4));
    }
    SECTION("a reference beyond the search box is flagged") {
        o.max_magnitude_um = 15.0;
        CHECK_FALSE(design::optimize_gear(model, c.geometry, o).reference_in_search_range);
    }
}

TEST_CASE("optimize_gear: magnitudes below the resolution give the best manufacturable design near the optimum",
          "[exact]") {
    // A resolution of 5 um makes such an optimum likely; the reported design has every magnitude 0 or at least
    // the resolution, is no worse than any neighbour of the search's best (each such magnitude 0 or the
    // resolution), and the polishes of the others with those held are counted.
    const io::Case c = io::load_case(test::source_path("configs/paper_case_a.toml"));
    const auto model = test::model_of(c, 0.5, 16);
    design::GearOptimizeOptions o = short_run(c);
    o.optimize.pipeline.budget = 400;
    o.optimize.pipeline.max_seconds = 0.0;
    o.optimize.pipeline.surrogate = opt::SurrogateMode::off;
    o.design_space.magnitude_resolution_um = 5.0;
    const design::CaseProblem problem = design::make_case_problem(
        model, {o.objective, o.shape, o.max_magnitude_um, o.torque_Nmm, o.robust, o.load_range, o.design_space});
    bool seen = false;
    for (std::uint64_t seed = 1; seed <= 6 && !seen; ++seed) {
        o.optimize.seed = seed;
        const design::GearOptimizeSummary r = design::optimize_gear(model, c.geometry, o);
        const auto choices = problem.nominal->resolution_choices(r.run.best_x);
        if (choices.size() == 1) continue;
        seen = true;
        INFO("seed " << seed << ": searched " << r.search_best_value << ", reported " << r.objective_value);
        CHECK(r.resolution_applied);
        for (const double m : {r.design.pinion.tip_mag_um, r.design.pinion.root_mag_um, r.design.gear.tip_mag_um,
                               r.design.gear.root_mag_um})
            CHECK((m == 0.0 || m >= 5.0 - 1e-12));
        for (const auto& y : choices) {
            const std::optional<double> v = problem.target().evaluate(y);
            REQUIRE(v);
            CHECK(r.objective_value <= *v);
        }
        CHECK(r.resolution_evaluations > choices.size());  // the neighbours and the polishes from them
        CHECK(r.exact_evaluations == r.run.evaluations + 2 + r.resolution_evaluations);
        CHECK(r.ste_evaluations == r.exact_evaluations);
        // The exact evaluation of the reported design itself (through parameters() it may move by an ulp).
        CHECK(r.objective_value == problem.nominal->objective_of(model->evaluate(r.design, o.torque_Nmm)));
    }
    CHECK(seen);  // else the test proves nothing: a seed whose optimum has such a magnitude must be found
}
