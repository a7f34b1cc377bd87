// Outputs of `gearopt harris` from its summary (contact/harris.hpp): harris.json, harris.csv, the Harris
// plot and the printed table. The JSON is built by to_json in src/io/json_reports.hpp (nlohmann stays out
// of public headers) and handed out as text.
#pragma once

#include <gearopt/contact/harris.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/html_report.hpp>
#include <gearopt/io/plot.hpp>

#include <string>

namespace gearopt::io {

/// harris.json as written: design_torque_Nmm, the geometry, per design the arrays of torque_Nmm,
/// peak_to_peak_um, mean_um, harmonic_objective_um, harmonics_um and where its peak-to-peak is smallest
/// and largest; `config` (the case file read), the geometry's warnings, the positions and the timing
/// (`total_s`: the command's wall time).
std::string harris_json_text(const contact::HarrisSummary& s, const std::string& config, double total_s);

/// harris.csv: one row per design and level, units in the column names.
std::string harris_csv(const contact::HarrisSummary& s);

/// Peak-to-peak against torque [N m], one line per design, the design torque marked.
PlotSpec harris_plot(const contact::HarrisSummary& s, const std::string& context = "");

/// The Harris-map section (plot harris.svg in `dir` and the tables); also part of the optimize report.
std::vector<HtmlSection> harris_html_sections(const contact::HarrisSummary& s, const std::filesystem::path& dir);
/// report.html of `gearopt harris`.
HtmlReport harris_html_report(const contact::HarrisSummary& s, const CaseConfig& config,
                              const std::filesystem::path& dir, const std::string& command_line);

/// The printed table: peak-to-peak of every design at every level, then each design's minimum and maximum.
std::string harris_table(const contact::HarrisSummary& s);

}  // namespace gearopt::io
