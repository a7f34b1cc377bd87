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

namespace gearopt::io {

/// Timing of an STE run.
struct SteTiming {
    double compliance_s = 0;
    bool compliance_cached = false;
    double evaluation_ms = 0;  ///< median of repeated complete evaluations
    int evaluation_repeats = 0;
};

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
std::string ste_report(const contact::MeshModel& model, const contact::SteSummary& s, const SteTiming& t);

}  // namespace gearopt::io
