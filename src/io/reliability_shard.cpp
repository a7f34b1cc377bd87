// The shard file of a reliability study and the merge of shards (see the header).
#include <gearopt/io/reliability_shard.hpp>

#include "shard_json.hpp"

#include <gearopt/common/error.hpp>
#include <gearopt/io/output.hpp>

#include <algorithm>

namespace gearopt::io {

namespace {
nlohmann::json values_json(const std::vector<std::optional<double>>& v) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& x : v) out.push_back(x ? nlohmann::json(*x) : nlohmann::json(nullptr));
    return out;
}

std::vector<std::optional<double>> values_from_json(const nlohmann::json& j) {
    std::vector<std::optional<double>> out;
    for (const nlohmann::json& x : j)
        out.push_back(x.is_null() ? std::nullopt : std::optional<double>(x.get<double>()));
    return out;
}
}  // namespace

ShardInputs reliability_shard_inputs(const ReliabilityCampaign& c) {
    const reliability::ReliabilityOptions& o = c.options;
    return {{"result", "content " + file_content_hash(c.result)},
            {"config", "content " + file_content_hash(c.config)},
            {"samples", std::to_string(o.samples)},
            {"seed", std::to_string(o.seed)},
            {"tol_mag_um", num(o.tolerance.mag_tol_um, 17)},
            {"tol_roll_deg", num(o.tolerance.roll_tol_deg, 17)},
            {"within", num(o.tolerance.within, 17)}};
}

std::string reliability_shard_json_text(const ReliabilityShard& s) {
    nlohmann::json j = shard_header_json(s.header);
    const reliability::ReliabilityOptions& o = s.campaign.options;
    j["campaign"] = {{"result", s.campaign.result},
                     {"config", s.campaign.config},
                     {"samples", o.samples},
                     {"seed", o.seed},
                     {"tol_mag_um", o.tolerance.mag_tol_um},
                     {"tol_roll_deg", o.tolerance.roll_tol_deg},
                     {"within", o.tolerance.within},
                     {"threads", o.threads}};
    const reliability::ReliabilityEvaluations& e = s.evaluations;
    j["fixed_designs_um"] = values_json(e.fixed_um);
    j["first_sample"] = e.first_sample;
    j["samples_um"] = values_json(e.samples_um);  // p-p of samples first_sample, first_sample + 1, ...; null: failed
    j["seconds"] = e.seconds;
    return j.dump(1) + "\n";
}

ReliabilityShard read_reliability_shard(const std::filesystem::path& dir) {
    ReliabilityShard s;
    read_shard_json(dir, "reliability", [&](const nlohmann::json& j, const ShardHeader& h) {
        s.header = h;
        const nlohmann::json& c = j.at("campaign");
        s.campaign.result = c.at("result").get<std::string>();
        s.campaign.config = c.at("config").get<std::string>();
        reliability::ReliabilityOptions& o = s.campaign.options;
        o.samples = c.at("samples").get<std::size_t>();
        o.seed = c.at("seed").get<std::uint64_t>();
        o.tolerance = {c.at("tol_mag_um").get<double>(), c.at("tol_roll_deg").get<double>(),
                       c.at("within").get<double>()};
        o.threads = c.at("threads").get<unsigned>();
        s.evaluations.fixed_um = values_from_json(j.at("fixed_designs_um"));
        s.evaluations.first_sample = j.at("first_sample").get<std::size_t>();
        s.evaluations.samples_um = values_from_json(j.at("samples_um"));
        s.evaluations.seconds = j.at("seconds").get<double>();
    });
    return s;
}

reliability::ReliabilityEvaluations merge_reliability_shards(const std::vector<ReliabilityShard>& shards) {
    std::vector<ShardHeader> headers;
    for (const ReliabilityShard& s : shards) headers.push_back(s.header);
    check_shard_set(headers);
    std::vector<const ReliabilityShard*> in_order;
    for (const ReliabilityShard& s : shards) in_order.push_back(&s);
    std::sort(in_order.begin(), in_order.end(),
              [](auto* a, auto* b) { return a->header.shard.index < b->header.shard.index; });
    const ReliabilityShard& first = *in_order.front();
    reliability::ReliabilityEvaluations all;
    all.fixed_um = first.evaluations.fixed_um;
    for (const ReliabilityShard* s : in_order) {
        const std::string file = s->header.file.string();
        const ShardBlock block = shard_block(s->header.shard, s->campaign.options.samples);
        const reliability::ReliabilityEvaluations& e = s->evaluations;
        require(e.first_sample == block.first && e.samples_um.size() == block.end - block.first, file, "samples",
                std::to_string(e.first_sample) + " .. " + std::to_string(e.first_sample + e.samples_um.size()) +
                    " (end excluded)",
                "the rule: the block of shard " + s->header.shard.str() + ": " + std::to_string(block.first) + " .. " +
                    std::to_string(block.end));
        require(e.fixed_um == first.evaluations.fixed_um, file, "fixed_designs_um", "other values",
                "the rule: the nominal, unmodified and one-at-a-time p-p of every shard equal (one gearopt build "
                "and evaluator; " +
                    first.header.file.string() + ")");
        all.samples_um.insert(all.samples_um.end(), e.samples_um.begin(), e.samples_um.end());
        all.seconds += e.seconds;
    }
    return all;
}

}  // namespace gearopt::io
