// Sampled outline of one tooth (root land, trochoidal fillet, involute with relief, tip land), in the
// tooth frame (centre line = +y), from the middle of one tooth space to the middle of the next.
// Used for profile.csv and the mesh plot; the FE mesher evaluates the same curves directly.
#pragma once

#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/relief.hpp>

#include <string>
#include <vector>

namespace gearopt {

struct ProfilePoint {
    double x_mm, y_mm;
    std::string segment;  ///< "root", "fillet", "involute", "tip"
    int side;             ///< −1 left flank, +1 right flank
    double roll_deg;      ///< roll angle on the involute (NaN-free: 0 off the involute)
    double relief_um;     ///< deviation applied normal to the involute
};

/// Outline of tooth `gear_index` (0 pinion, 1 gear) of pair `g` with relief `d`, left to right.
/// `n_involute` points per involute, `n_fillet` per fillet.
std::vector<ProfilePoint> generate_tooth_profile(const PairGeometry& g, int gear_index, const ReliefDesign& d,
                                                 int n_involute = 60, int n_fillet = 30);

/// Unit outward normal of the right-hand involute at radius R (tooth frame).
Eigen::Vector2d involute_normal(const GearGeometry& gear, double R);

}  // namespace gearopt
