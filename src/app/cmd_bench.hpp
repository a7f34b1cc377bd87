// `gearopt bench` as its shard and merge parts (cmd_bench_shard.cpp) see it: the command line, the setup of
// one pair, and the run that prints and writes the outputs, from runs computed here or merged from shards.
#pragma once

#include <gearopt/bench/benchmark.hpp>
#include <gearopt/bench/shard.hpp>
#include <gearopt/contact/ltca.hpp>
#include <gearopt/design/case_problem.hpp>
#include <gearopt/io/best_known.hpp>
#include <gearopt/io/config.hpp>

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gearopt::app {

struct BenchCli {
    std::vector<std::string> configs;
    std::optional<std::string> panel, best_known_file;
    std::optional<long long> seeds, budget;
    long long first_seed = 1;
    std::optional<double> best_known;
    std::optional<std::string> methods, out;
    bool quick = false;
    double extra_cost_ms = 0.0;
    int threads = 1;
    std::optional<std::string> shard;  ///< "K/N": run only shard K of N (cmd_bench_shard.cpp)
};

/// The command line as BenchOptions (without the case's settings), checked with the option names.
bench::BenchOptions bench_options(const BenchCli& o);
/// The configs of the run: those given, then (with --panel) every *.toml of the folder in name order.
std::vector<std::string> bench_configs(const BenchCli& o);
/// The best-known table and its path (empty if there is none).
std::pair<io::BestKnownTable, std::string> bench_best_known_table(const BenchCli& o,
                                                                  const std::vector<std::string>& configs);

/// One pair as gearopt bench runs it: the case, its model (built once), its objective (nominal, robust or load
/// range, as gearopt optimize would optimise it), the problem the methods run on (with the simulated extra
/// cost) and the reference without it, the options with the case's settings.
struct PairSetup {
    const io::Case& c;
    const contact::MeshModelBuild& build;
    const design::CaseProblem& cp;
    const opt::Problem& problem;
    const opt::Problem& reference;
    bench::BenchOptions& options;
};
/// Sets up `config` and calls `use` with it.
void with_pair(const BenchCli& o, const std::string& config, bench::BenchOptions b,
               const std::function<void(PairSetup&)>& use);

/// The progress line of one run (stderr).
void print_run(const bench::BenchRun& r);

/// What gearopt merge hands the command: the runs of every pair and the shards they came from.
struct MergedBench {
    std::vector<bench::BenchShardPair> pairs;
    std::vector<std::string> shards;  ///< io::shards_used
};
/// gearopt bench: every pair's benchmark, printed and written into the output folder; with `merged`, the
/// runs are the shards' (nothing is run but the best-known refinement) and bench.json names the shards.
int run_bench(const BenchCli& o, const MergedBench* merged = nullptr);

/// The campaign of a command line (its configs, best-known table and options resolved).
bench::BenchCampaign bench_campaign(const BenchCli& o);
/// gearopt bench --shard K/N: this shard's runs of every pair into shard.json, a summary on stderr.
int run_bench_shard(const BenchCli& o);
/// gearopt merge of bench shards: the outputs of the unsharded campaign into `out`.
int merge_bench(const std::vector<bench::BenchShard>& shards, const std::optional<std::string>& out);

}  // namespace gearopt::app
