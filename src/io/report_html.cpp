// The relief in drawing terms and report.html of `gearopt ste` (see io/report.hpp).
#include <gearopt/io/report.hpp>

#include <gearopt/common/units.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/stiffness_report.hpp>

#include <cstdio>

namespace gearopt::io {

HtmlTable relief_drawing_table(const ReliefDesign& d, const PairGeometry& g, const std::string& caption) {
    const ReliefStartForms p = start_forms(d.pinion, g.pinion, g.roll1), w = start_forms(d.gear, g.gear, g.roll2);
    HtmlTable t{caption + " (" + to_string(d.shape) + " relief)", {"quantity", "symbol", "pinion", "gear", "unit"}, {}};
    auto row = [&](const char* what, const char* symbol, double a, double b, int digits, const char* unit) {
        t.rows.push_back({what, symbol, decimals(a, digits), decimals(b, digits), unit});
    };
    row("tip relief amount", "C_a", d.pinion.tip_mag_um, d.gear.tip_mag_um, 2, "µm");
    row("tip relief length on the line of action, from the tip", "L_Ca", p.tip_length_mm, w.tip_length_mm, 3, "mm");
    row("tip relief start diameter", "d_Ca", p.tip_diameter_mm, w.tip_diameter_mm, 3, "mm");
    row("tip relief start roll angle", "ξ_Ca", p.tip_roll_deg, w.tip_roll_deg, 3, "°");
    row("root relief amount", "C_f", d.pinion.root_mag_um, d.gear.root_mag_um, 2, "µm");
    row("root relief length on the line of action, from the start of active profile", "L_Cf", p.root_length_mm,
        w.root_length_mm, 3, "mm");
    row("root relief start diameter", "d_Cf", p.root_diameter_mm, w.root_diameter_mm, 3, "mm");
    row("root relief start roll angle", "ξ_Cf", p.root_roll_deg, w.root_roll_deg, 3, "°");
    row("tip diameter (end of the tip relief)", "d_a", 2 * g.pinion.ra, 2 * g.gear.ra, 3, "mm");
    row("start of active profile (end of the root relief)", "d_Nf", 2 * g.r_sap1, 2 * g.r_sap2, 3, "mm");
    return t;
}

std::vector<HtmlSection> ste_html_sections(const contact::SteRunSummary& run, const std::filesystem::path& dir,
                                           const std::string& case_title) {
    const contact::SteSummary& s = run.ste;
    const PairGeometry& g = run.geometry();
    HtmlTable r{"", {"quantity", "value", "unit"}, {}};
    auto add = [&](const std::string& what, double v, int digits, const char* unit) {
        r.rows.push_back({what, decimals(v, digits), unit});
    };
    add(s.extrema_located ? "STE peak-to-peak (of the continuous curve)" : "STE peak-to-peak (of the samples)",
        s.peak_to_peak_um, 4, "µm");
    if (s.extrema_located) add("STE peak-to-peak of the samples alone", s.sampled_peak_to_peak_um, 4, "µm");
    add("mean STE", s.mean_um, 4, "µm");
    for (std::size_t j = 0; j < s.harmonics_um.size(); ++j)
        add("harmonic " + std::to_string(j + 1) + " of the mesh frequency", s.harmonics_um[j].amplitude, 4, "µm");
    if (s.harmonic_objective_um)
        add("average of the first seven harmonics", *s.harmonic_objective_um, 4, "µm");
    else
        r.rows.push_back({"average of the first seven harmonics", "not resolved (fewer than 15 mesh positions)", ""});
    add("mean mesh stiffness k0", 1e-3 * s.stiffness.mean_n_per_mm, 2, "N/µm");
    add("natural frequency ω_n (paper eq. 10)", s.omega_n_rad_s, 0, "rad/s");
    add("natural frequency ω_n / 2π", s.omega_n_rad_s / kTwoPi, 1, "Hz");
    r.rows.push_back({"pairs in contact (min / max)",
                      std::to_string(s.min_pairs_in_contact) + " / " + std::to_string(s.max_pairs_in_contact), ""});
    add("contact before A (approach, off the path)", s.approach_extension_mm, 4, "mm");
    add("contact beyond E (recess, off the path)", s.recess_extension_mm, 4, "mm");
    add("torque", 1e-3 * run.torque_Nmm, 3, "N·m");
    add("mesh positions (samples)", double(run.evaluation.positions.size()), 0, "");
    std::vector<HtmlSection> out;
    out.push_back({"Static transmission error",
                   {HtmlBlock::table_of(r),
                    HtmlBlock::figure(dir / "ste.svg",
                                      "STE over one mesh cycle against the roll angle of pair 0. Shaded: the zone with "
                                      "more pairs on the theoretical path of contact; dotted lines: the points A–E of "
                                      "the path where they fall in this cycle (E − p_b, where the pair ahead leaves, "
                                      "shares B's line for a contact ratio between 1 and 2). Circles: the located "
                                      "profile ends, contact changes and extrema; the peak-to-peak is that of the "
                                      "curve through them."),
                    HtmlBlock::figure(dir / "load_sharing.svg", "Share of the load carried by each tooth pair."),
                    HtmlBlock::figure(dir / "spectrum.svg", "Amplitudes of the STE harmonics.")}});
    out.push_back({"Tooth-pair stiffness", {HtmlBlock::preformatted(stiffness_report(run.pair_stiffness, run.iso))}});
    out.push_back({"Relief analysed", {HtmlBlock::table_of(relief_drawing_table(run.relief, g, "The design"))}});
    out.push_back({"Gear pair", {HtmlBlock::preformatted(calculation_sheet(g, run.relief, case_title))}});
    return out;
}

HtmlReport ste_html_report(const contact::SteRunSummary& s, const CaseConfig& config, const std::filesystem::path& dir,
                           const std::string& command_line) {
    HtmlReport r;
    r.title = "gearopt ste: static transmission error";
    r.subtitle = case_context(config, s.torque_Nmm);
    r.facts = run_facts(command_line, {{"case file", absolute_path(config.path)}});
    r.warnings = s.geometry().warnings;
    r.sections = ste_html_sections(s, dir, config.title);
    r.sections.push_back(files_section(dir, {{"ste.json", "every figure of this page"},
                                             {"ste.csv", "STE, loads and stiffness at each mesh position"},
                                             {"ste_curve_points.csv", "the located breakpoints and extrema"},
                                             {"ste.svg", "the STE plot"},
                                             {"load_sharing.svg", "the load sharing plot"},
                                             {"spectrum.svg", "the STE spectrum"}}));
    return r;
}

}  // namespace gearopt::io
