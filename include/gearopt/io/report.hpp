// Serialisation of the geometry stage: geometry.json content and the printed calculation sheet.
#pragma once

#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/relief.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace gearopt::io {

/// The geometry object of geometry.json / ste.json (contract "geometry").
nlohmann::json geometry_json(const PairGeometry& g);

/// Relief design as JSON (roll angles in degrees, root_end_roll_deg = start of active profile).
nlohmann::json relief_json(const ReliefDesign& d, const PairGeometry& g);

/// The human-readable calculation sheet.
std::string calculation_sheet(const PairGeometry& g, const ReliefDesign& d, const std::string& title);

}  // namespace gearopt::io
