// `gearopt optimize` end to end on a coarse FE mesh: certified result that `gearopt ste` reproduces,
// determinism across thread counts, refusal of invalid GA/surrogate options.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <regex>

using namespace gearopt;
using Catch::Matchers::Contains;

namespace {
/// Case D with a coarse FE mesh and a short run, in `tmp`.
std::string short_case_d(const test::TempDir& tmp, const std::string& extra_replace_from = "",
                         const std::string& extra_replace_to = "") {
    std::string t = test::read_file(test::source_path("configs/paper_case_d.toml"));
    t = std::regex_replace(t, std::regex("iterations = 100"), "iterations = 12");
    t = std::regex_replace(t, std::regex("max_evaluations = 298"), "max_evaluations = 40");
    // surrogate pinned: an automatic decision rests on the machine's timing; with it stated a run is reproducible.
    t = std::regex_replace(t, std::regex("\\[optimizer\\]"),
                           "[optimizer]\nbudget = 300\nmax_seconds = 0\nsurrogate = \"on\"");
    if (!extra_replace_from.empty()) t = std::regex_replace(t, std::regex(extra_replace_from), extra_replace_to);
    t += "\n[fem]\nrefinement = 0.5\n";
    return tmp.write("case_d.toml", t);
}
nlohmann::json without_timings(nlohmann::json j) {
    for (const char* k : {"wall_time_s", "compliance_s"}) j.erase(k);
    return j;
}
}  // namespace

TEST_CASE("optimize writes a certified result that gearopt ste reproduces to 1e-9", "[app][cli][optimize]") {
    setenv("GEAROPT_CACHE_DIR", test::test_cache_dir().c_str(), 1);
    test::TempDir tmp;
    const std::string cfg = short_case_d(tmp);
    std::string out;
    const std::string dir = (tmp.path / "opt").string();
    REQUIRE(test::run_gearopt("optimize " + cfg + " --seed 3 --out " + dir, out, tmp) == 0);
    CHECK_THAT(out, Contains("Table 5") && Contains("reduction"));
    const auto r = nlohmann::json::parse(test::read_file(dir + "/result.json"));
    CHECK(r["certified"].get<bool>());
    CHECK(r["strategy"] == "pipeline");
    // The search within the pipeline's budget; on top the baseline, the certification and the designs near
    // the optimum a grinder can make when its magnitudes fall below the resolution.
    CHECK(r["search_evaluations"].get<long long>() <= 300);
    CHECK(r["exact_evaluations"].get<long long>() ==
          r["search_evaluations"].get<long long>() + 2 + r["resolution_evaluations"].get<long long>());
    CHECK(r["polish"]["algorithm"] == "minimax");
    CHECK(r["ste_peak_to_peak_um"].get<double>() < r["baseline_peak_to_peak_um"].get<double>());
    const std::string sdir = (tmp.path / "ste").string();
    REQUIRE(test::run_gearopt("ste " + cfg + " --relief " + dir + "/result.json --out " + sdir, out, tmp) == 0);
    const auto s = nlohmann::json::parse(test::read_file(sdir + "/ste.json"));
    const double a = r["ste_peak_to_peak_um"].get<double>(), b = s["ste"]["peak_to_peak_um"].get<double>();
    CHECK(std::abs(a - b) <= 1e-9 * a);
}

TEST_CASE("the same seed gives the same result with 1 and 2 threads", "[app][cli][optimize][determinism]") {
    setenv("GEAROPT_CACHE_DIR", test::test_cache_dir().c_str(), 1);
    test::TempDir tmp;
    const std::string cfg = short_case_d(tmp);
    std::string out;
    for (const char* strategy : {"ga", "surrogate", "pipeline"}) {
        const std::string d1 = (tmp.path / (std::string(strategy) + "1")).string(),
                          d2 = (tmp.path / (std::string(strategy) + "2")).string();
        const std::string base = std::string("optimize ") + cfg + " --strategy " + strategy + " --seed 5 --no-polish ";
        REQUIRE(test::run_gearopt(base + "--threads 1 --out " + d1, out, tmp) == 0);
        REQUIRE(test::run_gearopt(base + "--threads 2 --out " + d2, out, tmp) == 0);
        const auto j1 = without_timings(nlohmann::json::parse(test::read_file(d1 + "/result.json")));
        const auto j2 = without_timings(nlohmann::json::parse(test::read_file(d2 + "/result.json")));
        CHECK(j1 == j2);
    }
}

TEST_CASE("invalid optimizer options are refused with field, value and rule", "[app][cli][optimize][input]") {
    test::TempDir tmp;
    std::string out;
    const std::vector<std::tuple<std::string, std::string, std::string>> cases{
        {"crossover_probability = 1.0", "crossover_probability = 1.3", "optimizer.crossover_probability = 1.3"},
        {"population = 50", "population = 51", "optimizer.population = 51"},
        {"population = 50", "population = 2", "optimizer.population = 2"},
        {"roll_angle_bits = 11", "roll_angle_bits = 0", "optimizer.roll_angle_bits = 0"},
        {"\nc_mult = 1.5", "\nc_mult = 1.0", "optimizer.c_mult = 1"},
        {"mutation_probability = 0.04", "mutation_probability = -0.1", "optimizer.mutation_probability = -0.1"},
        {"exact_per_generation = 9", "exact_per_generation = 50", "surrogate.exact_per_generation = 50"},
        {"infill = \"lower_confidence_bound\"", "infill = \"ei\"", "surrogate.infill = \"ei\""},
        {"algorithm = \"bobyqa\"", "algorithm = \"cobyla\"", "polish.algorithm = \"cobyla\""},
        {"seed = 1", "seed = 1\nbudget = 5", "optimizer.budget = 5"},
        {"seed = 1", "seed = 1\nmax_seconds = -2", "optimizer.max_seconds = -2"},
        {"seed = 1", "seed = 1\nrandom_share = 1.5", "optimizer.random_share = 1.5"},
        {"seed = 1", "seed = 1\npolish_method = \"cobyla\"", "optimizer.polish_method = \"cobyla\""},
        {"seed = 1", "seed = 1\nga_fraction = 0.95", "optimizer.ga_fraction = 0.95"},
        {"seed = 1", "seed = 1\nprescreen_factor = 0", "optimizer.prescreen_factor = 0"},
        {"seed = 1", "seed = 1\nbound_snap = 0.5", "optimizer.bound_snap"},  // removed with basin hopping: unknown
        {"seed = 1", "seed = 1\nsede = 2", "optimizer.sede"}};
    int k = 0;
    for (const auto& [from, to, expect] : cases) {
        std::string t = test::read_file(test::source_path("configs/paper_case_d.toml"));
        const auto pos = t.find(from);
        REQUIRE(pos != std::string::npos);
        t.replace(pos, from.size(), to);
        const std::string cfg = tmp.write("bad.toml", t);
        const std::string dir = (tmp.path / ("never" + std::to_string(k++))).string();
        CHECK(test::run_gearopt("optimize " + cfg + " --out " + dir, out, tmp) == 2);
        CHECK_THAT(out, Contains(expect) && Contains("bad.toml"));
        CHECK_FALSE(std::filesystem::exists(dir));
    }
}

TEST_CASE("the robust objective runs through optimize and is certified", "[app][cli][optimize][robust]") {
    setenv("GEAROPT_CACHE_DIR", test::test_cache_dir().c_str(), 1);
    test::TempDir tmp;
    const std::string cfg = short_case_d(tmp, "\\[optimizer\\]", "[robust]\nsamples = 4\nk = 1.0\n\n[optimizer]");
    std::string out;
    const std::string dir = (tmp.path / "rob").string();
    REQUIRE(test::run_gearopt("optimize " + cfg + " --seed 2 --out " + dir, out, tmp) == 0);
    const auto r = nlohmann::json::parse(test::read_file(dir + "/result.json"));
    CHECK(r["objective"]["name"].get<std::string>() == "robust_mean_plus_k_std");
    const double mean = r["robust"]["mean_um"].get<double>(), sd = r["robust"]["std_um"].get<double>();
    CHECK(std::abs(r["objective"]["value"].get<double>() - (mean + sd)) < 1e-12 * mean);
    // Counted by the model, against the designs the search evaluated: 4 per design in the search; the baseline;
    // the reference's robust statistic (the unmodified pair's 4 samples); the optimum's curve and the
    // certification's 4 samples.
    CHECK(r["ste_evaluations"].get<long long>() == 4 * r["search_evaluations"].get<long long>() + 1 + 4 + 1 + 4);
    // A bad [robust] value is refused like any other key.
    const std::string bad = short_case_d(tmp, "\\[optimizer\\]", "[robust]\nsamples = 1\n\n[optimizer]");
    CHECK(test::run_gearopt("optimize " + bad + " --out " + (tmp.path / "bad").string(), out, tmp) == 2);
    CHECK_THAT(out, Contains("robust.samples = 1"));
}

TEST_CASE("optimize: the budget covers the search, the baseline and the certification are counted on top",
          "[app][cli][optimize][extreme]") {
    test::TempDir tmp;
    setenv("GEAROPT_CACHE_DIR", test::test_cache_dir().c_str(), 1);
    const std::string cfg = short_case_d(tmp, "budget = 300", "budget = 200");
    const std::string dir = (tmp.path / "run").string();
    std::string out;
    REQUIRE(test::run_gearopt("optimize " + cfg + " --out " + dir, out, tmp) == 0);
    const auto r = nlohmann::json::parse(test::read_file(dir + "/result.json"));
    const long long search = r["search_evaluations"], book = r["bookkeeping_evaluations"];
    CHECK(r["pipeline"]["budget"] == 200);
    CHECK(search <= 200);
    CHECK(book == 2);
    CHECK(r["exact_evaluations"].get<long long>() == search + book);
    // The pipeline's phases add up to the search.
    const auto& p = r["pipeline"];
    CHECK(p["ga_evaluations"].get<long long>() + p["cmaes_evaluations"].get<long long>() +
              p["basin_evaluations"].get<long long>() + p["polish_evaluations"].get<long long>() ==
          search);
    CHECK(r["basins"]["evaluations"] == p["basin_evaluations"]);
    CHECK_THAT(out, Contains("exact evaluations: " + std::to_string(search) + " in the search (budget 200) + 2"));
}
