// The shard file of a bench campaign and the merge of shards (see the header).
#include <gearopt/bench/shard.hpp>

#include "io/shard_json.hpp"

#include <gearopt/common/error.hpp>
#include <gearopt/io/best_known.hpp>
#include <gearopt/io/output.hpp>

#include <algorithm>

namespace gearopt::bench {

namespace {
std::string joined(const std::vector<std::string>& v) {
    std::string out;
    for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
    return out;
}

// A trace column by column (a campaign's traces are most of the file).
nlohmann::json trace_json(const std::vector<opt::TraceEntry>& trace) {
    nlohmann::json evaluation = nlohmann::json::array(), value = evaluation, ok = evaluation, best = evaluation,
                   seconds = evaluation;
    for (const opt::TraceEntry& e : trace) {
        evaluation.push_back(e.evaluation);
        value.push_back(io::finite_or_null(e.value));
        ok.push_back(e.ok);
        best.push_back(io::finite_or_null(e.best_so_far));
        seconds.push_back(e.seconds);
    }
    return {{"evaluation", evaluation}, {"value", value}, {"ok", ok}, {"best_so_far", best}, {"seconds", seconds}};
}

std::vector<opt::TraceEntry> trace_from_json(const nlohmann::json& j) {
    const auto& evaluation = j.at("evaluation");
    const auto& value = j.at("value");
    const auto& ok = j.at("ok");
    const auto& best = j.at("best_so_far");
    const auto& seconds = j.at("seconds");
    std::vector<opt::TraceEntry> trace(evaluation.size());
    for (std::size_t i = 0; i < trace.size(); ++i)
        trace[i] = {evaluation.at(i).get<std::size_t>(), io::number_or_inf(value.at(i)), ok.at(i).get<bool>(),
                    io::number_or_inf(best.at(i)), seconds.at(i).get<double>()};
    return trace;
}

nlohmann::json run_json(const BenchRun& r) {
    return {{"method", r.method},
            {"seed", r.seed},
            {"budget", r.budget},
            {"generations", r.generations},
            {"best_value", io::finite_or_null(r.best_value)},
            {"best_x", r.best_x},
            {"trace", trace_json(r.trace)}};
}

BenchRun run_from_json(const nlohmann::json& j) {
    BenchRun r;
    r.method = j.at("method").get<std::string>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.budget = j.at("budget").get<std::size_t>();
    r.generations = j.at("generations").get<std::size_t>();
    r.best_value = io::number_or_inf(j.at("best_value"));
    r.best_x = j.at("best_x").get<std::vector<double>>();
    r.trace = trace_from_json(j.at("trace"));
    return r;
}
}  // namespace

io::ShardInputs bench_shard_inputs(const BenchCampaign& c) {
    io::ShardInputs in;
    for (std::size_t i = 0; i < c.configs.size(); ++i)
        in.emplace_back("config[" + std::to_string(i) + "]",
                        io::pair_name(c.configs[i]) + " content " + io::file_content_hash(c.configs[i]));
    in.emplace_back("best_known_file",
                    c.best_known_file.empty() ? "none" : "content " + io::file_content_hash(c.best_known_file));
    in.emplace_back("methods", joined(c.methods));
    in.emplace_back("seeds", std::to_string(c.seeds));
    in.emplace_back("first_seed", std::to_string(c.first_seed));
    in.emplace_back("budget", std::to_string(c.budget));
    in.emplace_back("best_known", c.best_known ? io::num(*c.best_known, 17) : "none");
    in.emplace_back("extra_cost_ms", io::num(c.extra_cost_ms, 17));
    in.emplace_back("threads", std::to_string(c.threads));
    return in;
}

std::string bench_shard_json_text(const BenchShard& s) {
    nlohmann::json j = io::shard_header_json(s.header);
    const BenchCampaign& c = s.campaign;
    j["campaign"] = {{"configs", c.configs},
                     {"best_known_file", c.best_known_file},
                     {"methods", c.methods},
                     {"seeds", c.seeds},
                     {"first_seed", c.first_seed},
                     {"budget", c.budget},
                     {"best_known", c.best_known ? nlohmann::json(*c.best_known) : nlohmann::json(nullptr)},
                     {"extra_cost_ms", c.extra_cost_ms},
                     {"threads", c.threads}};
    j["pairs"] = nlohmann::json::array();
    for (const BenchShardPair& p : s.pairs) {
        nlohmann::json runs = nlohmann::json::array();
        for (const BenchRun& r : p.runs) runs.push_back(run_json(r));
        j["pairs"].push_back({{"config", p.config},
                              {"eval_seconds", p.eval_seconds},
                              {"compliance_s", p.compliance_s},
                              {"wall_s", p.wall_s},
                              {"runs", std::move(runs)}});
    }
    return j.dump(1) + "\n";
}

BenchShard read_bench_shard(const std::filesystem::path& dir) {
    BenchShard s;
    io::read_shard_json(dir, "bench", [&](const nlohmann::json& j, const io::ShardHeader& h) {
        s.header = h;
        const nlohmann::json& c = j.at("campaign");
        s.campaign.configs = c.at("configs").get<std::vector<std::string>>();
        s.campaign.best_known_file = c.at("best_known_file").get<std::string>();
        s.campaign.methods = c.at("methods").get<std::vector<std::string>>();
        s.campaign.seeds = c.at("seeds").get<std::size_t>();
        s.campaign.first_seed = c.at("first_seed").get<std::uint64_t>();
        s.campaign.budget = c.at("budget").get<std::size_t>();
        if (!c.at("best_known").is_null()) s.campaign.best_known = c.at("best_known").get<double>();
        s.campaign.extra_cost_ms = c.at("extra_cost_ms").get<double>();
        s.campaign.threads = c.at("threads").get<int>();
        for (const nlohmann::json& p : j.at("pairs")) {
            BenchShardPair sp;
            sp.config = p.at("config").get<std::string>();
            sp.eval_seconds = p.at("eval_seconds").get<double>();
            sp.compliance_s = p.at("compliance_s").get<double>();
            sp.wall_s = p.at("wall_s").get<double>();
            for (const nlohmann::json& r : p.at("runs")) sp.runs.push_back(run_from_json(r));
            s.pairs.push_back(std::move(sp));
        }
        require(s.pairs.size() == s.campaign.configs.size(), h.file.string(), "pairs", s.pairs.size(),
                "the rule: one entry per config of the campaign");
    });
    return s;
}

std::vector<BenchShardPair> merge_bench_shards(const std::vector<BenchShard>& shards) {
    std::vector<io::ShardHeader> headers;
    for (const BenchShard& s : shards) headers.push_back(s.header);
    io::check_shard_set(headers);
    std::vector<const BenchShard*> in_order;  // shard order, whatever the order given: the same sums
    for (const BenchShard& s : shards) in_order.push_back(&s);
    std::sort(in_order.begin(), in_order.end(),
              [](auto* a, auto* b) { return a->header.shard.index < b->header.shard.index; });
    std::vector<BenchShardPair> pairs;
    for (std::size_t k = 0; k < in_order.front()->pairs.size(); ++k) {
        BenchShardPair merged;
        merged.config = in_order.front()->pairs[k].config;
        std::size_t measured = 0;
        for (const BenchShard* s : in_order) {
            const BenchShardPair& p = s->pairs.at(k);
            merged.runs.insert(merged.runs.end(), p.runs.begin(), p.runs.end());
            if (!p.runs.empty()) merged.eval_seconds += p.eval_seconds, ++measured;
            merged.compliance_s = std::max(merged.compliance_s, p.compliance_s);
            merged.wall_s += p.wall_s;
        }
        if (measured > 0) merged.eval_seconds /= double(measured);
        pairs.push_back(std::move(merged));
    }
    return pairs;
}

}  // namespace gearopt::bench
