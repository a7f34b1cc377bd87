// The report page and the plot axes: text escaped, SVG embedded intact, a missing plot said so, numbers
// right-aligned; log-axis tics at round values with enough of them, linear tics at 1, 2, 5 steps.
#include <catch2/catch.hpp>

#include <gearopt/io/html_report.hpp>
#include <gearopt/io/plot.hpp>

#include "support/test_support.hpp"

#include <cmath>

using namespace gearopt;
using Catch::Matchers::Contains;

TEST_CASE("report.html escapes every text and embeds the SVG as a data URI", "[io][report][exact]") {
    test::TempDir tmp;
    const std::string svg = "<svg viewBox=\"0 0 640 480\"><text>svgtext42</text></svg>\n";
    tmp.write("p.svg", svg);
    io::HtmlReport r;
    r.title = "T <b>&";
    r.facts = {{"command", "gearopt ste 'my case.toml'"}};
    r.warnings = {"w > 1"};
    io::HtmlTable t{"cap", {"design", "p-p"}, {{"result_1.json <x>", "1.4498 µm"}, {"n", "never"}}};
    r.sections = {{"S & s",
                   {io::HtmlBlock::paragraph("x < y"), io::HtmlBlock::table_of(t),
                    io::HtmlBlock::figure(tmp.path / "p.svg", "cap \"q\""),
                    io::HtmlBlock::figure(tmp.path / "missing.svg", "gone")}}};
    const std::string html = io::html_report_text(r);
    CHECK_THAT(html, Contains("<h1>T &lt;b&gt;&amp;</h1>"));
    CHECK_THAT(html, Contains("gearopt ste &#39;my case.toml&#39;"));
    CHECK_THAT(html, Contains("warning: w &gt; 1"));
    CHECK_THAT(html, Contains("<td>result_1.json &lt;x&gt;</td><td class=\"num\">1.4498 µm</td>"));
    CHECK_THAT(html, Contains("<td>n</td><td>never</td>"));
    CHECK_THAT(html, Contains("x &lt; y"));
    CHECK_THAT(html, Contains("alt=\"cap &quot;q&quot;\" width=\"640\" height=\"480\""));
    // base64 of the file (62 bytes: one '=' of padding)
    CHECK_THAT(
        html,
        Contains("src=\"data:image/"
                 "svg+xml;base64,PHN2ZyB2aWV3Qm94PSIwIDAgNjQwIDQ4MCI+PHRleHQ+c3ZndGV4dDQyPC90ZXh0Pjwvc3ZnPgo=\""));
    CHECK_THAT(html, Contains("missing.svg was not drawn"));
    CHECK(html.find("<script") == std::string::npos);
    CHECK(html.find("svgtext42") == std::string::npos);  // only inside the encoded SVG
}

namespace {
bool same(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::abs(a[i] - b[i]) > 1e-12 * std::abs(b[i])) return false;
    return true;
}
}  // namespace

TEST_CASE("log-axis tics at round values, enough of them, and linear tics at 1, 2, 5 steps", "[io][plot][exact]") {
    // The convergence plot of case D spans 1.4 to 11.3 um: 1.5, 2, 3, 5, 7, 10, not 1 and 10 alone.
    CHECK(same(io::log_tics(1.4, 11.5), {1.5, 2, 3, 5, 7, 10}));
    CHECK(same(io::log_tics(0.01, 20), {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20}));
    CHECK(same(io::log_tics(1e-4, 1e3), {1e-4, 1e-3, 1e-2, 1e-1, 1, 10, 100, 1000}));
    CHECK(same(io::log_tics(1.1, 1.3), {1.1, 1.3}));  // nothing round inside: the ends
    CHECK(io::log_tics(-1, 3).empty());
    CHECK(same(io::linear_tics(3033, 25273), {5000, 10000, 15000, 20000, 25000}));
    CHECK(same(io::linear_tics(-1.5, 2.5, 4), {-1, 0, 1, 2}));
    CHECK(io::linear_tics(2, 1).empty());
}

TEST_CASE("a plot's legends are literal and its units are written as such", "[io][plot]") {
    test::TempDir tmp;
    io::PlotSpec p{
        io::plot_title("STE", "case_d.toml — T = 470 N·m"), "x", "STE [µm]", {}, false, false, true, "", 400, 300};
    p.series.push_back({"runs/result_1.json", {1, 2, 3}, {1.4, 5, 11.3}});
    p.series.push_back({"k_j", {1, 2}, {2, 3}, "lines", {}, true});
    io::write_plot(tmp.path / "p", p);
    const std::string gp = test::read_file((tmp.path / "p.gp").string());
    CHECK_THAT(gp, Contains("set encoding utf8"));
    CHECK_THAT(gp, Contains("set title \"STE\\ncase_d.toml — T = 470 N·m\" noenhanced"));
    CHECK_THAT(gp, Contains("title \"runs/result_1.json\" noenhanced"));
    CHECK_THAT(gp, Contains("title \"k_j\"\n"));  // enhanced on request
    CHECK_THAT(gp, Contains("set ytics (\"1.5\" 1.5, \"2\" 2, \"3\" 3, \"5\" 5, \"7\" 7, \"10\" 10)"));
}
