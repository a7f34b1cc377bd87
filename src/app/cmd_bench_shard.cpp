// `gearopt bench --shard K/N` and the bench part of `gearopt merge` (declared in cmd_bench.hpp): a shard runs
// its part of the campaign's runs (bench/shard.hpp) on the pairs set up as gearopt bench sets them up and
// writes them into shard.json; the merge rebuilds the command line of the campaign from the shards and runs
// gearopt bench on their runs, so its outputs are those of the unsharded run.
#include "cmd_bench.hpp"
#include "common.hpp"

#include <gearopt/common/error.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/shard.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

namespace gearopt::app {

namespace {
std::string joined(const std::vector<std::string>& v) {
    std::string out;
    for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
    return out;
}
}  // namespace

bench::BenchCampaign bench_campaign(const BenchCli& o) {
    const bench::BenchOptions b = bench_options(o);
    const std::vector<std::string> configs = bench_configs(o);
    bench::BenchCampaign c;
    for (const std::string& config : configs) c.configs.push_back(io::absolute_path(config));
    const std::string table_path = bench_best_known_table(o, configs).second;
    c.best_known_file = table_path.empty() ? "" : io::absolute_path(table_path);
    c.methods = b.methods;
    c.seeds = b.seeds;
    c.budget = b.budget;
    c.first_seed = b.first_seed;
    c.best_known = o.best_known;
    c.extra_cost_ms = o.extra_cost_ms;
    c.threads = o.threads;
    return c;
}

int run_bench_shard(const BenchCli& o) {
    const auto t_start = std::chrono::steady_clock::now();
    const io::Shard shard = io::parse_shard(*o.shard, "gearopt bench", "--shard");
    bench::BenchOptions b = bench_options(o);
    bench::BenchShard sh;
    sh.campaign = bench_campaign(o);
    const std::vector<std::string> configs = bench_configs(o);
    for (const std::string& config : configs) (void)io::load_case(config);  // every input checked before any run
    sh.header = {"bench", shard, bench::bench_shard_inputs(sh.campaign), GEAROPT_VERSION, {}};
    io::OutputDir out = open_output(o.out, "bench");

    const std::size_t per_pair = b.methods.size() * b.seeds, total = configs.size() * per_pair;
    std::size_t mine = 0, done = 0;
    for (std::size_t i = 0; i < total; ++i) mine += io::shard_owns(shard, i);
    std::fprintf(stderr,
                 "gearopt bench: shard %s: %zu of the campaign's %zu runs (pair x method x seed, run i in shard i "
                 "mod %zu)\n",
                 shard.str().c_str(), mine, total, shard.count);
    b.on_run = [&](const bench::BenchRun& r) {
        std::fprintf(stderr, "[%zu/%zu]", ++done, mine);
        print_run(r);
    };
    for (std::size_t p = 0; p < configs.size(); ++p) {
        bench::BenchShardPair& sp = sh.pairs.emplace_back();
        sp.config = sh.campaign.configs[p];
        const std::size_t first = p * per_pair;
        const auto keep = [&](std::size_t run) { return io::shard_owns(shard, first + run); };
        std::size_t runs = 0;
        for (std::size_t j = 0; j < per_pair; ++j) runs += keep(j);
        if (runs == 0) continue;  // no run of this pair here: its model is not built
        const auto t0 = std::chrono::steady_clock::now();
        std::fprintf(stderr, "gearopt bench: shard %s, pair %zu of %zu (%zu runs), %s\n", shard.str().c_str(), p + 1,
                     configs.size(), runs, configs[p].c_str());
        with_pair(o, configs[p], b, [&](PairSetup& s) {
            sp.eval_seconds = bench::measure_eval_seconds(s.problem);
            s.options.on_start(sp.eval_seconds);
            sp.runs = bench::run_benchmark_runs(s.problem, s.options, keep);
            sp.compliance_s = s.build.compliance_seconds;
        });
        sp.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    io::write_text(out.file("shard.json"), bench::bench_shard_json_text(sh));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    const auto dir = out.commit();

    // The shard's summary: its best run per pair (the statistics need every shard: gearopt merge).
    std::fprintf(stderr, "gearopt bench: shard %s done: %zu runs in %.1f s\n", shard.str().c_str(), mine, wall);
    for (const bench::BenchShardPair& sp : sh.pairs) {
        const auto best = std::min_element(sp.runs.begin(), sp.runs.end(),
                                           [](const auto& a, const auto& c) { return a.best_value < c.best_value; });
        if (best != sp.runs.end())
            std::fprintf(stderr, "  %-24s %3zu runs, best %.9g um (%s seed %llu)\n", io::pair_name(sp.config).c_str(),
                         sp.runs.size(), best->best_value, best->method.c_str(),
                         static_cast<unsigned long long>(best->seed));
    }
    std::cerr << "gearopt bench: wrote " << dir.string() << "/shard.json (inputs " << sh.header.fingerprint()
              << "); join the " << shard.count << " shard folders with: gearopt merge DIR... [--out DIR]\n";
    return 0;
}

int merge_bench(const std::vector<bench::BenchShard>& shards, const std::optional<std::string>& out) {
    MergedBench merged;
    merged.pairs = bench::merge_bench_shards(shards);  // a complete set of one campaign, or an InputError
    std::vector<io::ShardHeader> headers;
    for (const bench::BenchShard& s : shards) headers.push_back(s.header);
    merged.shards = io::shards_used(headers);
    // The campaign's command line, from the shards: every option explicit.
    const bench::BenchCampaign& c = shards.front().campaign;
    BenchCli o;
    o.configs = c.configs;
    if (!c.best_known_file.empty()) o.best_known_file = c.best_known_file;
    o.seeds = static_cast<long long>(c.seeds);
    o.budget = static_cast<long long>(c.budget);
    o.first_seed = static_cast<long long>(c.first_seed);
    o.best_known = c.best_known;
    o.methods = joined(c.methods);
    o.extra_cost_ms = c.extra_cost_ms;
    o.threads = c.threads;
    o.out = out;
    io::check_inputs_unchanged(shards.front().header, bench::bench_shard_inputs(bench_campaign(o)));
    std::cerr << "gearopt merge: " << shards.size() << " shards of one gearopt bench campaign (inputs "
              << shards.front().header.fingerprint() << "):\n";
    for (const std::string& s : merged.shards) std::cerr << "  " << s << "\n";
    return run_bench(o, &merged);
}

}  // namespace gearopt::app
