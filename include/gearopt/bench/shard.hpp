// The shards of a bench campaign (`gearopt bench --shard K/N`) and their merge (`gearopt merge`); the part
// every shard file shares is io/shard.hpp.
//
// The campaign's runs in order: pair (the order of the configs), then method (the order of --methods), then
// seed; run i belongs to shard i mod N, so every shard gets a mix of pairs, methods and seeds. A shard
// writes its runs (traces, best points) into shard.json; the merge joins the runs of a complete set of
// shards and computes the summary from them with bench::summarize_benchmark, the call an unsharded run
// makes, so the best-known refinement and every statistic are those of the unsharded run.
#pragma once

#include <gearopt/bench/methods.hpp>
#include <gearopt/io/shard.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gearopt::bench {

/// The command line of a bench campaign, resolved: what a merge needs to redo the summary.
struct BenchCampaign {
    std::vector<std::string> configs;  ///< the case files, absolute, in order (a --panel expanded)
    std::string best_known_file;       ///< absolute; empty if none was read
    std::vector<std::string> methods;  ///< in order
    std::size_t seeds = 0, budget = 0;
    std::uint64_t first_seed = 0;
    std::optional<double> best_known;  ///< --best-known
    double extra_cost_ms = 0.0;
    int threads = 0;
};

/// The campaign's inputs as a shard records them: per config its pair name and content hash, the
/// best-known table's content hash, every option (paths are not part of them: the same files elsewhere
/// are the same campaign). Reads the files (InputError naming one that cannot be read).
[[nodiscard]] io::ShardInputs bench_shard_inputs(const BenchCampaign& c);

/// One pair's runs in a shard.
struct BenchShardPair {
    std::string config;          ///< the case file (absolute)
    std::vector<BenchRun> runs;  ///< this shard's runs of the pair, in campaign order
    double eval_seconds = 0.0;   ///< measured cost of one exact evaluation (0: no run of the pair here)
    double compliance_s = 0.0;   ///< FE compliance build (0: no run of the pair here)
    double wall_s = 0.0;         ///< the pair's share of the shard's wall time
};

struct BenchShard {
    io::ShardHeader header;
    BenchCampaign campaign;
    std::vector<BenchShardPair> pairs;  ///< every pair of the campaign, in order (some maybe without runs)
};

/// shard.json of a bench shard; read_bench_shard reads it back exactly (InputError naming the file).
[[nodiscard]] std::string bench_shard_json_text(const BenchShard& s);
[[nodiscard]] BenchShard read_bench_shard(const std::filesystem::path& dir);

/// The runs of a complete set of shards, per pair: io::check_shard_set first (InputError naming the
/// shard and the rule); eval_seconds the mean of the shards' measurements, compliance_s their largest,
/// wall_s their sum.
[[nodiscard]] std::vector<BenchShardPair> merge_bench_shards(const std::vector<BenchShard>& shards);

}  // namespace gearopt::bench
