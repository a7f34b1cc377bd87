// The load-range objective through `gearopt optimize`: result.json reports the objective and the per-level
// peak-to-peak, which `gearopt harris` reproduces; bad [load_range] values exit 2 and write nothing.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <regex>

using namespace gearopt;
using Catch::Matchers::Contains;

namespace {
/// The shipped load-range case with a coarse FE mesh, a short GA and `section` as its [load_range].
std::string short_case(const test::TempDir& tmp, const std::string& section) {
    setenv("GEAROPT_CACHE_DIR", test::test_cache_dir().c_str(), 1);
    std::string t = test::read_file(test::source_path("configs/paper_case_d_load_range.toml"));
    t = std::regex_replace(t, std::regex("iterations = 100"), "iterations = 6");
    t = std::regex_replace(t, std::regex("max_evaluations = 298"), "max_evaluations = 30");
    const auto a = t.find("[load_range]"), b = t.find("[polish]");
    REQUIRE(a != std::string::npos);
    REQUIRE(b != std::string::npos);
    t = t.substr(0, a) + section + "\n" + t.substr(b);
    return tmp.write("case.toml", t + "\n[fem]\nrefinement = 0.5\n");
}
}  // namespace

TEST_CASE("optimize with the load-range objective: certified per-level peak-to-peak",
          "[app][cli][optimize][load-range]") {
    test::TempDir tmp;
    const std::string cfg = short_case(tmp, "[load_range]\nfrom = 0.5\nto = 1.0\nlevels = 3\nstatistic = \"max\"\n");
    const std::string dir = (tmp.path / "opt").string();
    std::string out;
    REQUIRE(test::run_gearopt("optimize " + cfg + " --seed 2 --out " + dir, out, tmp) == 0);
    CHECK_THAT(out, Contains("objective load_range_max"));
    const auto r = nlohmann::json::parse(test::read_file(dir + "/result.json"));
    CHECK(r["objective"]["name"] == "load_range_max");
    const auto& lr = r["load_range"];
    REQUIRE(lr["peak_to_peak_um"].size() == 3);
    CHECK(lr["torque_Nmm"][0].get<double>() == Approx(235000.0));
    CHECK(lr["torque_Nmm"][2].get<double>() == Approx(470000.0));
    const std::vector<double> pp = lr["peak_to_peak_um"].get<std::vector<double>>();
    CHECK(r["objective"]["value"].get<double>() == *std::max_element(pp.begin(), pp.end()));
    // The STE evaluations the mesh model counted against the designs the optimizer evaluated: 3 levels per
    // design, the baseline and the optimum's curve, and the certification's 3 levels.
    const long long designs = r["exact_evaluations"].get<long long>() - 2;
    CHECK(designs > 0);
    CHECK(r["ste_evaluations"].get<long long>() == 3 * designs + 2 + 3);
    // gearopt harris on the same levels gives the same values.
    const std::string hdir = (tmp.path / "harris").string();
    REQUIRE(test::run_gearopt(
                "harris " + cfg + " --compare " + dir + "/result.json --from 0.5 --to 1.0 --steps 3 --out " + hdir, out,
                tmp) == 0);
    const auto h = nlohmann::json::parse(test::read_file(hdir + "/harris.json"));
    for (size_t i = 0; i < 3; ++i)
        CHECK(std::abs(h["designs"][1]["peak_to_peak_um"][i].get<double>() - pp[i]) <= 1e-9 * pp[i]);
}

TEST_CASE("optimize: bad load_range values exit 2 and write nothing", "[app][cli][optimize][load-range][input]") {
    test::TempDir tmp;
    struct Bad {
        std::string section, message;
    };
    const std::vector<Bad> bad{
        {"[load_range]\nfrom = 0\n", "load_range.from = 0 violates the rule: from > 0"},
        {"[load_range]\nfrom = 0.8\nto = 0.5\n", "load_range.to = 0.5 violates the rule: to > from"},
        {"[load_range]\nlevels = 1\n", "load_range.levels = 1 violates"},
        {"[load_range]\nstatistic = \"median\"\n", "load_range.statistic"},
        {"[load_range]\nlevels = 3\nstatistic = \"mean\"\nweights = [1, 2]\n",
         "load_range.weights = 2 violates the rule: one weight per level"},
        {"[load_range]\nlevels = 2\nstatistic = \"mean\"\nweights = [1, -2]\n", "load_range.weights = -2 violates"},
        {"[load_range]\nlevels = 2\nstatistic = \"mean\"\nweights = [0, 0]\n", "at least one weight > 0"},
        {"[load_range]\nlevels = 2\nweights = [1, 1]\n", "weights go with statistic = \"mean\""},
        {"[load_range]\nlevel = 3\n", "load_range.level"},
        {"", "needs a [load_range] section"},
        {"[load_range]\n[robust]\nsamples = 4\n", "cannot be combined"},
    };
    const std::string dir = (tmp.path / "run").string();
    for (const auto& b : bad) {
        INFO(b.section);
        std::string out;
        CHECK(test::run_gearopt("optimize " + short_case(tmp, b.section) + " --out " + dir, out, tmp) == 2);
        CHECK_THAT(out, Contains(b.message));
        CHECK_FALSE(std::filesystem::exists(dir));
    }
    // [load_range] without the objective is an error too, not silently ignored.
    std::string t = test::read_file(short_case(tmp, "[load_range]\n"));
    t = std::regex_replace(t, std::regex("objective = \"load_range\""), "objective = \"peak_to_peak\"");
    std::string out;
    CHECK(test::run_gearopt("optimize " + tmp.write("p.toml", t) + " --out " + dir, out, tmp) == 2);
    CHECK_THAT(out, Contains("[load_range] is read only with [optimizer] objective = \"load_range\""));
    CHECK_FALSE(std::filesystem::exists(dir));
}

TEST_CASE("optimize: a load range beyond the model's load limits exits 2 naming the key",
          "[app][cli][load-range][extreme]") {
    test::TempDir tmp;
    const std::string dir = (tmp.path / "run").string();
    std::string out;
    // At a design torque of 2000 N m, 0.25 m is reached at about 5.4 times it (1.08e7 N mm for this pair).
    const std::string high =
        tmp.write("high.toml", test::edit(test::read_file(short_case(tmp, "[load_range]\nfrom = 0.5\nto = 10\n")),
                                          "torque_Nmm = 470000.0", "torque_Nmm = 2000000.0"));
    CHECK(test::run_gearopt("optimize " + high + " --out " + dir, out, tmp) == 2);
    CHECK_THAT(out, Contains("load_range.to = 10 violates") && Contains("0.25 m"));
    CHECK(test::run_gearopt("optimize " + short_case(tmp, "[load_range]\nfrom = 1e-12\nto = 1\n") + " --out " + dir,
                            out, tmp) == 2);
    CHECK_THAT(out, Contains("load_range.from = 1e-12 violates") && Contains("1e-8 m"));
    CHECK_FALSE(std::filesystem::exists(dir));
}

TEST_CASE("bench optimizes the case's own objective and says which (issue 19)", "[app][cli][bench][load-range]") {
    test::TempDir tmp;
    const std::string cfg = short_case(tmp, "[load_range]\nfrom = 0.5\nto = 1.0\nlevels = 2\nstatistic = \"max\"\n");
    std::string out;
    REQUIRE(test::run_gearopt(
                "bench " + cfg + " --seeds 1 --budget 100 --methods random-search --out " + (tmp.path / "b").string(),
                out, tmp) == 0);
    // Two torques per design, the worst peak-to-peak: not the nominal peak-to-peak of one torque.
    CHECK_THAT(out, Contains("objective load_range_max, one exact evaluation"));
    CHECK_THAT(out, Contains("(2 STE evaluations per design"));
    const auto j = nlohmann::json::parse(test::read_file((tmp.path / "b" / "bench.json").string()));
    CHECK(j.dump().find("load_range_max") != std::string::npos);
}
