// Outputs of `gearopt geometry` from its summary (geometry/run.hpp): geometry.json, profile.csv,
// kchart.csv and the plots. The printed sheet is io::calculation_sheet (io/report.hpp); the JSON is built
// by to_json in src/io/json_reports.hpp (nlohmann stays out of public headers) and handed out as text.
#pragma once

#include <gearopt/geometry/relief.hpp>
#include <gearopt/geometry/run.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/html_report.hpp>
#include <gearopt/io/plot.hpp>

#include <string>
#include <vector>

namespace gearopt::io {

/// geometry.json as written: the geometry object, the relief object and `config` (the case file read).
std::string geometry_json_text(const GeometrySummary& s, const std::string& config);

/// profile.csv: both tooth outlines, one row per point.
std::string profile_csv(const GeometrySummary& s);

/// kchart.csv: the deviation from the involute of both gears against roll angle and diameter.
std::string kchart_csv(const GeometrySummary& s);

/// The K-chart plot (deviation from the involute against roll angle, pinion and gear) of `points`.
PlotSpec kchart_plot(const std::vector<KChartPoint>& points, std::string title);

/// The teeth in mesh at the operating pitch point (pinion blue, gear red, the pitch point marked).
PlotSpec mesh_plot(const GeometrySummary& s);

/// report.html of `gearopt geometry`: the calculation sheet, the relief in drawing units, the K-charts and
/// the teeth in mesh (the SVGs in `dir`).
HtmlReport geometry_html_report(const GeometrySummary& s, const CaseConfig& config, const std::filesystem::path& dir,
                                const std::string& command_line);

}  // namespace gearopt::io
