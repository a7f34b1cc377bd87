// report.html of gearopt bench (the hook the command calls): the run's two plots embedded, its tables.
#include <catch2/catch.hpp>

#include <gearopt/bench/benchmark.hpp>
#include <gearopt/bench/html_report.hpp>
#include <gearopt/bench/report.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/optimize/test_problems.hpp>

#include "support/test_support.hpp"

using Catch::Matchers::Contains;
namespace bench = gearopt::bench;
namespace io = gearopt::io;
namespace test = gearopt::test;

TEST_CASE("bench: report.html embeds both error plots and the console tables", "[optimize][bench][report]") {
    const gearopt::opt::Branin p;
    bench::BenchOptions o;
    o.methods = {"random-search", "nlopt-direct-l"};
    o.seeds = 2;
    o.budget = 100;
    o.report_evaluations = {50, 100};
    const bench::BenchSummary s = bench::run_benchmark(p, p, o);
    test::TempDir tmp;
    io::OutputDir out = io::OutputDir::create((tmp.path / "bench").string(), "bench");
    bench::write_bench_plots(out.staging_path(), s);
    const bench::BenchTables tables = bench::bench_tables(s);
    const bench::BenchFacts facts{"branin.toml", "branin", 0.0, 1, 2, 0.0, 1.0, {}, {}};
    io::write_html_report(out.file("report.html"),
                          bench::bench_html_report(s, facts, tables, out.staging_path(), "gearopt bench x"));
    const auto dir = out.commit();
    const std::string html = test::read_file((dir / "report.html").string());
    std::size_t images = 0;
    for (std::size_t at = html.find("data:image/svg+xml;base64,"); at != std::string::npos;
         at = html.find("data:image/svg+xml;base64,", at + 1))
        ++images;
    CHECK(images == 2);
    CHECK_THAT(html, Contains("random-search") && Contains("nlopt-direct-l") && Contains("gearopt bench x"));
    CHECK(html.find("was not drawn") == std::string::npos);
}
