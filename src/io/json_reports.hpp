// The JSON outputs of the library (geometry.json, ste.json, harris.json, dynamics.json, result.json of
// optimize, bench.json) and the reader of result.json files.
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
#include <gearopt/io/bench_report.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/optimize_report.hpp>
#include <gearopt/io/report.hpp>
#include <gearopt/optimize/benchmark.hpp>
#include <gearopt/optimize/gear_optimize.hpp>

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

/// result.json of gearopt optimize (contract "optimize").
nlohmann::json optimize_result_json(const opt::GearOptimizeSummary& s, const opt::GearOptimizeOptions& o,
                                    const OptimizeRunFacts& f, const Case& cs);

/// bench.json of gearopt bench.
nlohmann::json bench_json(const opt::BenchSummary& s, const BenchFacts& f);

}  // namespace gearopt::io
