// Campaigns split into shards (`gearopt bench --shard K/N`, `gearopt reliability --shard K/N`) and joined
// again (`gearopt merge`): what every shard file has, whatever the command. A shard K of N owns a fixed,
// deterministic part of the run's ordered items (bench: the runs pair x method x seed, strided, item i in
// shard i mod N; reliability: a contiguous block of the sample indices). Its shard.json records the inputs
// of the whole campaign (the content hash of each input file and every option that changes a value) and its
// raw results; a merge accepts a set of shards only if they are one complete partition of the same inputs.
// The bench and reliability parts of the file are bench/shard.hpp and io/reliability_shard.hpp.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace gearopt::io {

/// Shard `index` of `count` (0 <= index < count).
struct Shard {
    std::size_t index = 0;
    std::size_t count = 1;
    [[nodiscard]] std::string str() const;  ///< "K/N"
};

/// "K/N" from the command line; InputError "WHERE: KEY = TEXT violates the rule: ..." if it is not two
/// integers with 0 <= K < N <= 100000.
[[nodiscard]] Shard parse_shard(const std::string& text, const std::string& where, const std::string& key);

/// Strided partition: item i (of an ordered list) belongs to shard i mod N.
[[nodiscard]] bool shard_owns(const Shard& shard, std::size_t item);
/// Contiguous partition of `total` items: shard K owns [first, end) with first = floor(K total / N).
struct ShardBlock {
    std::size_t first = 0, end = 0;
};
[[nodiscard]] ShardBlock shard_block(const Shard& shard, std::size_t total);

/// 16 hex digits of the 64-bit FNV-1a hash of `text`: the fingerprint of an input's content.
[[nodiscard]] std::string content_hash(const std::string& text);
/// content_hash of a file's bytes (InputError naming the file if it cannot be read).
[[nodiscard]] std::string file_content_hash(const std::string& path);

/// The inputs of a campaign as ordered (key, value) pairs, values as text: "config[0]" = "NAME hash H",
/// "budget" = "300", ... Two shards belong to one campaign iff their inputs are equal.
using ShardInputs = std::vector<std::pair<std::string, std::string>>;

/// What every shard.json holds besides its command's results.
struct ShardHeader {
    std::string command;  ///< "bench" or "reliability"
    Shard shard;
    ShardInputs inputs;
    std::string version;                            ///< gearopt version that wrote it
    std::filesystem::path file;                     ///< where it was read from (empty for one being written)
    [[nodiscard]] std::string fingerprint() const;  ///< content_hash of the command and the inputs
};

/// The shard file of an output folder: DIR/shard.json (or DIR itself if it is a file).
[[nodiscard]] std::filesystem::path shard_file(const std::filesystem::path& dir);
/// The command ("bench", "reliability") of the shard file of `dir`, from its header alone (InputError naming
/// the file if it is not a shard file).
[[nodiscard]] std::string read_shard_command(const std::filesystem::path& dir);

/// Refuses (InputError naming the shard file, the key and the rule) a set of shards that is not exactly
/// one partition of one campaign: shards of another command, of other inputs (the first key that differs)
/// or of another N, a shard given twice, a shard missing.
void check_shard_set(const std::vector<ShardHeader>& shards);

/// Refuses (InputError naming the shard file) a campaign whose input files changed since `shard` ran:
/// `now` the inputs as they are at the merge.
void check_inputs_unchanged(const ShardHeader& shard, const ShardInputs& now);

/// "K/N (FILE)" for each shard, in shard order: what a merge used.
[[nodiscard]] std::vector<std::string> shards_used(const std::vector<ShardHeader>& shards);

}  // namespace gearopt::io
