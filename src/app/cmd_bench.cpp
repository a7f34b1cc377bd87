// `gearopt bench [CONFIG...] [--panel DIR] [--seeds N] [--budget N] [--methods LIST] [--quick] [--extra-cost-ms X]
// [--threads N] [--shard K/N] [--out DIR]`: for each pair, every method x seed on the same exact evaluator and the
// case's own objective (the mesh model is built once per pair and shared); with several pairs, data profiles across
// them; error against exact evaluations and against wall time, evaluations / time to 1 % and 5 %, and the break-even
// exact-evaluation cost of the surrogate GA against the paper's GA (bench::run_benchmark). Writes bench.json,
// traces.csv, summary.csv and SVG plots. The command parses, calls, prints and writes. With --shard K/N it runs its
// part of the runs only (cmd_bench_shard.cpp, which also holds the merge).
#include "cmd_bench.hpp"
#include "commands.hpp"
#include "common.hpp"

#include <gearopt/bench/benchmark.hpp>
#include <gearopt/bench/delayed_problem.hpp>
#include <gearopt/bench/html_report.hpp>
#include <gearopt/bench/report.hpp>
#include <gearopt/common/error.hpp>
#include <gearopt/contact/ltca.hpp>
#include <gearopt/design/case_problem.hpp>
#include <gearopt/design/gear_optimize.hpp>
#include <gearopt/io/best_known.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/optimize_config.hpp>
#include <gearopt/io/output.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <thread>

namespace gearopt::app {

namespace {
std::vector<std::string> split_methods(const std::string& list) {
    std::vector<std::string> out;
    std::stringstream s(list);
    std::string m;
    while (std::getline(s, m, ','))
        if (!m.empty()) out.push_back(m);
    return out;
}
}  // namespace

bench::BenchOptions bench_options(const BenchCli& o) {
    const long long seeds = o.seeds.value_or(o.quick ? 3 : 15);
    const long long budget = o.budget.value_or(o.quick ? 1000 : 5000);
    require(seeds >= 1 && seeds <= 1000, "--seeds", "N", seeds, "the rule: 1 <= N <= 1000");
    if (o.best_known)
        require(std::isfinite(*o.best_known) && *o.best_known > 0.0, "--best-known", "X", *o.best_known,
                "the rule: X > 0");
    require(o.first_seed >= 0 && o.first_seed <= 1000000000, "--first-seed", "N", o.first_seed,
            "the rule: 0 <= N <= 1e9");
    require(budget >= 100 && budget <= 1000000, "--budget", "N", budget, "the rule: 100 <= N <= 1000000");
    require(std::isfinite(o.extra_cost_ms) && o.extra_cost_ms >= 0.0 && o.extra_cost_ms <= 10000.0, "--extra-cost-ms",
            "X", o.extra_cost_ms, "the rule: 0 <= X <= 10000");
    require(o.threads >= 0 && o.threads <= 256, "--threads", "N", o.threads, "the rule: 0 <= threads <= 256");
    bench::BenchOptions b;
    const std::vector<std::string> all = bench::benchmark_methods();
    b.methods = o.methods ? split_methods(*o.methods) : all;
    for (const auto& m : b.methods)
        require(std::find(all.begin(), all.end(), m) != all.end(), "--methods", "method", m,
                "the rule: a comma-separated list of gearopt bench methods (see --help)");
    require(!b.methods.empty(), "--methods", "LIST", *o.methods, "the rule: at least one method");
    for (std::size_t i = 0; i < b.methods.size(); ++i)
        require(std::find(b.methods.begin() + static_cast<std::ptrdiff_t>(i) + 1, b.methods.end(), b.methods[i]) ==
                    b.methods.end(),
                "--methods", "method", b.methods[i], "the rule: each method once");
    b.seeds = static_cast<std::size_t>(seeds);
    b.budget = static_cast<std::size_t>(budget);
    b.first_seed = static_cast<std::uint64_t>(o.first_seed);
    b.best_known = o.best_known;
    b.settings.threads = static_cast<unsigned>(o.threads);
    return b;
}

std::vector<std::string> bench_configs(const BenchCli& o) {
    std::vector<std::string> configs = o.configs;
    if (o.panel) {
        const std::filesystem::path dir(*o.panel);
        std::error_code ec;
        require(std::filesystem::is_directory(dir, ec), "--panel", "DIR", *o.panel,
                "the rule: a folder of case files (*.toml)");
        std::vector<std::string> found;
        for (const auto& e : std::filesystem::directory_iterator(dir))
            if (e.is_regular_file() && e.path().extension() == ".toml" && e.path().filename() != "best_known.toml")
                found.push_back(e.path().string());
        std::sort(found.begin(), found.end());
        require(!found.empty(), "--panel", "DIR", *o.panel, "the rule: a folder holding at least one case file");
        configs.insert(configs.end(), found.begin(), found.end());
    }
    require(!configs.empty(), "gearopt bench", "CONFIG", "none", "the rule: a case file or --panel DIR");
    for (std::size_t i = 0; i < configs.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            require(io::pair_name(configs[i]) != io::pair_name(configs[j]), "gearopt bench", "CONFIG", configs[i],
                    "the rule: pairs of different names (the tables and folders are named by the file name)");
    require(!(o.best_known && configs.size() > 1), "--best-known", "X", *o.best_known,
            "the rule: one value for one case (a panel reads its best_known.toml or --best-known-file)");
    return configs;
}

/// The best-known table: --best-known-file, else the panel's best_known.toml, else the one beside a single
/// config.
std::pair<io::BestKnownTable, std::string> bench_best_known_table(const BenchCli& o,
                                                                  const std::vector<std::string>& configs) {
    std::string path;
    if (o.best_known_file) {
        path = *o.best_known_file;
    } else {
        const std::filesystem::path beside =
            (o.panel ? std::filesystem::path(*o.panel) : std::filesystem::path(configs.front()).parent_path()) /
            "best_known.toml";
        if (std::filesystem::exists(beside)) path = beside.string();
    }
    if (path.empty()) return {{}, ""};
    return {io::read_best_known(path), path};
}

void with_pair(const BenchCli& o, const std::string& config, bench::BenchOptions b,
               const std::function<void(PairSetup&)>& use) {
    const io::Case c = io::load_case(config);
    require_analysable(c.geometry, config);
    const contact::EvaluatorSettings es = io::read_evaluator_settings(c.config);
    const design::GearOptimizeOptions go = io::read_gear_optimize_options(c.config);
    b.settings.optimize = go.optimize;
    print_warnings(c.geometry);
    const contact::MeshModelBuild build = build_model("bench", c.geometry, es, config, ", built once for all runs...");
    // The case's own objective (nominal, robust or load range), as gearopt optimize would optimise it.
    const design::CaseProblem cp = design::make_case_problem(
        build.model,
        {go.objective, go.shape, go.max_magnitude_um, go.torque_Nmm, go.robust, go.load_range, go.design_space});
    design::fit_ga_coding(b.settings.optimize, *cp.nominal, go.roll_angle_bits, go.magnitude_bits);
    const opt::Problem& base = cp.target();
    const bench::DelayedProblem delayed(base, o.extra_cost_ms);
    const opt::Problem& problem = o.extra_cost_ms > 0.0 ? static_cast<const opt::Problem&>(delayed) : base;
    const std::size_t per_design = cp.ste_per_design();
    b.on_start = [&b, &o, per_design, &cp](double eval_s) {
        std::fprintf(stderr,
                     "gearopt bench: objective %s, one exact evaluation %.4f ms (%zu STE evaluation%s per design, "
                     "extra cost %.3g ms included); %zu methods x %zu seeds, budget %zu\n",
                     cp.objective_name().c_str(), 1e3 * eval_s, per_design, per_design == 1 ? "" : "s", o.extra_cost_ms,
                     b.methods.size(), b.seeds, b.budget);
    };
    PairSetup setup{c, build, cp, problem, base, b};
    use(setup);
}

void print_run(const bench::BenchRun& r) {
    std::fprintf(stderr, "  %-20s seed %3llu: best %9.5f um  %5zu exact evals  %7.2f s\n", r.method.c_str(),
                 static_cast<unsigned long long>(r.seed), r.best_value, r.trace.size(),
                 r.trace.empty() ? 0.0 : r.trace.back().seconds);
}

namespace {
/// One pair's benchmark and what its report needs.
struct PairBench {
    std::string config, name;
    bench::BenchSummary summary;
    bench::BenchFacts facts;
    std::optional<double> given;  ///< the best-known value it started from (--best-known or the table)
};

/// `merged`: the pair's runs from shards (summarised, not run) and the shards' names.
PairBench bench_pair(const BenchCli& o, const std::string& config, bench::BenchOptions b,
                     const io::BestKnownTable& table, const bench::BenchShardPair* merged,
                     const std::vector<std::string>& shards) {
    const auto t0 = std::chrono::steady_clock::now();
    PairBench pb;
    pb.config = config;
    pb.name = io::pair_name(config);
    with_pair(o, config, std::move(b), [&](PairSetup& s) {
        pb.given = o.best_known ? o.best_known : io::best_known_value(table, config, s.cp.objective_name());
        s.options.best_known = pb.given;
        pb.summary = merged ? bench::summarize_benchmark(merged->runs, s.reference, s.options, merged->eval_seconds)
                            : bench::run_benchmark(s.problem, s.reference, s.options);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        pb.facts = bench::BenchFacts{config,
                                     s.cp.objective_name(),
                                     o.extra_cost_ms,
                                     o.threads,
                                     std::thread::hardware_concurrency(),
                                     s.build.compliance_seconds,
                                     wall + (merged ? merged->wall_s : 0.0),
                                     s.c.geometry.warnings,
                                     shards};
    });
    return pb;
}

/// The console tables of one pair.
void print_pair(const PairBench& p) {
    const bench::BenchSummary& r = p.summary;
    const bench::BenchBestKnown& bk = r.best_known;
    if (bk.given && bk.found < *bk.given)
        std::fprintf(stderr, "gearopt bench: this run found %.9g um, below the best-known %.9g: using it\n", bk.found,
                     *bk.given);
    const bench::BenchTables tables = bench::bench_tables(r);
    std::cout << "gearopt bench: " << p.config << ", objective " << p.facts.objective << ", " << r.seeds
              << " seeds, budget " << r.budget << " exact evaluations, one exact evaluation "
              << io::num(1e3 * r.eval_seconds, 4) << " ms, extra cost " << p.facts.extra_cost_ms << " ms, threads "
              << p.facts.threads << "\n"
              << "best_known = " << io::num(bk.value, 8) << " um (" << bench::best_known_how(r) << ")\n\n"
              << "median [q25, q75] relative error in % at exact-evaluation budgets:\n"
              << tables.evals
              << "\nmedian [q25, q75] relative error in % at wall times (in parentheses: some runs had ended before, "
                 "their final value carried; bench.json keeps those null):\n"
              << tables.time << "\nmedian exact evaluations / seconds to reach 1 % and 5 % (success rate):\n"
              << tables.target << "\n"
              << bench::break_even_text(r);
    for (const auto& [m, why] : r.skipped) std::cout << "skipped " << m << ": " << why << "\n";
}

/// bench.json, summary.csv, traces.csv and the plots of one pair, into `folder`.
void write_pair(const std::filesystem::path& folder, const PairBench& p) {
    std::filesystem::create_directories(folder);
    const bench::BenchTables tables = bench::bench_tables(p.summary);
    io::write_text(folder / "bench.json", bench::bench_json_text(p.summary, p.facts));
    io::write_text(folder / "summary.csv", tables.summary_csv);
    io::write_text(folder / "traces.csv", bench::bench_traces_csv(p.summary));
    bench::write_bench_plots(folder, p.summary);
    io::write_html_report(folder / "report.html",
                          bench::bench_html_report(p.summary, p.facts, tables, folder, command_line()));
}

}  // namespace

int run_bench(const BenchCli& o, const MergedBench* merged) {
    if (o.shard && !merged) return run_bench_shard(o);
    const auto t_start = std::chrono::steady_clock::now();
    const bench::BenchOptions b = bench_options(o);
    const std::vector<std::string> configs = bench_configs(o);
    const auto [table, table_path] = bench_best_known_table(o, configs);
    for (const std::string& config : configs) (void)io::load_case(config);  // every input checked before any run
    io::OutputDir out = open_output(o.out, "bench");
    bench::BenchOptions progress = b;
    progress.on_run = print_run;
    progress.on_refine = [](const bench::BenchRun& best) {
        std::cerr << "gearopt bench: refining the best-known value (BOBYQA, 3000 evaluations, from the best point of "
                  << best.method << " seed " << best.seed << ")...\n";
    };
    std::vector<PairBench> pairs;
    for (std::size_t i = 0; i < configs.size(); ++i) {
        if (configs.size() > 1)
            std::fprintf(stderr, "gearopt bench: pair %zu of %zu, %s\n", i + 1, configs.size(), configs[i].c_str());
        pairs.push_back(bench_pair(o, configs[i], progress, table, merged ? &merged->pairs.at(i) : nullptr,
                                   merged ? merged->shards : std::vector<std::string>{}));
        print_pair(pairs.back());
        std::cout << "\n";
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    if (pairs.size() == 1) {
        write_pair(out.staging_path(), pairs.front());
    } else {
        std::vector<std::string> names;
        std::vector<const bench::BenchSummary*> summaries;
        std::vector<bench::BenchFacts> facts;
        for (const PairBench& p : pairs) {
            names.push_back(p.name);
            summaries.push_back(&p.summary);
            facts.push_back(p.facts);
            write_pair(out.staging_path() / "pairs" / p.name, p);
        }
        constexpr double kTarget = 0.01;
        std::vector<std::size_t> evals;
        for (std::size_t n : {50, 100, 250, 500, 1000, 2500, 5000, 10000, 20000, 50000})
            if (n <= b.budget) evals.push_back(n);
        if (evals.empty() || evals.back() != b.budget) evals.push_back(b.budget);
        const std::vector<double> secs{0.03, 0.1, 0.3, 1, 3, 10, 30};
        const std::vector<bench::PanelProfile> profiles = bench::panel_profiles(summaries, kTarget, evals, secs);
        const bench::PanelTables t = bench::panel_tables(profiles);
        std::cout << "gearopt bench: panel of " << pairs.size() << " pairs, best-known values from "
                  << (table_path.empty() ? std::string("these runs") : table_path) << "\n"
                  << "median final relative error and runs within 1 % of the best-known, per pair:\n"
                  << bench::panel_pair_table(names, summaries)
                  << "\ndata profile: fraction of the pair x seed runs within 1 % of the best-known, at exact "
                     "evaluations:\n"
                  << t.evals << "\nthe same at wall times (a run that ended keeps its final value):\n"
                  << t.time;
        io::write_text(out.file("bench.json"),
                       bench::panel_json_text(names, summaries, facts, profiles, kTarget, table_path, wall));
        io::write_text(out.file("profiles.csv"), t.csv);
        bench::write_panel_plots(out.staging_path(), profiles, kTarget, pairs.size());
        io::write_html_report(out.file("report.html"),
                              bench::bench_panel_html_report(names, bench::panel_pair_table(names, summaries), t,
                                                             table_path.empty() ? "these runs" : table_path, wall,
                                                             out.staging_path(), command_line()));
    }
    char line[200];
    std::snprintf(line, sizeof line, "total wall time %.1f s\n", wall);
    std::cout << line;
    const auto dir = out.commit();
    if (pairs.size() == 1)
        std::cout
            << "\nwrote " << dir.string()
            << "/{bench.json, summary.csv, traces.csv, error_vs_evaluations.svg, error_vs_seconds.svg, report.html}\n";
    else
        std::cout << "\nwrote " << dir.string()
                  << "/{bench.json, profiles.csv, profile_vs_evaluations.svg, profile_vs_seconds.svg, report.html, "
                     "pairs/NAME/...}\n";
    return 0;
}

Command register_bench(CLI::App& app) {
    auto o = std::make_shared<BenchCli>();
    std::string names, table;
    for (const auto& m : bench::benchmark_method_info()) {
        if (!m.unavailable.empty()) continue;
        names += (names.empty() ? "" : ", ") + m.name;
        char line[300];
        std::snprintf(line, sizeof line, "  %-20s %s\n", m.name.c_str(), m.description.c_str());
        table += line;
    }
    auto* sub = app.add_subcommand("bench", "Benchmark the optimizers: error against exact evaluations and wall time");
    sub->add_option("config", o->configs,
                    "case file(s) (TOML): each pair is benchmarked on its own objective ([optimizer] objective, "
                    "[robust], [load_range]) with its [optimizer], [surrogate], [polish] settings");
    sub->add_option("--panel", o->panel,
                    "also every *.toml of this folder (a panel of pairs, e.g. configs/panel): per-pair tables, "
                    "then data profiles across the panel (fraction of pair x seed runs within 1 % of each pair's "
                    "best-known value, against evaluations and seconds)");
    sub->add_option("--best-known-file", o->best_known_file,
                    "best-known values per pair and objective (TOML, see configs/panel/best_known.toml; default: "
                    "best_known.toml of the panel folder, or beside a single config)");
    sub->add_option("--seeds", o->seeds, "seeds per method (default 15; --quick: 3)");
    sub->add_option("--first-seed", o->first_seed,
                    "first seed: seeds N0 .. N0 + seeds - 1 (default 1; tune on 1-15, confirm on e.g. 101-115)");
    sub->add_option("--budget", o->budget, "exact evaluations per run (default 5000; --quick: 1000)");
    sub->add_option("--methods", o->methods,
                    "comma-separated subset of: " + names + " (default: all; see Methods below)");
    sub->add_option(
        "--best-known", o->best_known,
        "reference value [objective units] for the relative errors (default: the best of this run, refined); "
        "a lower value found here replaces it");
    sub->add_flag("--quick", o->quick, "CI-sized run: 3 seeds, budget 1000, all methods");
    sub->add_option("--extra-cost-ms", o->extra_cost_ms,
                    "sleep X ms in every exact evaluation: simulates an expensive external FE code (default 0)");
    sub->add_option("--threads", o->threads,
                    "threads for the GA populations' exact evaluations (default 1: every method sequential, so wall "
                    "times compare; 0 = all cores)");
    sub->add_option("--shard", o->shard,
                    "run only shard K of N (0 <= K < N) of the campaign's runs: the runs pair x method x seed in "
                    "that order, run i in shard i mod N; writes shard.json (inputs fingerprint and raw runs) into "
                    "--out, not the tables; gearopt merge joins the N shard folders into the outputs of the whole "
                    "run (see docs/user_guide.md, Campaigns on a cluster)")
        ->type_name("K/N");
    add_out_option(sub, o->out);
    sub->footer("Methods:\n" + table + "\n" + sub->get_footer());
    return {sub, [o] { return run_bench(*o); }};
}

}  // namespace gearopt::app
