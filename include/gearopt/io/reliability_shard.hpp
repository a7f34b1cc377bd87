// The shards of a reliability study (`gearopt reliability --shard K/N`) and their merge (`gearopt merge`);
// the part every shard file shares is io/shard.hpp. Shard K evaluates the contiguous block of sample
// indices io::shard_block gives it, plus the fixed designs every part evaluates (reliability::
// ReliabilityEvaluations); the merge joins the blocks in sample order into the evaluations of the whole
// study, which reliability::summarize_reliability turns into the very summary of an unsharded run.
#pragma once

#include <gearopt/io/shard.hpp>
#include <gearopt/reliability/monte_carlo.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace gearopt::io {

/// The command line of a reliability study, resolved: what a merge needs to redo the summary.
struct ReliabilityCampaign {
    std::string result, config;  ///< the result.json and the case file (absolute)
    reliability::ReliabilityOptions options;
};

/// The study's inputs as a shard records them: the content hashes of the result and the case file, the
/// samples, the seed and the tolerances (not the threads: the results do not depend on them).
[[nodiscard]] ShardInputs reliability_shard_inputs(const ReliabilityCampaign& c);

struct ReliabilityShard {
    ShardHeader header;
    ReliabilityCampaign campaign;
    reliability::ReliabilityEvaluations evaluations;  ///< the fixed designs and this shard's block of samples
};

/// shard.json of a reliability shard; read_reliability_shard reads it back exactly (InputError naming the file).
[[nodiscard]] std::string reliability_shard_json_text(const ReliabilityShard& s);
[[nodiscard]] ReliabilityShard read_reliability_shard(const std::filesystem::path& dir);

/// The evaluations of the whole study from a complete set of shards: io::check_shard_set first, then
/// every shard's block where io::shard_block puts it and the same fixed-design values in every shard
/// (InputError naming the shard and the rule otherwise); seconds the sum of the shards'.
[[nodiscard]] reliability::ReliabilityEvaluations merge_reliability_shards(const std::vector<ReliabilityShard>& shards);

}  // namespace gearopt::io
