// Shards of a campaign and the check of a set of them (see the header).
#include <gearopt/io/shard.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/fem/compliance_cache.hpp>  // fnv1a

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>

namespace gearopt::io {

std::string Shard::str() const { return std::to_string(index) + "/" + std::to_string(count); }

Shard parse_shard(const std::string& text, const std::string& where, const std::string& key) {
    const std::string rule = "the rule: K/N, two integers with 0 <= K < N <= 100000 (shard K of N)";
    const auto slash = text.find('/');
    require(slash != std::string::npos, where, key, text, rule);
    auto number = [&](std::size_t from, std::size_t to) {
        std::size_t v = 0;
        const char* b = text.data() + from;
        const char* e = text.data() + to;
        const auto [p, ec] = std::from_chars(b, e, v);
        require(b != e && ec == std::errc() && p == e, where, key, text, rule);
        return v;
    };
    Shard s{number(0, slash), number(slash + 1, text.size())};
    require(s.count >= 1 && s.count <= 100000 && s.index < s.count, where, key, text, rule);
    return s;
}

bool shard_owns(const Shard& shard, std::size_t item) { return item % shard.count == shard.index; }

ShardBlock shard_block(const Shard& shard, std::size_t total) {
    auto edge = [&](std::size_t k) { return k * total / shard.count; };  // exact: total <= 1e6, N <= 1e5
    return {edge(shard.index), edge(shard.index + 1)};
}

std::string content_hash(const std::string& text) {
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fem::fnv1a(text.data(), text.size())));
    return hex;
}

std::string file_content_hash(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    require(bool(in), path, "file", path, "the rule: a readable input file (its content is the shards' fingerprint)");
    return content_hash(std::string(std::istreambuf_iterator<char>(in), {}));
}

std::string ShardHeader::fingerprint() const {
    std::map<std::string, std::string> sorted(inputs.begin(), inputs.end());  // the file stores them by key
    std::string text = command + "\n";
    for (const auto& [k, v] : sorted) text += k + "=" + v + "\n";
    return content_hash(text);
}

std::filesystem::path shard_file(const std::filesystem::path& dir) {
    std::error_code ec;
    return std::filesystem::is_directory(dir, ec) ? dir / "shard.json" : dir;
}

void check_shard_set(const std::vector<ShardHeader>& shards) {
    require(!shards.empty(), "gearopt merge", "DIR", "none", "the rule: at least one shard folder");
    const ShardHeader& first = shards.front();
    const std::string ref = " (" + first.file.string() + ": ";
    const std::map<std::string, std::string> inputs(first.inputs.begin(), first.inputs.end());
    for (const ShardHeader& s : shards) {
        const std::string file = s.file.string();
        require(s.command == first.command, file, "command", s.command,
                "the rule: shards of one command" + ref + first.command + ")");
        require(s.shard.count == first.shard.count, file, "shard", s.shard.str(),
                "the rule: shards of one split into N parts" + ref + first.shard.str() + ")");
        const std::map<std::string, std::string> mine(s.inputs.begin(), s.inputs.end());
        for (const auto& [k, v] : inputs) {
            const auto it = mine.find(k);
            require(it != mine.end() && it->second == v, file, "inputs." + k, it == mine.end() ? "missing" : it->second,
                    "the rule: the inputs of every shard equal" + ref + k + " = " + v + ")");
        }
        for (const auto& [k, v] : mine)
            require(inputs.count(k) == 1, file, "inputs." + k, v,
                    "the rule: the inputs of every shard equal" + ref + "no " + k + ")");
        require(s.version == first.version, file, "version", s.version,
                "the rule: shards written by one gearopt version" + ref + first.version + ")");
    }
    std::vector<const ShardHeader*> by_index(first.shard.count, nullptr);
    for (const ShardHeader& s : shards) {
        const ShardHeader*& slot = by_index[s.shard.index];
        require(slot == nullptr, s.file.string(), "shard", s.shard.str(),
                "the rule: each shard once (" + (slot ? slot->file.string() : std::string()) + " is " + s.shard.str() +
                    " too)");
        slot = &s;
    }
    std::string missing;
    for (std::size_t k = 0; k < by_index.size(); ++k)
        if (!by_index[k]) missing += (missing.empty() ? "" : ", ") + Shard{k, first.shard.count}.str();
    require(missing.empty(), "gearopt merge", "missing shards", missing,
            "the rule: every shard K/" + std::to_string(first.shard.count) + ", K = 0 .. " +
                std::to_string(first.shard.count - 1) + ", once (" + std::to_string(shards.size()) + " given)");
}

void check_inputs_unchanged(const ShardHeader& shard, const ShardInputs& now) {
    const std::map<std::string, std::string> then(shard.inputs.begin(), shard.inputs.end());
    for (const auto& [k, v] : now) {
        const auto it = then.find(k);
        require(it != then.end() && it->second == v, shard.file.string(), "inputs." + k,
                it == then.end() ? std::string("missing") : it->second,
                "the rule: the inputs unchanged since the shards ran (now " + k + " = " + v + ")");
    }
}

std::vector<std::string> shards_used(const std::vector<ShardHeader>& shards) {
    std::vector<const ShardHeader*> sorted;
    for (const ShardHeader& s : shards) sorted.push_back(&s);
    std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->shard.index < b->shard.index; });
    std::vector<std::string> out;
    for (const ShardHeader* s : sorted) out.push_back(s->shard.str() + " (" + s->file.string() + ")");
    return out;
}

}  // namespace gearopt::io
