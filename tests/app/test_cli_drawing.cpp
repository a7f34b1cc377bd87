// The issue-20 acceptance on the shipped drawing pair: a case file with only the drawing's inputs (teeth,
// module, pressure angle, shift, face width, bore, basic rack, centre distance, torque) runs geometry, ste,
// optimize and dynamics with the very figures of its fully spelled-out twin.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

using namespace gearopt;
using Catch::Matchers::Contains;
using test::edit;

namespace {
/// configs/drawing_23x47.toml with the inputs a drawing gives and nothing else (no [case], no material,
/// no relief), on a coarse mesh and short runs.
std::string minimal() {
    std::string t = test::read_file(test::source_path("configs/drawing_23x47.toml"));
    t = t.substr(t.find("[pair]"));
    t = t.substr(0, t.find("[relief]"));
    t = std::regex_replace(t, std::regex("material = \"steel\"\n"), "");
    return t +
           "[fem]\nrefinement = 0.5\n[contact]\npositions = 24\n[optimizer]\nbudget = 60\nsurrogate = \"off\"\n";  // pinned:
                                                                                                                   // auto
                                                                                                                   // rests
                                                                                                                   // on
                                                                                                                   // timing
}

std::string spelled_out() {
    std::string t = minimal();
    t = edit(t, "basic_rack = \"ISO 53 A\"\n",
             "hob_addendum_mm = 3.75\nhob_tip_radius_mm = 1.14\nouter_diameter_mm = 76.2\n"
             "youngs_modulus_MPa = 206000.0\npoisson_ratio = 0.3\n");
    t = edit(t, "basic_rack = \"ISO 53 A\"\n",
             "hob_addendum_mm = 3.75\nhob_tip_radius_mm = 1.14\nouter_diameter_mm = 146.4\n"
             "youngs_modulus_MPa = 206000.0\npoisson_ratio = 0.3\n");
    return t;
}

/// `j` without what differs between two runs of the same case: timings, paths, the notes on defaults.
nlohmann::json figures(nlohmann::json j) {
    static const std::regex drop("(_s$|_ms$|time|timing|seconds|config|notes|cached)");
    if (j.is_object()) {
        nlohmann::json out = nlohmann::json::object();
        for (auto& [k, v] : j.items())
            if (!std::regex_search(k, drop)) out[k] = figures(v);
        return out;
    }
    if (j.is_array())
        for (auto& v : j) v = figures(v);
    return j;
}
}  // namespace

TEST_CASE("a case with only the drawing inputs gives the figures of its spelled-out twin in every command",
          "[app][cli][drawing][input]") {
    setenv("GEAROPT_CACHE_DIR", test::test_cache_dir().c_str(), 1);
    test::TempDir tmp;
    const std::string drawn = tmp.write("drawn.toml", minimal()), full = tmp.write("full.toml", spelled_out());
    struct Run {
        const char* command;
        const char* args;
        const char* json;
        const char* figure;  ///< a key the comparison must hold
    };
    for (const Run r : {Run{"geometry", "", "geometry.json", "contact_ratio"}, Run{"ste", "", "ste.json", "ste"},
                        Run{"optimize", "--seed 2", "result.json", "ste_peak_to_peak_um"},
                        Run{"dynamics", "--steps 6", "dynamics.json", "sweeps"}}) {
        INFO(r.command);
        std::string out;
        const std::string a = (tmp.path / (std::string(r.command) + "-drawn")).string();
        const std::string b = (tmp.path / (std::string(r.command) + "-full")).string();
        REQUIRE(test::run_gearopt(std::string(r.command) + " " + drawn + " " + r.args + " --out " + a, out, tmp) == 0);
        if (std::string(r.command) == "geometry")
            CHECK_THAT(out, Catch::Matchers::Contains("not given in the case file") &&
                                Catch::Matchers::Contains("basic_rack = \"ISO 53 A\""));
        REQUIRE(test::run_gearopt(std::string(r.command) + " " + full + " " + r.args + " --out " + b, out, tmp) == 0);
        const auto ja = nlohmann::json::parse(test::read_file(a + "/" + r.json));
        const auto jb = nlohmann::json::parse(test::read_file(b + "/" + r.json));
        CHECK(figures(ja) == figures(jb));
        CHECK(figures(ja).contains(r.figure));
    }
}

namespace {
/// The shipped drawing pair with its relief (C_a = 8 um by magnitude alone), on a coarse mesh, short run.
std::string with_relief() {
    return test::read_file(test::source_path("configs/drawing_23x47.toml")) +
           "\n[fem]\nrefinement = 0.5\n[contact]\npositions = 24\n[optimizer]\nbudget = 80\nsurrogate = \"off\"\n";
}

std::vector<std::vector<std::string>> csv_rows(const std::string& path) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(test::read_file(path));
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> row;
        std::istringstream l(line);
        for (std::string cell; std::getline(l, cell, ',');) row.push_back(cell);
        if (!line.empty() && line.back() == ',') row.push_back("");
        rows.push_back(row);
    }
    return rows;
}
}  // namespace

TEST_CASE("optimize against the drawing relief, manufacturing tables, geometry --relief, reliability anywhere",
          "[app][cli][drawing]") {
    // The optimum measured against the drawing's relief, its manufacturing tables, geometry --relief of the
    // result, and reliability run from another folder than optimize.
    setenv("GEAROPT_CACHE_DIR", test::test_cache_dir().c_str(), 1);
    test::TempDir tmp;
    const auto cases = tmp.path / "cases", elsewhere = tmp.path / "elsewhere";
    std::filesystem::create_directories(cases);
    std::filesystem::create_directories(elsewhere);
    std::ofstream(cases / "d.toml") << with_relief();
    std::string out;
    // optimize run in the folder of the case, the case given relative to it.
    REQUIRE(test::run_gearopt_args({"optimize", "d.toml", "--seed", "1", "--out", "opt"}, out, tmp, cases) == 0);
    CHECK_THAT(out, Contains("case relief  optimized   reduction") && Contains("the case's relief:"));
    const std::string result = (cases / "opt" / "result.json").string();
    const auto r = nlohmann::json::parse(test::read_file(result));

    SECTION("the reference: the drawing's relief, evaluated as gearopt ste evaluates the case") {
        REQUIRE(test::run_gearopt_args({"ste", "d.toml", "--out", "ste"}, out, tmp, cases) == 0);
        const auto s = nlohmann::json::parse(test::read_file((cases / "ste" / "ste.json").string()));
        CHECK(r["reference"]["source"] == "config");
        const double ref = r["reference"]["peak_to_peak_um"].get<double>();
        CHECK(ref == Approx(s["ste"]["peak_to_peak_um"].get<double>()).epsilon(1e-12));
        CHECK(r["reference"]["objective"]["value"].get<double>() == ref);
        CHECK(r["reference"]["relief"]["pinion"]["tip_mag_um"].get<double>() == 8.0);
        CHECK(r["reduction_vs_reference_percent"].get<double>() ==
              Approx(100.0 * (1.0 - r["ste_peak_to_peak_um"].get<double>() / ref)).epsilon(1e-12));
        CHECK(r["baseline_peak_to_peak_um"].get<double>() > ref);  // the drawing's relief helps
    }
    SECTION("paths: absolute, and as given with the folder they were relative to") {
        CHECK(r["config"].get<std::string>() == (cases / "d.toml").string());
        CHECK(r["config_as_given"] == "d.toml");
        CHECK(r["working_directory"].get<std::string>() == cases.string());
    }
    SECTION("the manufacturing tables: relief against diameter with its band, d_Nf to d_a") {
        for (const char* gear : {"pinion", "gear"}) {
            INFO(gear);
            const auto rows = csv_rows((cases / "opt" / (std::string("modification_") + gear + ".csv")).string());
            REQUIRE(rows.size() > 100);
            CHECK(rows[0] == std::vector<std::string>{"point", "diameter_mm", "roll_angle_deg",
                                                      "length_on_line_of_action_mm", "roll_length_mm", "relief_um",
                                                      "relief_min_um", "relief_max_um"});
            CHECK(rows[1][0] == "d_Nf (SAP)");
            CHECK(rows.back()[0] == "d_a (tip)");
            // At the tip: the optimum's C_a, band ± tol_mag_um = 1 (the reliability default).
            const double tip = std::stod(rows.back()[5]);
            CHECK(tip == Approx(r["relief"][gear]["tip_mag_um"].get<double>()).margin(1e-9));
            CHECK(std::stod(rows.back()[7]) - tip == Approx(1.0).epsilon(1e-9));
            CHECK(std::stod(rows.back()[1]) == Approx(2 * r["geometry"][gear]["tip_radius_mm"].get<double>()));
            CHECK(std::filesystem::exists(cases / "opt" / (std::string("modification_") + gear + ".svg")));
        }
    }
    SECTION("geometry --relief result.json shows the optimum, with the same tables") {
        REQUIRE(test::run_gearopt_args({"geometry", "d.toml", "--relief", "opt/result.json", "--out", "geo"}, out, tmp,
                                       cases) == 0);
        const auto g = nlohmann::json::parse(test::read_file((cases / "geo" / "geometry.json").string()));
        // The same relief: the result's starts come back through degrees (deg -> rad -> deg), so equal to a few
        // ulps, not bit for bit.
        CHECK(g["relief"]["type"] == r["relief"]["type"]);
        for (const char* gear : {"pinion", "gear"})
            for (const auto& [key, value] : r["relief"][gear].items()) {
                INFO(gear << "." << key);
                CHECK(g["relief"][gear][key].get<double>() == Approx(value.get<double>()).epsilon(1e-13).margin(1e-13));
            }
        // The same tables: the result's starts come back through degrees, so equal to a few ulps.
        for (const char* gear : {"pinion", "gear"}) {
            const std::string name = std::string("modification_") + gear + ".csv";
            const auto a = csv_rows((cases / "geo" / name).string()), b = csv_rows((cases / "opt" / name).string());
            REQUIRE(a.size() == b.size());
            for (std::size_t i = 1; i < a.size(); ++i) {
                CHECK(a[i][0] == b[i][0]);
                for (std::size_t c = 1; c < a[i].size(); ++c)
                    CHECK(std::stod(a[i][c]) == Approx(std::stod(b[i][c])).margin(1e-9));
            }
        }
        // The K-chart marks the start diameter of each relief the optimum has (and of no other).
        for (const char* gear : {"pinion", "gear"}) {
            const std::string gp =
                test::read_file((cases / "geo" / (std::string("modification_") + gear + ".gp")).string());
            INFO(gear);
            CHECK((gp.find("d_{Ca}") != std::string::npos) == (r["relief"][gear]["tip_mag_um"].get<double>() > 0));
            CHECK((gp.find("d_{Cf}") != std::string::npos) == (r["relief"][gear]["root_mag_um"].get<double>() > 0));
        }
        // The case's own relief notes are gone with it.
        for (const auto& n : g["notes"]) CHECK(n.get<std::string>().rfind("relief.", 0) != 0);
    }
    SECTION("reliability from another folder follows the absolute path the result records") {
        REQUIRE(test::run_gearopt_args({"reliability", result, "--samples", "4", "--out", "rel"}, out, tmp,
                                       elsewhere) == 0);
        const auto j = nlohmann::json::parse(test::read_file((elsewhere / "rel" / "reliability.json").string()));
        CHECK(j["config"].get<std::string>() == (cases / "d.toml").string());
    }
    SECTION("a path the result records that leads nowhere: the message says it came from the result") {
        nlohmann::json old = r;
        old.erase("working_directory");
        old["config"] = "d.toml";  // as results stored it before: relative to where optimize ran
        const std::string old_path = (elsewhere / "old.json").string();
        std::ofstream(old_path) << old.dump();
        CHECK(test::run_gearopt_args({"reliability", old_path, "--samples", "4", "--out", "rel2"}, out, tmp,
                                     elsewhere) == 2);
        CHECK_THAT(out, Contains("old.json: config = \"d.toml\" violates the rule: the case file the result records "
                                 "must exist") &&
                            Contains("relative to the folder gearopt optimize ran in") && Contains("give --config"));
        // With the folder recorded, the relative path is found from anywhere.
        old["working_directory"] = cases.string();
        std::ofstream(old_path) << old.dump();
        CHECK(test::run_gearopt_args({"reliability", old_path, "--samples", "4", "--out", "rel3"}, out, tmp,
                                     elsewhere) == 0);
        // A case file that changed since: the error is the case's, introduced by where its path came from.
        std::ofstream(cases / "d.toml") << with_relief() + "\n[polish]\ncolour = 1\n";
        CHECK(test::run_gearopt_args({"reliability", result, "--samples", "4", "--out", "rel4"}, out, tmp, elsewhere) ==
              2);
        CHECK_THAT(out, Contains("result.json: config = \"" + (cases / "d.toml").string() +
                                 "\" is the case file recorded in the result") &&
                            Contains("polish.colour = 1"));
    }
}

TEST_CASE("an ISO 53 profile D pair runs through ste", "[app][cli][drawing][extreme]") {
    // The deepest ISO 53 dedendum, h_fP = 1.40 m: a root land of 0.003 m, meshed as the tail of the fillet.
    setenv("GEAROPT_CACHE_DIR", test::test_cache_dir().c_str(), 1);
    test::TempDir tmp;
    const std::string cfg = tmp.write("d.toml", std::regex_replace(minimal(), std::regex("ISO 53 A"), "ISO 53 D"));
    std::string out;
    REQUIRE(test::run_gearopt("ste " + cfg + " --out " + (tmp.path / "ste").string(), out, tmp) == 0);
    const auto s = nlohmann::json::parse(test::read_file((tmp.path / "ste" / "ste.json").string()));
    CHECK(s["geometry"]["pinion"]["hob_addendum_mm"].get<double>() == 4.2);
    CHECK(s["ste"]["peak_to_peak_um"].get<double>() > 0);
}
