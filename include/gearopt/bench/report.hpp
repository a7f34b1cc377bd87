// The reports of `gearopt bench` (opt::run_benchmark): console tables, summary.csv, traces.csv and the plots.
// bench.json is built in src/bench/report_json.cpp (nlohmann stays out of public headers and of app/).
#pragma once

#include <gearopt/bench/benchmark.hpp>
#include <gearopt/io/output.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace gearopt::bench {

/// What bench.json reports beside the summary.
struct BenchFacts {
    std::string config, objective;
    double extra_cost_ms = 0.0;
    int threads = 1;
    unsigned hardware_threads = 0;
    double compliance_s = 0.0, wall_s = 0.0;
    std::vector<std::string> warnings;
    std::vector<std::string> merged_from;  ///< the shards a gearopt merge joined (io::shards_used); empty: not a merge
};

/// bench.json as text (built with nlohmann in src/bench/report_json.cpp, so the command needs no JSON header).
std::string bench_json_text(const BenchSummary& s, const BenchFacts& f);

/// JSON keys and CSV columns: a wall time as printed ("0.1", "1", "10"), a target as "1pct".
std::string seconds_label(double seconds);
std::string target_label(double target);

/// How the best-known value was obtained (bench.json best_known_how, the console).
std::string best_known_how(const BenchSummary& s);

/// The three console tables (errors at budgets, errors at wall times, evaluations / seconds to the
/// targets) and summary.csv.
struct BenchTables {
    std::string evals, time, target, summary_csv;
};
BenchTables bench_tables(const BenchSummary& s);

/// The break-even paragraph of the console.
std::string break_even_text(const BenchSummary& s);

/// The panel's profiles as text: one table against exact evaluations, one against seconds (fraction of the
/// pair x seed runs within the target), and profiles.csv.
struct PanelTables {
    std::string evals, time, csv;
};
PanelTables panel_tables(const std::vector<PanelProfile>& profiles);
/// Each pair's median final relative error [%] per method (rows: methods, columns: pairs).
std::string panel_pair_table(const std::vector<std::string>& pairs, const std::vector<const BenchSummary*>& summaries);

/// bench.json of a panel: the pairs (each its own bench.json object, as bench_json_text) and the profiles.
std::string panel_json_text(const std::vector<std::string>& pairs, const std::vector<const BenchSummary*>& summaries,
                            const std::vector<BenchFacts>& facts, const std::vector<PanelProfile>& profiles,
                            double target, const std::string& best_known_file, double wall_s);
/// profile_vs_evaluations.svg and profile_vs_seconds.svg of a panel.
void write_panel_plots(const std::filesystem::path& folder, const std::vector<PanelProfile>& profiles, double target,
                       std::size_t pairs);

/// traces.csv: every exact evaluation of every run.
std::string bench_traces_csv(const BenchSummary& s);

/// error_vs_evaluations.svg and error_vs_seconds.svg: median and quartile band per method (log axes).
void write_bench_plots(const std::filesystem::path& folder, const BenchSummary& s);

}  // namespace gearopt::bench
