// report.html of every command, end to end on a coarse FE mesh: one self-contained page (no script, no
// external resource), every figure the run's own SVG embedded byte for byte, the sections of the command.
// (scripts/check_report.sh renders the page of case D in headless Chromium and checks the screenshot.)
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <filesystem>
#include <map>
#include <regex>

using namespace gearopt;
using Catch::Matchers::Contains;

namespace {

std::string base64_decode(const std::string& in) {
    static const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    unsigned v = 0;
    int bits = 0;
    for (char ch : in) {
        if (ch == '=') break;
        const auto d = digits.find(ch);
        REQUIRE(d != std::string::npos);
        v = (v << 6) | static_cast<unsigned>(d);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out += static_cast<char>((v >> bits) & 0xff);
        }
    }
    return out;
}

/// Checks the page of `dir` and returns the file names of its figures, in order: each embedded image is one
/// of the folder's SVG files, byte for byte; nothing loads from outside the page.
std::vector<std::string> check_page(const std::string& dir) {
    const std::string html = test::read_file(dir + "/report.html");
    CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
    CHECK_THAT(html, Contains("</html>"));
    CHECK(html.find("<script") == std::string::npos);
    CHECK(html.find("<link") == std::string::npos);
    CHECK(html.find("was not drawn") == std::string::npos);  // gnuplot is installed where the tests run
    // The only src/href values: embedded images and the page's own anchors.
    std::map<std::string, std::string> svgs;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().extension() == ".svg") svgs[test::read_file(e.path().string())] = e.path().filename().string();
    std::vector<std::string> figures;
    for (const std::string attr : {"src=\"", "href=\""})
        for (std::size_t at = html.find(attr); at != std::string::npos; at = html.find(attr, at + 1)) {
            const std::size_t begin = at + attr.size(), end = html.find('"', begin);
            REQUIRE(end != std::string::npos);
            const std::string v = html.substr(begin, end - begin);
            const std::string data = "data:image/svg+xml;base64,";
            INFO(v.substr(0, 40));
            if (attr == "href=\"") {
                CHECK(v.rfind("#s", 0) == 0);
                continue;
            }
            REQUIRE(v.rfind(data, 0) == 0);
            const auto found = svgs.find(base64_decode(v.substr(data.size())));
            REQUIRE(found != svgs.end());
            figures.push_back(found->second);
        }
    return figures;
}

}  // namespace

TEST_CASE("optimize writes report.html with every plot of the run and of its checks embedded",
          "[app][cli][optimize][report]") {
    test::TempDir tmp;
    std::string t = test::read_file(test::source_path("configs/paper_case_d.toml"));
    t = std::regex_replace(t, std::regex("budget = 1000"), "budget = 150");
    const std::string cfg = tmp.write("case_d.toml", t + "\n[fem]\nrefinement = 0.5\n[dynamics]\nsteps = 20\n");
    setenv("GEAROPT_CACHE_DIR", test::test_cache_dir().c_str(), 1);
    std::string out;
    const std::string dir = (tmp.path / "opt").string();
    REQUIRE(test::run_gearopt("optimize " + cfg + " --reliability --harris --dynamics --out " + dir, out, tmp) == 0);
    CHECK_THAT(out, Contains("report.html"));
    const std::vector<std::string> figures = check_page(dir);
    const std::vector<std::string> expected{"ste_before_after.svg",
                                            "ste_before_after_mean_removed.svg",
                                            "harmonics_before_after.svg",
                                            "modification_pinion.svg",
                                            "modification_gear.svg",
                                            "kchart.svg",
                                            "convergence.svg",
                                            "histogram.svg",
                                            "bands.svg",
                                            "sensitivity.svg",
                                            "harris.svg",
                                            "amplitude_frequency.svg",
                                            "mesh_stiffness.svg",
                                            "stiffness_spectrum.svg"};
    CHECK(figures == expected);
    const std::string html = test::read_file(dir + "/report.html");
    for (const char* section : {"The optimum in drawing units", "STE before and after", "Harmonics before and after",
                                "K-charts of the optimum", "Convergence and search", "Reliability under manufacturing",
                                "Harris map", "Dynamic check", "Gear pair", "Files of this run"})
        CHECK_THAT(html, Contains(section));
    CHECK_THAT(html, Contains("L_Ca") && Contains("d_Cf") && Contains("µm"));
    // The plots speak µm, name their case and torque, and take legends literally.
    const std::string gp = test::read_file(dir + "/ste_before_after.gp");
    CHECK_THAT(gp, Contains("[µm]") && Contains("T = 470 N·m") && Contains("noenhanced"));
    CHECK(gp.find("[um]") == std::string::npos);
    CHECK_THAT(test::read_file(dir + "/amplitude_frequency.gp"), Contains("set link x2") && Contains(" rpm\\n"));

    // Without the checks: only the optimizer's own figures.
    const std::string plain = (tmp.path / "plain").string();
    REQUIRE(test::run_gearopt("optimize " + cfg + " --out " + plain, out, tmp) == 0);
    CHECK(check_page(plain).size() == 7);
}

TEST_CASE("ste, geometry, harris, reliability and dynamics write their report.html", "[app][cli][report]") {
    test::TempDir tmp;
    const std::string cfg = test::cheap_config(tmp, "[dynamics]\nsteps = 20\n[optimizer]\nbudget = 100\n");
    std::string out;
    auto run = [&](const std::string& name, const std::string& args) {
        const std::string dir = (tmp.path / name).string();
        INFO(args);
        REQUIRE(test::run_gearopt(args + " --out " + dir, out, tmp) == 0);
        return check_page(dir);
    };
    CHECK(run("ste", "ste " + cfg) == std::vector<std::string>{"ste.svg", "load_sharing.svg", "spectrum.svg"});
    CHECK(run("geometry", "geometry " + cfg) ==
          std::vector<std::string>{"modification_pinion.svg", "modification_gear.svg", "kchart.svg", "mesh.svg"});
    CHECK(run("harris", "harris " + cfg + " --steps 4") == std::vector<std::string>{"harris.svg"});
    CHECK(run("dynamics", "dynamics " + cfg) ==
          std::vector<std::string>{"amplitude_frequency.svg", "mesh_stiffness.svg", "stiffness_spectrum.svg"});
    // A short optimisation gives the result.json the reliability study starts from.
    const std::string opt = (tmp.path / "opt").string();
    REQUIRE(test::run_gearopt("optimize " + cfg + " --out " + opt, out, tmp) == 0);
    CHECK(run("reliability", "reliability " + opt + "/result.json --samples 8") ==
          std::vector<std::string>{"histogram.svg", "bands.svg", "sensitivity.svg"});
}
