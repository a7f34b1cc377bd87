// Rack-generated spur gear geometry (see include/gearopt/geometry/gear.hpp and reference.md §1).
#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/profile.hpp>
#include <gearopt/geometry/relief.hpp>

#include <gearopt/common/error.hpp>

#include <cmath>
#include <numbers>
#include <sstream>

namespace gearopt {

namespace {
constexpr double pi = std::numbers::pi;

std::string fmt(double v, int prec = 6) {
    std::ostringstream s;
    s.precision(prec);
    s << std::fixed << v;
    return s.str();
}

void warn(std::vector<std::string>* w, const std::string& msg) {
    if (w) w->push_back(msg);
}

/// Warns unless `computed`, cut to the digits the value was stated with, gives the stated value: rounded
/// (|difference| ≤ half a unit of the last digit) or truncated (same sign, |computed| − |stated| below one
/// unit; papers print both ways, e.g. the 28/43 = 0.651163 of a ratio printed 0.6511).
void check_stated(std::vector<std::string>* w, const std::string& what, const std::optional<StatedValue>& stated,
                  double computed) {
    if (!stated) return;
    const double h = stated->half_unit * (1 + 1e-9) + 1e-12 * std::abs(stated->value);
    const double excess = std::abs(computed) - std::abs(stated->value);
    const bool rounded = std::abs(stated->value - computed) <= h;
    const bool truncated = (stated->value >= 0) == (computed >= 0) && excess >= 0 && excess < 2 * h;
    if (!rounded && !truncated)
        warn(w, what + ": stated " + fmt(stated->value) + ", computed " + fmt(computed) + " (differ by " +
                    fmt(std::abs(stated->value - computed)) + ": neither rounds nor truncates to the stated digits, unit " +
                    fmt(2 * stated->half_unit) + ")");
}
}  // namespace

double involute_function(double t) { return std::tan(t) - t; }

double inverse_involute(double v) {
    if (v < 0) throw NumericalError("inverse_involute: negative argument " + fmt(v, 12));
    if (v == 0) return 0.0;
    // Start from the series inversion t ≈ (3v)^(1/3) and polish with Newton (d inv/dt = tan² t).
    double t = std::cbrt(3.0 * v);
    if (t > 1.4) t = 1.4;
    for (int it = 0; it < 60; ++it) {
        const double f = involute_function(t) - v;
        const double d = std::pow(std::tan(t), 2);
        const double step = f / d;
        t -= step;
        if (t <= 0) t = 1e-6;
        if (t >= pi / 2) t = pi / 2 - 1e-9;
        if (std::abs(step) < 1e-15) return t;
    }
    throw NumericalError("inverse_involute: no convergence for " + fmt(v, 12));
}

double GearGeometry::angular_pitch() const { return 2.0 * pi / z; }

double GearGeometry::involute_half_angle(double R) const {
    const double aR = std::acos(std::min(1.0, rb / R));
    return s / (2.0 * r) + involute_function(alpha) - involute_function(aR);
}

Eigen::Vector2d GearGeometry::involute_point(double R) const {
    const double th = involute_half_angle(R);
    return {R * std::sin(th), R * std::cos(th)};
}

double GearGeometry::roll_angle(double R) const { return std::sqrt(std::max(0.0, (R / rb) * (R / rb) - 1.0)); }

double GearGeometry::radius_at_roll(double xi) const { return rb * std::sqrt(1.0 + xi * xi); }

Eigen::Vector2d GearGeometry::fillet_point(double gamma) const {
    // Envelope of the hob tip round (centre at depth a1 below the pitch line, b1 from the tooth
    // centre line); γ is the angle of the common normal with the rack pitch line.
    const double a1 = h_a0 - x * m - rho;
    const double b1 = pi * m / 4.0 + h_a0 * std::tan(alpha) + rho * (1.0 - std::sin(alpha)) / std::cos(alpha);
    const double phi = (a1 / std::tan(gamma) + b1) / r;
    const double q = a1 / std::sin(gamma) + rho;
    return {r * std::sin(phi) - q * std::cos(gamma - phi), r * std::cos(phi) - q * std::sin(gamma - phi)};
}

GearGeometry make_gear_geometry(const GearInput& in, const std::string& where, std::vector<std::string>* w) {
    GearGeometry g;
    g.name = in.name;
    g.z = in.teeth;
    g.m = in.module_mm;
    g.alpha = in.pressure_angle_deg * pi / 180.0;
    g.x = in.profile_shift_mm / in.module_mm;
    g.r = g.m * g.z / 2.0;
    g.rb = g.r * std::cos(g.alpha);
    g.ra = in.outer_diameter_mm / 2.0;
    g.h_a0 = in.hob_addendum_mm;
    g.rho = in.hob_tip_radius_mm;
    g.rf = g.r - g.h_a0 + g.x * g.m;
    g.r_inner = in.inner_diameter_mm / 2.0;
    g.s = g.m * (pi / 2.0 + 2.0 * g.x * std::tan(g.alpha));
    g.face_width = in.face_width_mm;
    g.E = in.youngs_modulus_MPa;
    g.nu = in.poisson_ratio;
    g.inertia = in.inertia_kgm2.value_or(0.0);
    g.density = in.density_kg_m3;
    const std::string at = where + ": [" + in.name + "]";

    check_stated(w, in.name + " thickness on the reference circle [mm] (from the profile shift)", in.stated_thickness_mm, g.s);
    check_stated(w, in.name + " base radius [mm]", in.stated_base_radius_mm, g.rb);
    check_stated(w, in.name + " reference radius [mm]", in.stated_pitch_radius_mm, g.r);

    // The two tip rounds of one hob tooth must not overlap: b1 <= half the pitch.
    const double b1 = pi * g.m / 4.0 + g.h_a0 * std::tan(g.alpha) + g.rho * (1.0 - std::sin(g.alpha)) / std::cos(g.alpha);
    if (b1 > pi * g.m / 2.0 + 1e-9)
        throw input_error(at, "hob_tip_radius_mm", g.rho,
                          "the rule: the hob tip rounds overlap (tool tip too narrow for this radius and addendum)");
    if (g.rf <= g.r_inner)
        throw input_error(at, "inner_diameter_mm", in.inner_diameter_mm,
                          "the rule: the bore must be inside the root circle (root diameter " + fmt(2 * g.rf, 4) + " mm)");
    if (g.ra <= g.rb)
        throw input_error(at, "outer_diameter_mm", in.outer_diameter_mm,
                          "the rule: the tip circle must lie outside the base circle (d_b = " + fmt(2 * g.rb, 4) + " mm)");

    // Form circle (involute–fillet junction) and undercut (reference.md §1).
    const double d_t = g.h_a0 - g.x * g.m - g.rho * (1.0 - std::sin(g.alpha));
    const double lever = g.r * std::sin(g.alpha) - d_t / std::sin(g.alpha);
    if (lever >= 0) {
        g.undercut = false;
        g.gamma_form = g.alpha;
        g.r_form = std::sqrt(g.rb * g.rb + lever * lever);
    } else {
        // Undercut: the trochoid cuts into the involute; the form circle is the outermost crossing.
        g.undercut = true;
        auto gap = [&](double gamma) {
            const Eigen::Vector2d p = g.fillet_point(gamma);
            const double R = p.norm();
            if (R <= g.rb) return -1.0;  // below the base circle: no involute to cross
            return polar_angle(p) - g.involute_half_angle(R);
        };
        const int n = 4000;
        double best_R = g.rb, best_gamma = g.alpha;
        double g0 = g.alpha + 1e-9, f0 = gap(g0);
        for (int i = 1; i <= n; ++i) {
            const double g1 = g.alpha + (pi / 2 - g.alpha) * i / n - 1e-12;
            const double f1 = gap(g1);
            if ((f0 < 0) != (f1 < 0) && f0 != -1.0 && f1 != -1.0) {
                double lo = g0, hi = g1, flo = f0;
                for (int it = 0; it < 100; ++it) {
                    const double mid = 0.5 * (lo + hi);
                    const double fm = gap(mid);
                    if ((fm < 0) == (flo < 0)) lo = mid, flo = fm; else hi = mid;
                }
                const double R = g.fillet_point(0.5 * (lo + hi)).norm();
                if (R > best_R) best_R = R, best_gamma = 0.5 * (lo + hi);
            }
            g0 = g1;
            f0 = f1;
        }
        g.r_form = best_R;
        g.gamma_form = best_gamma;
        warn(w, in.name + " is undercut: the hob tip cuts into the involute below r = " + fmt(g.r_form, 4) +
                    " mm (roll angle " + fmt(g.roll_angle(g.r_form) * 180 / pi, 3) + " deg)");
    }
    if (g.r_form >= g.ra)
        throw input_error(at, "outer_diameter_mm", in.outer_diameter_mm,
                          "the rule: the tip circle must lie above the form circle (r_Ff = " + fmt(g.r_form, 4) + " mm)");

    // Pointed tip: thickness at the tip circle.
    g.tip_thickness = g.thickness_at(g.ra);
    if (g.tip_thickness <= 0)
        throw input_error(at, "outer_diameter_mm", in.outer_diameter_mm,
                          "the rule: pointed tip, the tooth thickness at the tip circle is " + fmt(g.tip_thickness, 4) +
                              " mm <= 0 (reduce the profile shift or the tip diameter)");
    if (g.tip_thickness < 0.2 * g.m)
        warn(w, in.name + " tip is nearly pointed: tip thickness " + fmt(g.tip_thickness, 4) + " mm < 0.2 m = " +
                    fmt(0.2 * g.m, 4) + " mm");
    return g;
}

PairGeometry make_pair_geometry(const PairInput& in, const std::string& where) {
    PairGeometry p;
    p.pinion = make_gear_geometry(in.pinion, where, &p.warnings);
    p.gear = make_gear_geometry(in.gear, where, &p.warnings);
    const GearGeometry& g1 = p.pinion;
    const GearGeometry& g2 = p.gear;
    if (std::abs(g1.m - g2.m) > 1e-12)
        throw input_error(where, "gear.module_mm", g2.m, "the rule: both gears must have the same module (" + fmt(g1.m) + ")");
    if (std::abs(g1.alpha - g2.alpha) > 1e-12)
        throw input_error(where, "gear.pressure_angle_deg", g2.alpha * 180 / pi,
                          "the rule: both gears must have the same pressure angle");

    p.a_w = in.centre_distance_mm;
    const double a0 = g1.m * (g1.z + g2.z) / 2.0;
    const double cos_aw = a0 * std::cos(g1.alpha) / p.a_w;
    if (cos_aw >= 1.0)
        throw input_error(where, "pair.centre_distance_mm", p.a_w,
                          "the rule: must exceed the base-circle distance r_b1 + r_b2 = " + fmt(g1.rb + g2.rb, 4) + " mm");
    p.alpha_w = std::acos(cos_aw);
    p.p_b = pi * g1.m * std::cos(g1.alpha);
    p.r_w1 = g1.rb / cos_aw;
    p.r_w2 = g2.rb / cos_aw;

    // Backlash from the tooth thicknesses on the operating pitch circles.
    const double p_w = 2.0 * pi * p.r_w1 / g1.z;
    const double s_w1 = g1.thickness_at(p.r_w1), s_w2 = g2.thickness_at(p.r_w2);
    p.backlash_circumferential = p_w - s_w1 - s_w2;
    p.backlash_loa = p.backlash_circumferential * cos_aw;
    // A deficit below 1 µm is the rounding of published data (x to four decimals moves the thickness by
    // ~0.3 µm): accepted as a tight mesh with a warning; a larger one is interference.
    if (p.backlash_circumferential < 0 && p.backlash_circumferential >= -1e-3)
        p.warnings.push_back("backlash " + fmt(p.backlash_circumferential, 5) +
                             " mm: a tight mesh within the rounding of the data (treated as zero backlash)");
    if (p.backlash_circumferential < -1e-3) {
        const double inv_w0 = involute_function(g1.alpha) + 2.0 * (g1.x + g2.x) * std::tan(g1.alpha) / (g1.z + g2.z);
        const double a_w0 = a0 * std::cos(g1.alpha) / std::cos(inverse_involute(inv_w0));
        throw input_error(where, "pair.centre_distance_mm", p.a_w,
                          "the rule: the teeth interfere (negative backlash " + fmt(p.backlash_circumferential, 4) +
                              " mm); the zero-backlash centre distance is " + fmt(a_w0, 4) + " mm");
    }
    p.space_width_w1 = p_w - s_w1;
    // Eq. 9's phase of the back-side mesh, in mesh-cycle radians: half the pinion tooth-space angle at
    // the operating pitch circle times z1 (the pinion turns 2π/z1 per mesh cycle).
    p.backside_phase = in.backside_phase_rad ? *in.backside_phase_rad : g1.z * p.space_width_w1 / (2.0 * p.r_w1);
    if (in.backside_phase_rad && std::abs(*in.backside_phase_rad - g1.z * p.space_width_w1 / (2.0 * p.r_w1)) > 1e-3)
        p.warnings.push_back("back-side stiffness phase: stated " + fmt(*in.backside_phase_rad) + " rad, geometry gives " +
                             fmt(g1.z * p.space_width_w1 / (2.0 * p.r_w1)) + " rad (the stated value is used)");

    // Tip clearance (tip of one gear against the root of the other).
    p.tip_clearance1 = p.a_w - g1.ra - g2.rf;
    p.tip_clearance2 = p.a_w - g2.ra - g1.rf;
    if (p.tip_clearance1 <= 0)
        throw input_error(where, "pinion.outer_diameter_mm", 2 * g1.ra,
                          "the rule: the pinion tip must clear the gear root (clearance " + fmt(p.tip_clearance1, 4) + " mm)");
    if (p.tip_clearance2 <= 0)
        throw input_error(where, "gear.outer_diameter_mm", 2 * g2.ra,
                          "the rule: the gear tip must clear the pinion root (clearance " + fmt(p.tip_clearance2, 4) + " mm)");

    // Path of contact along the line of action (pinion roll lengths from T1).
    p.T1T2 = p.a_w * std::sin(p.alpha_w);
    p.g_a1 = std::sqrt(g1.ra * g1.ra - g1.rb * g1.rb);
    p.g_a2 = std::sqrt(g2.ra * g2.ra - g2.rb * g2.rb);
    p.A = p.T1T2 - p.g_a2;
    p.E = p.g_a1;
    p.C = g1.rb * std::tan(p.alpha_w);
    p.B = p.E - p.p_b;
    p.D = p.A + p.p_b;
    p.contact_ratio = (p.E - p.A) / p.p_b;
    const double gear_sap_roll_length = p.T1T2 - p.g_a1;  // from T2
    if (p.A <= 0 || gear_sap_roll_length <= 0)
        throw input_error(where, p.A <= 0 ? "gear.outer_diameter_mm" : "pinion.outer_diameter_mm",
                          p.A <= 0 ? 2 * g2.ra : 2 * g1.ra,
                          "the rule: the mating tip circle must cut the line of action between T1 and T2 "
                          "(contact below the base circle, involute interference)");
    p.r_sap1 = std::sqrt(g1.rb * g1.rb + p.A * p.A);
    p.r_sap2 = std::sqrt(g2.rb * g2.rb + gear_sap_roll_length * gear_sap_roll_length);
    p.roll1 = {p.A / g1.rb, std::tan(p.alpha_w), p.g_a1 / g1.rb};
    p.roll2 = {gear_sap_roll_length / g2.rb, std::tan(p.alpha_w), p.g_a2 / g2.rb};
    p.fillet_interference1 = p.r_sap1 < g1.r_form;
    p.fillet_interference2 = p.r_sap2 < g2.r_form;
    if (p.fillet_interference1)
        p.warnings.push_back("fillet interference on the pinion: start of active profile r = " + fmt(p.r_sap1, 4) +
                             " mm lies below its form circle r = " + fmt(g1.r_form, 4) + " mm");
    if (p.fillet_interference2)
        p.warnings.push_back("fillet interference on the gear: start of active profile r = " + fmt(p.r_sap2, 4) +
                             " mm lies below its form circle r = " + fmt(g2.r_form, 4) + " mm");
    p.transmission_ratio = static_cast<double>(g1.z) / g2.z;

    check_stated(&p.warnings, "circumferential backlash [mm]", in.stated_backlash_mm, p.backlash_circumferential);
    check_stated(&p.warnings, "backlash on the line of action 2b [mm]", in.stated_backlash_loa_mm, p.backlash_loa);
    check_stated(&p.warnings, "transmission ratio", in.stated_transmission_ratio, p.transmission_ratio);
    check_stated(&p.warnings, "contact ratio", in.stated_contact_ratio, p.contact_ratio);
    // The blank as a solid of the generated section: its inertia stands in when none is given.
    for (int k = 0; k < 2; ++k) {
        GearGeometry& gg = k == 0 ? p.pinion : p.gear;
        const SectionProperties sp = section_properties(p, k);
        const double rho_b = gg.density * 1e-9 * gg.face_width;  // kg/mm³ × mm = kg/mm²
        gg.blank_mass = rho_b * sp.area_mm2;
        gg.blank_inertia = rho_b * sp.polar_moment_mm4 * 1e-6;    // kg mm² → kg m²
        if (!(gg.inertia > 0)) gg.inertia = gg.blank_inertia, gg.inertia_from_blank = true;
    }
    return p;
}

double shift_from_thickness_mm(double s_mm, double m, double alpha) { return (s_mm - m * pi / 2.0) / (2.0 * std::tan(alpha)); }

double shift_from_span_mm(double span_mm, int k, int z, double m, double alpha) {
    return (span_mm - m * std::cos(alpha) * (pi * (k - 0.5) + z * involute_function(alpha))) / (2.0 * std::sin(alpha));
}

SectionProperties section_properties(const PairGeometry& pg, int gear_index) {
    const GearGeometry& g = gear_index == 0 ? pg.pinion : pg.gear;
    const std::vector<ProfilePoint> o = generate_tooth_profile(pg, gear_index, no_relief(pg), 400, 200);
    // Triangles (axis, p_i, p_i+1) over one tooth's outline, which spans exactly one angular pitch.
    double a = 0, j = 0;
    for (size_t i = 0; i + 1 < o.size(); ++i) {
        const double x1 = o[i].x_mm, y1 = o[i].y_mm, x2 = o[i + 1].x_mm, y2 = o[i + 1].y_mm;
        const double t = 0.5 * (x1 * y2 - x2 * y1);
        a += t;
        j += t / 6.0 * (x1 * x1 + y1 * y1 + x2 * x2 + y2 * y2 + x1 * x2 + y1 * y2);
    }
    const double ri = g.r_inner;
    return {std::abs(a) * g.z - pi * ri * ri, std::abs(j) * g.z - 0.5 * pi * ri * ri * ri * ri};
}

void require_analysable(const PairGeometry& g, const std::string& where) {
    if (g.contact_ratio < 1.0)
        throw input_error(where, "contact_ratio", g.contact_ratio,
                          "the rule: the contact analysis needs a contact ratio >= 1 (continuous contact)");
    if (g.fillet_interference1 || g.fillet_interference2)
        throw input_error(where, g.fillet_interference1 ? "pinion start of active profile radius [mm]"
                                                        : "gear start of active profile radius [mm]",
                          g.fillet_interference1 ? g.r_sap1 : g.r_sap2,
                          "the rule: must lie above the form circle (fillet interference)");
    if (g.pinion.undercut || g.gear.undercut)
        throw input_error(where, g.pinion.undercut ? "pinion form radius [mm]" : "gear form radius [mm]",
                          g.pinion.undercut ? g.pinion.r_form : g.gear.r_form,
                          "the rule: undercut teeth are not modelled by the FE mesher (increase the profile shift)");
}

}  // namespace gearopt
