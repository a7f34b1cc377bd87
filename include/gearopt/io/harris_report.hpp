// Outputs of `gearopt harris`: harris.json, harris.csv, the Harris plot and the printed table.
#pragma once

#include <gearopt/contact/load_range.hpp>
#include <gearopt/geometry/gear.hpp>
#include <gearopt/io/plot.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace gearopt::io {

/// One line of the Harris map.
struct HarrisDesign {
    std::string name;    ///< "unmodified" for the first
    std::string source;  ///< where the relief came from
    ReliefDesign relief;
    std::vector<contact::LoadLevel> levels;
};

/// harris.json: design_torque_Nmm, the levels and per design the arrays of torque_Nmm, peak_to_peak_um,
/// mean_um, harmonic_objective_um, harmonics_um and where its peak-to-peak is smallest and largest.
nlohmann::json harris_json(const std::vector<HarrisDesign>& designs, const PairGeometry& g, double design_torque_Nmm);

/// harris.csv: one row per design and level, units in the column names.
std::string harris_csv(const std::vector<HarrisDesign>& designs, double design_torque_Nmm);

/// Peak-to-peak against torque [N m], one line per design, the design torque marked.
PlotSpec harris_plot(const std::vector<HarrisDesign>& designs, double design_torque_Nmm);

/// The printed table: peak-to-peak of every design at every level, then each design's minimum and maximum.
std::string harris_table(const std::vector<HarrisDesign>& designs, double design_torque_Nmm);

}  // namespace gearopt::io
