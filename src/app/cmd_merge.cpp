// `gearopt merge DIR... [--out DIR]`: joins the output folders of `gearopt bench --shard K/N` or `gearopt
// reliability --shard K/N` (their shard.json) into the outputs one unsharded run writes. The shards must be
// one complete split of one campaign: the same command, inputs and N, each K once (io::check_shard_set);
// the merge reads the campaign's input files again (their content must be unchanged) and hands the shards'
// results to the command's own run (cmd_bench_shard.cpp, cmd_reliability_shard.cpp).
#include "cmd_bench.hpp"
#include "cmd_reliability.hpp"
#include "commands.hpp"

#include <gearopt/common/error.hpp>
#include <gearopt/io/shard.hpp>

namespace gearopt::app {

namespace {
struct MergeCli {
    std::vector<std::string> dirs;
    std::optional<std::string> out;
};

int run_merge(const MergeCli& o) {
    const std::string command = io::read_shard_command(o.dirs.front());
    if (command == "bench") {
        std::vector<bench::BenchShard> shards;
        for (const std::string& d : o.dirs) shards.push_back(bench::read_bench_shard(d));
        return merge_bench(shards, o.out);
    }
    if (command == "reliability") {
        std::vector<io::ReliabilityShard> shards;
        for (const std::string& d : o.dirs) shards.push_back(io::read_reliability_shard(d));
        return merge_reliability(shards, o.out);
    }
    throw input_error(io::shard_file(o.dirs.front()).string(), "command", command,
                      "the rule: a shard of gearopt bench or gearopt reliability");
}
}  // namespace

Command register_merge(CLI::App& app) {
    auto o = std::make_shared<MergeCli>();
    auto* sub = app.add_subcommand(
        "merge", "Join the shard folders of a gearopt bench or reliability campaign run with --shard K/N");
    sub->add_option("dir", o->dirs,
                    "the output folders of the shards 0/N .. N-1/N (each holding shard.json; a shard.json itself "
                    "also works), in any order. Refused (exit 2, naming the shard and the rule): shards of other "
                    "inputs (config, result or best-known file content, methods, seeds, budget, samples, "
                    "options), of another N, a shard given twice or missing, an input file changed since. The "
                    "outputs are those of the unsharded run, value for value (timings aside: wall times add up "
                    "the shards'); bench runs the best-known refinement here (it needs the config and builds "
                    "its model, from the FE cache if present); the JSON lists the shards in merged_from_shards")
        ->required()
        ->type_name("DIR");
    add_out_option(sub, o->out);
    return {sub, [o] { return run_merge(*o); }};
}

}  // namespace gearopt::app
