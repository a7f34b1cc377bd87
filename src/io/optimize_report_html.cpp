// report.html of `gearopt optimize` (see io/optimize_report.hpp): the result, the optimum in drawing units,
// STE and harmonics before and after, the K-charts, the convergence and the search, the checks run with
// the optimum, the pair's calculation sheet and the run's files.
#include <gearopt/io/optimize_report.hpp>

#include <gearopt/io/report.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gearopt::io {

namespace {

std::string count(std::size_t n) { return std::to_string(n); }

/// The best exact value after `evaluations` exact evaluations of the trace (+inf before the first success).
double best_after(const opt::OptimizeSummary& r, std::size_t evaluations) {
    double best = HUGE_VAL;
    for (const auto& e : r.trace) {
        if (e.evaluation > evaluations) break;
        best = e.best_so_far;
    }
    return best;
}

HtmlSection result_section(const design::GearOptimizeSummary& s, const design::GearOptimizeOptions& o,
                           const PairGeometry& g, double wall_s) {
    const bool config = s.reference_source == "config";
    HtmlTable pp{"STE peak-to-peak (of the continuous curve) at the design torque",
                 {"design", "peak-to-peak", "mean", "reduction vs unmodified"},
                 {}};
    pp.rows.push_back({"unmodified", decimals(s.baseline_ste.peak_to_peak_um, 4) + " µm",
                       decimals(s.baseline_ste.mean_um, 4) + " µm", "–"});
    if (config) {
        const double red = 100.0 * (1.0 - s.reference_ste.peak_to_peak_um / s.baseline_ste.peak_to_peak_um);
        pp.rows.push_back({"case relief", decimals(s.reference_ste.peak_to_peak_um, 4) + " µm",
                           decimals(s.reference_ste.mean_um, 4) + " µm", decimals(red, 2) + " %"});
    }
    pp.rows.push_back({"optimized", decimals(s.ste.peak_to_peak_um, 4) + " µm", decimals(s.ste.mean_um, 4) + " µm",
                       decimals(s.reduction_percent, 2) + " %"});
    HtmlTable run{"The run", {"quantity", "value"}, {}};
    const opt::OptimizeSummary& r = s.run;
    const bool pipeline = o.optimize.strategy == opt::OptimizeStrategy::pipeline;
    run.rows.push_back({"objective", s.objective_name});
    run.rows.push_back({"objective of the optimum", decimals(s.objective_value, 6) + " µm"});
    run.rows.push_back({std::string("objective of the reference (") + (config ? "case relief" : "unmodified") + ")",
                        decimals(s.reference_objective_value, 6) + " µm"});
    run.rows.push_back(
        {"objective reduction vs the reference", decimals(s.objective_reduction_vs_reference_percent, 2) + " %"});
    if (config)
        run.rows.push_back(
            {"peak-to-peak reduction vs the case relief", decimals(s.reduction_vs_reference_percent, 2) + " %"});
    run.rows.push_back(
        {"optimizer", (pipeline ? std::string("pipeline") : opt::to_string(o.optimize.strategy) + " GA") +
                          (r.polished ? " + " + r.polish_used + " polish" : "")});
    run.rows.push_back({"seed", std::to_string(s.seed)});
    run.rows.push_back({"exact evaluations", count(s.exact_evaluations)});
    run.rows.push_back(
        {"exact STE evaluations (robust and load-range objectives count each sample)", count(s.ste_evaluations)});
    run.rows.push_back({"wall time", decimals(wall_s, 1) + " s"});
    run.rows.push_back({"design torque", decimals(1e-3 * o.torque_Nmm, 3) + " N·m"});
    run.rows.push_back({"largest relief magnitude searched", decimals(o.max_magnitude_um, 1) + " µm"});
    HtmlSection sec{"Result", {HtmlBlock::table_of(pp), HtmlBlock::table_of(run)}};
    if (!s.reference_in_search_range)
        sec.blocks.push_back(
            HtmlBlock::warning("The case's relief lies outside the search range (magnitudes up to "
                               "[optimizer] max_magnitude_um), so the optimum need not beat it."));
    else if (config && s.objective_value > s.reference_objective_value)
        sec.blocks.push_back(HtmlBlock::warning(
            "The optimum does not improve on the case's relief (a longer run or another seed may)."));
    if (s.robust_value) {
        HtmlTable rb{"Robust objective: the optimum over the common error samples", {"statistic", "value"}, {}};
        rb.rows.push_back({"mean peak-to-peak", decimals(s.robust_value->mean_um, 4) + " µm"});
        rb.rows.push_back({"standard deviation", decimals(s.robust_value->std_um, 4) + " µm"});
        if (o.robust) {
            rb.rows.push_back({"samples M", count(o.robust->samples)});
            rb.rows.push_back({"k (objective mean + k std)", decimals(o.robust->k, 3)});
        }
        sec.blocks.push_back(HtmlBlock::table_of(rb));
    }
    if (s.level_pp && !s.level_pp->empty()) {
        HtmlTable lr{"Load-range objective: the optimum's peak-to-peak at each level",
                     {"torque", "of the design torque", "peak-to-peak"},
                     {}};
        for (std::size_t i = 0; i < s.level_pp->size() && i < s.level_torques_Nmm.size(); ++i)
            lr.rows.push_back({decimals(1e-3 * s.level_torques_Nmm[i], 2) + " N·m",
                               decimals(100.0 * s.level_torques_Nmm[i] / o.torque_Nmm, 1) + " %",
                               decimals((*s.level_pp)[i], 4) + " µm"});
        sec.blocks.push_back(HtmlBlock::table_of(lr));
    }
    (void)g;
    return sec;
}

HtmlSection search_section(const design::GearOptimizeSummary& s, const std::filesystem::path& dir) {
    const opt::OptimizeSummary& r = s.run;
    HtmlTable ph{
        "Phases (exact evaluations in order)", {"phase", "exact evaluations", "from", "to", "best at its end"}, {}};
    for (const OptimizePhase& p : optimize_phases(r))
        ph.rows.push_back({p.name, count(p.last - p.first), count(p.first + 1), count(p.last),
                           std::isfinite(best_after(r, p.last)) ? decimals(best_after(r, p.last), 6) + " µm" : "–"});
    HtmlSection sec{"Convergence and search",
                    {HtmlBlock::figure(dir / "convergence.svg",
                                       "Best exact objective so far against the exact evaluations (log axis), each "
                                       "phase of the run shaded and named; dashed: the reference's objective."),
                     HtmlBlock::table_of(ph)}};
    if (r.pipeline) {
        const opt::PipelineResult& p = *r.pipeline;
        HtmlTable b{"Search details (basins)", {"quantity", "value"}, {}};
        for (const opt::SurrogateDecision& d : p.surrogate_decisions)
            b.rows.push_back({"surrogate for the " + d.phase, std::string(d.on ? "on" : "off") + ": " + d.why});
        if (!p.surrogate_decisions.empty())
            b.rows.push_back({"Kriging predictions (every reported value is exact)", count(p.surrogate_predictions)});
        if (p.ga_evaluations > 0) b.rows.push_back({"surrogate GA: best", decimals(p.ga_best, 6) + " µm"});
        b.rows.push_back({"CMA-ES runs (with restarts)", count(p.cmaes_runs)});
        if (p.cmaes_evaluations > 0) b.rows.push_back({"CMA-ES: best", decimals(p.cmaes_best, 6) + " µm"});
        b.rows.push_back({"basin search: starts", count(p.basins.starts)});
        b.rows.push_back({"basins found", count(p.basins.basins.size())});
        if (p.basin_evaluations > 0) b.rows.push_back({"basin search: best", decimals(p.basin_best, 6) + " µm"});
        const std::size_t independent = p.basins.independent_starts();
        if (!p.basins.basins.empty())
            b.rows.push_back({"best basin reached by", count(p.basins.basins.front().hits) + " starts, " +
                                                           count(p.basins.basins.front().independent_hits) +
                                                           " of them independent"});
        b.rows.push_back({"independent starts (initial designs and random points)", count(independent)});
        b.rows.push_back({"a better basin would have been found with 95 % probability if it drew at least",
                          decimals(100 * opt::detectable_share(independent), 3) + " % of the independent starts"});
        b.rows.push_back({"why the search stopped", p.basins.stop_reason});
        b.rows.push_back({"final polish", p.polish_used + ", " + count(p.polish_evaluations) + " evaluations (" +
                                              p.polish_stop_reason + ")"});
        sec.blocks.push_back(HtmlBlock::table_of(b));
    }
    return sec;
}

HtmlSection harmonics_section(const design::GearOptimizeSummary& s, const std::filesystem::path& dir) {
    const bool config = s.reference_source == "config";
    HtmlTable h{"STE harmonics [µm]", {"harmonic", "unmodified"}, {}};
    if (config) h.header.push_back("case relief");
    h.header.push_back("optimized");
    for (std::size_t j = 0; j < s.ste.harmonics_um.size(); ++j) {
        std::vector<std::string> row{std::to_string(j + 1)};
        auto amp = [&](const contact::SteSummary& st) {
            return j < st.harmonics_um.size() ? decimals(st.harmonics_um[j].amplitude, 4) : std::string("–");
        };
        row.push_back(amp(s.baseline_ste));
        if (config) row.push_back(amp(s.reference_ste));
        row.push_back(amp(s.ste));
        h.rows.push_back(row);
    }
    return {"Harmonics before and after",
            {HtmlBlock::figure(dir / "harmonics_before_after.svg",
                               "Amplitudes of the STE harmonics of the mesh frequency, before and after."),
             HtmlBlock::table_of(h)}};
}
}  // namespace

HtmlReport optimize_html_report(const design::GearOptimizeSummary& s, const design::GearOptimizeOptions& o,
                                const Case& c, const std::filesystem::path& dir, const std::string& command_line,
                                double wall_s, std::vector<HtmlSection> checks) {
    const PairGeometry& g = c.geometry;
    HtmlReport r;
    r.title = "gearopt optimize: tip and root relief for minimum STE";
    r.subtitle = case_context(c.config, o.torque_Nmm);
    r.facts = run_facts(command_line, {{"case file", absolute_path(c.config.path)}});
    r.warnings = g.warnings;
    r.sections.push_back(result_section(s, o, g, wall_s));
    HtmlSection design{"The optimum in drawing units",
                       {HtmlBlock::table_of(relief_drawing_table(s.design, g, "Optimum"))}};
    if (s.reference_source == "config")
        design.blocks.push_back(HtmlBlock::table_of(relief_drawing_table(s.reference_design, g, "Case relief")));
    design.blocks.push_back(HtmlBlock::paragraph(
        "The same optimum in the paper's Table 5 form (start roll angles and magnitudes), as printed:"));
    design.blocks.push_back(HtmlBlock::preformatted(optimum_table(s.design, g)));
    r.sections.push_back(design);
    r.sections.push_back(
        {"STE before and after",
         {HtmlBlock::figure(
              dir / "ste_before_after.svg",
              "STE over one mesh cycle against the roll angle of pair 0. Shaded: the zone with more pairs "
              "on the theoretical path of contact; dotted lines: the points A–E of the path where they "
              "fall in this cycle (E − p_b, where the pair ahead leaves, shares B's line)."),
          HtmlBlock::figure(dir / "ste_before_after_mean_removed.svg",
                            "The same curves, each less its mean: the peak-to-peaks compare on one scale.")}});
    r.sections.push_back(harmonics_section(s, dir));
    r.sections.push_back(
        {"K-charts of the optimum",
         {HtmlBlock::figure(dir / "modification_pinion.svg",
                            "Pinion: relief against the diameter, as a drawing gives it, with the tolerance band "
                            "(modification_pinion.csv is the table)."),
          HtmlBlock::figure(dir / "modification_gear.svg",
                            "Gear: relief against the diameter, with the tolerance band."),
          HtmlBlock::figure(dir / "kchart.svg",
                            "Both flanks against the roll angle (deviation from the involute; the gear dashed).")}});
    r.sections.push_back(search_section(s, dir));
    for (auto& sec : checks) r.sections.push_back(std::move(sec));
    r.sections.push_back({"Gear pair", {HtmlBlock::preformatted(calculation_sheet(g, s.design, c.config.title))}});
    r.sections.push_back(files_section(
        dir, {{"result.json", "every figure of the run: the optimum, before and after, the options"},
              {"history.csv",
               "one row per GA or CMA-ES generation, basin-search start and polish (exact evaluations, "
               "best, Kriging predictions, wall time so far), then the certification"},
              {"modification_pinion.csv", "the pinion's manufacturing table: relief against diameter, tolerance band"},
              {"modification_gear.csv", "the gear's manufacturing table"},
              {"convergence.svg", "convergence plot"},
              {"ste_before_after.svg", "STE before and after"},
              {"ste_before_after_mean_removed.svg", "the same, mean removed"},
              {"harmonics_before_after.svg", "harmonics before and after"},
              {"kchart.svg", "K-chart on the roll angle"},
              {"modification_pinion.svg", "K-chart of the pinion on the diameter"},
              {"modification_gear.svg", "K-chart of the gear on the diameter"},
              {"reliability.json", "the Monte Carlo of the optimum under manufacturing tolerances"},
              {"samples.csv", "its samples"},
              {"harris.json", "the Harris map: peak-to-peak against load"},
              {"harris.csv", "its table"},
              {"dynamics.json", "the dynamic check"},
              {"sweep.csv", "its frequency sweeps"}}));
    return r;
}

}  // namespace gearopt::io
