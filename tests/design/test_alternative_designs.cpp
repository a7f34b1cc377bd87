// The gear problem's alternative designs (GearReliefProblem::alternative_designs), the starting points of
// the pipeline's basin hopping: a mate transfer keeps the relief along the path of contact exactly; the
// long/short moves scale the lengths on the line of action; all stay in the bounds. And the shipped
// default pipeline on paper case D reaches the best-known design (fast: 1000 evaluations, about 1 s with
// the compliance cached).
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <gearopt/design/case_problem.hpp>
#include <gearopt/design/design_space.hpp>
#include <gearopt/design/gear_optimize.hpp>
#include <gearopt/design/gear_problem.hpp>
#include <gearopt/geometry/relief.hpp>
#include <gearopt/io/optimize_config.hpp>
#include <gearopt/optimize/pipeline.hpp>

#include <cmath>

// Inside the namespace, not `using namespace`: the unity batch of this folder must not see gearopt's names.
namespace gearopt {

namespace {
design::GearReliefProblem coarse_problem() {
    const io::Case c = test::paper_case();
    return design::GearReliefProblem(test::model_of(c, 0.5, 16), ReliefShape::linear,
                                     design::GearObjective::peak_to_peak, c.config.pair.torque_Nmm);
}

/// Sum of both flanks' reliefs [um] at the point s of the line of action (from T1) strictly inside the path.
double separation(const design::GearReliefProblem& p, const std::vector<double>& x, double s) {
    const PairGeometry& g = p.model().geometry();
    const ReliefDesign d = p.design(x);
    return relief_um(d, g, 0, s / g.pinion.rb) + relief_um(d, g, 1, (g.T1T2 - s) / g.gear.rb);
}

double max_separation_difference(const design::GearReliefProblem& p, const std::vector<double>& a,
                                 const std::vector<double>& b) {
    const PairGeometry& g = p.model().geometry();
    double worst = 0.0;
    for (int i = 1; i < 400; ++i) {
        const double s = g.A + (g.E - g.A) * i / 400.0;
        worst = std::max(worst, std::abs(separation(p, a, s) - separation(p, b, s)));
    }
    return worst;
}

bool inside(const opt::Bounds& b, const std::vector<double>& x) {
    for (std::size_t k = 0; k < x.size(); ++k)
        if (x[k] < b.lower[k] || x[k] > b.upper[k]) return false;
    return true;
}
}  // namespace

TEST_CASE("a mate transfer keeps the relief along the path of contact", "[exact]") {
    const design::GearReliefProblem p = coarse_problem();
    const PairGeometry& g = p.model().geometry();
    const opt::Bounds b = p.bounds();
    // Recess relieved on the pinion tip only, approach on the gear tip only (both roots off at the SAP).
    const std::vector<double> x{31.0, 14.0, b.lower[2], 0.0, 30.0, 12.0, b.lower[6], 0.0};
    const auto alt = p.alternative_designs(x);
    // Two transfers (onto the roots), long and short at both ends, then each end's relief split in two.
    REQUIRE(alt.size() == 2 + 4 + 4);
    for (const auto& y : alt) CHECK(inside(b, y));
    // Transfer 1: the recess onto the gear's root, the same length from E: the same separation on the path.
    CHECK(alt[0][1] == 0.0);
    CHECK(alt[0][7] == 14.0);
    CHECK(max_separation_difference(p, x, alt[0]) < 1e-9);
    // Transfer 2: the approach onto the pinion's root.
    CHECK(alt[1][5] == 0.0);
    CHECK(alt[1][3] == 12.0);
    CHECK(max_separation_difference(p, x, alt[1]) < 1e-9);
    // Long relief at the recess: the pinion tip relief 1.5 times longer on the line of action, same magnitude.
    const double L = g.pinion.rb * (g.roll1.tip - x[0] * kRadPerDeg);
    const double L_long = g.pinion.rb * (g.roll1.tip - alt[2][0] * kRadPerDeg);
    CHECK(L_long == Approx(1.5 * L).epsilon(1e-12));
    CHECK(alt[2][1] == x[1]);
    // The recess relief split: half the magnitude on the pinion tip 1.5 times longer, half on the gear root
    // 1.5 times shorter; the full magnitude still at E, so the separation at the end of the path is kept.
    const std::vector<double>& split = alt[6];
    CHECK(split[1] == 7.0);
    CHECK(split[7] == 7.0);
    CHECK(g.pinion.rb * (g.roll1.tip - split[0] * kRadPerDeg) == Approx(1.5 * L).epsilon(1e-12));
    CHECK(g.gear.rb * (split[6] * kRadPerDeg - g.roll2.sap) == Approx(L / 1.5).epsilon(1e-12));
    CHECK(separation(p, split, g.E - 1e-9) == Approx(separation(p, x, g.E - 1e-9)).margin(1e-6));
}

TEST_CASE("mate transfers of an end relieved on both gears add the magnitudes", "[exact]") {
    const design::GearReliefProblem p = coarse_problem();
    const std::vector<double> x{31.0, 10.0, 24.0, 6.0, 30.0, 3.0, 25.0, 4.0};
    const auto alt = p.alternative_designs(x);
    REQUIRE(alt.size() == 4 + 4 + 2);  // transfers, long and short at both ends, then the swap at each end
    CHECK(alt[0][7] == 14.0);          // recess onto the gear root
    CHECK(alt[1][1] == 14.0);          // recess onto the pinion tip
    CHECK(alt[2][3] == 9.0);           // approach onto the pinion root
    CHECK(alt[3][5] == 9.0);           // approach onto the gear tip
    // Not a claim of equal STE: the length is that of the larger relief, so only the larger one's shape stays.
    CHECK(max_separation_difference(p, x, alt[0]) > 0.1);
    // The swap of an end's two reliefs (each one's length and magnitude onto the other gear) keeps the
    // separation along the path exactly.
    CHECK(alt[8][1] == 4.0);
    CHECK(alt[8][7] == 10.0);
    CHECK(max_separation_difference(p, x, alt[8]) < 1e-9);
    CHECK(max_separation_difference(p, x, alt[9]) < 1e-9);
    // No relief at all: nothing to move.
    const opt::Bounds b = p.bounds();
    CHECK(p.alternative_designs(std::vector<double>{b.upper[0], 0.0, b.lower[2], 0.0, b.upper[4], 0.0, b.lower[6], 0.0})
              .empty());
}

TEST_CASE("the default pipeline reaches the best-known design of paper case D in 2500 evaluations", "[regression]") {
    const io::Case c = io::load_case(test::source_path("configs/paper_case_d.toml"));
    const design::GearOptimizeOptions go = io::read_gear_optimize_options(c.config);
    const design::CaseProblem problem = design::make_case_problem(
        test::model_of(c, 1.0),
        {go.objective, go.shape, go.max_magnitude_um, go.torque_Nmm, go.robust, go.load_range, go.design_space});
    // Best-known 1.44532 um (configs/best_known.toml: a recorded value, not a proven optimum; how it was found is
    // written there). Seed 1 of the shipped defaults with a budget of 2500 exact evaluations must end within 1 %
    // of it (gearopt bench configs/paper_case_d.toml --seeds 10 --budget 3000 --methods pipeline: all 10 seeds
    // within 0.01 % at 2500, median 1126 evaluations to 1 %). A guard against a change that makes the default
    // optimizer worse at small budgets; the default itself runs to 60000 evaluations or 10 s.
    opt::PipelineOptions po = go.optimize.pipeline;
    po.budget = 2500;
    po.max_seconds = 0.0;
    const opt::PipelineResult r = opt::run_pipeline(problem.target(), po, go.optimize.ga, go.optimize.surrogate);
    INFO("pipeline seed 1: " << r.best_value << " um, " << r.basins.starts << " starts, " << r.basins.basins.size()
                             << " basins; " << r.stop_reason);
    CHECK(r.evaluations <= 2500);
    CHECK(r.best_value <= 1.44532 * 1.01);
    CHECK(*problem.target().evaluate(r.best_x) == r.best_value);
}

TEST_CASE("the manufacturable neighbours of a design with a magnitude below the resolution", "[design][exact]") {
    // On the default design space (1 um resolution) a pinion tip relief of 0.6 um is not made: the optimum
    // reported is the better of the design without it and the design with 1 um (its start kept).
    const io::Case c = test::paper_case();
    const auto model = test::model_of(c, 0.5, 16);
    const design::DesignSpace s = design::DesignSpace::resolve(model->geometry(), design::DesignSpaceSettings{}, 40.0);
    const design::GearReliefProblem p(model, ReliefShape::linear, design::GearObjective::peak_to_peak,
                                      c.config.pair.torque_Nmm, s);
    const opt::Bounds b = p.bounds();
    std::vector<double> x(b.lower.size());
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = 0.5 * (b.lower[k] + b.upper[k]);
    REQUIRE(p.free_parameter_names()[1] == "pinion.tip_mag_um");
    REQUIRE(p.free_parameter_names()[7] == "gear.root_mag_um");
    CHECK(p.resolution_choices(x) == std::vector<std::vector<double>>{x});  // nothing below the resolution
    x[1] = 0.6;
    auto choices = p.resolution_choices(x);
    REQUIRE(choices.size() == 2);
    CHECK(choices[0][1] == 0.0);
    CHECK(choices[1][1] == 1.0);
    for (const auto& y : choices)
        for (std::size_t k = 0; k < x.size(); ++k)
            if (k != 1) CHECK(y[k] == x[k]);
    CHECK(p.reported_design(choices[0]).pinion.tip_mag_um == 0.0);
    CHECK(p.reported_design(choices[1]).pinion.tip_mag_um == 1.0);
    CHECK(p.reported_design(x).pinion.tip_mag_um == 0.0);  // reported as it is: no relief
    x[7] = 0.2;  // two such magnitudes: four neighbours, the one without both first
    choices = p.resolution_choices(x);
    REQUIRE(choices.size() == 4);
    CHECK((choices[0][1] == 0.0 && choices[0][7] == 0.0));
    CHECK((choices[3][1] == 1.0 && choices[3][7] == 1.0));
}

}  // namespace gearopt
