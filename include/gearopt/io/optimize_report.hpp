// The reports of `gearopt optimize` (design::optimize_gear): the console text, history.csv and the plots.
// result.json is built in src/io/optimize_report_json.cpp (nlohmann stays out of public headers and of app/).
#pragma once

#include <gearopt/contact/ltca.hpp>
#include <gearopt/design/gear_optimize.hpp>
#include <gearopt/geometry/gear.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/html_report.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>

#include <string>
#include <vector>

namespace gearopt::io {

/// What result.json reports beside the summary and the options.
struct OptimizeRunFacts {
    std::string config;
    double wall_s = 0.0, compliance_s = 0.0;
};

/// result.json as text (built with nlohmann in src/io/optimize_report_json.cpp, so the command needs no JSON header).
std::string optimize_result_json_text(const design::GearOptimizeSummary& s, const design::GearOptimizeOptions& o,
                                      const OptimizeRunFacts& f, const Case& cs);

/// The optimum in the paper's Table 5 form (roll angles and magnitudes of both flanks) and its lengths.
std::string optimum_table(const ReliefDesign& d, const PairGeometry& g);

/// What `gearopt optimize` prints on stdout before the list of files: the header line, the optimum, the
/// peak-to-peak before and after and the objective line (wall_s: the command's wall time).
std::string optimize_report(const design::GearOptimizeSummary& s, const design::GearOptimizeOptions& o,
                            const PairGeometry& g, double wall_s);

/// history.csv: one row per step of the search (a GA or CMA-ES generation, a basin-search start, the polish),
/// each with the exact evaluations, the best exact value, the Kriging predictions and the wall time so far;
/// the GA's own columns on its rows; a last row "certification" with every exact evaluation of the run (the
/// baseline, the case's relief and the certification of the optimum on top of the search) and the certified
/// value.
std::string optimize_history_csv(const design::GearOptimizeSummary& s);

/// A phase of the run as the convergence plot shades it: exact evaluations (first, last] of the trace.
struct OptimizePhase {
    std::string name;
    std::size_t first = 0, last = 0;
};
/// The phases of a run in order (the pipeline's GA screening, CMA-ES, basin hopping and polish; a GA and
/// its polish), from the evaluation counts of its summary.
std::vector<OptimizePhase> optimize_phases(const opt::OptimizeSummary& r);

/// The plots of `gearopt optimize`; `context` is the title's second line (io::case_context).
/// Best exact objective against exact evaluations (log axis), the phases shaded, the reference's objective.
PlotSpec convergence_plot(const design::GearOptimizeSummary& s, const std::string& context = "");
/// STE of the unmodified pair, the case's relief (if any) and the optimum over one mesh cycle, the contact
/// zones and the points A–E marked; `mean_removed` subtracts each curve's mean, so the peak-to-peaks compare.
PlotSpec ste_before_after_plot(const design::GearOptimizeSummary& s, const contact::MeshModel& model, bool mean_removed,
                               const std::string& context = "");
/// The STE harmonics of the same designs side by side.
PlotSpec harmonics_before_after_plot(const design::GearOptimizeSummary& s, const std::string& context = "");

/// report.html of `gearopt optimize`: the result, the optimum in drawing units, STE and harmonics before and
/// after, the K-charts, the convergence with its phases and the search details, then `checks` (sections of
/// the analyses run with the optimum: reliability, Harris map, dynamics), the calculation sheet and the files.
/// `dir` holds the run's SVG files (the staging folder).
HtmlReport optimize_html_report(const design::GearOptimizeSummary& s, const design::GearOptimizeOptions& o,
                                const Case& c, const std::filesystem::path& dir, const std::string& command_line,
                                double wall_s, std::vector<HtmlSection> checks = {});

/// convergence.svg, ste_before_after.svg, ste_before_after_mean_removed.svg and harmonics_before_after.svg.
void write_optimize_plots(const OutputDir& out, const design::GearOptimizeSummary& s, const contact::MeshModel& model,
                          const std::string& context = "");

}  // namespace gearopt::io
