// Profile modifications (tip and root relief) as deviations normal to the involute, functions of the
// roll angle ξ (paper §3, Fig. 2; docs/theory.md §3):
//   tip:  e(ξ) = C_t · u^p,  u = (ξ − ξ_ts)/(ξ_tip − ξ_ts)  for ξ > ξ_ts,
//   root: e(ξ) = C_r · u^p,  u = (ξ_rs − ξ)/(ξ_rs − ξ_re)   for ξ < ξ_rs,
// p = 1 (linear) or 2 (parabolic), ξ_re the roll angle of the start of active profile. Between ξ_rs and
// ξ_ts the involute is unmodified. Beyond the ends (above the tip — never reached — or below the start of
// active profile, reachable only by contact outside the theoretical path) the same law continues: a
// profile grinder keeps its path, and a step back to zero would be excess material.
// A start at its end (ξ_ts = ξ_tip, ξ_rs = ξ_re: zero length) is the limit of a start approaching the
// end: no relief on the flank, C at the end point itself (the tip corner is cut back by C_t), and below
// the start of active profile an unboundedly steep law. So the objective is continuous at the bound of
// the design space. A start beyond its end (only a perturbed design) leaves no relief.
#pragma once

#include <gearopt/geometry/gear.hpp>

#include <string>

namespace gearopt {

enum class ReliefShape { linear, parabolic };

const char* to_string(ReliefShape s);

/// Relief of one gear's flank; roll angles dimensionless (radians of roll), magnitudes in µm.
struct FlankRelief {
    double tip_start_roll = 0;   ///< ξ_ts
    double tip_mag_um = 0;       ///< C_t at the tip
    double root_start_roll = 0;  ///< ξ_rs
    double root_mag_um = 0;      ///< C_r at ξ_re
};

/// The full design: relief type and both gears' flanks.
struct ReliefDesign {
    ReliefShape shape = ReliefShape::linear;
    FlankRelief pinion, gear;
};

/// A design with no relief, its start angles at the operating pitch point.
ReliefDesign no_relief(const PairGeometry& g);

/// Deviation [µm] of the flank at roll angle ξ (material removed, ≥ 0).
/// `root_end_roll` = ξ_re (start of active profile), `tip_roll` = ξ at the tip.
double relief_um(const FlankRelief& f, ReliefShape shape, double xi, double root_end_roll, double tip_roll);

/// Same, bound to the pair's roll angles: gear 0 = pinion, 1 = gear.
double relief_um(const ReliefDesign& d, const PairGeometry& g, int gear_index, double xi);

/// Checks the design against the allowed ranges (paper Table 1): tip start in [ξ_pitch, ξ_tip],
/// root start in [ξ_sap, ξ_pitch], magnitudes ≥ 0. Throws InputError naming `where`, the key, the
/// value and the allowed range.
void validate_relief(const ReliefDesign& d, const PairGeometry& g, const std::string& where);

/// Validity warnings of a design (docs/theory.md §14): magnitudes more than 10 times the estimated
/// deflection of one tooth pair at g.nominal's load. `prefix` names the design in the messages ("relief").
std::vector<std::string> relief_warnings(const ReliefDesign& d, const PairGeometry& g, const std::string& prefix);

/// A design as a report names it: the analyses of several designs at once (Harris map, dynamic check)
/// take a list of these.
struct NamedRelief {
    std::string name;    ///< its label in tables, plots and JSON (e.g. "unmodified", "baseline")
    std::string source;  ///< where its relief came from (a file, "config relief", "no relief")
    ReliefDesign relief;
};

/// Replaces the design warnings of `g` (those about "relief.*") by the ones of `d` at g.nominal's load: what
/// a command does when it analyses another design or another torque than the case file's.
void replace_relief_warnings(PairGeometry& g, const ReliefDesign& d);

/// Where a relief starts, in the form a drawing gives it (ISO 21771 / DIN 3960 terms; docs/theory.md
/// §3.2): the roll angle ξ_s, the relief length on the line of action (L_Ca from the
/// tip, L_Cf from the start of active profile, L = r_b Δξ) or the diameter d = 2 r_b sqrt(1 + ξ²) where it
/// starts. All three are exact transformations of one another.
enum class StartForm { roll_deg, length_mm, diameter_mm };
struct ReliefStart {
    StartForm form = StartForm::roll_deg;
    double value = 0;  ///< deg, mm on the line of action, or mm of diameter
};

/// Roll angle ξ of a tip start (`tip` = true, length measured from the tip) or a root start (length
/// measured from the start of active profile) of gear `gg` with roll angles `ra`. A diameter below the base
/// circle has no roll angle: NaN (the reader refuses it first).
double start_roll(const ReliefStart& s, bool tip, const GearGeometry& gg, const RollAngles& ra);

/// Roll angle of the boundary of single tooth contact on a flank of gear `gear_index` (0 pinion, 1 gear),
/// where Harris's "long" relief starts: the tip relief at the flank's highest point of single tooth contact,
/// the root relief at its lowest (pinion tip: path point D, pinion root: B; gear tip: B, gear root: D). Only
/// meaningful for 1 <= ε_α < 2; it may lie beyond the operating pitch point (then outside the relief range).
double single_contact_roll(const PairGeometry& g, int gear_index, bool tip);

/// The three forms of a flank's starts [deg, mm, mm]: L_Ca = r_b (ξ_tip − ξ_ts), L_Cf = r_b (ξ_rs − ξ_sap).
struct ReliefStartForms {
    double tip_roll_deg = 0, tip_length_mm = 0, tip_diameter_mm = 0;
    double root_roll_deg = 0, root_length_mm = 0, root_diameter_mm = 0;
};
ReliefStartForms start_forms(const FlankRelief& f, const GearGeometry& gg, const RollAngles& ra);

/// One row of the K-chart (deviation against roll angle).
struct KChartPoint {
    int gear_index;   ///< 0 pinion, 1 gear
    double roll_deg;  ///< ξ in degrees
    double diameter_mm;
    double relief_um;
};

/// K-chart samples of both gears from the start of active profile to the tip, `n` points each.
std::vector<KChartPoint> kchart(const ReliefDesign& d, const PairGeometry& g, int n = 201);

}  // namespace gearopt
