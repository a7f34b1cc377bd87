// Rack-generated spur gear geometry: involute flank, trochoidal fillet, pair kinematics.
//
// Formulas: docs/theory.md §2 (after ISO 21771 / Litvin): involute polar half-angle
// θ(R) = s/(2r) + inv α − inv α_R; trochoidal fillet as the envelope of the hob's tip round;
// operating pressure angle from the centre distance; path of contact A–E along the line of action.
// Conventions: mm and rad; the tooth centre line is the +y axis; the "right" flank has x > 0.
// Roll angle ξ at radius R is ξ = sqrt((R/r_b)² − 1) = tan α_R (dimensionless, i.e. radians of roll).
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace gearopt {

/// Polar angle of a point measured clockwise from the +y axis (the tooth axis of the tooth frames) [rad].
inline double polar_angle(const Eigen::Vector2d& p) { return std::atan2(p.x(), p.y()); }

/// A value stated in a file (from a drawing or a paper) that the geometry recomputes and checks. `half_unit`
/// is half a unit of its last printed digit (2.16 → 0.005): a stated value is correct when the model's
/// figure rounds to it, so the check uses the digits it was given with, not a fixed tolerance.
struct StatedValue {
    double value = 0;
    double half_unit = 0;  ///< 0: unknown digits (then only rounding-level differences pass)
};

/// One gear as the user gives it (the paper's Table 2 row, or an ISO-style rack description).
struct GearInput {
    std::string name;  ///< "pinion" or "gear" (used in messages)
    int teeth = 0;
    double module_mm = 0;
    double pressure_angle_deg = 0;  ///< of the generating rack
    double profile_shift_mm = 0;    ///< addendum modification x·m (rack moved away from the centre)
    std::string shift_key = "profile_shift_coefficient";  ///< the key it was given by (for messages)
    double hob_addendum_mm = 0;    ///< tool addendum h_a0 (cuts the dedendum); from the root diameter
    double hob_tip_radius_mm = 0;  ///< tool tip round ρ
    double outer_diameter_mm = 0;  ///< tip diameter d_a
    double inner_diameter_mm = 0;  ///< bore diameter (FE model boundary)
    double face_width_mm = 0;
    double youngs_modulus_MPa = 0;
    double poisson_ratio = 0;
    std::optional<double> inertia_kgm2;  ///< rotary inertia; computed from the blank when not given
    std::optional<double> mass_kg;
    double density_kg_m3 = 7850.0;              ///< of the blank (steel by default), for the inertia and mass from it
    std::optional<double> span_measurement_mm;  ///< W_k when the shift was given as a span measurement
    int span_teeth = 0;                         ///< its k
    /// What the case file left to a rule or a default (basic rack, tip diameter, material), one sentence
    /// each: the calculation sheet and geometry.json say so (PairGeometry::notes).
    std::vector<std::string> notes;
    // Stated values that the geometry checks (warnings when they disagree beyond their printed digits):
    std::optional<StatedValue> stated_thickness_mm;  ///< tooth thickness on the reference circle
    std::optional<StatedValue> stated_base_radius_mm;
    std::optional<StatedValue> stated_pitch_radius_mm;
};

/// Derived geometry of one gear.
struct GearGeometry {
    std::string name;
    int z = 0;
    double m = 0, alpha = 0;                              ///< module [mm], rack pressure angle [rad]
    double x = 0;                                         ///< profile shift coefficient
    std::string shift_key = "profile_shift_coefficient";  ///< the input key of the shift (messages)
    double r = 0, rb = 0, ra = 0, rf = 0;                 ///< reference, base, tip, root radii [mm]
    double r_inner = 0;                                   ///< bore radius [mm]
    double s = 0;                                         ///< tooth thickness on the reference circle [mm]
    double h_a0 = 0, rho = 0;                             ///< hob addendum and tip radius [mm]
    double r_form = 0;                                    ///< form circle: involute–fillet junction [mm]
    double tip_thickness = 0;                             ///< [mm]
    bool undercut = false;
    double face_width = 0, E = 0, nu = 0, inertia = 0;
    /// The blank as a solid: the 2D section (teeth of the real outline, bore removed) times face width and
    /// density. Its inertia is used when none is given (inertia_from_blank).
    double blank_mass = 0, blank_inertia = 0, density = 0;
    bool inertia_from_blank = false;
    double gamma_form = 0;  ///< fillet parameter at the junction (α unless undercut)

    /// Polar half-angle of the involute at radius R (rad from the tooth centre line). R ≥ r_b.
    double involute_half_angle(double R) const;
    /// Point of the right-hand trochoidal fillet for γ ∈ [γ_form, π/2] (tooth frame, mm).
    Eigen::Vector2d fillet_point(double gamma) const;
    /// Point of the right-hand involute at radius R (tooth frame, mm).
    Eigen::Vector2d involute_point(double R) const;
    /// Roll angle at radius R (R ≥ r_b).
    double roll_angle(double R) const;
    /// Radius at roll angle ξ.
    double radius_at_roll(double xi) const;
    /// Tooth thickness (chordal arc length) at radius R on the involute.
    double thickness_at(double R) const { return 2.0 * R * involute_half_angle(R); }
    /// Angular pitch 2π/z.
    double angular_pitch() const;
};

/// A gear pair as given: both gears and the operating data.
struct PairInput {
    GearInput pinion, gear;
    double centre_distance_mm = 0;
    double torque_Nmm = 0;  ///< pinion torque T_g1
    double damping_ratio = 0.01;
    std::optional<StatedValue> stated_backlash_mm;      ///< circumferential, checked
    std::optional<StatedValue> stated_backlash_loa_mm;  ///< 2b on the line of action, checked
    std::optional<double> backside_phase_rad;           ///< overrides eq. 9's phase from the geometry
    std::optional<StatedValue> stated_transmission_ratio;
    std::optional<StatedValue> stated_contact_ratio;
};

/// Roll angles of one gear at the start of active profile, the operating pitch point and the tip.
struct RollAngles {
    double sap = 0, pitch = 0, tip = 0;  ///< ξ (dimensionless, radians of roll)
};

/// The scale of the load (docs/theory.md §14): the whole pinion torque on one pair at the operating pitch
/// point. Used by the validity checks, not by the contact analysis.
struct NominalLoad {
    double line_load_N_per_mm = 0;     ///< P = T1/(r_b1 b), b the smaller face width
    double radius_mm = 0;              ///< relative radius of curvature at the pitch point
    double e_star_MPa = 0;             ///< plane-strain contact modulus E*
    double half_width_mm = 0;          ///< Hertz half-width a
    double hertz_pressure_MPa = 0;     ///< Hertz peak pressure p0
    double single_pair_stiffness = 0;  ///< ISO 6336-1 c'_th C_B, scaled by E [N/(mm µm)]
    double deflection_um = 0;          ///< P / c'
};

/// Geometry of the pair in mesh.
struct PairGeometry {
    GearGeometry pinion, gear;
    double a_w = 0;             ///< centre distance [mm]
    double alpha_w = 0;         ///< operating pressure angle [rad]
    double p_b = 0;             ///< base pitch [mm]
    double contact_ratio = 0;   ///< ε_α
    double T1T2 = 0;            ///< length of the line of action between the tangency points [mm]
    double g_a1 = 0, g_a2 = 0;  ///< tip roll lengths [mm]
    /// Pinion roll lengths from T1 of the path points A (SAP pinion), B, C (pitch), D, E (tip pinion) [mm].
    double A = 0, B = 0, C = 0, D = 0, E = 0;
    double r_w1 = 0, r_w2 = 0;                      ///< operating pitch radii
    double r_sap1 = 0, r_sap2 = 0;                  ///< start of active profile radii
    RollAngles roll1, roll2;                        ///< pinion, gear
    double backlash_circumferential = 0;            ///< on the operating pitch circle [mm]
    double backlash_loa = 0;                        ///< on the line of action, 2b [mm]
    double space_width_w1 = 0;                      ///< pinion tooth space at the operating pitch circle s_ts1 [mm]
    double backside_phase = 0;                      ///< eq. 9: s_ts1 / d_g1 (d_g1 the base diameter) [rad]
    double tip_clearance1 = 0, tip_clearance2 = 0;  ///< a_w − r_a1 − r_f2, a_w − r_a2 − r_f1 [mm]
    double transmission_ratio = 0;                  ///< z1/z2
    bool fillet_interference1 = false, fillet_interference2 = false;
    NominalLoad nominal;                ///< at the case's torque (check_load)
    std::vector<std::string> warnings;  ///< disagreements with stated values, thin tips, validity, ...
    std::vector<std::string> notes;     ///< the gears' GearInput::notes and the relief's defaulted starts
};

/// Derives one gear's geometry; throws InputError for impossible data (pointed tip, tool too wide, ...).
GearGeometry make_gear_geometry(const GearInput& in, const std::string& where,
                                std::vector<std::string>* warnings = nullptr);

/// Derives the pair geometry; throws InputError for a pair that cannot mesh (tip–root interference,
/// centre distance below the zero-backlash one, ...). Warnings go into `warnings`.
PairGeometry make_pair_geometry(const PairInput& in, const std::string& where);

/// 2 E1 E2/(E1 + E2) / 206000 MPa: how ISO 6336-1 scales the stiffness of a steel pair to the pair's moduli
/// (docs/theory.md §7); exactly 1 for steel.
double iso_modulus_factor(const PairGeometry& g);

/// The nominal load state of `g` under pinion torque `torque_Nmm` (docs/theory.md §14).
NominalLoad nominal_load(const PairGeometry& g, double torque_Nmm);

/// Sets g.nominal for `torque_Nmm`; throws InputError naming `key` where the estimated deflection leaves small
/// displacements (above 0.25 m) or falls to the rounding of the contact positions (below 1e-8 m), warns where
/// it is large or below the flank roughness and where the contact stress leaves the elastic range
/// (docs/theory.md §14); g's load warnings are those of this torque.
void check_load(PairGeometry& g, double torque_Nmm, const std::string& where, const std::string& key);

/// check_load for every torque of a list from t_min to t_max (a Harris map, a load range): InputError naming
/// `max_key` = max_value or `min_key` = min_value (the caller's spelling of the list's ends) when the largest
/// or smallest torque breaks a limit; g's load warnings become those of the list's extremes (g.nominal, the
/// design torque's, is kept).
void check_load_range(PairGeometry& g, double t_min, double t_max, const std::string& where, const std::string& min_key,
                      double min_value, const std::string& max_key, double max_value);

/// Refuses a pair that the contact analysis cannot handle (contact ratio < 1, fillet interference,
/// undercut): throws InputError naming the figure.
void require_analysable(const PairGeometry& g, const std::string& where);

/// Area [mm²] and polar second moment about the axis [mm⁴] of gear `gear_index`'s section: every tooth of
/// the generated outline (root land, fillets, involutes, tip land) minus the bore.
struct SectionProperties {
    double area_mm2 = 0, polar_moment_mm4 = 0;
};
SectionProperties section_properties(const PairGeometry& g, int gear_index);

/// Profile shift x·m [mm] that gives the tooth thickness `s_mm` on the reference circle,
/// s = m (π/2 + 2 x tan α) (docs/theory.md §2.1).
double shift_from_thickness_mm(double s_mm, double module_mm, double pressure_angle_rad);
/// Profile shift x·m [mm] from the span measurement W_k over k teeth,
/// W_k = m cos α [π (k − 0.5) + z inv α] + 2 x m sin α.
double shift_from_span_mm(double span_mm, int k, int z, double module_mm, double pressure_angle_rad);
/// Radius where the anvils of a span measurement W touch the flanks: sqrt(r_b² + (W/2)²).
inline double span_contact_radius_mm(double span_mm, double rb_mm) { return std::hypot(rb_mm, 0.5 * span_mm); }

/// inv t = tan t − t.
double involute_function(double t);
/// Inverse of the involute function (Newton), for 0 ≤ v < inv(π/2 − ε).
double inverse_involute(double v);

}  // namespace gearopt
