// Outputs of `gearopt harris`: harris.csv, the Harris plot and the printed table (harris.json: harris_json in
// src/io/json_reports.hpp).
#pragma once

#include <gearopt/contact/load_range.hpp>
#include <gearopt/geometry/gear.hpp>
#include <gearopt/io/plot.hpp>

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

/// harris.csv: one row per design and level, units in the column names.
std::string harris_csv(const std::vector<HarrisDesign>& designs, double design_torque_Nmm);

/// Peak-to-peak against torque [N m], one line per design, the design torque marked.
PlotSpec harris_plot(const std::vector<HarrisDesign>& designs, double design_torque_Nmm);

/// The printed table: peak-to-peak of every design at every level, then each design's minimum and maximum.
std::string harris_table(const std::vector<HarrisDesign>& designs, double design_torque_Nmm);

}  // namespace gearopt::io
