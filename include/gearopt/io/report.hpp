// Serialisation of the geometry and STE stages: the printed calculation sheet, the STE tables and report.
// Their JSON (geometry.json, ste.json, the relief object) is built in src/io/json_reports.hpp, private to
// io/ and app/, so that no public header includes nlohmann-json.
#pragma once

#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/relief.hpp>

#include <string>
#include <vector>

namespace gearopt::io {

/// Relief lengths on the line of action and start diameters of both flanks (the rows printed beside the
/// roll angles of the paper's Table 5).
std::string relief_units_table(const ReliefDesign& d, const PairGeometry& g);

/// The human-readable calculation sheet.
std::string calculation_sheet(const PairGeometry& g, const ReliefDesign& d, const std::string& title);

}  // namespace gearopt::io

#include <gearopt/io/html_report.hpp>

namespace gearopt::io {

/// A relief in the terms of a drawing (ISO 21771): per gear the amounts C_a, C_f [µm], the lengths L_Ca,
/// L_Cf [mm], the start diameters d_Ca, d_Cf [mm], the start roll angles [deg] and the flank ends d_a, d_Nf.
HtmlTable relief_drawing_table(const ReliefDesign& d, const PairGeometry& g, const std::string& caption);

}  // namespace gearopt::io

#include <gearopt/contact/ltca.hpp>
#include <gearopt/contact/ste_run.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/plot.hpp>

namespace gearopt::io {

/// ste.json as written: the evaluation, its summary, the tooth-pair stiffness, `config` (the case file
/// read) and the geometry's warnings (built by to_json in src/io/json_reports.hpp).
std::string ste_json_text(const contact::SteRunSummary& s, const std::string& config);

/// The per-position table of ste.csv.
std::string ste_csv(const contact::MeshModel& model, const contact::SteEvaluation& e);

/// The located curve points of ste_curve_points.csv (pinion roll angle, STE, kind).
std::string ste_curve_points_csv(const contact::MeshModel& model, const contact::SteEvaluation& e);

/// The STE curve as plotted: the samples and the located curve points in order of the pinion roll angle
/// [deg, µm]; a jump at a profile end shows as a vertical step.
struct SteCurve {
    std::vector<double> roll_deg, ste_um;
};
SteCurve ste_curve(const contact::MeshModel& model, const contact::SteEvaluation& e);

/// The printed STE report.
std::string ste_report(const contact::SteRunSummary& s);

/// gnuplot commands (PlotSpec::extra) for a plot against the pinion roll angle of pair 0 over one mesh
/// cycle, L0 in [A, A + p_b]: the zones with more pairs on the path of contact shaded and named (single,
/// double contact), the points A–E of the path marked where they fall in the cycle (E − p_b is where the
/// pair ahead leaves, so E shares B's line when 1 < eps_alpha < 2).
std::string contact_zone_marks(const PairGeometry& g);

/// The plots of `gearopt ste`: the STE curve with its samples and located points, the load sharing of
/// every pair, the STE spectrum. `context` is the title's second line (io::case_context).
PlotSpec ste_plot(const contact::SteRunSummary& s, const std::string& context = "");
PlotSpec load_sharing_plot(const contact::SteRunSummary& s, const std::string& context = "");
PlotSpec ste_spectrum_plot(const contact::SteRunSummary& s, const std::string& context = "");

/// The sections of the STE page (figures, the relief, the pair), with the SVGs of `gearopt ste` in `dir`.
std::vector<HtmlSection> ste_html_sections(const contact::SteRunSummary& s, const std::filesystem::path& dir,
                                           const std::string& case_title);
/// report.html of `gearopt ste`.
HtmlReport ste_html_report(const contact::SteRunSummary& s, const CaseConfig& config, const std::filesystem::path& dir,
                           const std::string& command_line);

}  // namespace gearopt::io
