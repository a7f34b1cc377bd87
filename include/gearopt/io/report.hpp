// Serialisation of the geometry stage: geometry.json content and the printed calculation sheet.
#pragma once

#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/relief.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace gearopt::io {

/// The geometry object of geometry.json / ste.json (contract "geometry").
nlohmann::json geometry_json(const PairGeometry& g);

/// Relief design as JSON (roll angles in degrees, root_end_roll_deg = start of active profile).
nlohmann::json relief_json(const ReliefDesign& d, const PairGeometry& g);

/// Parses a JSON file (a result.json); a missing file or bad JSON is an InputError naming the file.
nlohmann::json read_json_file(const std::string& path);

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

/// ste.json (contract "ste").
nlohmann::json ste_json(const contact::MeshModel& model, const ReliefDesign& relief, double torque_Nmm,
                        const contact::SteEvaluation& e, const contact::SteSummary& s, const SteTiming& t);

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
