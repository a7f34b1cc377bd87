// The JSON outputs of the library (geometry.json, ste.json, harris.json, dynamics.json, reliability.json,
// the relief and geometry objects of result.json) and the reader of result.json files.
//
// Private to the io/ and app/ layers (and the tests): nlohmann-json is a heavy header, so no public header
// under include/ includes it. src/app/ and tests/ reach this file through their include path
// ${PROJECT_SOURCE_DIR}/src as "io/json_reports.hpp".
#pragma once

#include <gearopt/contact/ltca.hpp>
#include <gearopt/contact/stiffness.hpp>
#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/relief.hpp>
#include <gearopt/io/dynamics_report.hpp>
#include <gearopt/io/harris_report.hpp>
#include <gearopt/io/reliability_report.hpp>
#include <gearopt/io/report.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace gearopt::io {

/// The geometry object of geometry.json / ste.json (contract "geometry").
nlohmann::json geometry_json(const PairGeometry& g);

/// Relief design as JSON (roll angles in degrees, root_end_roll_deg = start of active profile).
nlohmann::json relief_json(const ReliefDesign& d, const PairGeometry& g);

/// Parses a JSON file (a result.json); a missing file or bad JSON is an InputError naming the file.
nlohmann::json read_json_file(const std::string& path);

/// ste.json (contract "ste").
nlohmann::json ste_json(const contact::MeshModel& model, const ReliefDesign& relief, double torque_Nmm,
                        const contact::SteEvaluation& e, const contact::SteSummary& s, const SteTiming& t);

/// The tooth-pair stiffness block of ste.json; `model` is empty at zero torque (nothing carries load).
nlohmann::json stiffness_json(const std::optional<contact::ToothPairStiffness>& model, const contact::IsoStiffness& iso);

/// harris.json: design_torque_Nmm, the levels and per design the arrays of torque_Nmm, peak_to_peak_um,
/// mean_um, harmonic_objective_um, harmonics_um and where its peak-to-peak is smallest and largest.
nlohmann::json harris_json(const std::vector<HarrisDesign>& designs, const PairGeometry& g, double design_torque_Nmm);

/// dynamics.json (contract "dynamics").
nlohmann::json dynamics_json(const std::vector<DesignDynamics>& designs, const PairGeometry& g,
                             const DynamicsSettings& s);

/// reliability.json of `gearopt reliability`: the inputs' paths, every figure of the summary, the nominal
/// relief (relief_json on the input's pair) and the geometry's warnings.
nlohmann::json reliability_json(const reliability::ReliabilitySummary& s, const ReliabilityInput& input);

}  // namespace gearopt::io
