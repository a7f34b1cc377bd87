// The JSON outputs of the library (geometry.json, ste.json, harris.json, dynamics.json, reliability.json,
// result.json of optimize; bench.json is src/bench/report_json.cpp) and the reader of result.json files.
//
// Private to the io/ and app/ layers (and the tests): nlohmann-json is a heavy header, so no public header
// under include/ includes it. src/app/ and tests/ reach this file through their include path
// ${PROJECT_SOURCE_DIR}/src as "io/json_reports.hpp".
#pragma once

#include <gearopt/contact/ltca.hpp>
#include <gearopt/contact/ste_run.hpp>
#include <gearopt/contact/stiffness.hpp>
#include <gearopt/design/gear_optimize.hpp>
#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/relief.hpp>
#include <gearopt/geometry/run.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/dynamics_report.hpp>
#include <gearopt/io/harris_report.hpp>
#include <gearopt/io/optimize_report.hpp>
#include <gearopt/io/reliability_report.hpp>
#include <gearopt/io/report.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace gearopt::io {

/// The geometry object of geometry.json / ste.json (contract "geometry").
nlohmann::json geometry_json(const PairGeometry& g);

/// geometry.json: the geometry object, the relief object and `config` (the case file read).
nlohmann::json to_json(const GeometrySummary& s, const std::string& config);

/// Relief design as JSON (roll angles in degrees, root_end_roll_deg = start of active profile).
nlohmann::json relief_json(const ReliefDesign& d, const PairGeometry& g);

/// Parses a JSON file (a result.json); a missing file or bad JSON is an InputError naming the file.
nlohmann::json read_json_file(const std::string& path);

/// ste.json (contract "ste"): the run, `config` (the case file read) and the geometry's warnings.
nlohmann::json to_json(const contact::SteRunSummary& s, const std::string& config);

/// The tooth-pair stiffness block of ste.json; `model` is empty where the separation does not apply, with
/// `note` (written as model_note) saying why.
nlohmann::json stiffness_json(const std::optional<contact::ToothPairStiffness>& model, const contact::IsoStiffness& iso,
                              const std::string& note = "");

/// harris.json (see io/harris_report.hpp); `total_s`: the command's wall time.
nlohmann::json to_json(const contact::HarrisSummary& s, const std::string& config, double total_s);

/// dynamics.json (contract "dynamics"; see io/dynamics_report.hpp); `total_s`: the command's wall time.
nlohmann::json to_json(const dyn::DynamicsSummary& s, const std::string& config, double total_s);

/// reliability.json of `gearopt reliability`: the inputs' paths, every figure of the summary, the nominal
/// relief (relief_json on the input's pair) and the geometry's warnings.
nlohmann::json reliability_json(const reliability::ReliabilitySummary& s, const ReliabilityInput& input);

/// result.json of gearopt optimize (contract "optimize").
/// The basin report of a pipeline run (the "basins" object of result.json).
nlohmann::json basin_report_json(const opt::BasinSearchResult& b);

nlohmann::json optimize_result_json(const design::GearOptimizeSummary& s, const design::GearOptimizeOptions& o,
                                    const OptimizeRunFacts& f, const Case& cs);

}  // namespace gearopt::io
