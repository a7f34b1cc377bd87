// geometry.json and the calculation sheet (see the header).
#include <gearopt/io/report.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

namespace gearopt::io {

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;

nlohmann::json gear_json(const GearGeometry& g, const RollAngles& ra, double r_sap, double r_w, bool interference) {
    return {{"teeth", g.z},
            {"module_mm", g.m},
            {"profile_shift_coefficient", g.x},
            {"reference_radius_mm", g.r},
            {"base_radius_mm", g.rb},
            {"tip_radius_mm", g.ra},
            {"root_radius_mm", g.rf},
            {"form_radius_mm", g.r_form},
            {"sap_radius_mm", r_sap},
            {"operating_pitch_radius_mm", r_w},
            {"inner_radius_mm", g.r_inner},
            {"hob_addendum_mm", g.h_a0},
            {"hob_tip_radius_mm", g.rho},
            {"reference_thickness_mm", g.s},
            {"operating_pitch_thickness_mm", g.thickness_at(r_w)},
            {"tip_thickness_mm", g.tip_thickness},
            {"undercut", g.undercut},
            {"fillet_interference", interference},
            {"roll_angle_deg", {{"sap", ra.sap * kDeg}, {"pitch", ra.pitch * kDeg}, {"tip", ra.tip * kDeg}}},
            {"roll_angle_rad", {{"sap", ra.sap}, {"pitch", ra.pitch}, {"tip", ra.tip}}}};
}

std::string line(const char* label, double a, double b, const char* unit, int prec = 4) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "  %-38s %12.*f %12.*f  %s\n", label, prec, a, prec, b, unit);
    return buf;
}
std::string line1(const char* label, double a, const char* unit, int prec = 4) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "  %-38s %12.*f  %s\n", label, prec, a, unit);
    return buf;
}
}  // namespace

nlohmann::json geometry_json(const PairGeometry& g) {
    return {{"contact_ratio", g.contact_ratio},
            {"operating_pressure_angle_deg", g.alpha_w * kDeg},
            {"centre_distance_mm", g.a_w},
            {"backlash_circumferential_mm", g.backlash_circumferential},
            {"backlash_line_of_action_mm", g.backlash_loa},
            {"base_pitch_mm", g.p_b},
            {"transmission_ratio", g.transmission_ratio},
            {"backside_phase_rad", g.backside_phase},
            {"tip_clearance_mm", {{"pinion_tip", g.tip_clearance1}, {"gear_tip", g.tip_clearance2}}},
            {"path_mm", {{"AB", g.B - g.A}, {"AC", g.C - g.A}, {"AD", g.D - g.A}, {"AE", g.E - g.A}}},
            {"path_from_T1_mm", {{"A", g.A}, {"B", g.B}, {"C", g.C}, {"D", g.D}, {"E", g.E}, {"T1T2", g.T1T2}}},
            {"pinion", gear_json(g.pinion, g.roll1, g.r_sap1, g.r_w1, g.fillet_interference1)},
            {"gear", gear_json(g.gear, g.roll2, g.r_sap2, g.r_w2, g.fillet_interference2)},
            {"warnings", g.warnings}};
}

nlohmann::json relief_json(const ReliefDesign& d, const PairGeometry& g) {
    auto flank = [&](const FlankRelief& f, const RollAngles& ra) {
        return nlohmann::json{{"tip_start_roll_deg", f.tip_start_roll * kDeg},
                              {"tip_mag_um", f.tip_mag_um},
                              {"root_start_roll_deg", f.root_start_roll * kDeg},
                              {"root_mag_um", f.root_mag_um},
                              {"root_end_roll_deg", ra.sap * kDeg},
                              {"tip_roll_deg", ra.tip * kDeg}};
    };
    return {{"type", to_string(d.shape)}, {"pinion", flank(d.pinion, g.roll1)}, {"gear", flank(d.gear, g.roll2)}};
}

std::string calculation_sheet(const PairGeometry& g, const ReliefDesign& d, const std::string& title) {
    std::ostringstream s;
    s << "gearopt geometry" << (title.empty() ? "" : ": " + title) << "\n\n";
    s << "  per gear                                     pinion         gear\n";
    const GearGeometry &p = g.pinion, &w = g.gear;
    s << line("teeth z", p.z, w.z, "", 0);
    s << line("profile shift coefficient x", p.x, w.x, "", 5);
    s << line("reference radius r", p.r, w.r, "mm");
    s << line("base radius r_b", p.rb, w.rb, "mm");
    s << line("operating pitch radius r_w", g.r_w1, g.r_w2, "mm");
    s << line("tip radius r_a", p.ra, w.ra, "mm");
    s << line("root radius r_f", p.rf, w.rf, "mm");
    s << line("form radius r_Ff", p.r_form, w.r_form, "mm");
    s << line("start of active profile r_SAP", g.r_sap1, g.r_sap2, "mm");
    s << line("bore radius", p.r_inner, w.r_inner, "mm");
    s << line("hob addendum h_a0 (from d_f)", p.h_a0, w.h_a0, "mm");
    s << line("hob tip radius", p.rho, w.rho, "mm");
    s << line("thickness on reference circle", p.s, w.s, "mm");
    s << line("thickness on operating pitch circle", p.thickness_at(g.r_w1), w.thickness_at(g.r_w2), "mm");
    s << line("tip thickness s_a", p.tip_thickness, w.tip_thickness, "mm");
    s << line("roll angle at SAP", g.roll1.sap * kDeg, g.roll2.sap * kDeg, "deg");
    s << line("roll angle at operating pitch point", g.roll1.pitch * kDeg, g.roll2.pitch * kDeg, "deg");
    s << line("roll angle at tip", g.roll1.tip * kDeg, g.roll2.tip * kDeg, "deg");
    s << "  undercut / fillet interference        " << (p.undercut ? "   undercut" : "         no") << " / "
      << (g.fillet_interference1 ? "yes" : "no") << "   " << (w.undercut ? "undercut" : "no") << " / "
      << (g.fillet_interference2 ? "yes" : "no") << "\n\n";
    s << "  pair\n";
    s << line1("centre distance a_w", g.a_w, "mm");
    s << line1("operating pressure angle alpha_w", g.alpha_w * kDeg, "deg", 5);
    s << line1("base pitch p_b", g.p_b, "mm");
    s << line1("contact ratio eps_alpha", g.contact_ratio, "", 5);
    s << line1("backlash, circumferential", g.backlash_circumferential, "mm");
    s << line1("backlash on the line of action 2b", g.backlash_loa, "mm");
    s << line1("back-side stiffness phase (eq. 9)", g.backside_phase, "rad", 6);
    s << line1("tip clearance pinion tip / gear root", g.tip_clearance1, "mm");
    s << line1("tip clearance gear tip / pinion root", g.tip_clearance2, "mm");
    s << line1("path AB", g.B - g.A, "mm");
    s << line1("path AC (A to pitch point)", g.C - g.A, "mm");
    s << line1("path AD", g.D - g.A, "mm");
    s << line1("path AE (length of contact)", g.E - g.A, "mm");
    s << "\n  relief (" << to_string(d.shape) << ")                         pinion         gear\n";
    s << line("tip start roll angle", d.pinion.tip_start_roll * kDeg, d.gear.tip_start_roll * kDeg, "deg");
    s << line("tip magnitude", d.pinion.tip_mag_um, d.gear.tip_mag_um, "um", 2);
    s << line("root start roll angle", d.pinion.root_start_roll * kDeg, d.gear.root_start_roll * kDeg, "deg");
    s << line("root magnitude", d.pinion.root_mag_um, d.gear.root_mag_um, "um", 2);
    s << line("root end roll angle (SAP)", g.roll1.sap * kDeg, g.roll2.sap * kDeg, "deg");
    if (!g.warnings.empty()) {
        s << "\n  warnings:\n";
        for (const auto& w2 : g.warnings) s << "  - " << w2 << "\n";
    }
    return s.str();
}

}  // namespace gearopt::io
