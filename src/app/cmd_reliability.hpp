// `gearopt reliability` as its shard and merge parts (cmd_reliability_shard.cpp) see it: the command line,
// and the run that prints and writes the outputs, from evaluations made here or merged from shards.
#pragma once

#include <gearopt/design/gear_problem.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/reliability_report.hpp>
#include <gearopt/io/reliability_shard.hpp>
#include <gearopt/io/shard.hpp>
#include <gearopt/reliability/monte_carlo.hpp>

#include <optional>
#include <string>
#include <vector>

namespace gearopt::app {

struct ReliabilityArgs {
    std::string result;
    std::optional<std::string> config, out;
    long long samples = 100;
    double tol_mag_um = 1.0, tol_roll_deg = 0.2, within = 0.9;
    long long seed = 1;
    int threads = 0;
    std::optional<std::string> shard;  ///< "K/N": evaluate only shard K of N (cmd_reliability_shard.cpp)
};

/// What gearopt merge hands the command: the evaluations of the whole study and the shards they came from.
struct MergedReliability {
    reliability::ReliabilityEvaluations evaluations;
    std::vector<std::string> shards;  ///< io::shards_used
};
/// gearopt reliability: the study, printed and written into the output folder; with `merged`, the
/// evaluations are the shards' (nothing is evaluated) and reliability.json names the shards.
int run_reliability(const ReliabilityArgs& o, const MergedReliability* merged = nullptr);

/// gearopt reliability --shard K/N, once the inputs are read and the problem is built: this shard's block
/// of samples into shard.json in `out`, a summary on stderr.
int run_reliability_shard(const ReliabilityArgs& o, const io::Shard& shard,
                          const reliability::ReliabilityOptions& options, const io::ReliabilityInput& in,
                          const design::GearReliefProblem& problem, io::OutputDir& out);
/// gearopt merge of reliability shards: the outputs of the unsharded study into `out`.
int merge_reliability(const std::vector<io::ReliabilityShard>& shards, const std::optional<std::string>& out);

}  // namespace gearopt::app
