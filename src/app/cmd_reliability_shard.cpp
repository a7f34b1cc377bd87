// `gearopt reliability --shard K/N` and the reliability part of `gearopt merge` (declared in
// cmd_reliability.hpp): a shard evaluates its block of samples (io/reliability_shard.hpp) and writes them
// into shard.json; the merge rebuilds the command line of the study from the shards and runs gearopt
// reliability on their evaluations, so its outputs are those of the unsharded run.
#include "cmd_reliability.hpp"
#include "common.hpp"

#include <gearopt/io/output.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace gearopt::app {

int run_reliability_shard(const ReliabilityArgs& o, const io::Shard& shard,
                          const reliability::ReliabilityOptions& options, const io::ReliabilityInput& in,
                          const design::GearReliefProblem& problem, io::OutputDir& out) {
    io::ReliabilityShard sh;
    sh.campaign = {io::absolute_path(o.result), io::absolute_path(in.config_path), options};
    sh.header = {"reliability", shard, io::reliability_shard_inputs(sh.campaign), GEAROPT_VERSION, {}};
    const io::ShardBlock block = io::shard_block(shard, options.samples);
    std::fprintf(stderr, "gearopt reliability: shard %s: samples %zu .. %zu of %zu (seed %llu), and the %s\n",
                 shard.str().c_str(), block.first, block.end, options.samples,
                 static_cast<unsigned long long>(options.seed),
                 "nominal, unmodified and one-at-a-time designs every shard evaluates (end excluded)");
    sh.evaluations = reliability::evaluate_reliability(problem, in.nominal, options, block.first, block.end);
    io::write_text(out.file("shard.json"), io::reliability_shard_json_text(sh));
    const auto dir = out.commit();

    // The shard's summary: its samples' range of p-p (the statistics need every shard: gearopt merge).
    const auto& pp = sh.evaluations.samples_um;
    const std::size_t failed = static_cast<std::size_t>(std::count(pp.begin(), pp.end(), std::nullopt));
    double lo = 0, hi = 0, mean = 0;
    std::size_t ok = 0;
    for (const auto& v : pp)
        if (v) lo = ok ? std::min(lo, *v) : *v, hi = ok ? std::max(hi, *v) : *v, mean += *v, ++ok;
    std::fprintf(stderr, "gearopt reliability: shard %s done: %zu samples (%zu failed), nominal p-p %.6g um",
                 shard.str().c_str(), pp.size(), failed, sh.evaluations.fixed_um[0].value_or(0.0));
    if (ok > 0) std::fprintf(stderr, ", samples' p-p mean %.6g um in [%.6g, %.6g]", mean / double(ok), lo, hi);
    std::fprintf(stderr, "; %zu exact evaluations in %.1f s\n", sh.evaluations.fixed_um.size() + pp.size(),
                 sh.evaluations.seconds);
    std::cerr << "gearopt reliability: wrote " << dir.string() << "/shard.json (inputs " << sh.header.fingerprint()
              << "); join the " << shard.count << " shard folders with: gearopt merge DIR... [--out DIR]\n";
    return 0;
}

int merge_reliability(const std::vector<io::ReliabilityShard>& shards, const std::optional<std::string>& out) {
    MergedReliability merged;
    merged.evaluations = io::merge_reliability_shards(shards);  // a complete set of one study, or an InputError
    std::vector<io::ShardHeader> headers;
    for (const io::ReliabilityShard& s : shards) headers.push_back(s.header);
    merged.shards = io::shards_used(headers);
    const io::ReliabilityCampaign& c = shards.front().campaign;
    io::check_inputs_unchanged(shards.front().header, io::reliability_shard_inputs(c));
    // The study's command line, from the shards: every option explicit.
    ReliabilityArgs o;
    o.result = c.result;
    o.config = c.config;
    o.out = out;
    o.samples = static_cast<long long>(c.options.samples);
    o.tol_mag_um = c.options.tolerance.mag_tol_um;
    o.tol_roll_deg = c.options.tolerance.roll_tol_deg;
    o.within = c.options.tolerance.within;
    o.seed = static_cast<long long>(c.options.seed);
    o.threads = static_cast<int>(c.options.threads);
    std::cerr << "gearopt merge: " << shards.size() << " shards of one gearopt reliability study (inputs "
              << shards.front().header.fingerprint() << "):\n";
    for (const std::string& s : merged.shards) std::cerr << "  " << s << "\n";
    return run_reliability(o, &merged);
}

}  // namespace gearopt::app
