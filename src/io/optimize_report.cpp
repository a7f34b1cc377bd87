// The console text, history.csv and plots of gearopt optimize (see optimize_report.hpp).
#include <gearopt/io/optimize_report.hpp>

#include <gearopt/common/units.hpp>
#include <gearopt/io/plot.hpp>
#include <gearopt/io/report.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gearopt::io {

std::string optimum_table(const ReliefDesign& d, const PairGeometry& g) {
    std::string s =
        "  Optimal profile modifications (" + std::string(to_string(d.shape)) + ", the paper's Table 5 form)\n";
    s += "           alpha_ts [deg]  mag_t [um]  alpha_rs [deg]  mag_r [um]  alpha_re [deg]\n";
    char b[200];
    for (int k = 0; k < 2; ++k) {
        const FlankRelief& f = k == 0 ? d.pinion : d.gear;
        std::snprintf(b, sizeof b, "  %-8s %14.4f %11.3f %15.4f %11.3f %15.4f\n", k == 0 ? "pinion" : "gear",
                      f.tip_start_roll * kDegPerRad, f.tip_mag_um, f.root_start_roll * kDegPerRad, f.root_mag_um,
                      (k == 0 ? g.roll1.sap : g.roll2.sap) * kDegPerRad);
        s += b;
    }
    return s + relief_units_table(d, g);
}

std::string optimize_report(const design::GearOptimizeSummary& s, const design::GearOptimizeOptions& o,
                            const PairGeometry& g, double wall_s) {
    const opt::OptimizeSummary& r = s.run;
    const bool pipeline = o.optimize.strategy == opt::OptimizeStrategy::pipeline;
    std::string t =
        "gearopt optimize: " + (pipeline ? std::string("pipeline") : opt::to_string(o.optimize.strategy) + " GA") +
        (r.polished ? " + " + r.polish_used + " polish" : "") + ", seed " + std::to_string(s.seed) + "\n\n" +
        optimum_table(s.design, g) + "\n";
    char b[400];
    std::snprintf(b, sizeof b,
                  "  STE peak to peak (the paper's Table 4 form)\n           unmodified   optimized   reduction\n"
                  "  p-p [um] %10.4f %11.4f %10.2f %%\n",
                  s.baseline_ste.peak_to_peak_um, s.ste.peak_to_peak_um, s.reduction_percent);
    t += b;
    const bool config = s.reference_source == "config";
    if (config) {
        // The case's own relief (a drawing's) is the reference the optimum is measured against.
        std::snprintf(b, sizeof b,
                      "           case relief  optimized   reduction\n  p-p [um] %10.4f %11.4f %10.2f %%\n",
                      s.reference_ste.peak_to_peak_um, s.ste.peak_to_peak_um, s.reduction_vs_reference_percent);
        t += b;
    }
    t += "\n";
    std::snprintf(b, sizeof b,
                  "  objective %s = %.6f um (%s: %.6f um, %.2f %% lower); %zu exact evaluations (polish %zu), %zu "
                  "surrogate predictions, %.1f s\n",
                  s.objective_name.c_str(), s.objective_value, config ? "the case's relief" : "unmodified",
                  s.reference_objective_value, s.objective_reduction_vs_reference_percent, s.exact_evaluations,
                  r.polish_evaluations, r.surrogate_predictions, wall_s);
    t += b;
    if (!s.reference_in_search_range)
        t += "  note: the case's relief lies outside the search range (magnitudes up to [optimizer] "
             "max_magnitude_um), so the optimum need not beat it\n";
    else if (config && s.objective_value > s.reference_objective_value)
        t += "  note: the optimum does not improve on the case's relief (a longer run or another seed may)\n";
    // What a budget covers: the search; the baseline, the reference and the certification are counted on top.
    std::snprintf(b, sizeof b, "  exact evaluations: %zu in the search", s.search_evaluations);
    t += b;
    if (pipeline) t += " (budget " + std::to_string(o.optimize.pipeline.budget) + ")";
    t += " + " + std::to_string(s.bookkeeping_evaluations) +
         " (the baseline, the case's relief when given, and the certification of the optimum";
    if (s.resolution_evaluations > 0) {
        std::snprintf(b, sizeof b,
                      "; %zu of them the optimum's designs with each relief below the resolution made 0 or the "
                      "resolution, and polishes of the others with those held, the best kept: %.6f um searched, "
                      "%.6f um reported",
                      s.resolution_evaluations, s.search_best_value, s.objective_value);
        t += b;
    }
    t += ")\n";
    return t;
}

std::string optimize_history_csv(const design::GearOptimizeSummary& s) {
    const opt::OptimizeSummary& r = s.run;
    CsvTable hist{{"phase", "step", "exact_evaluations", "best_um", "surrogate_predictions", "wall_time_s",
                   "population_mean_um", "online_um", "offline_um", "surrogate_rmse_um", "surrogate_rank_correlation"},
                  {}};
    auto finite = [](double v) { return std::isfinite(v) ? num(v) : std::string(); };
    // The GA's own columns of generation `g` (empty if it has none).
    auto ga_columns = [&](std::size_t g) -> std::vector<std::string> {
        if (g >= r.ga.history.size()) return {"", "", "", "", ""};
        const opt::GenerationRecord& h = r.ga.history[g];
        return {finite(h.mean), num(h.online), num(h.offline),
                h.surrogate && h.surrogate->compared ? num(h.surrogate->rmse) : "",
                h.surrogate && h.surrogate->spearman ? num(*h.surrogate->spearman) : ""};
    };
    auto add = [&](const std::string& phase, std::size_t step, std::size_t evaluations, double best,
                   std::size_t predictions, double seconds, std::vector<std::string> ga) {
        std::vector<std::string> row{phase,        std::to_string(step),        std::to_string(evaluations),
                                     finite(best), std::to_string(predictions), num(seconds)};
        row.insert(row.end(), ga.begin(), ga.end());
        hist.add(row);
    };
    if (r.pipeline) {
        for (const opt::PipelineHistoryRow& h : r.pipeline->history)
            add(h.phase, h.step, h.evaluations, h.best, h.surrogate_predictions, h.seconds,
                h.phase == "surrogate GA" ? ga_columns(h.step) : ga_columns(r.ga.history.size()));
    } else {
        const std::string phase = r.surrogate_predictions > 0 ? "surrogate GA" : "GA";
        std::size_t cum_pred = 0;
        for (const auto& h : r.ga.history) {
            if (h.surrogate) cum_pred += h.surrogate->novel_candidates;
            add(phase, h.generation, h.evaluations, h.best, cum_pred, h.seconds, ga_columns(h.generation));
        }
        if (r.polished)
            add("polish", 0, r.evaluations, r.best_value, cum_pred, r.global_seconds + r.polish_seconds,
                ga_columns(r.ga.history.size()));
    }
    // The evaluations outside the search (the baseline, the case's relief, the certification of the optimum),
    // counted on top of the budget; the value is the certified objective.
    add("certification", 0, s.exact_evaluations, s.objective_value, r.surrogate_predictions, r.seconds,
        ga_columns(r.ga.history.size()));
    return hist.str();
}

std::vector<OptimizePhase> optimize_phases(const opt::OptimizeSummary& r) {
    std::vector<OptimizePhase> phases;
    std::size_t at = 0;
    auto add = [&](const std::string& name, std::size_t evaluations) {
        if (evaluations == 0) return;
        phases.push_back({name, at, at + evaluations});
        at += evaluations;
    };
    if (r.pipeline) {
        const opt::PipelineResult& p = *r.pipeline;
        add("surrogate GA", p.ga_evaluations);
        add("CMA-ES", p.cmaes_evaluations);
        add("basin search", p.basin_evaluations);
        add(p.polish_used + " polish", p.polish_evaluations);
    } else {
        add(r.surrogate_predictions > 0 ? "surrogate GA" : "GA", r.global_evaluations);
        add(r.polish_used + " polish", r.polish_evaluations);
    }
    // What the phases do not account for (a restart, the certification) stays unlabelled.
    return phases;
}

namespace {
const char* kBefore = "#7f7f7f";  // the unmodified pair: grey
const char* kReference = "#ff7f0e";
const char* kAfter = "#1f77b4";

std::string reference_name(const design::GearOptimizeSummary& s) {
    return s.reference_source == "config" ? "case relief" : "unmodified";
}
}  // namespace

PlotSpec convergence_plot(const design::GearOptimizeSummary& s, const std::string& context) {
    PlotSpec conv{plot_title("Convergence: best exact " + s.objective_name + " so far", context),
                  "exact evaluations",
                  "best objective so far [µm]",
                  {},
                  false,
                  false,
                  true,
                  "",
                  900,
                  500};
    Series tr{"best so far (optimum " + num(s.objective_value, 6) + " µm)",
              {},
              {},
              "steps lw 2 lc rgb '" + std::string(kAfter) + "'"};
    for (const auto& e : s.run.trace)
        if (std::isfinite(e.best_so_far)) tr.x.push_back(double(e.evaluation)), tr.y.push_back(e.best_so_far);
    std::string extra;
    const double last = tr.x.empty() ? 1.0 : tr.x.back();
    int shade = 0;
    for (const OptimizePhase& p : optimize_phases(s.run)) {
        const double from = double(p.first), to = std::min(double(p.last), last);
        if (to <= from) continue;
        if (shade++ % 2 == 0)
            extra += "set object rect from first " + num(from + 0.5, 9) + ", graph 0 to first " + num(to + 0.5, 9) +
                     ", graph 1 fc rgb '#eef3fa' fs solid 1.0 noborder behind\n";
        // A short phase is named below the others, its label ending at the phase.
        const bool narrow = to - from < 0.15 * last;
        extra += "set label " + gnuplot_single_quoted(p.name) + " at first " + num(narrow ? to : 0.5 * (from + to), 9) +
                 (narrow ? ", graph 0.90 right" : ", graph 0.96 center") + " noenhanced textcolor rgb '#444444'\n";
    }
    conv.series.push_back(tr);
    if (!tr.x.empty()) {
        // The reference's objective, for scale: where the search started from.
        Series ref{reference_name(s) + " (" + num(s.reference_objective_value, 6) + " µm)",
                   {1.0, last},
                   {s.reference_objective_value, s.reference_objective_value},
                   "lines dt 2 lw 1.5 lc rgb '" + std::string(kBefore) + "'"};
        conv.series.push_back(ref);
    }
    conv.extra = extra + "set xrange [0:" + num(last + 1, 9) + "]";
    return conv;
}

PlotSpec ste_before_after_plot(const design::GearOptimizeSummary& s, const contact::MeshModel& model, bool mean_removed,
                               const std::string& context) {
    PlotSpec ste{plot_title(mean_removed ? "STE before and after, mean removed (the peak-to-peak compared)"
                                         : "STE before and after",
                            context),
                 "pinion roll angle of pair 0 [deg]",
                 mean_removed ? "STE − mean STE [µm]" : "STE [µm]",
                 {},
                 false,
                 false,
                 false,
                 contact_zone_marks(model.geometry()),
                 900,
                 500};
    auto series = [&](const contact::SteEvaluation& e, const contact::SteSummary& st, const std::string& name,
                      const char* colour, const char* dash) {
        SteCurve c = ste_curve(model, e);
        if (mean_removed)
            for (double& v : c.ste_um) v -= st.mean_um;
        return Series{name + " (p-p " + num(st.peak_to_peak_um, 4) + " µm" +
                          (mean_removed ? "" : ", mean " + num(st.mean_um, 4) + " µm") + ")",
                      c.roll_deg, c.ste_um, "lines lw 2 " + std::string(dash) + "lc rgb '" + colour + "'"};
    };
    ste.series = {series(s.baseline, s.baseline_ste, "unmodified", kBefore, "")};
    if (s.reference_source == "config")
        ste.series.push_back(series(s.reference, s.reference_ste, "case relief", kReference, "dt 2 "));
    ste.series.push_back(series(s.eval, s.ste, "optimized", kAfter, ""));
    return ste;
}

PlotSpec harmonics_before_after_plot(const design::GearOptimizeSummary& s, const std::string& context) {
    const bool ref = s.reference_source == "config";
    const double width = ref ? 0.26 : 0.36;
    PlotSpec spec{
        plot_title("STE harmonics before and after", context),
        "harmonic of the mesh frequency",
        "amplitude [µm]",
        {},
        false,
        false,
        false,
        "set boxwidth " + num(width, 3) + "\nset style fill solid 0.85 noborder\nset xtics 1\nset yrange [0:*]",
        900,
        450};
    auto bars = [&](const contact::SteSummary& st, const std::string& name, const char* colour, double shift) {
        Series b{name, {}, {}, "boxes lc rgb '" + std::string(colour) + "'"};
        for (size_t j = 0; j < st.harmonics_um.size(); ++j)
            b.x.push_back(double(j + 1) + shift), b.y.push_back(st.harmonics_um[j].amplitude);
        return b;
    };
    spec.series.push_back(bars(s.baseline_ste, "unmodified", kBefore, ref ? -width : -0.5 * width));
    if (ref) spec.series.push_back(bars(s.reference_ste, "case relief", kReference, 0.0));
    spec.series.push_back(bars(s.ste, "optimized", kAfter, ref ? width : 0.5 * width));
    return spec;
}

void write_optimize_plots(const OutputDir& out, const design::GearOptimizeSummary& s, const contact::MeshModel& model,
                          const std::string& context) {
    write_plot(out.file("convergence"), convergence_plot(s, context));
    write_plot(out.file("ste_before_after"), ste_before_after_plot(s, model, false, context));
    write_plot(out.file("ste_before_after_mean_removed"), ste_before_after_plot(s, model, true, context));
    write_plot(out.file("harmonics_before_after"), harmonics_before_after_plot(s, context));
}

}  // namespace gearopt::io
