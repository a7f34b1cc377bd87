// The JSON of a shard.json's common part (see shard_json.hpp) and read_shard_command of io/shard.hpp.
#include "shard_json.hpp"

#include "json_reports.hpp"  // read_json_file

#include <gearopt/common/error.hpp>

#include <cmath>
#include <limits>

namespace gearopt::io {

namespace {
constexpr const char* kFormat = "gearopt-shard-v1";

ShardHeader header_from_json(const nlohmann::json& j, const std::filesystem::path& file) {
    ShardHeader h;
    h.file = file;
    h.command = j.at("command").get<std::string>();
    h.shard.index = j.at("shard").at("index").get<std::size_t>();
    h.shard.count = j.at("shard").at("count").get<std::size_t>();
    require(h.shard.count >= 1 && h.shard.index < h.shard.count, file.string(), "shard", h.shard.str(),
            "the rule: 0 <= K < N");
    h.version = j.at("version").get<std::string>();
    for (const auto& [k, v] : j.at("inputs").items()) h.inputs.emplace_back(k, v.get<std::string>());
    return h;
}

nlohmann::json read_file(const std::filesystem::path& file) {
    std::error_code ec;
    require(std::filesystem::is_regular_file(file, ec), file.string(), "shard file", "missing",
            "the rule: the output folder of a gearopt bench or reliability --shard run (holding shard.json)");
    nlohmann::json j = read_json_file(file.string());
    const std::string format = j.is_object() && j.contains("format") && j["format"].is_string()
                                   ? j["format"].get<std::string>()
                                   : std::string("missing");
    require(
        format == kFormat, file.string(), "format", format,
        std::string("the rule: a shard.json written by gearopt bench or reliability --shard (format ") + kFormat + ")");
    return j;
}
}  // namespace

nlohmann::json shard_header_json(const ShardHeader& h) {
    nlohmann::json j;
    j["format"] = kFormat;
    j["command"] = h.command;
    j["shard"] = {{"index", h.shard.index}, {"count", h.shard.count}};
    j["fingerprint"] = h.fingerprint();
    j["version"] = h.version;
    j["inputs"] = nlohmann::json::object();
    for (const auto& [k, v] : h.inputs) j["inputs"][k] = v;
    return j;
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

double number_or_inf(const nlohmann::json& j) {
    return j.is_null() ? std::numeric_limits<double>::infinity() : j.get<double>();
}

void read_shard_json(const std::filesystem::path& dir, const std::string& command,
                     const std::function<void(const nlohmann::json&, const ShardHeader&)>& read) {
    const std::filesystem::path file = shard_file(dir);
    const nlohmann::json j = read_file(file);
    try {
        const ShardHeader h = header_from_json(j, file);
        require(h.command == command, file.string(), "command", h.command, "the rule: a shard of gearopt " + command);
        read(j, h);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(file.string() + ": " + e.what() + " violates the rule: a shard.json of gearopt " + command +
                         " --shard");
    }
}

std::string read_shard_command(const std::filesystem::path& dir) {
    const std::filesystem::path file = shard_file(dir);
    const nlohmann::json j = read_file(file);
    require(j.contains("command") && j["command"].is_string(), file.string(), "command", "missing",
            "the rule: a shard.json of gearopt bench or reliability --shard");
    return j["command"].get<std::string>();
}

}  // namespace gearopt::io
