// One library call for `gearopt geometry` (Ceres style, as opt::optimize): GeometryOptions (validated) ->
// run_geometry(pair, relief, options) -> GeometrySummary, which holds every figure the command prints and
// writes: the pair's derived geometry (the calculation sheet, geometry.json), the outline of one tooth of
// each gear (profile.csv), the K-chart (kchart.csv) and three teeth of each gear placed in mesh at the
// operating pitch point (the mesh plot). No printing and no files here: io/ serialises the summary.
#pragma once

#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/profile.hpp>
#include <gearopt/geometry/relief.hpp>

#include <vector>

namespace gearopt {

struct GeometryOptions {
    int involute_points = 60;  ///< points per involute of each tooth outline
    int fillet_points = 30;    ///< points per fillet of each tooth outline
    int kchart_points = 201;   ///< points per flank of the K-chart
    int neighbour_teeth = 1;   ///< teeth placed on either side of the pair at the pitch point (mesh view)

    /// InputError "GeometryOptions: KEY = VALUE violates RULE".
    void validate() const;
};

/// One tooth outline in the global frame: pinion centre at the origin, gear centre at (0, a_w), the right
/// pinion flank touching the gear at the operating pitch point.
struct PlacedTooth {
    int gear_index = 0;  ///< 0 pinion, 1 gear
    int tooth = 0;       ///< 0 for the teeth meeting at the pitch point; pinion tooth k meshes with gear tooth −k
    std::vector<double> x_mm, y_mm;
};

struct GeometrySummary {
    PairGeometry geometry;  ///< as given (its warnings included)
    ReliefDesign relief;
    std::vector<ProfilePoint> profile[2];  ///< outline of one tooth, pinion [0] and gear [1], tooth frame
    std::vector<KChartPoint> kchart;       ///< deviation from the involute of both gears
    /// For k = −n … n (n = neighbour_teeth): pinion tooth k, then gear tooth −k.
    std::vector<PlacedTooth> mesh;
};

/// Everything `gearopt geometry` reports about `pair` with `relief` (validated against `pair` by the
/// caller, e.g. io::load_case).
[[nodiscard]] GeometrySummary run_geometry(const PairGeometry& pair, const ReliefDesign& relief,
                                           const GeometryOptions& options = {});

}  // namespace gearopt
