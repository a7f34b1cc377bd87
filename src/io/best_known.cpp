// The best-known values file (see the header).
#include <gearopt/io/best_known.hpp>

#include <gearopt/common/error.hpp>

#include "toml_reader.hpp"

#include <cmath>
#include <filesystem>

namespace gearopt::io {

BestKnownTable read_best_known(const std::string& path) {
    toml::table doc;
    try {
        doc = toml::parse_file(path);
    } catch (const toml::parse_error& e) {
        throw InputError(path + ": not a TOML file (" + std::string(e.description()) + ")");
    }
    Problems problems;
    BestKnownTable out;
    for (const auto& [key, node] : doc) {
        const std::string name(key.str());
        const toml::table* t = node.as_table();
        if (!t) {
            problems.add(path + ": " + name + " violates the rule: a table per pair ([" + name + "])");
            continue;
        }
        BestKnownEntry e;
        for (const auto& [k, v] : *t) {
            const std::string kk(k.str());
            if (kk == "how") {
                if (const auto s = v.value<std::string>())
                    e.how = *s;
                else
                    problems.add(path + ": " + name + ".how violates the rule: a string");
                continue;
            }
            const std::optional<double> x = v.value<double>();
            if (kk.size() < 4 || kk.substr(kk.size() - 3) != "_um" || !x || !std::isfinite(*x) || *x <= 0)
                problems.add(path + ": " + name + "." + kk +
                             " violates the rule: an objective value OBJECTIVE_um > 0 (or how = \"...\")");
            else
                e.values[kk] = *x;
        }
        out[name] = e;
    }
    problems.throw_if_any();
    return out;
}

std::string pair_name(const std::string& config_path) { return std::filesystem::path(config_path).stem().string(); }

std::optional<double> best_known_value(const BestKnownTable& table, const std::string& pair,
                                       const std::string& objective) {
    const auto it = table.find(pair_name(pair));
    if (it == table.end()) return std::nullopt;
    const auto v = it->second.values.find(objective + "_um");
    if (v == it->second.values.end()) return std::nullopt;
    return v->second;
}

}  // namespace gearopt::io
