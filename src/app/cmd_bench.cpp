// `gearopt bench CONFIG [--seeds N] [--budget N] [--methods LIST] [--quick] [--extra-cost-ms X] [--threads N]
// [--out DIR]`: every method x seed on the same exact evaluator (the mesh model is built once and shared);
// error against exact evaluations and against wall time, evaluations / time to 1 % and 5 %, and the
// break-even exact-evaluation cost of the surrogate GA against the paper's GA (benchmark.hpp).
// Writes bench.json, traces.csv, summary.csv and SVG plots.
#include "commands.hpp"
#include "common.hpp"

#include <gearopt/common/error.hpp>
#include <gearopt/contact/ltca.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/optimize_config.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>
#include <gearopt/optimize/benchmark.hpp>
#include <gearopt/optimize/gear_problem.hpp>
#include <gearopt/optimize/random.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

namespace gearopt::app {

namespace {
struct BenchOptions {
    std::string config;
    std::optional<long long> seeds, budget;
    long long first_seed = 1;
    std::optional<double> best_known;
    std::optional<std::string> methods, out;
    bool quick = false;
    double extra_cost_ms = 0.0;
    int threads = 1;
};

const std::vector<std::pair<std::string, std::size_t>> kEvalBudgets = {
    {"100", 100}, {"250", 250}, {"500", 500}, {"1000", 1000}, {"2500", 2500}, {"5000", 5000}};
const std::vector<std::pair<std::string, double>> kTimes = {{"0.1", 0.1}, {"0.3", 0.3}, {"1", 1.0}, {"3", 3.0}, {"10", 10.0}};
constexpr double kPlotFloor = 1e-4;  // relative errors below are drawn at this level (log axis)

nlohmann::json opt_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

std::string pct(const std::optional<opt::Quartiles>& q) {
    if (!q) return "null";
    char b[80];
    std::snprintf(b, sizeof b, "%.3g [%.3g, %.3g]", 100 * q->median, 100 * q->q25, 100 * q->q75);
    return b;
}

std::string num_or_null(const std::optional<double>& v, const char* fmt) {
    if (!v) return "null";
    char b[40];
    std::snprintf(b, sizeof b, fmt, *v);
    return b;
}

std::vector<std::string> split_methods(const std::string& list) {
    std::vector<std::string> out;
    std::stringstream s(list);
    std::string m;
    while (std::getline(s, m, ','))
        if (!m.empty()) out.push_back(m);
    return out;
}

/// Mean wall time of one exact evaluation at random points (at most 200 evaluations or about 2 s).
double measure_eval_seconds(const opt::Problem& problem) {
    opt::Rng rng(987654321);
    const opt::Bounds b = problem.bounds();
    std::vector<double> x(problem.dimension());
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t n = 0;
    double elapsed = 0.0;
    while (n < 200 && (n < 5 || elapsed < 2.0)) {
        for (std::size_t k = 0; k < x.size(); ++k) x[k] = b.lower[k] + rng.uniform() * (b.upper[k] - b.lower[k]);
        (void)problem.evaluate(x);
        ++n;
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return elapsed / double(n);
}

/// The checked method list of --methods (default: all); seeds and budget are checked here too.
std::vector<std::string> bench_checked_methods(const BenchOptions& o, long long seeds, long long budget) {
    require(seeds >= 1 && seeds <= 1000, "--seeds", "N", seeds, "the rule: 1 <= N <= 1000");
    if (o.best_known)
        require(std::isfinite(*o.best_known) && *o.best_known > 0.0, "--best-known", "X", *o.best_known, "the rule: X > 0");
    require(o.first_seed >= 0 && o.first_seed <= 1000000000, "--first-seed", "N", o.first_seed,
            "the rule: 0 <= N <= 1e9");
    require(budget >= 100 && budget <= 1000000, "--budget", "N", budget, "the rule: 100 <= N <= 1000000");
    require(std::isfinite(o.extra_cost_ms) && o.extra_cost_ms >= 0.0 && o.extra_cost_ms <= 10000.0, "--extra-cost-ms",
            "X", o.extra_cost_ms, "the rule: 0 <= X <= 10000");
    require(o.threads >= 0 && o.threads <= 256, "--threads", "N", o.threads, "the rule: 0 <= threads <= 256");
    const std::vector<std::string> all = opt::benchmark_methods();
    std::vector<std::string> methods = o.methods ? split_methods(*o.methods) : all;
    for (const auto& m : methods)
        require(std::find(all.begin(), all.end(), m) != all.end(), "--methods", "method", m,
                "the rule: a comma-separated list of gearopt bench methods (see --help)");
    require(!methods.empty(), "--methods", "LIST", *o.methods, "the rule: at least one method");
    return methods;
}

using BenchRuns = std::map<std::string, std::vector<opt::BenchRun>>;

/// The best-known value: the best exact value over all runs, refined by a long BOBYQA polish from its
/// point (on the evaluator without the extra cost: the value does not depend on it), or --best-known.
struct BenchBestKnown {
    double value = 0.0;           // the reference of the relative errors
    double over_runs = 0.0;       // before the refinement
    double found = 0.0;           // the best found here (runs and refinement)
    const opt::BenchRun* run = nullptr;
    opt::PolishResult refined;
};

BenchBestKnown bench_best_known(const BenchRuns& runs, const opt::Problem& base, const std::optional<double>& given) {
    BenchBestKnown bk;
    for (const auto& [m, rs] : runs)
        for (const auto& r : rs)
            if (!r.best_x.empty() && (!bk.run || r.best_value < bk.run->best_value)) bk.run = &r;
    if (!bk.run) throw NumericalError("no run of any method found a design whose evaluation succeeded");
    bk.over_runs = bk.run->best_value;
    opt::PolishOptions refine;
    refine.algorithm = opt::LocalAlgorithm::bobyqa;
    refine.max_evaluations = 3000;
    refine.initial_step = 0.02;
    refine.xtol_abs = 1e-9;
    std::cerr << "gearopt bench: refining the best-known value (BOBYQA, 3000 evaluations, from the best point of "
              << bk.run->method << " seed " << bk.run->seed << ")...\n";
    bk.refined = opt::polish(base, bk.run->best_x, refine);
    bk.found = std::min(bk.over_runs, bk.refined.best_value);
    // A given best-known makes tables of separate runs comparable; a run that beats it says so.
    bk.value = given ? std::min(*given, bk.found) : bk.found;
    if (given && bk.found < *given)
        std::fprintf(stderr, "gearopt bench: this run found %.9g um, below --best-known %.9g: using it\n", bk.found, *given);
    require(bk.value > 0.0, "gearopt bench", "best_known", bk.value, "the rule: a positive objective (relative errors)");
    return bk;
}

/// The console tables and summary.csv, filled method by method.
struct BenchTables {
    io::CsvTable summary{{"method", "seeds", "budget"}, {}};
    std::ostringstream evals, time, target;
};

void bench_table_headers(BenchTables& t) {
    for (const auto& [k, n] : kEvalBudgets) t.summary.header.push_back("median_error_at_" + k + "_evals");
    for (const auto& [k, s] : kTimes) t.summary.header.push_back("median_error_at_" + k + "_s");
    for (const char* h : {"evals_to_1pct", "evals_to_1pct_success", "seconds_to_1pct", "seconds_to_1pct_success",
                          "evals_to_5pct", "evals_to_5pct_success", "seconds_to_5pct", "seconds_to_5pct_success"})
        t.summary.header.push_back(h);
    char line[400];
    std::snprintf(line, sizeof line, "%-20s", "method");
    t.evals << line;
    t.time << line;
    for (const auto& [k, n] : kEvalBudgets) std::snprintf(line, sizeof line, " %22s", (k + " evals").c_str()), t.evals << line;
    for (const auto& [k, s] : kTimes) std::snprintf(line, sizeof line, " %22s", (k + " s").c_str()), t.time << line;
    t.evals << "\n";
    t.time << "\n";
    std::snprintf(line, sizeof line, "%-20s %14s %14s %14s %14s\n", "method", "evals to 1%", "s to 1%", "evals to 5%", "s to 5%");
    t.target << line;
}

/// Errors at the evaluation budgets and wall times, and the evaluations / seconds to 1 % and 5 %:
/// the method's JSON fields, its summary.csv columns and its rows of the console tables.
void bench_method_errors(const std::vector<opt::BenchRun>& rs, const std::string& m, double best_known,
                         nlohmann::json& mj, std::vector<std::string>& row, BenchTables& t) {
    char line[400];
    std::snprintf(line, sizeof line, "%-20s", m.c_str());
    t.evals << line;
    t.time << line;
    for (const auto& [k, n] : kEvalBudgets) {
        const auto q = opt::error_at_evaluations(rs, n, best_known);
        mj["median_error_at_evals"][k] = q ? nlohmann::json(q->median) : nlohmann::json(nullptr);
        mj["quartiles_error_at_evals"][k] = q ? nlohmann::json({q->q25, q->median, q->q75}) : nlohmann::json(nullptr);
        row.push_back(q ? io::num(q->median) : "");
        std::snprintf(line, sizeof line, " %22s", pct(q).c_str());
        t.evals << line;
    }
    for (const auto& [k, s] : kTimes) {
        const auto q = opt::error_at_seconds(rs, s, best_known);
        const auto qc = opt::error_at_seconds(rs, s, best_known, true);
        mj["median_error_at_seconds"][k] = q ? nlohmann::json(q->median) : nlohmann::json(nullptr);
        mj["quartiles_error_at_seconds"][k] = q ? nlohmann::json({q->q25, q->median, q->q75}) : nlohmann::json(nullptr);
        mj["median_error_at_seconds_final_carried"][k] = qc ? nlohmann::json(qc->median) : nlohmann::json(nullptr);
        row.push_back(q ? io::num(q->median) : "");
        std::snprintf(line, sizeof line, " %22s", q ? pct(q).c_str() : qc ? ("(" + pct(qc) + ")").c_str() : "null");
        t.time << line;
    }
    t.evals << "\n";
    t.time << "\n";
    std::snprintf(line, sizeof line, "%-20s", m.c_str());
    t.target << line;
    for (const auto& [tag, target] : std::vector<std::pair<std::string, double>>{{"1pct", 0.01}, {"5pct", 0.05}}) {
        const opt::TargetStats ts = opt::target_stats(rs, target, best_known);
        mj["evals_to_" + tag] = {{"median", opt_json(ts.median_evaluations)}, {"success_rate", ts.success_rate}};
        mj["seconds_to_" + tag] = {{"median", opt_json(ts.median_seconds)}, {"success_rate", ts.success_rate}};
        row.push_back(ts.median_evaluations ? io::num(*ts.median_evaluations) : "");
        row.push_back(io::num(ts.success_rate));
        row.push_back(ts.median_seconds ? io::num(*ts.median_seconds) : "");
        row.push_back(io::num(ts.success_rate));
        const std::string ev = num_or_null(ts.median_evaluations, "%.0f") + " (" + num_or_null(ts.success_rate, "%.2f") + ")";
        const std::string se = num_or_null(ts.median_seconds, "%.3g") + " (" + num_or_null(ts.success_rate, "%.2f") + ")";
        std::snprintf(line, sizeof line, " %14s %14s", ev.c_str(), se.c_str());
        t.target << line;
    }
    t.target << "\n";
}

/// One method's entry of bench.json (and its rows of the tables).
nlohmann::json bench_method_json(const std::vector<opt::BenchRun>& rs, const std::string& m, long long budget,
                                 double best_known, BenchTables& t) {
    nlohmann::json mj;
    mj["name"] = m;
    mj["seeds"] = static_cast<long long>(rs.size());
    std::vector<std::string> row{m, std::to_string(rs.size()), std::to_string(budget)};
    bench_method_errors(rs, m, best_known, mj, row, t);
    std::vector<double> finals, secs;
    for (const auto& r : rs) {
        finals.push_back(r.best_value);
        secs.push_back(r.trace.empty() ? 0.0 : r.trace.back().seconds);
    }
    std::sort(finals.begin(), finals.end());
    std::sort(secs.begin(), secs.end());
    {  // Moré–Wild data profiles (seeds as the problem set)
        const std::vector<double> kappas{1, 2, 5, 10, 20, 50, 100, 200, 500, 1000};
        nlohmann::json dp = nlohmann::json::array();
        for (double tau : {1e-1, 1e-2, 1e-3})
            dp.push_back({{"tau", tau}, {"kappa", kappas}, {"fraction", opt::data_profile(rs, tau, best_known, 8, kappas)}});
        mj["data_profile"] = dp;
    }
    mj["median_final_value_um"] = finals[finals.size() / 2];
    mj["runs"] = nlohmann::json::array();  // each run's best design: reproducible best-known points
    for (const auto& r : rs)
        mj["runs"].push_back({{"seed", static_cast<long long>(r.seed)}, {"best_um", r.best_value}, {"best_x", r.best_x}});
    mj["median_run_seconds"] = secs[secs.size() / 2];
    t.summary.add(row);
    return mj;
}

/// Break-even of surrogate-ga against paper-ga: bench.json's break_even fields and the console text.
std::string bench_break_even(const std::optional<opt::BreakEven>& be, BenchRuns& runs, double eval_s,
                             double best_known, nlohmann::json& j) {
    std::ostringstream t_be;
    if (!be) {
        j["break_even_eval_ms"] = nullptr;
        j["break_even"] = {{"note", "needs both surrogate-ga and paper-ga in --methods"}};
        t_be << "break-even: not computed (needs both surrogate-ga and paper-ga in --methods)\n";
        return t_be.str();
    }
    nlohmann::json bj;
    bj["target"] = be->target;
    bj["target_rule"] = be->target_rule;
    bj["eval_ms_measured"] = 1e3 * eval_s;
    bj["surrogate_evals_to_target"] = opt_json(be->surrogate_evaluations);
    bj["ga_evals_to_target"] = opt_json(be->ga_evaluations);
    bj["surrogate_overhead_to_target_s"] = opt_json(be->surrogate_overhead_s);
    bj["ga_overhead_to_target_s"] = opt_json(be->ga_overhead_s);
    bj["surrogate_overhead_per_generation_ms"] = opt_json(be->surrogate_overhead_per_generation_ms);
    bj["break_even_eval_ms"] = opt_json(be->eval_ms);
    bj["note"] = be->note;
    // The check at this run's cost: predicted winner against the measured times to the target.
    const auto ts = opt::target_stats(runs["surrogate-ga"], be->target, best_known);
    const auto tg = opt::target_stats(runs["paper-ga"], be->target, best_known);
    std::string predicted = "undefined", observed = "undefined";
    if (be->eval_ms) predicted = 1e3 * eval_s > *be->eval_ms ? "surrogate-ga" : "paper-ga";
    else if (be->surrogate_evaluations && be->ga_evaluations) predicted = "paper-ga";
    if (ts.median_seconds && tg.median_seconds) observed = *ts.median_seconds < *tg.median_seconds ? "surrogate-ga" : "paper-ga";
    bj["check"] = {{"surrogate_seconds_to_target", opt_json(ts.median_seconds)},
                   {"ga_seconds_to_target", opt_json(tg.median_seconds)},
                   {"predicted_faster", predicted},
                   {"observed_faster", observed}};
    j["break_even"] = bj;
    j["break_even_eval_ms"] = opt_json(be->eval_ms);
    char line[400];
    std::snprintf(line, sizeof line,
                  "break-even (surrogate-ga vs paper-ga, target %.3g %%: %s)\n"
                  "  exact evaluation %.4f ms; evaluations to target: surrogate %s, GA %s; overhead to target: "
                  "surrogate %s s, GA %s s; surrogate overhead per generation %s ms\n",
                  100 * be->target, be->target_rule.c_str(), 1e3 * eval_s,
                  num_or_null(be->surrogate_evaluations, "%.0f").c_str(), num_or_null(be->ga_evaluations, "%.0f").c_str(),
                  num_or_null(be->surrogate_overhead_s, "%.3g").c_str(), num_or_null(be->ga_overhead_s, "%.3g").c_str(),
                  num_or_null(be->surrogate_overhead_per_generation_ms, "%.3g").c_str());
    t_be << line;
    std::snprintf(line, sizeof line,
                  "  break_even_eval_ms = %s (%s)\n  check at this cost: predicted faster %s, observed faster %s "
                  "(median seconds to target: surrogate %s, GA %s)\n",
                  num_or_null(be->eval_ms, "%.4g").c_str(), be->note.c_str(), predicted.c_str(), observed.c_str(),
                  num_or_null(ts.median_seconds, "%.3g").c_str(), num_or_null(tg.median_seconds, "%.3g").c_str());
    t_be << line;
    return t_be.str();
}

/// traces.csv: every exact evaluation of every run.
std::string bench_traces_csv(const std::vector<std::string>& methods, BenchRuns& runs) {
    io::CsvTable tr{{"method", "seed", "evaluation", "value_um", "ok", "best_so_far_um", "seconds"}, {}};
    for (const auto& m : methods)
        for (const auto& r : runs[m])
            for (const auto& e : r.trace)
                tr.add({m, std::to_string(r.seed), std::to_string(e.evaluation), io::num(e.value), e.ok ? "1" : "0",
                        io::num(e.best_so_far), io::num(e.seconds, 6)});
    return tr.str();
}

/// Plots: median relative error per method against evaluations and wall time (log axes, floor kPlotFloor).
void bench_plots(const io::OutputDir& out, const std::vector<std::string>& methods, BenchRuns& runs, long long seeds,
                 long long budget, double best_known) {
    io::PlotSpec pe{"Relative error vs exact evaluations: median, band q25-q75 (" + std::to_string(seeds) + " seeds)", "exact evaluations",
                    "relative error to best-known", {}, false, true, true, "set key outside right\nset yrange [1e-4:*]\nset format y '10^{%L}'", 1100, 600};
    io::PlotSpec pt{"Relative error vs wall time: median, band q25-q75 (" + std::to_string(seeds) + " seeds, all overhead included)",
                    "wall time [s]", "relative error to best-known", {}, false, true, true, "set key outside right\nset yrange [1e-4:*]\nset format y '10^{%L}'", 1100, 600};
    double t_min = 1e300, t_max = 0.0;
    for (const auto& m : methods)
        for (const auto& r : runs[m])
            if (!r.trace.empty()) t_min = std::min(t_min, r.trace.front().seconds), t_max = std::max(t_max, r.trace.back().seconds);
    t_min = std::max(t_min, 1e-5);
    for (std::size_t mi = 0; mi < methods.size(); ++mi) {
        const std::string& m = methods[mi];
        const auto& rs = runs[m];
        // gnuplot cycles 8 colours: the dash pattern tells methods of the same colour apart.
        const std::string colour = " lt " + std::to_string(1 + mi % 8);
        const std::string style = "lines lw 2 dt " + std::to_string(1 + mi / 8) + colour;
        const std::string band_style = "filledcurves fs transparent solid 0.12 noborder" + colour;
        io::Series se{m, {}, {}, style}, st{m, {}, {}, style};
        io::Series be{"", {}, {}, band_style}, bt{"", {}, {}, band_style};  // quartile bands [q25, q75]
        std::size_t last = 0;
        for (int i = 0; i <= 120; ++i) {
            const auto n = static_cast<std::size_t>(std::round(std::pow(double(budget), i / 120.0)));
            if (n == last) continue;
            last = n;
            if (const auto q = opt::error_at_evaluations(rs, n, best_known)) {
                se.x.push_back(double(n)), se.y.push_back(std::max(kPlotFloor, q->median));
                be.x.push_back(double(n)), be.y.push_back(std::max(kPlotFloor, q->q25)), be.y_high.push_back(std::max(kPlotFloor, q->q75));
            }
        }
        for (int i = 0; i <= 120; ++i) {
            const double t = t_min * std::pow(t_max / t_min, i / 120.0);
            if (const auto q = opt::error_at_seconds(rs, t, best_known)) {
                st.x.push_back(t), st.y.push_back(std::max(kPlotFloor, q->median));
                bt.x.push_back(t), bt.y.push_back(std::max(kPlotFloor, q->q25)), bt.y_high.push_back(std::max(kPlotFloor, q->q75));
            }
        }
        if (!se.x.empty()) pe.series.push_back(be), pe.series.push_back(se);
        if (!st.x.empty()) pt.series.push_back(bt), pt.series.push_back(st);
    }
    io::write_plot(out.file("error_vs_evaluations"), pe);
    io::write_plot(out.file("error_vs_seconds"), pt);
}

int run_bench(const BenchOptions& o) {
    const auto t_start = std::chrono::steady_clock::now();
    const long long seeds = o.seeds.value_or(o.quick ? 3 : 15);
    const long long budget = o.budget.value_or(o.quick ? 1000 : 5000);
    const std::vector<std::string> methods = bench_checked_methods(o, seeds, budget);

    const io::Case c = io::load_case(o.config);
    require_analysable(c.geometry, o.config);
    const contact::EvaluatorSettings es = io::read_evaluator_settings(c.config);
    io::OptimizeSettings s = io::read_optimize_settings(c.config);
    print_warnings(c.geometry);
    io::OutputDir out = open_output(o.out, "bench");

    const contact::MeshModelBuild build = build_model("bench", c.geometry, es, ", built once for all runs...");
    const opt::GearReliefProblem base(build.model, s.shape, s.objective, c.config.pair.torque_Nmm, s.max_magnitude_um);
    const opt::DelayedProblem delayed(base, o.extra_cost_ms);
    const opt::Problem& problem = o.extra_cost_ms > 0.0 ? static_cast<const opt::Problem&>(delayed) : base;

    opt::BenchSettings bs;
    bs.ga = s.ga;
    bs.surrogate = s.surrogate;
    bs.surrogate.ga = s.ga;
    bs.polish = s.polish_options;
    bs.pipeline = s.pipeline;
    bs.threads = static_cast<unsigned>(o.threads);

    const double eval_s = measure_eval_seconds(problem);
    std::fprintf(stderr, "gearopt bench: one exact evaluation %.4f ms (extra cost %.3g ms included); %zu methods x %lld seeds, budget %lld\n",
                 1e3 * eval_s, o.extra_cost_ms, methods.size(), seeds, budget);

    BenchRuns runs;
    for (const auto& m : methods) {
        for (long long seed = o.first_seed; seed < o.first_seed + seeds; ++seed) {
            opt::BenchRun r = opt::run_method(problem, m, static_cast<std::uint64_t>(seed), static_cast<std::size_t>(budget), bs);
            std::fprintf(stderr, "  %-20s seed %3lld: best %9.5f um  %5zu exact evals  %7.2f s\n", m.c_str(), seed,
                         r.best_value, r.trace.size(), r.trace.empty() ? 0.0 : r.trace.back().seconds);
            runs[m].push_back(std::move(r));
        }
    }

    const BenchBestKnown bk = bench_best_known(runs, base, o.best_known);
    const double best_known = bk.value;

    // Break-even of surrogate-ga against paper-ga.
    std::optional<opt::BreakEven> be;
    if (runs.count("surrogate-ga") && runs.count("paper-ga"))
        be = opt::break_even(runs["surrogate-ga"], runs["paper-ga"], best_known, eval_s);

    // ---- tables ----
    nlohmann::json j;
    j["best_known"] = best_known;
    j["best_known_how"] = "best exact value over all " + std::to_string(methods.size() * std::size_t(seeds)) +
                          " runs (" + io::num(bk.over_runs, 10) + " um, " + bk.run->method + " seed " +
                          std::to_string(bk.run->seed) + "), refined by an NLopt BOBYQA polish of " +
                          std::to_string(bk.refined.evaluations) + " exact evaluations from that point (initial step 0.02, " +
                          bk.refined.stop_reason + ")";
    j["best_known_before_refinement"] = bk.over_runs;
    j["best_known_found_here"] = bk.found;
    if (o.best_known) j["best_known_how"] = "given by --best-known (" + io::num(*o.best_known, 10) + " um); found here: " + io::num(bk.found, 10) + " um";
    j["best_known_x"] = bk.refined.best_value < bk.over_runs ? bk.refined.best_x : bk.run->best_x;
    j["error_definition"] = "relative error = (best-so-far exact objective - best_known) / best_known (a fraction, not %)";
    j["config"] = o.config;
    j["objective"] = opt::to_string(s.objective);
    j["seeds"] = seeds;
    j["first_seed"] = o.first_seed;
    j["budget"] = budget;
    j["extra_cost_ms"] = o.extra_cost_ms;
    j["eval_ms"] = 1e3 * eval_s;
    j["threads"] = o.threads;
    j["hardware_threads"] = std::thread::hardware_concurrency();
    j["compliance_s"] = build.compliance_seconds;
    j["skipped_methods"] = nlohmann::json::array();
    for (const auto& [m, why] : opt::skipped_methods()) j["skipped_methods"].push_back({{"name", m}, {"reason", why}});
    j["methods"] = nlohmann::json::array();

    BenchTables tables;
    bench_table_headers(tables);
    for (const auto& m : methods) j["methods"].push_back(bench_method_json(runs[m], m, budget, best_known, tables));
    const std::string t_be = bench_break_even(be, runs, eval_s, best_known, j);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    j["wall_time_s"] = wall;

    std::cout << "gearopt bench: " << o.config << ", objective " << opt::to_string(s.objective) << ", " << seeds
              << " seeds, budget " << budget << " exact evaluations, extra cost " << o.extra_cost_ms << " ms, threads "
              << o.threads << "\n"
              << "best_known = " << io::num(best_known, 8) << " um (" << j["best_known_how"].get<std::string>() << ")\n\n"
              << "median [q25, q75] relative error in % at exact-evaluation budgets:\n"
              << tables.evals.str()
              << "\nmedian [q25, q75] relative error in % at wall times (in parentheses: some runs had ended before, "
                 "their final value carried; bench.json keeps those null):\n"
              << tables.time.str() << "\nmedian exact evaluations / seconds to reach 1 % and 5 % (success rate):\n"
              << tables.target.str() << "\n"
              << t_be;
    for (const auto& [m, why] : opt::skipped_methods()) std::cout << "skipped " << m << ": " << why << "\n";
    char line[400];
    std::snprintf(line, sizeof line, "total wall time %.1f s\n", wall);
    std::cout << line;

    j["warnings"] = c.geometry.warnings;
    io::write_text(out.file("bench.json"), j.dump(2) + "\n");
    io::write_text(out.file("summary.csv"), tables.summary.str());
    io::write_text(out.file("traces.csv"), bench_traces_csv(methods, runs));
    bench_plots(out, methods, runs, seeds, budget, best_known);

    const auto dir = out.commit();
    std::cout << "\nwrote " << dir.string()
              << "/{bench.json, summary.csv, traces.csv, error_vs_evaluations.svg, error_vs_seconds.svg}\n";
    return 0;
}
}  // namespace

Command register_bench(CLI::App& app) {
    auto o = std::make_shared<BenchOptions>();
    std::string names;
    for (const auto& m : opt::benchmark_methods()) names += (names.empty() ? "" : ", ") + m;
    auto* sub = app.add_subcommand("bench", "Benchmark the optimizers: error against exact evaluations and wall time");
    sub->add_option("config", o->config, "case file (TOML); its [optimizer], [surrogate], [polish] settings are used")->required();
    sub->add_option("--seeds", o->seeds, "seeds per method (default 15; --quick: 3)");
    sub->add_option("--first-seed", o->first_seed,
                    "first seed: seeds N0 .. N0 + seeds - 1 (default 1; tune on 1-15, confirm on e.g. 101-115)");
    sub->add_option("--budget", o->budget, "exact evaluations per run (default 5000; --quick: 1000)");
    sub->add_option("--methods", o->methods, "comma-separated subset of: " + names + " (default: all)");
    sub->add_option("--best-known", o->best_known,
                    "reference value [objective units] for the relative errors (default: the best of this run, refined); "
                    "a lower value found here replaces it");
    sub->add_flag("--quick", o->quick, "CI-sized run: 3 seeds, budget 1000, all methods");
    sub->add_option("--extra-cost-ms", o->extra_cost_ms,
                    "sleep X ms in every exact evaluation: simulates an expensive external FE code (default 0)");
    sub->add_option("--threads", o->threads,
                    "threads for the GA populations' exact evaluations (default 1: every method sequential, so wall "
                    "times compare; 0 = all cores)");
    add_out_option(sub, o->out);
    return {sub, [o] { return run_bench(*o); }};
}

}  // namespace gearopt::app
