// Console tables, CSV files and plots of gearopt bench (see the header).
#include <gearopt/bench/report.hpp>

#include <gearopt/io/plot.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace gearopt::bench {

namespace {
constexpr double kBenchPlotFloor = 1e-4;  // relative errors below are drawn at this level (log axis)

std::string bench_pct(const std::optional<Quartiles>& q) {
    if (!q) return "null";
    char b[80];
    std::snprintf(b, sizeof b, "%.3g [%.3g, %.3g]", 100 * q->median, 100 * q->q25, 100 * q->q75);
    return b;
}

std::string bench_num_or_null(const std::optional<double>& v, const char* fmt) {
    if (!v) return "null";
    char b[40];
    std::snprintf(b, sizeof b, fmt, *v);
    return b;
}

std::string bench_pad(const char* fmt, const std::string& s) {
    char b[400];
    std::snprintf(b, sizeof b, fmt, s.c_str());
    return b;
}
}  // namespace

std::string seconds_label(double seconds) {
    char b[40];
    std::snprintf(b, sizeof b, "%g", seconds);
    return b;
}

std::string target_label(double target) { return seconds_label(100 * target) + "pct"; }

std::string best_known_how(const BenchSummary& s) {
    const BenchBestKnown& bk = s.best_known;
    if (bk.given)
        return "given (--best-known or the best-known file) (" + io::num(*bk.given, 10) +
               " um); found here: " + io::num(bk.found, 10) + " um";
    return "best exact value over all " + std::to_string(s.methods.size() * s.seeds) + " runs (" +
           io::num(bk.over_runs, 10) + " um, " + bk.method + " seed " + std::to_string(bk.seed) +
           "), refined by an NLopt BOBYQA polish of " + std::to_string(bk.refined.evaluations) +
           " exact evaluations from that point (initial step 0.02, " + bk.refined.stop_reason + ")";
}

namespace {
void bench_table_headers(const BenchSummary& s, io::CsvTable& csv, std::ostringstream& evals, std::ostringstream& time,
                         std::ostringstream& target) {
    const BenchMethodSummary& first = s.methods.front();
    for (const auto& e : first.at_evaluations)
        csv.header.push_back("median_error_at_" + std::to_string(e.evaluations) + "_evals");
    for (const auto& e : first.at_seconds) csv.header.push_back("median_error_at_" + seconds_label(e.seconds) + "_s");
    for (const auto& t : first.targets)
        for (const char* k : {"evals_to_", "seconds_to_"}) {
            csv.header.push_back(k + target_label(t.target));
            csv.header.push_back(k + target_label(t.target) + "_success");
        }
    evals << bench_pad("%-20s", "method");
    time << bench_pad("%-20s", "method");
    for (const auto& e : first.at_evaluations) evals << bench_pad(" %22s", std::to_string(e.evaluations) + " evals");
    for (const auto& e : first.at_seconds) time << bench_pad(" %22s", seconds_label(e.seconds) + " s");
    evals << "\n";
    time << "\n";
    target << bench_pad("%-20s", "method");
    for (const auto& t : first.targets) {
        const std::string p = seconds_label(100 * t.target) + "%";
        target << bench_pad(" %14s", "evals to " + p) << bench_pad(" %14s", "s to " + p);
    }
    target << "\n";
}

// One method's rows of the three tables and its summary.csv row.
void bench_method_rows(const BenchMethodSummary& m, std::size_t budget, io::CsvTable& csv, std::ostringstream& evals,
                       std::ostringstream& time, std::ostringstream& target) {
    std::vector<std::string> row{m.name, std::to_string(m.runs.size()), std::to_string(budget)};
    evals << bench_pad("%-20s", m.name);
    time << bench_pad("%-20s", m.name);
    for (const auto& e : m.at_evaluations) {
        row.push_back(e.error ? io::num(e.error->median) : "");
        evals << bench_pad(" %22s", bench_pct(e.error));
    }
    for (const auto& e : m.at_seconds) {
        row.push_back(e.error ? io::num(e.error->median) : "");
        time << bench_pad(" %22s", e.error                 ? bench_pct(e.error)
                                   : e.error_final_carried ? "(" + bench_pct(e.error_final_carried) + ")"
                                                           : "null");
    }
    evals << "\n";
    time << "\n";
    target << bench_pad("%-20s", m.name);
    for (const auto& t : m.targets) {
        const TargetStats& ts = t.stats;
        row.push_back(ts.median_evaluations ? io::num(*ts.median_evaluations) : "");
        row.push_back(io::num(ts.success_rate));
        row.push_back(ts.median_seconds ? io::num(*ts.median_seconds) : "");
        row.push_back(io::num(ts.success_rate));
        const std::string rate = " (" + bench_num_or_null(ts.success_rate, "%.2f") + ")";
        target << bench_pad(" %14s", bench_num_or_null(ts.median_evaluations, "%.0f") + rate)
               << bench_pad(" %14s", bench_num_or_null(ts.median_seconds, "%.3g") + rate);
    }
    target << "\n";
    csv.add(row);
}
}  // namespace

BenchTables bench_tables(const BenchSummary& s) {
    io::CsvTable csv{{"method", "seeds", "budget"}, {}};
    std::ostringstream evals, time, target;
    if (!s.methods.empty()) bench_table_headers(s, csv, evals, time, target);
    for (const auto& m : s.methods) bench_method_rows(m, s.budget, csv, evals, time, target);
    return {evals.str(), time.str(), target.str(), csv.str()};
}

std::string break_even_text(const BenchSummary& s) {
    if (!s.break_even) return "break-even: not computed (needs both surrogate-ga and paper-ga in --methods)\n";
    const BreakEven& be = *s.break_even;
    const BreakEvenCheck& c = *s.break_even_check;
    char line[400];
    std::snprintf(line, sizeof line,
                  "break-even (surrogate-ga vs paper-ga, target %.3g %%: %s)\n"
                  "  exact evaluation %.4f ms; evaluations to target: surrogate %s, GA %s; overhead to target: "
                  "surrogate %s s, GA %s s; surrogate overhead per generation %s ms\n",
                  100 * be.target, be.target_rule.c_str(), 1e3 * s.eval_seconds,
                  bench_num_or_null(be.surrogate_evaluations, "%.0f").c_str(),
                  bench_num_or_null(be.ga_evaluations, "%.0f").c_str(),
                  bench_num_or_null(be.surrogate_overhead_s, "%.3g").c_str(),
                  bench_num_or_null(be.ga_overhead_s, "%.3g").c_str(),
                  bench_num_or_null(be.surrogate_overhead_per_generation_ms, "%.3g").c_str());
    std::string t = line;
    std::snprintf(line, sizeof line,
                  "  break_even_eval_ms = %s (%s)\n  check at this cost: predicted faster %s, observed faster %s "
                  "(median seconds to target: surrogate %s, GA %s)\n",
                  bench_num_or_null(be.eval_ms, "%.4g").c_str(), be.note.c_str(), c.predicted_faster.c_str(),
                  c.observed_faster.c_str(), bench_num_or_null(c.surrogate_seconds, "%.3g").c_str(),
                  bench_num_or_null(c.ga_seconds, "%.3g").c_str());
    return t + line;
}

std::string bench_traces_csv(const BenchSummary& s) {
    io::CsvTable tr{{"method", "seed", "evaluation", "value_um", "ok", "best_so_far_um", "seconds"}, {}};
    for (const auto& m : s.methods)
        for (const auto& r : m.runs)
            for (const auto& e : r.trace)
                tr.add({m.name, std::to_string(r.seed), std::to_string(e.evaluation), io::num(e.value),
                        e.ok ? "1" : "0", io::num(e.best_so_far), io::num(e.seconds, 6)});
    return tr.str();
}

namespace {
// One method's median curve and quartile band against evaluations (log-spaced) and wall time.
void bench_method_curves(const BenchMethodSummary& m, std::size_t mi, const BenchSummary& s, double t_min, double t_max,
                         io::PlotSpec& pe, io::PlotSpec& pt) {
    const double best_known = s.best_known.value;
    // gnuplot cycles 8 colours: the dash pattern tells methods of the same colour apart.
    const std::string colour = " lt " + std::to_string(1 + mi % 8);
    const std::string style = "lines lw 2 dt " + std::to_string(1 + mi / 8) + colour;
    const std::string band_style = "filledcurves fs transparent solid 0.12 noborder" + colour;
    io::Series se{m.name, {}, {}, style}, st{m.name, {}, {}, style};
    io::Series be{"", {}, {}, band_style}, bt{"", {}, {}, band_style};  // quartile bands [q25, q75]
    std::size_t last = 0;
    for (int i = 0; i <= 120; ++i) {
        const auto n = static_cast<std::size_t>(std::round(std::pow(double(s.budget), i / 120.0)));
        if (n == last) continue;
        last = n;
        if (const auto q = error_at_evaluations(m.runs, n, best_known)) {
            se.x.push_back(double(n)), se.y.push_back(std::max(kBenchPlotFloor, q->median));
            be.x.push_back(double(n)), be.y.push_back(std::max(kBenchPlotFloor, q->q25)),
                be.y_high.push_back(std::max(kBenchPlotFloor, q->q75));
        }
    }
    for (int i = 0; i <= 120; ++i) {
        const double t = t_min * std::pow(t_max / t_min, i / 120.0);
        if (const auto q = error_at_seconds(m.runs, t, best_known)) {
            st.x.push_back(t), st.y.push_back(std::max(kBenchPlotFloor, q->median));
            bt.x.push_back(t), bt.y.push_back(std::max(kBenchPlotFloor, q->q25)),
                bt.y_high.push_back(std::max(kBenchPlotFloor, q->q75));
        }
    }
    if (!se.x.empty()) pe.series.push_back(be), pe.series.push_back(se);
    if (!st.x.empty()) pt.series.push_back(bt), pt.series.push_back(st);
}
}  // namespace

void write_bench_plots(const std::filesystem::path& folder, const BenchSummary& s) {
    const std::string seeds = std::to_string(s.seeds);
    io::PlotSpec pe{"Relative error vs exact evaluations: median, band q25-q75 (" + seeds + " seeds)",
                    "exact evaluations",
                    "relative error to best-known",
                    {},
                    false,
                    true,
                    true,
                    "set key outside right\nset yrange [1e-4:*]\nset format y '10^{%L}'",
                    1100,
                    600};
    io::PlotSpec pt{"Relative error vs wall time: median, band q25-q75 (" + seeds + " seeds, all overhead included)",
                    "wall time [s]",
                    "relative error to best-known",
                    {},
                    false,
                    true,
                    true,
                    "set key outside right\nset yrange [1e-4:*]\nset format y '10^{%L}'",
                    1100,
                    600};
    double t_min = 1e300, t_max = 0.0;
    for (const auto& m : s.methods)
        for (const auto& r : m.runs)
            if (!r.trace.empty())
                t_min = std::min(t_min, r.trace.front().seconds), t_max = std::max(t_max, r.trace.back().seconds);
    t_min = std::max(t_min, 1e-5);
    for (std::size_t mi = 0; mi < s.methods.size(); ++mi)
        bench_method_curves(s.methods[mi], mi, s, t_min, t_max, pe, pt);
    io::write_plot(folder / "error_vs_evaluations", pe);
    io::write_plot(folder / "error_vs_seconds", pt);
}

}  // namespace gearopt::bench

namespace gearopt::bench {

PanelTables panel_tables(const std::vector<PanelProfile>& profiles) {
    PanelTables t;
    if (profiles.empty()) return t;
    std::ostringstream e, s, csv;
    e << bench_pad("%-20s", "method");
    s << bench_pad("%-20s", "method");
    csv << "method,runs";
    for (std::size_t n : profiles.front().evaluations) {
        e << bench_pad(" %9s", std::to_string(n));
        csv << ",within_at_" << n << "_evals";
    }
    for (double x : profiles.front().seconds) {
        s << bench_pad(" %9s", seconds_label(x) + " s");
        csv << ",within_at_" << seconds_label(x) << "_s";
    }
    e << "\n";
    s << "\n";
    csv << "\n";
    for (const PanelProfile& p : profiles) {
        e << bench_pad("%-20s", p.method);
        s << bench_pad("%-20s", p.method);
        csv << p.method << "," << p.runs;
        char b[40];
        for (double f : p.at_evaluations) {
            std::snprintf(b, sizeof b, " %8.1f%%", 100 * f);
            e << b;
            csv << "," << io::num(f, 6);
        }
        for (double f : p.at_seconds) {
            std::snprintf(b, sizeof b, " %8.1f%%", 100 * f);
            s << b;
            csv << "," << io::num(f, 6);
        }
        e << "\n";
        s << "\n";
        csv << "\n";
    }
    t.evals = e.str();
    t.time = s.str();
    t.csv = csv.str();
    return t;
}

std::string panel_pair_table(const std::vector<std::string>& pairs, const std::vector<const BenchSummary*>& summaries) {
    std::ostringstream o;
    o << bench_pad("%-20s", "method");
    for (const auto& p : pairs) o << bench_pad(" %16s", p.substr(0, 16));
    o << "\n";
    if (summaries.empty()) return o.str();
    for (std::size_t k = 0; k < summaries.front()->methods.size(); ++k) {
        o << bench_pad("%-20s", summaries.front()->methods[k].name);
        for (const BenchSummary* s : summaries) {
            const BenchMethodSummary& m = s->methods[k];
            std::vector<double> e;
            std::size_t within = 0;
            for (const BenchRun& r : m.runs) {
                e.push_back(relative_error(r.best_value, s->best_known.value));
                within += e.back() <= 0.01;
            }
            std::sort(e.begin(), e.end());
            char b[60];
            std::snprintf(b, sizeof b, " %8.3g%% %2zu/%-3zu", 100 * e[(e.size() - 1) / 2], within, e.size());
            o << b;
        }
        o << "\n";
    }
    return o.str();
}

void write_panel_plots(const std::filesystem::path& folder, const std::vector<PanelProfile>& profiles, double target,
                       std::size_t pairs) {
    const std::string what = "fraction of the pair x seed runs within " + seconds_label(100 * target) +
                             " % of the best-known (" + std::to_string(pairs) + " pairs)";
    auto spec = [&](const std::string& title, const std::string& x_label) {
        return io::PlotSpec{title, x_label, what, {}, false, true, false, "set key outside right\nset yrange [0:1]",
                            1100,  600};
    };
    io::PlotSpec pe = spec("Panel data profile against exact evaluations", "exact evaluations");
    io::PlotSpec pt = spec("Panel data profile against wall time", "wall time [s]");
    for (const PanelProfile& p : profiles) {
        io::Series se{p.method, {}, {}, "lines"}, st{p.method, {}, {}, "lines"};
        for (std::size_t i = 0; i < p.evaluations.size(); ++i)
            se.x.push_back(double(p.evaluations[i])), se.y.push_back(p.at_evaluations[i]);
        for (std::size_t i = 0; i < p.seconds.size(); ++i)
            st.x.push_back(p.seconds[i]), st.y.push_back(p.at_seconds[i]);
        pe.series.push_back(se);
        pt.series.push_back(st);
    }
    io::write_plot(folder / "profile_vs_evaluations", pe);
    io::write_plot(folder / "profile_vs_seconds", pt);
}

}  // namespace gearopt::bench
