// Reliability Monte Carlo: the tolerance model (σ, quantile accuracy, seeded draws, out-of-range
// perturbations), determinism across thread counts, the 1/√N fall of the standard error, shards merged into
// the unsharded study, and the CLI (outputs and refusals). FE on a coarse mesh (refinement 0.5) with the shared test
// cache.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <gearopt/common/units.hpp>
#include <gearopt/geometry/relief_parameters.hpp>
#include <gearopt/io/reliability_report.hpp>
#include <gearopt/io/reliability_shard.hpp>
#include <gearopt/io/report.hpp>
#include <gearopt/io/shard.hpp>
#include <gearopt/reliability/monte_carlo.hpp>
#include "io/json_reports.hpp"  // private: the JSON builders (nlohmann)

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <utility>

using namespace gearopt;
using Catch::Matchers::Contains;

namespace {
// A design near the case-D optimum (deg, µm in GearReliefProblem order).
const std::vector<double> kNominal{31.40, 16.25, 23.84, 13.125, 29.77, 9.375, 23.06, 2.5};

struct CheapCase {
    io::Case c = io::load_case(test::source_path("configs/paper_case_d.toml"));
    std::shared_ptr<const contact::MeshModel> model =
        contact::build_mesh_model(c.geometry, test::test_settings(c, 0.5)).model;
    design::GearReliefProblem problem{model, ReliefShape::linear, design::GearObjective::peak_to_peak,
                                      c.config.pair.torque_Nmm};
};

}  // namespace

TEST_CASE("sigma of the tolerance model: 1 um and 0.2 deg at 90 percent", "[reliability][tolerance]") {
    const design::ToleranceModel t;
    CHECK(t.z() == Approx(1.6448536269514722).epsilon(1e-14));
    CHECK(t.sigma_mag_um() == Approx(0.6080).margin(5e-5));
    CHECK(t.sigma_roll_deg() == Approx(0.1216).margin(5e-5));
    CHECK(t.sigma_mag_um() == Approx(1.0 / 1.6448536269514722).epsilon(1e-13));
    const ReliefParameters s = t.sigmas();
    for (const FlankReliefParameters& f : {s.pinion, s.gear}) {
        CHECK(f.tip_start_roll_deg == t.sigma_roll_deg());
        CHECK(f.root_start_roll_deg == t.sigma_roll_deg());
        CHECK(f.tip_mag_um == t.sigma_mag_um());
        CHECK(f.root_mag_um == t.sigma_mag_um());
    }
}

TEST_CASE("normal quantile is accurate to 1e-13 relative from 1e-300 to the upper tail", "[reliability][tolerance]") {
    // Reference values (Wolfram/mpmath, 16 digits).
    CHECK(normal_quantile(0.975) == Approx(1.959963984540054).epsilon(1e-14));
    CHECK(normal_quantile(0.5) == Approx(0.0).margin(1e-16));
    CHECK(normal_quantile(0.8413447460685429) == Approx(1.0).epsilon(1e-13));
    CHECK(normal_quantile(1e-10) == Approx(-6.361340902404056).epsilon(1e-13));
    CHECK(normal_quantile(0.02) == Approx(-2.053748910631823).epsilon(1e-13));
    // Round trip through the CDF across the three regions of Acklam's approximation.
    for (double p : {1e-300, 1e-20, 1e-5, 0.01, 0.02425, 0.1, 0.3, 0.5, 0.7, 0.9, 0.97575, 0.99})
        CHECK(normal_cdf(normal_quantile(p)) == Approx(p).epsilon(1e-13));
    for (double q : {1e-5, 1e-10, 1e-15}) {  // upper tail: Q(x) = 1 - p, which is exact in double
        const double p = 1.0 - q;
        const double x = normal_quantile(p);
        CHECK(0.5 * std::erfc(x / std::sqrt(2.0)) == Approx(1.0 - p).epsilon(1e-12));
        CHECK(x == Approx(-normal_quantile(1.0 - p)).epsilon(1e-12));
    }
    CHECK_THROWS_AS(normal_quantile(0.0), InputError);
    CHECK_THROWS_AS(normal_quantile(1.0), InputError);
}

TEST_CASE("seeded normal draws are reproducible, prefix-stable and standard normal", "[reliability][random]") {
    const auto a = design::draw_standard_errors(5000, 42), b = design::draw_standard_errors(5000, 42);
    const auto small = design::draw_standard_errors(10, 42), other = design::draw_standard_errors(10, 43);
    CHECK(a == b);
    CHECK(std::equal(small.begin(), small.end(), a.begin()));
    CHECK(small != other);
    double m = 0, v = 0, n = 0;
    for (const ReliefParameters& row : a)
        for (double x : to_design_vector(row)) m += x, v += x * x, n += 1;
    m /= n;
    v = v / n - m * m;
    CHECK(std::abs(m) < 4.0 / std::sqrt(n));  // 4 standard errors
    CHECK(std::abs(v - 1.0) < 4.0 * std::sqrt(2.0 / n));
}

TEST_CASE("out-of-range perturbations: negative magnitude kept, starts at the flank ends, overlaps merged",
          "[reliability][tolerance]") {
    const io::Case c = io::load_case(test::source_path("configs/paper_case_d.toml"));
    const PairGeometry& g = c.geometry;
    constexpr double deg = 180.0 / 3.14159265358979323846;
    const ReliefParameters nominal = from_design_vector(kNominal);
    ReliefParameters e;
    e.gear.root_mag_um = -4.0;           // gear root magnitude 2.5 → −1.5 µm: excess material
    e.pinion.tip_start_roll_deg = 10.0;  // pinion tip start beyond the tip
    e.gear.root_start_roll_deg = -5.0;   // gear root start below the SAP
    auto p = design::perturb(nominal, e, g);
    CHECK(p.relief.gear.root_mag_um == Approx(-1.5));
    CHECK(p.negative_magnitudes == 1);
    CHECK(p.relief.pinion.tip_start_roll_deg == Approx(g.roll1.tip * deg));
    CHECK(p.relief.gear.root_start_roll_deg == Approx(g.roll2.sap * deg));
    CHECK(p.relief.pinion.tip_mag_um == nominal.pinion.tip_mag_um);  // an unperturbed quantity stays
    CHECK(p.ends_clamped == 2);
    CHECK(p.overlaps_merged == 0);
    // Clamping to the flank end is what relief_um already does beyond it: no relief on the flank.
    FlankRelief beyond{g.roll1.tip + 0.01, 16.0, 0.4, 0.0}, at_end{g.roll1.tip, 16.0, 0.4, 0.0};
    for (double xi = g.roll1.sap; xi <= g.roll1.tip; xi += 0.01)
        CHECK(relief_um(beyond, ReliefShape::linear, xi, g.roll1.sap, g.roll1.tip) ==
              relief_um(at_end, ReliefShape::linear, xi, g.roll1.sap, g.roll1.tip));
    // A negative magnitude is the same law with the opposite sign.
    FlankRelief pos{0.55, 10.0, 0.40, 5.0}, neg{0.55, -10.0, 0.40, -5.0};
    for (double xi : {0.35, 0.45, 0.6})
        CHECK(relief_um(neg, ReliefShape::linear, xi, g.roll1.sap, g.roll1.tip) ==
              Approx(-relief_um(pos, ReliefShape::linear, xi, g.roll1.sap, g.roll1.tip)));
    // Tip start below root start: both move to the midpoint.
    ReliefParameters close = nominal, e2;
    close.pinion.tip_start_roll_deg = 27.6, close.pinion.root_start_roll_deg = 27.4;
    e2.pinion.tip_start_roll_deg = -0.3, e2.pinion.root_start_roll_deg = 0.1;  // 27.3 < 27.5
    p = design::perturb(close, e2, g);
    CHECK(p.relief.pinion.tip_start_roll_deg == Approx(27.4));
    CHECK(p.relief.pinion.root_start_roll_deg == Approx(27.4));
    CHECK(p.overlaps_merged == 1);
}

TEST_CASE("a negative relief magnitude is evaluated by the LTCA", "[reliability][tolerance]") {
    CheapCase cc;
    std::vector<double> x = kNominal;
    x[7] = -1.0;
    const auto e = cc.model->evaluate(cc.problem.design(x), cc.c.config.pair.torque_Nmm);
    CHECK(e.ok());
    const auto v = cc.problem.evaluate(x);
    REQUIRE(v);
    CHECK(std::isfinite(*v));
    CHECK(*v > 0);
}

TEST_CASE("reliability: the same seed gives the same study with 1 and 2 threads",
          "[reliability][montecarlo][determinism]") {
    CheapCase cc;
    reliability::ReliabilityOptions s;
    s.samples = 40;
    s.seed = 7;
    s.threads = 1;
    const auto a = reliability::run_reliability(cc.problem, cc.problem.design(kNominal), s);
    s.threads = 2;
    const auto b = reliability::run_reliability(cc.problem, cc.problem.design(kNominal), s);
    REQUIRE(a.samples.size() == 40);
    for (std::size_t k = 0; k < a.samples.size(); ++k) {
        CHECK(a.samples[k].error == b.samples[k].error);
        CHECK(a.samples[k].peak_to_peak_um == b.samples[k].peak_to_peak_um);
    }
    CHECK(a.mean_um == b.mean_um);
    CHECK(a.std_um == b.std_um);
    CHECK(a.most_sensitive == b.most_sensitive);
    // Consistency of the summary.
    CHECK(a.min_um <= a.mean_um);
    CHECK(a.mean_um <= a.max_um);
    double total_emp = 0, total_gauss = 0;
    for (const auto& band : a.bands) total_emp += band.probability_empirical, total_gauss += band.probability_gaussian;
    CHECK(total_emp == Approx(1.0));
    CHECK(total_gauss == Approx(1.0));
    CHECK(a.bands.size() == 7);
    CHECK(*a.bands[0].reduction_percent == Approx(100.0 * (1.0 - a.nominal_um / a.baseline_um)));
    CHECK_FALSE(a.bands[6].reduction_percent);
    // Another seed draws other samples.
    s.seed = 8;
    const auto c = reliability::run_reliability(cc.problem, cc.problem.design(kNominal), s);
    CHECK(c.samples[0].error != a.samples[0].error);
}

TEST_CASE("relief parameters: the eight named quantities are the design vector and the relief, by name",
          "[reliability][tolerance][exact]") {
    CheapCase cc;
    const ReliefDesign d = cc.problem.design(kNominal);
    const ReliefParameters p = relief_parameters(d);
    CHECK(to_design_vector(p) == cc.problem.parameters(d));  // the same products as the problem's
    CHECK(p.pinion.tip_mag_um == d.pinion.tip_mag_um);
    CHECK(p.gear.root_start_roll_deg == d.gear.root_start_roll * kDegPerRad);
    const ReliefDesign back = relief_design(from_design_vector(kNominal), ReliefShape::linear);
    for (const auto& [a, b] : {std::pair{back.pinion, d.pinion}, std::pair{back.gear, d.gear}}) {
        CHECK(a.tip_start_roll == b.tip_start_roll);
        CHECK(a.tip_mag_um == b.tip_mag_um);
        CHECK(a.root_start_roll == b.root_start_roll);
        CHECK(a.root_mag_um == b.root_mag_um);
    }
    const auto& list = relief_parameter_list();
    const auto& names = design::GearReliefProblem::parameter_names();
    REQUIRE(list.size() == names.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
        CHECK(names[i] == list[i].name);
        CHECK(list[i].of(p) == kNominal[i]);
        CHECK(list[i].is_roll == (std::string(list[i].name).find("roll") != std::string::npos));
    }
    CHECK_THROWS_AS(from_design_vector(std::vector<double>(7, 0.0)), std::invalid_argument);
}

TEST_CASE("reliability API: options validated, the summary holds what the command prints and writes",
          "[reliability][montecarlo]") {
    CheapCase cc;
    const ReliefDesign d = cc.problem.design(kNominal);
    reliability::ReliabilityOptions o;
    o.samples = 24;
    o.seed = 5;
    o.threads = 2;
    const std::size_t evaluations_before = cc.problem.model().evaluations();
    const reliability::ReliabilitySummary s = reliability::run_reliability(cc.problem, d, o);
    CHECK(s.options.samples == 24);
    CHECK(s.exact_evaluations == 24 + 18);  // nominal, unmodified, 2 x 8 one-at-a-time, the samples
    // Counted: the STE evaluations the mesh model received during the study.
    CHECK(cc.problem.model().evaluations() - evaluations_before == s.exact_evaluations);
    CHECK(s.nominal_parameters == relief_parameters(d));
    CHECK(s.torque_Nmm == cc.c.config.pair.torque_Nmm);
    CHECK(s.warnings == cc.c.geometry.warnings);
    REQUIRE(s.samples.size() == 24);
    CHECK(s.evaluated + s.failed == 24);
    // The statistics are those of the samples' own values, and each sample is its error applied by name.
    double mean = 0;
    for (const auto& smp : s.samples) {
        REQUIRE(smp.peak_to_peak_um);
        mean += *smp.peak_to_peak_um / 24.0;
        CHECK(smp.parameters.relief == design::perturb(s.nominal_parameters, smp.error, cc.c.geometry).relief);
    }
    CHECK(s.mean_um == Approx(mean).epsilon(1e-14));
    CHECK(s.nominal_um == *cc.problem.evaluate(kNominal));
    CHECK(s.reproduces(s.nominal_um));
    CHECK_FALSE(s.reproduces(s.nominal_um + 1e-3));
    REQUIRE(s.sensitivity.size() == 8);
    for (std::size_t i = 0; i < 8; ++i) CHECK(s.sensitivity[i].parameter == relief_parameter_list()[i].name);
    CHECK(s.sensitivity[0].sigma == o.tolerance.sigma_roll_deg());
    CHECK(s.sensitivity[1].sigma == o.tolerance.sigma_mag_um());
    for (const auto& q : s.sensitivity) CHECK(s.most_sensitive_parameter().index_um >= q.index_um);
    // The text, CSV and JSON are built from the summary alone.
    const std::string text = io::reliability_statistics_text(s) + io::reliability_tables_text(s);
    CHECK_THAT(text, Contains("24 samples, seed 5") && Contains("42 exact evaluations") &&
                         Contains("most sensitive parameter: " + s.most_sensitive_parameter().parameter));
    const std::string csv = io::reliability_samples_csv(s);
    CHECK(std::count(csv.begin(), csv.end(), '\n') == 25);  // header + 24 rows
    CHECK_THAT(csv, Contains("error.pinion.tip_start_roll_deg") && Contains("gear.root_mag_um"));
    io::ReliabilityInput in{"r.json", "c.toml", cc.c, d, s.torque_Nmm, std::nullopt};
    const auto j = nlohmann::json::parse(io::reliability_json_text(s, in));
    CHECK(j["mean_um"].get<double>() == s.mean_um);
    CHECK(j["samples"].get<long long>() == 24);
    CHECK(j["most_sensitive_parameter"].get<std::string>() == s.most_sensitive_parameter().parameter);
    // The paths it came from, absolute (a reader in another folder finds them).
    CHECK(j["config"].get<std::string>() == (std::filesystem::current_path() / "c.toml").string());
    CHECK(j["result"].get<std::string>() == (std::filesystem::current_path() / "r.json").string());
    // Invalid options are refused before any evaluation.
    o.samples = 1;
    CHECK_THROWS_AS(reliability::run_reliability(cc.problem, d, o), InputError);
    o.samples = 10;
    o.threads = 300;
    CHECK_THROWS_AS(reliability::run_reliability(cc.problem, d, o), InputError);
    o.threads = 0;
    o.tolerance.within = 1.0;
    CHECK_THROWS_AS(reliability::run_reliability(cc.problem, d, o), InputError);
}

TEST_CASE("the standard error of the mean falls like 1 over sqrt(N): 100 against 400 samples",
          "[reliability][montecarlo][convergence]") {
    // SEM = s/sqrt(N): the ratio SEM(100)/SEM(400) = 2 s(100)/s(400). The sample std of a skewed p-p
    // distribution fluctuates by ~10 % at N = 100, so the stated tolerance is 2 within [1.6, 2.5];
    // with the seed fixed the first 100 samples of the 400-sample run are those of the 100-sample run.
    CheapCase cc;
    reliability::ReliabilityOptions s;
    s.seed = 11;
    s.samples = 100;
    const auto a = reliability::run_reliability(cc.problem, cc.problem.design(kNominal), s);
    s.samples = 400;
    const auto b = reliability::run_reliability(cc.problem, cc.problem.design(kNominal), s);
    for (std::size_t k = 0; k < 100; ++k) CHECK(a.samples[k].peak_to_peak_um == b.samples[k].peak_to_peak_um);
    const double ratio = a.sem_um / b.sem_um;
    INFO("SEM(100) = " << a.sem_um << ", SEM(400) = " << b.sem_um << ", ratio " << ratio);
    CHECK(ratio > 1.6);
    CHECK(ratio < 2.5);
    CHECK(std::abs(a.mean_um - b.mean_um) < 4 * a.sem_um);
}

namespace {
/// Case D on the coarse mesh and a result.json of `design` for it (as gearopt optimize writes it).
std::string write_case_and_result(const test::TempDir& tmp, std::string& result_path, int pinion_teeth_in_result = 0,
                                  const std::string& result_name = "result.json") {
    const std::string cfg = tmp.write(
        "case_d.toml", test::read_file(test::source_path("configs/paper_case_d.toml")) + "\n[fem]\nrefinement = 0.5\n");
    const io::Case c = io::load_case(cfg);
    constexpr double rad = 3.14159265358979323846 / 180.0;
    ReliefDesign d;
    d.pinion = {kNominal[0] * rad, kNominal[1], kNominal[2] * rad, kNominal[3]};
    d.gear = {kNominal[4] * rad, kNominal[5], kNominal[6] * rad, kNominal[7]};
    nlohmann::json j;
    j["config"] = cfg;
    j["relief"] = io::relief_json(d, c.geometry);
    j["geometry"] = io::geometry_json(c.geometry);
    if (pinion_teeth_in_result) j["geometry"]["pinion"]["teeth"] = pinion_teeth_in_result;
    j["torque_Nmm"] = c.config.pair.torque_Nmm;
    result_path = tmp.write(result_name, j.dump(2));
    return cfg;
}
}  // namespace

TEST_CASE("gearopt reliability writes its report, CSV and plots", "[reliability][cli]") {
    setenv("GEAROPT_CACHE_DIR", test::test_cache_dir().c_str(), 1);
    test::TempDir tmp;
    std::string result, out;
    write_case_and_result(tmp, result);
    const std::string dir = (tmp.path / "rel").string();
    REQUIRE(test::run_gearopt("reliability " + result + " --samples 20 --seed 3 --out " + dir, out, tmp) == 0);
    CHECK_THAT(out,
               Contains("Table 6") && Contains("most sensitive parameter") && Contains("sigma 0.6080 um, 0.1216 deg"));
    for (const char* f : {"reliability.json", "samples.csv", "histogram.gp", "bands.gp", "sensitivity.gp"})
        CHECK(std::filesystem::exists(std::filesystem::path(dir) / f));
    const auto j = nlohmann::json::parse(test::read_file(dir + "/reliability.json"));
    CHECK(j["samples"].get<int>() == 20);
    CHECK(j["sigma"]["mag_um"].get<double>() == Approx(0.6080).margin(5e-5));
    CHECK(j["bands"].size() == 7);
    CHECK(j["bands"][0]["increase_percent"].get<std::string>() == "<0");
    CHECK(j["bands"][6]["reduction_percent"].is_null());
    CHECK(j["std_um"].get<double>() > 0);
    // The command is the library call: the same inputs through the API give the same reliability.json,
    // its wall time aside.
    const io::ReliabilityInput in = io::read_reliability_input(result, std::nullopt);
    const auto model =
        contact::build_mesh_model(in.config.geometry, io::read_evaluator_settings(in.config.config)).model;
    const design::GearReliefProblem problem(model, in.nominal.shape, design::GearObjective::peak_to_peak,
                                            in.torque_Nmm);
    reliability::ReliabilityOptions o;
    o.samples = 20;
    o.seed = 3;
    auto api =
        nlohmann::json::parse(io::reliability_json_text(reliability::run_reliability(problem, in.nominal, o), in));
    auto cli = j;
    api.erase("wall_time_s");
    cli.erase("wall_time_s");
    CHECK(api == cli);
}

TEST_CASE("gearopt reliability refuses bad input with exit 2 and writes nothing", "[reliability][cli][input]") {
    setenv("GEAROPT_CACHE_DIR", test::test_cache_dir().c_str(), 1);
    test::TempDir tmp;
    std::string result, other, out;
    write_case_and_result(tmp, result);
    write_case_and_result(tmp, other, 30, "other.json");  // recorded geometry of a 30-tooth pinion
    const std::string dir = (tmp.path / "rel").string();
    struct Bad {
        std::string args, message;
    };
    const std::vector<Bad> bad{
        {result + " --tol-mag-um 0", "--tol-mag-um = 0 violates the rule: tolerance > 0"},
        {result + " --tol-roll-deg -0.1", "--tol-roll-deg = -0.1 violates the rule: tolerance > 0"},
        {result + " --within 1", "--within = 1 violates the rule: 0 < within < 1"},
        {result + " --within 0", "--within = 0 violates"},
        {result + " --samples 1", "--samples = 1 violates the rule: samples >= 2"},
        {other, "geometry.pinion.teeth = 30 violates the rule: the result must come from the gear pair of"},
        {result + " --config " + test::source_path("configs/fzg_c14.toml"),
         "geometry.pinion.teeth = 28 violates the rule: the result must come from the gear pair"},
    };
    for (const auto& b : bad) {
        INFO(b.args);
        CHECK(test::run_gearopt("reliability " + b.args + " --out " + dir, out, tmp) == 2);
        CHECK_THAT(out, Contains(b.message));
        CHECK_FALSE(std::filesystem::exists(dir));
    }
}

TEST_CASE(
    "tolerances against the pair: 3 sigma within half the tooth and the start ranges, a warning beyond the "
    "deflection",
    "[reliability][tolerance][extreme]") {
    const io::Case c = test::paper_case();
    const PairGeometry& g = c.geometry;
    const double T = c.config.pair.torque_Nmm;
    constexpr double deg = 180.0 / std::numbers::pi;
    // The hard limits of a relief: half the tooth thickness at either flank end, the spans of the start ranges.
    double mag = 1e300, span = 1e300;
    for (int k = 0; k < 2; ++k) {
        const GearGeometry& gg = k == 0 ? g.pinion : g.gear;
        const RollAngles& ra = k == 0 ? g.roll1 : g.roll2;
        mag = std::min({mag, 500 * gg.tip_thickness, 500 * gg.thickness_at(gg.radius_at_roll(ra.sap))});
        span = std::min({span, (ra.tip - ra.pitch) * deg, (ra.pitch - ra.sap) * deg});
    }
    const double z = design::ToleranceModel{}.z();
    auto check = [&](design::ToleranceModel t) {
        return t.check_against(g, T, "gearopt reliability", "--tol-mag-um", "--tol-roll-deg", "--within");
    };
    CHECK(check({1.0, 0.2, 0.9}).empty());  // the paper's tolerances
    CHECK_NOTHROW(check({0.99 * mag * z / 3, 0.2, 0.9}));
    CHECK_THROWS_WITH(check({1.01 * mag * z / 3, 0.2, 0.9}),
                      Contains("--tol-mag-um =") && Contains("half the tooth thickness"));
    CHECK_NOTHROW(check({1.0, 0.99 * span * z / 3, 0.9}));
    CHECK_THROWS_WITH(check({1.0, 1.01 * span * z / 3, 0.9}), Contains("--tol-roll-deg ="));
    // A tiny `within` is what makes sigma huge: it is the key named.
    CHECK_THROWS_WITH(check({1.0, 0.2, 1e-9}), Contains("--within = 1e-09"));
    // Beyond the estimated deflection (and 1 um): computed, with a warning.
    const double defl = nominal_load(g, T).deflection_um;
    CHECK(check({0.99 * defl * z, 0.2, 0.9}).empty());
    const auto w = check({1.01 * defl * z, 0.2, 0.9});
    REQUIRE(w.size() == 1);
    CHECK_THAT(w[0], Contains("outweighs the deflection"));
}

TEST_CASE("gearopt reliability and the robust objective refuse an error band beyond the tooth before the FE",
          "[reliability][cli][extreme]") {
    setenv("GEAROPT_CACHE_DIR", test::test_cache_dir().c_str(), 1);
    test::TempDir tmp;
    std::string result, out;
    write_case_and_result(tmp, result);
    const std::string dir = (tmp.path / "rel").string();
    CHECK(test::run_gearopt("reliability " + result + " --tol-mag-um 1e9 --out " + dir, out, tmp) == 2);
    CHECK_THAT(out, Contains("gearopt reliability: --tol-mag-um = 1000000000 violates"));
    CHECK(test::run_gearopt("reliability " + result + " --within 1e-9 --out " + dir, out, tmp) == 2);
    CHECK_THAT(out, Contains("--within = 1e-09 violates"));
    CHECK_FALSE(std::filesystem::exists(dir));
    const std::string robust =
        tmp.write("robust.toml", test::read_file(test::source_path("configs/paper_case_d_robust.toml")) +
                                     "\n[fem]\nrefinement = 0.5\n");
    const std::string bad =
        tmp.write("bad.toml", test::edit(test::read_file(robust), "tol_mag_um = 1.0", "tol_mag_um = 1e9"));
    CHECK(test::run_gearopt("optimize " + bad + " --out " + dir, out, tmp) == 2);
    CHECK_THAT(out, Contains("robust.tol_mag_um = 1000000000 violates"));
    CHECK_THAT(out, !Contains("flank compliance"));
    CHECK_FALSE(std::filesystem::exists(dir));
}

TEST_CASE("seeded draws of a block of samples are those samples of the whole draw", "[reliability][random][shard]") {
    const auto all = design::draw_standard_errors(50, 42);
    for (std::size_t first : {0, 1, 17, 49}) {
        const auto block = design::draw_standard_errors(50 - first, 42, first);
        for (std::size_t k = 0; k < block.size(); ++k) CHECK(block[k] == all[first + k]);
    }
}

TEST_CASE("reliability: a study merged from shards equals the unsharded study", "[reliability][montecarlo][shard]") {
    CheapCase cc;
    reliability::ReliabilityOptions s;
    s.samples = 30;
    s.seed = 7;
    s.threads = 2;
    const ReliefDesign nominal = cc.problem.design(kNominal);
    const auto whole = reliability::run_reliability(cc.problem, nominal, s);

    // Four shards through their shard.json files, given to the merge out of order.
    test::TempDir tmp;
    std::vector<io::ReliabilityShard> read;
    for (std::size_t k : {3, 1, 0, 2}) {
        io::ReliabilityShard sh;
        sh.header = {"reliability", {k, 4}, {{"samples", "30"}}, "test", ""};
        sh.campaign.options = s;
        const io::ShardBlock b = io::shard_block(sh.header.shard, s.samples);
        sh.evaluations = reliability::evaluate_reliability(cc.problem, nominal, s, b.first, b.end);
        const auto dir = tmp.path / ("shard" + std::to_string(k));
        std::filesystem::create_directories(dir);
        io::write_text(dir / "shard.json", io::reliability_shard_json_text(sh));
        read.push_back(io::read_reliability_shard(dir));
        CHECK(read.back().evaluations.samples_um == sh.evaluations.samples_um);  // bit for bit
        CHECK(read.back().evaluations.fixed_um == sh.evaluations.fixed_um);
    }
    const auto joined = reliability::summarize_reliability(cc.problem, nominal, s, io::merge_reliability_shards(read));
    REQUIRE(joined.samples.size() == whole.samples.size());
    for (std::size_t k = 0; k < whole.samples.size(); ++k) {
        CHECK(joined.samples[k].error == whole.samples[k].error);
        CHECK(joined.samples[k].peak_to_peak_um == whole.samples[k].peak_to_peak_um);
    }
    CHECK(joined.nominal_um == whole.nominal_um);
    CHECK(joined.baseline_um == whole.baseline_um);
    CHECK(joined.mean_um == whole.mean_um);
    CHECK(joined.std_um == whole.std_um);
    CHECK(joined.min_um == whole.min_um);
    CHECK(joined.max_um == whole.max_um);
    CHECK(joined.exact_evaluations == whole.exact_evaluations);
    CHECK(joined.ends_clamped == whole.ends_clamped);
    for (std::size_t i = 0; i < whole.bands.size(); ++i)
        CHECK(joined.bands[i].probability_empirical == whole.bands[i].probability_empirical);
    for (std::size_t i = 0; i < whole.sensitivity.size(); ++i) {
        CHECK(joined.sensitivity[i].index_um == whole.sensitivity[i].index_um);
        CHECK(joined.sensitivity[i].correlation == whole.sensitivity[i].correlation);
    }
    CHECK(joined.most_sensitive == whole.most_sensitive);

    // A shard whose block is not its own, or whose fixed designs differ: refused, naming it.
    std::vector<io::ReliabilityShard> bad = read;
    bad[0].evaluations.first_sample += 1;
    CHECK_THROWS_WITH(io::merge_reliability_shards(bad), Contains("shard3/shard.json: samples = ") &&
                                                             Contains("violates the rule: the block of shard 3/4"));
    bad = read;
    bad[1].evaluations.fixed_um[0] = 1.0;
    CHECK_THROWS_WITH(io::merge_reliability_shards(bad), Contains("shard1/shard.json: fixed_designs_um"));
    bad = read;
    bad.pop_back();
    CHECK_THROWS_WITH(io::merge_reliability_shards(bad), Contains("missing shards = 2/4"));
}

TEST_CASE("gearopt reliability in 3 shards, merged, writes the reliability.json and samples.csv of one run",
          "[reliability][cli][shard]") {
    setenv("GEAROPT_CACHE_DIR", test::test_cache_dir().c_str(), 1);
    test::TempDir tmp;
    std::string result, out;
    write_case_and_result(tmp, result);
    const std::string whole = (tmp.path / "whole").string(), merged = (tmp.path / "merged").string();
    const std::string run = "reliability " + result + " --samples 12 --seed 3 ";
    REQUIRE(test::run_gearopt(run + "--out " + whole, out, tmp) == 0);
    std::string dirs;
    for (int k = 0; k < 3; ++k) {
        const std::string dir = (tmp.path / "s").string() + std::to_string(k);
        REQUIRE(test::run_gearopt(run + "--shard " + std::to_string(k) + "/3 --out " + dir, out, tmp) == 0);
        CHECK_THAT(out, Contains("shard " + dir.substr(dir.size() - 1) + "/3 done: 4 samples"));
        CHECK_FALSE(std::filesystem::exists(dir + "/reliability.json"));
        dirs += " " + dir;
    }
    // Another seed is another study: refused, naming the shard.
    const std::string other = (tmp.path / "other").string();
    REQUIRE(test::run_gearopt("reliability " + result + " --samples 12 --seed 4 --shard 2/3 --out " + other, out,
                              tmp) == 0);
    CHECK(test::run_gearopt("merge " + (tmp.path / "s0").string() + " " + (tmp.path / "s1").string() + " " + other, out,
                            tmp) == 2);
    CHECK_THAT(out,
               Contains(other + "/shard.json: inputs.seed = 4 violates the rule: the inputs of every shard equal"));

    REQUIRE(test::run_gearopt("merge" + dirs + " --out " + merged, out, tmp) == 0);
    CHECK_THAT(out, Contains("gearopt merge: 3 shards of one gearopt reliability study") && Contains("2/3 ("));
    auto a = nlohmann::json::parse(test::read_file(whole + "/reliability.json"));
    auto b = nlohmann::json::parse(test::read_file(merged + "/reliability.json"));
    CHECK(b["merged_from_shards"].size() == 3);
    for (const char* key : {"wall_time_s", "merged_from_shards"}) a.erase(key), b.erase(key);
    CHECK(a == b);
    CHECK(test::read_file(whole + "/samples.csv") == test::read_file(merged + "/samples.csv"));
}
