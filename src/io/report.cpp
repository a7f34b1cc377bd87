// geometry.json and the calculation sheet, ste.json and the STE report and plots (see the header).
#include <gearopt/io/report.hpp>

#include <gearopt/common/units.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>

#include "json_reports.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <sstream>

namespace gearopt::io {

namespace {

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
            {"inertia_kgm2", g.inertia},
            {"inertia_source", g.inertia_from_blank ? "blank" : "given"},
            {"blank_mass_kg", g.blank_mass},
            {"blank_inertia_kgm2", g.blank_inertia},
            {"density_kg_m3", g.density},
            {"fillet_interference", interference},
            {"roll_angle_deg",
             {{"sap", ra.sap * kDegPerRad}, {"pitch", ra.pitch * kDegPerRad}, {"tip", ra.tip * kDegPerRad}}},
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
            {"operating_pressure_angle_deg", g.alpha_w * kDegPerRad},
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
    auto flank = [&](const FlankRelief& f, const GearGeometry& gg, const RollAngles& ra) {
        const ReliefStartForms u = start_forms(f, gg, ra);
        return nlohmann::json{{"tip_start_roll_deg", f.tip_start_roll * kDegPerRad},
                              {"tip_length_mm", u.tip_length_mm},
                              {"tip_start_diameter_mm", u.tip_diameter_mm},
                              {"tip_mag_um", f.tip_mag_um},
                              {"root_start_roll_deg", f.root_start_roll * kDegPerRad},
                              {"root_length_mm", u.root_length_mm},
                              {"root_start_diameter_mm", u.root_diameter_mm},
                              {"root_mag_um", f.root_mag_um},
                              {"root_end_roll_deg", ra.sap * kDegPerRad},
                              {"tip_roll_deg", ra.tip * kDegPerRad}};
    };
    return {{"type", to_string(d.shape)},
            {"pinion", flank(d.pinion, g.pinion, g.roll1)},
            {"gear", flank(d.gear, g.gear, g.roll2)}};
}

std::string relief_units_table(const ReliefDesign& d, const PairGeometry& g) {
    char b[200];
    std::snprintf(b, sizeof b, "  %-8s %10s %10s %11s %10s   (lengths on the line of action, start diameters)\n", "",
                  "L_Ca [mm]", "d_ts [mm]", "L_Cf [mm]", "d_rs [mm]");
    std::string s = b;
    for (int k = 0; k < 2; ++k) {
        const ReliefStartForms u =
            k == 0 ? start_forms(d.pinion, g.pinion, g.roll1) : start_forms(d.gear, g.gear, g.roll2);
        // A length within rounding of zero (a start on the flank's end) prints as 0, not -0.0000.
        auto tidy = [](double v) { return std::abs(v) < 5e-5 ? 0.0 : v; };
        std::snprintf(b, sizeof b, "  %-8s %10.4f %10.4f %11.4f %10.4f\n", k == 0 ? "pinion" : "gear",
                      tidy(u.tip_length_mm), u.tip_diameter_mm, tidy(u.root_length_mm), u.root_diameter_mm);
        s += b;
    }
    return s;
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
    s << line("hob addendum h_a0 (cuts the dedendum)", p.h_a0, w.h_a0, "mm");
    s << line("hob tip radius", p.rho, w.rho, "mm");
    s << line("thickness on reference circle", p.s, w.s, "mm");
    s << line("thickness on operating pitch circle", p.thickness_at(g.r_w1), w.thickness_at(g.r_w2), "mm");
    s << line("tip thickness s_a", p.tip_thickness, w.tip_thickness, "mm");
    s << line(
        "rotary inertia used", p.inertia, w.inertia,
        p.inertia_from_blank || w.inertia_from_blank ? "kg m^2 (from the blank where not given)" : "kg m^2 (given)", 7);
    s << line("blank inertia (section x width x density)", p.blank_inertia, w.blank_inertia, "kg m^2", 7);
    s << line("blank mass", p.blank_mass, w.blank_mass, "kg", 5);
    s << line("roll angle at SAP", g.roll1.sap * kDegPerRad, g.roll2.sap * kDegPerRad, "deg");
    s << line("roll angle at operating pitch point", g.roll1.pitch * kDegPerRad, g.roll2.pitch * kDegPerRad, "deg");
    s << line("roll angle at tip", g.roll1.tip * kDegPerRad, g.roll2.tip * kDegPerRad, "deg");
    s << "  undercut / fillet interference        " << (p.undercut ? "   undercut" : "         no") << " / "
      << (g.fillet_interference1 ? "yes" : "no") << "   " << (w.undercut ? "undercut" : "no") << " / "
      << (g.fillet_interference2 ? "yes" : "no") << "\n\n";
    s << "  pair\n";
    s << line1("centre distance a_w", g.a_w, "mm");
    s << line1("operating pressure angle alpha_w", g.alpha_w * kDegPerRad, "deg", 5);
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
    const ReliefStartForms u1 = start_forms(d.pinion, p, g.roll1), u2 = start_forms(d.gear, w, g.roll2);
    s << line("tip start roll angle", u1.tip_roll_deg, u2.tip_roll_deg, "deg");
    s << line("tip relief length L_Ca (from the tip)", u1.tip_length_mm, u2.tip_length_mm, "mm");
    s << line("tip relief start diameter", u1.tip_diameter_mm, u2.tip_diameter_mm, "mm");
    s << line("tip magnitude C_a", d.pinion.tip_mag_um, d.gear.tip_mag_um, "um", 2);
    s << line("root start roll angle", u1.root_roll_deg, u2.root_roll_deg, "deg");
    s << line("root relief length L_Cf (from SAP)", u1.root_length_mm, u2.root_length_mm, "mm");
    s << line("root relief start diameter", u1.root_diameter_mm, u2.root_diameter_mm, "mm");
    s << line("root magnitude C_f", d.pinion.root_mag_um, d.gear.root_mag_um, "um", 2);
    s << line("root end roll angle (SAP)", g.roll1.sap * kDegPerRad, g.roll2.sap * kDegPerRad, "deg");
    if (!g.notes.empty()) {
        s << "\n  not given in the case file (rules and defaults, docs/theory.md §2.5):\n";
        for (const auto& n : g.notes) s << "  - " << n << "\n";
    }
    if (!g.warnings.empty()) {
        s << "\n  warnings:\n";
        for (const auto& w2 : g.warnings) s << "  - " << w2 << "\n";
    }
    return s.str();
}

nlohmann::json to_json(const contact::SteRunSummary& run, const std::string& config) {
    const contact::MeshModel& model = *run.model;
    const ReliefDesign& relief = run.relief;
    const double torque_Nmm = run.torque_Nmm;
    const contact::SteEvaluation& e = run.evaluation;
    const contact::SteSummary& s = run.ste;
    const contact::SteTiming& t = run.timing;
    const PairGeometry& g = model.geometry();
    nlohmann::json harm = nlohmann::json::array(), phases = nlohmann::json::array();
    for (const auto& h : s.harmonics_um) harm.push_back(h.amplitude), phases.push_back(h.phase);
    nlohmann::json kharm = nlohmann::json::array();
    for (const auto& h : s.stiffness.harmonics_n_per_mm)
        kharm.push_back({{"amplitude_N_per_m", 1e3 * h.amplitude}, {"phase_rad", h.phase}});
    nlohmann::json ste_um = nlohmann::json::array();
    for (int i = 0; i < e.ste_mm.size(); ++i) ste_um.push_back(1e3 * e.ste_mm[i]);
    nlohmann::json points = nlohmann::json::array();
    for (const auto& p : e.curve_points)
        points.push_back({{"pinion_roll_deg", p.L0 / g.pinion.rb * kDegPerRad},
                          {"ste_um", 1e3 * p.ste_mm},
                          {"kind", to_string(p.kind)}});
    const auto& c1 = model.pinion_compliance();
    nlohmann::json j = {{"geometry", geometry_json(g)},
                        {"relief", relief_json(relief, g)},
                        {"torque_Nmm", torque_Nmm},
                        {"total_load_N", e.total_load_N},
                        {"ste",
                         {{"peak_to_peak_um", s.peak_to_peak_um},
                          {"peak_to_peak_of", s.extrema_located ? "curve" : "samples"},
                          {"sampled_peak_to_peak_um", s.sampled_peak_to_peak_um},
                          {"max_um", 1e3 * e.ste_max_mm},
                          {"max_pinion_roll_deg", e.max_L0 / g.pinion.rb * kDegPerRad},
                          {"min_um", 1e3 * e.ste_min_mm},
                          {"min_pinion_roll_deg", e.min_L0 / g.pinion.rb * kDegPerRad},
                          {"mean_um", s.mean_um},
                          {"harmonics_um", harm},
                          {"harmonic_phases_rad", phases},
                          {"positions", static_cast<int>(e.positions.size())},
                          {"curve_um", ste_um},
                          {"curve_points", points},
                          {"located_positions", e.located_positions}}},
                        {"mesh_stiffness",
                         {{"mean_N_per_m", s.stiffness.mean_n_per_m()},
                          {"harmonics", kharm},
                          {"equivalent_mass_kg", s.equivalent_mass_kg},
                          {"omega_n_rad_s", s.omega_n_rad_s}}},
                        {"contact",
                         {{"max_pairs_in_contact", s.max_pairs_in_contact},
                          {"min_pairs_in_contact", s.min_pairs_in_contact},
                          {"extended_contact_mm", s.approach_extension_mm + s.recess_extension_mm},
                          {"approach_extension_mm", s.approach_extension_mm},
                          {"recess_extension_mm", s.recess_extension_mm},
                          {"max_load_share", s.max_load_share},
                          {"min_load_share", s.min_load_share},
                          {"contact_loss", s.contact_loss}}},
                        {"solver",
                         {{"failed_positions", e.failed_positions},
                          {"max_torque_residual", s.max_torque_residual},
                          {"max_penetration_um", s.max_penetration_um}}},
                        {"model",
                         {{"pinion_dofs", c1.dofs},
                          {"gear_dofs", model.gear_compliance().dofs},
                          {"reference_depth_mm", c1.depth},
                          {"load_half_width_mm", c1.load_half_width},
                          {"flank_samples", static_cast<int>(c1.roll.size())},
                          {"boundary_condition", "bore bonded to a rigid fixed shaft (bore nodes clamped)"}}},
                        {"timing",
                         {{"compliance_s", t.compliance_s},
                          {"compliance_cached", t.compliance_cached},
                          {"evaluation_ms", t.evaluation_ms},
                          {"evaluation_repeats", t.evaluation_repeats}}},
                        {"tooth_pair_stiffness", stiffness_json(run.pair_stiffness, run.iso, run.pair_stiffness_note)},
                        {"config", absolute_path(config)},
                        {"warnings", g.warnings}};
    // Left out when the N positions cannot resolve seven harmonics (N < 15).
    if (s.harmonic_objective_um) j["ste"]["harmonic_objective_um"] = *s.harmonic_objective_um;
    return j;
}

std::string ste_json_text(const contact::SteRunSummary& s, const std::string& config) {
    return to_json(s, config).dump(2) + "\n";
}

std::string ste_csv(const contact::MeshModel& model, const contact::SteEvaluation& e) {
    int lo = 100, hi = -100;
    for (const auto& p : model.positions())
        for (const auto& c : p.candidates) lo = std::min(lo, c.pair), hi = std::max(hi, c.pair);
    CsvTable t;
    t.header = {"position", "pinion_roll_deg", "ste_um"};
    for (int n = lo; n <= hi; ++n) t.header.push_back("load_pair_" + std::to_string(n) + "_N");
    t.header.push_back("mesh_stiffness_N_per_um");
    for (size_t i = 0; i < e.positions.size(); ++i) {
        std::vector<std::string> row{std::to_string(i), num(model.pinion_roll(static_cast<int>(i)) * kDegPerRad),
                                     num(e.positions[i].ste_um)};
        std::vector<double> loads(hi - lo + 1, 0.0);
        const auto& cands = model.positions()[i].candidates;
        for (size_t k = 0; k < cands.size(); ++k) loads[cands[k].pair - lo] = e.positions[i].loads_N[k];
        for (double L : loads) row.push_back(num(L));
        row.push_back(e.ste_mm[i] > 0 ? num(1e-3 * e.total_load_N / e.ste_mm[i]) : "");
        t.add(row);
    }
    return t.str();
}

std::string ste_curve_points_csv(const contact::MeshModel& model, const contact::SteEvaluation& e) {
    CsvTable t;
    t.header = {"pinion_roll_deg", "ste_um", "kind"};
    for (const auto& p : e.curve_points)
        t.add({num(p.L0 / model.geometry().pinion.rb * kDegPerRad), num(1e3 * p.ste_mm), contact::to_string(p.kind)});
    return t.str();
}

SteCurve ste_curve(const contact::MeshModel& model, const contact::SteEvaluation& e) {
    struct Point {
        double L0, ste_mm;
        int order;  // at equal L0 a located point (possibly a left limit) precedes the sample (a right limit)
    };
    std::vector<Point> pts;
    for (size_t i = 0; i < e.positions.size(); ++i)
        pts.push_back({model.positions()[i].L0, e.ste_mm[Eigen::Index(i)], 1});
    for (const auto& p : e.curve_points) pts.push_back({p.L0, p.ste_mm, 0});
    std::stable_sort(pts.begin(), pts.end(),
                     [](const Point& a, const Point& b) { return a.L0 != b.L0 ? a.L0 < b.L0 : a.order < b.order; });
    SteCurve c;
    for (const Point& p : pts)
        c.roll_deg.push_back(p.L0 / model.geometry().pinion.rb * kDegPerRad), c.ste_um.push_back(1e3 * p.ste_mm);
    return c;
}

std::string ste_report(const contact::SteRunSummary& run) {
    const contact::SteSummary& s = run.ste;
    const contact::SteTiming& t = run.timing;
    const PairGeometry& g = run.geometry();
    std::ostringstream o;
    char b[200];
    auto put = [&](const char* label, double v, const char* unit, int prec = 4) {
        std::snprintf(b, sizeof b, "  %-44s %12.*f  %s\n", label, prec, v, unit);
        o << b;
    };
    o << "gearopt ste: static transmission error over one mesh cycle\n\n";
    put(s.extrema_located ? "peak-to-peak (of the curve)" : "peak-to-peak (of the samples)", s.peak_to_peak_um, "um");
    if (s.extrema_located) put("peak-to-peak of the samples alone", s.sampled_peak_to_peak_um, "um");
    put("mean", s.mean_um, "um");
    for (size_t j = 0; j < s.harmonics_um.size(); ++j) {
        char label[64];
        std::snprintf(label, sizeof label, "harmonic %zu of the mesh frequency", j + 1);
        put(label, s.harmonics_um[j].amplitude, "um");
    }
    if (s.harmonic_objective_um) {
        put("average of the first seven harmonics", *s.harmonic_objective_um, "um");
    } else {
        std::snprintf(b, sizeof b, "  %-44s %12s  (%zu positions resolve %zu harmonics; seven need 15)\n",
                      "average of the first seven harmonics", "-", run.evaluation.positions.size(),
                      (run.evaluation.positions.size() - 1) / 2);
        o << b;
    }
    put("mean mesh stiffness k0", 1e-3 * s.stiffness.mean_n_per_mm, "N/um");
    put("mean mesh stiffness per face width",
        1e-3 * s.stiffness.mean_n_per_mm / std::min(g.pinion.face_width, g.gear.face_width), "N/(mm um)");
    put("equivalent mass m_e (eq. 2)", s.equivalent_mass_kg, "kg", 5);
    put("natural frequency omega_n (eq. 10)", s.omega_n_rad_s, "rad/s", 1);
    std::snprintf(b, sizeof b, "  %-44s %12d / %d\n", "pairs in contact (min / max)", s.min_pairs_in_contact,
                  s.max_pairs_in_contact);
    o << b;
    std::snprintf(b, sizeof b, "  %-44s %12.4f / %.4f\n", "largest / smallest load share of a loaded pair",
                  s.max_load_share, s.min_load_share);
    o << b;
    put("contact before A (approach, off the path)", s.approach_extension_mm, "mm");
    put("contact beyond E (recess, off the path)", s.recess_extension_mm, "mm");
    put("theoretical path of contact A-E", g.E - g.A, "mm");
    put("max torque-balance residual (relative)", s.max_torque_residual, "", 2);
    if (s.contact_loss) o << "  note: some position carries no load or did not converge\n";
    put("compliance (both gears)", t.compliance_s, t.compliance_cached ? "s (cached)" : "s (computed)", 3);
    put("one evaluation (median)", t.evaluation_ms, "ms", 3);
    return o.str();
}

std::string contact_zone_marks(const PairGeometry& g) {
    const double A = g.A, pb = g.p_b, end = A + pb;
    if (!(pb > 0) || !(g.E > A)) return "";
    const double tol = 1e-9 * pb;
    auto deg = [&](double L) { return L / g.pinion.rb * kDegPerRad; };
    // A point of the path as it falls in the cycle of pair 0: itself when inside, else shifted by base pitches.
    auto fold = [&](double L) {
        if (L >= A - tol && L <= end + tol) return L;
        double f = A + std::fmod(L - A, pb);
        return f < A ? f + pb : f;
    };
    auto pairs_at = [&](double L0) {
        int n = 0;
        for (int k = -8; k <= 8; ++k)
            if (L0 + k * pb >= g.A && L0 + k * pb <= g.E) ++n;
        return n;
    };
    std::vector<double> cuts{A, end};
    for (int k = -8; k <= 8; ++k) {
        const double L = g.E + k * pb;
        if (L > A + tol && L < end - tol) cuts.push_back(L);
    }
    std::sort(cuts.begin(), cuts.end());
    std::ostringstream e;
    e << "set xrange [" << num(deg(A), 9) << ":" << num(deg(end), 9) << "]\n";  // the cycle, no margin
    int most = 0;
    for (size_t i = 0; i + 1 < cuts.size(); ++i) most = std::max(most, pairs_at(0.5 * (cuts[i] + cuts[i + 1])));
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
        if (cuts[i + 1] - cuts[i] <= tol) continue;
        const int n = pairs_at(0.5 * (cuts[i] + cuts[i + 1]));
        const std::string name = n == 1 ? "single contact" : n == 2 ? "double contact" : std::to_string(n) + " pairs";
        if (n == most && most > 1)
            e << "set object rect from first " << num(deg(cuts[i]), 9) << ", graph 0 to first "
              << num(deg(cuts[i + 1]), 9) << ", graph 1 fc rgb '#e8e8e8' fs solid 1.0 noborder behind\n";
        e << "set label " << gnuplot_single_quoted(name) << " at first " << num(deg(0.5 * (cuts[i] + cuts[i + 1])), 9)
          << ", graph 0.96 center noenhanced textcolor rgb '#555555'\n";
    }
    // A, B, C, D, E where they fall in the cycle; coinciding points share one line and label.
    std::vector<std::pair<double, std::string>> points;
    const std::pair<double, const char*> path[] = {{g.A, "A"}, {g.B, "B"}, {g.C, "C"}, {g.D, "D"}, {g.E, "E"}};
    for (const auto& [L, name] : path) {
        const double f = fold(L);
        auto same =
            std::find_if(points.begin(), points.end(), [&](const auto& p) { return std::abs(p.first - f) < 1e-6; });
        if (same != points.end())
            same->second += std::string(", ") + name;
        else
            points.push_back({f, name});
    }
    for (const auto& [L, name] : points)
        e << "set arrow from first " << num(deg(L), 9) << ", graph 0 to first " << num(deg(L), 9)
          << ", graph 1 nohead dt 3 lw 1.2 lc rgb '#444444'\nset label " << gnuplot_single_quoted(name) << " at first "
          << num(deg(L), 9) << ", graph 0.04 " << (L > end - 0.05 * pb ? "right offset -0.4,0" : "offset 0.4,0")
          << " noenhanced textcolor rgb '#222222'\n";
    return e.str();
}

PlotSpec ste_plot(const contact::SteRunSummary& run, const std::string& context) {
    const contact::MeshModel& model = *run.model;
    const contact::SteEvaluation& e = run.evaluation;
    PlotSpec ste{plot_title("Static transmission error over one mesh cycle", context),
                 "pinion roll angle of pair 0 [deg]",
                 "STE on the line of action [µm]",
                 {},
                 false,
                 false,
                 false,
                 contact_zone_marks(model.geometry()),
                 900,
                 500};
    const SteCurve sc = ste_curve(model, e);
    Series curve{"STE (p-p " + num(run.ste.peak_to_peak_um, 4) + " µm)", sc.roll_deg, sc.ste_um,
                 "lines lw 2 lc rgb '#1f77b4'"};
    Series samples{
        std::to_string(e.positions.size()) + " mesh positions", {}, {}, "points pt 7 ps 0.5 lc rgb '#1f77b4'"};
    for (size_t i = 0; i < e.positions.size(); ++i) {
        samples.x.push_back(model.pinion_roll(static_cast<int>(i)) * kDegPerRad);
        samples.y.push_back(e.positions[i].ste_um);
    }
    Series located{
        "located profile ends, contact changes, extrema", {}, {}, "points pt 6 ps 1.2 lw 2 lc rgb '#d62728'"};
    for (const auto& p : e.curve_points)
        located.x.push_back(p.L0 / model.geometry().pinion.rb * kDegPerRad), located.y.push_back(1e3 * p.ste_mm);
    ste.series = {curve, samples};
    if (!located.x.empty()) ste.series.push_back(located);
    return ste;
}

PlotSpec load_sharing_plot(const contact::SteRunSummary& run, const std::string& context) {
    const contact::MeshModel& model = *run.model;
    const contact::SteEvaluation& e = run.evaluation;
    PlotSpec load{plot_title("Load sharing", context),
                  "pinion roll angle of pair 0 [deg]",
                  "share of the load T1/r_b1",
                  {},
                  false,
                  false,
                  false,
                  contact_zone_marks(model.geometry()) + "set yrange [0:1.1]",
                  900,
                  500};
    std::map<int, Series> pairs;
    for (size_t i = 0; i < e.positions.size(); ++i) {
        const auto& cands = model.positions()[i].candidates;
        for (size_t k = 0; k < cands.size(); ++k) {
            auto& sr = pairs[cands[k].pair];
            sr.title = "pair " + std::to_string(cands[k].pair);
            sr.style = "lines lw 2";
            sr.x.push_back(model.pinion_roll(static_cast<int>(i)) * kDegPerRad);
            sr.y.push_back(e.total_load_N > 0 ? e.positions[i].loads_N[k] / e.total_load_N : 0.0);
        }
    }
    for (auto& [n, sr] : pairs) load.series.push_back(sr);
    return load;
}

PlotSpec ste_spectrum_plot(const contact::SteRunSummary& run, const std::string& context) {
    PlotSpec spec{plot_title("STE spectrum", context),
                  "harmonic of the mesh frequency",
                  "amplitude [µm]",
                  {},
                  false,
                  false,
                  false,
                  "set boxwidth 0.6\nset style fill solid 0.7\nset xtics 1\nset yrange [0:*]",
                  900,
                  500};
    Series bars{"STE harmonics", {}, {}, "boxes lc rgb '#1f77b4'"};
    const auto& h = run.ste.harmonics_um;
    for (size_t j = 0; j < h.size(); ++j) bars.x.push_back(j + 1.0), bars.y.push_back(h[j].amplitude);
    spec.series.push_back(bars);
    return spec;
}

}  // namespace gearopt::io
