// Serialisation of the geometry and STE stages: the printed calculation sheet, the STE tables and report.
// Their JSON (geometry.json, ste.json, the relief object) is built in src/io/json_reports.hpp, private to
// io/ and app/, so that no public header includes nlohmann-json.
#pragma once

#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/relief.hpp>

#include <string>
#include <vector>

namespace gearopt::io {

/// Relief lengths on the line of action and start diameters of both flanks (the rows printed beside the
/// roll angles of the paper's Table 5).
std::string relief_units_table(const ReliefDesign& d, const PairGeometry& g);

/// The human-readable calculation sheet.
std::string calculation_sheet(const PairGeometry& g, const ReliefDesign& d, const std::string& title);

}  // namespace gearopt::io

#include <gearopt/contact/ltca.hpp>
#include <gearopt/contact/ste_run.hpp>
#include <gearopt/io/plot.hpp>

namespace gearopt::io {

/// ste.json as written: the evaluation, its summary, the tooth-pair stiffness, `config` (the case file
/// read) and the geometry's warnings (built by to_json in src/io/json_reports.hpp).
std::string ste_json_text(const contact::SteRunSummary& s, const std::string& config);

/// The per-position table of ste.csv.
std::string ste_csv(const contact::MeshModel& model, const contact::SteEvaluation& e);

/// The located curve points of ste_curve_points.csv (pinion roll angle, STE, kind).
std::string ste_curve_points_csv(const contact::MeshModel& model, const contact::SteEvaluation& e);

/// The STE curve as plotted: the samples and the located curve points in order of the pinion roll angle
/// [deg, µm]; a jump at a profile end shows as a vertical step.
struct SteCurve {
    std::vector<double> roll_deg, ste_um;
};
SteCurve ste_curve(const contact::MeshModel& model, const contact::SteEvaluation& e);

/// The printed STE report.
std::string ste_report(const contact::SteRunSummary& s);

/// The plots of `gearopt ste`: the STE curve with its samples and located points, the load sharing of
/// every pair, the STE spectrum.
PlotSpec ste_plot(const contact::SteRunSummary& s);
PlotSpec load_sharing_plot(const contact::SteRunSummary& s);
PlotSpec ste_spectrum_plot(const contact::SteRunSummary& s);

}  // namespace gearopt::io
