// report.html of `gearopt bench`: a basic page from the run's own outputs (the console tables, the
// break-even paragraph and the two plots), built with io::HtmlReport like every other command's report.
// The command writes it with
//   io::write_html_report(out.file("report.html"), bench::bench_html_report(r, facts, tables, out.staging_path(),
//                                                                           command_line()));
#pragma once

#include <gearopt/bench/benchmark.hpp>
#include <gearopt/bench/report.hpp>
#include <gearopt/io/html_report.hpp>

#include <filesystem>
#include <string>

namespace gearopt::bench {

/// The page: the run's facts, the error plots (error_vs_evaluations.svg, error_vs_seconds.svg in `dir`), the
/// console tables, the break-even paragraph, the skipped methods and the files.
io::HtmlReport bench_html_report(const BenchSummary& s, const BenchFacts& facts, const BenchTables& tables,
                                 const std::filesystem::path& dir, const std::string& command_line);

/// The page of a panel run: the data profiles (profile_vs_evaluations.svg, profile_vs_seconds.svg in `dir`),
/// the per-pair table and the profile tables; each pair's own page is pairs/NAME/report.html.
io::HtmlReport bench_panel_html_report(const std::vector<std::string>& pairs, const std::string& pair_table,
                                       const PanelTables& tables, const std::string& best_known_source, double wall_s,
                                       const std::filesystem::path& dir, const std::string& command_line);

}  // namespace gearopt::bench
