// The configuration reference, docs/configuration.md, checked against the validator: the case readers record
// every key they look up (io::record_config_keys) while they read every shipped config and a few configs with
// every section present; each key must have a row in the reference, in its section, with its unit, its
// default (the very value the reader falls back to, where it has one constant default), its range and its
// meaning, and no row may name a key that no reader accepts. A key added to a reader without its row, or a
// default changed without the reference, fails here; the failure prints the rows to add.
#include <catch2/catch.hpp>

#include <gearopt/io/config.hpp>

#include "support/test_support.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

using namespace gearopt;

namespace {

struct Row {
    std::string unit, fallback, range, meaning;
};

/// The reference's rows: per table (a heading may name several, "`[pinion]` and `[gear]`"), per key.
std::map<std::string, std::map<std::string, Row>> reference_rows(const std::string& text,
                                                                 std::set<std::string>& headed) {
    std::map<std::string, std::map<std::string, Row>> rows;
    std::vector<std::string> tables;
    std::istringstream in(text);
    const std::regex section(R"(`\[([a-z_.]+)\]`)");
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("#", 0) == 0) {
            tables.clear();
            for (std::sregex_iterator it(line.begin(), line.end(), section), end; it != end; ++it)
                tables.push_back((*it)[1]), headed.insert((*it)[1]);
            continue;
        }
        if (line.rfind("| `", 0) != 0 || tables.empty()) continue;
        std::vector<std::string> cells;
        std::string cell;
        for (std::size_t i = 1; i < line.size(); ++i) {
            if (line[i] == '|' && line[i - 1] != '\\') {
                cells.push_back(cell), cell.clear();
                continue;
            }
            cell += line[i];
        }
        for (auto& c : cells) {
            c.erase(0, c.find_first_not_of(' '));
            c.erase(c.find_last_not_of(' ') + 1);
        }
        if (cells.size() < 5) continue;
        std::string key = cells[0];
        key.erase(std::remove(key.begin(), key.end(), '`'), key.end());
        for (const auto& t : tables) rows[t][key] = {cells[1], cells[2], cells[3], cells[4]};
    }
    return rows;
}

/// The unit a key's name states (keys carry their unit in their name), or "" when it states none.
std::string unit_of(const std::string& key) {
    static const std::vector<std::pair<std::string, std::string>> suffixes = {
        {"_um_per_mm", "µm/mm"}, {"_kg_m3", "kg/m³"}, {"_kgm2", "kg·m²"}, {"_Nmm", "N·mm"},
        {"_MPa", "MPa"},         {"_per_m", "1/m"},   {"_mm", "mm"},      {"_um", "µm"},
        {"_deg", "°"},           {"_rad", "rad"},     {"_kg", "kg"}};
    for (const auto& [s, u] : suffixes)
        if (key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) return u;
    return "";
}

/// Whether the reference's default cell states the reader's fallback.
bool states(const std::string& text, const std::string& fallback) {
    std::string cell;  // the text with U+2212 (minus) as '-'
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text.compare(i, 3, "−") == 0) {
            cell += '-', i += 2;
            continue;
        }
        cell += text[i];
    }
    if (fallback.size() >= 2 && fallback.front() == '"') {  // a string: its text, in quotes or not
        const std::string text = fallback.substr(1, fallback.size() - 2);
        return text.empty() ? cell.find("\"\"") != std::string::npos || cell.find("empty") != std::string::npos
                            : cell.find(text) != std::string::npos;
    }
    if (fallback == "true" || fallback == "false") return cell.find(fallback) != std::string::npos;
    const double v = std::stod(fallback);
    const std::regex number(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
    for (std::sregex_iterator it(cell.begin(), cell.end(), number), end; it != end; ++it) {
        const double c = std::stod(it->str());
        if (std::abs(c - v) <= 1e-9 * std::max(1.0, std::abs(v))) return true;
    }
    return false;
}

/// A shipped config with every section it lacks added empty, so the readers look up every key of those.
std::string with_every_section(const std::string& text) {
    std::string out = text;
    for (const auto& s : io::known_sections())
        if (!std::regex_search(text, std::regex("^\\[" + s + "\\]", std::regex::multiline))) out += "\n[" + s + "]\n";
    if (!std::regex_search(text, std::regex(R"(^\[relief\.pinion\])", std::regex::multiline)))
        out += "\n[relief.pinion]\n[relief.gear]\n";
    if (!std::regex_search(text, std::regex(R"(^\[design_space\.pinion\])", std::regex::multiline)))
        out += "\n[design_space.pinion]\n[design_space.gear]\n";
    return out;
}

}  // namespace

TEST_CASE("docs/configuration.md names every key the case readers accept, with its unit and default",
          "[io][config][docs]") {
    const test::TempDir tmp;
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::recursive_directory_iterator(test::source_path("configs")))
        if (e.path().extension() == ".toml" && e.path().filename() != "best_known.toml")  // bench values, no case
            files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    REQUIRE(files.size() >= 10);
    // Every section present: the readers of the stage sections look up every key of a table they find.
    std::vector<std::string> reads = files;
    reads.push_back(tmp.write("every_section_d.toml",
                              with_every_section(test::read_file(test::source_path("configs/paper_case_d.toml")))));
    reads.push_back(tmp.write("every_section_drawing.toml",
                              with_every_section(test::read_file(test::source_path("configs/drawing_23x47.toml")))));
    reads.push_back(
        tmp.write("load_range.toml",
                  test::read_file(test::source_path("configs/paper_case_d_load_range.toml")) + "\n[robust]\n"));

    struct Seen {
        std::string kind, rule;
        std::set<std::string> fallbacks;
        bool always_fallback = true;  ///< every look-up had a default
    };
    std::map<std::pair<std::string, std::string>, Seen> seen;
    std::vector<std::pair<std::string, std::string>> order;
    for (const auto& f : reads)
        for (const io::ConfigKey& k : io::record_config_keys([&] { (void)io::load_case(f); })) {
            auto id = std::make_pair(k.table, k.key);
            if (!seen.count(id)) order.push_back(id);
            Seen& s = seen[id];
            if (s.kind.empty()) s.kind = k.kind;
            if (s.rule.empty()) s.rule = k.rule;
            if (k.fallback)
                s.fallbacks.insert(*k.fallback);
            else if (!k.kind.empty())
                s.always_fallback = false;
        }
    REQUIRE(seen.size() > 100);

    const std::string text = test::read_file(test::source_path("docs/configuration.md"));
    std::set<std::string> headed;
    const auto rows = reference_rows(text, headed);

    std::vector<std::string> missing_sections, missing, wrong;
    for (const auto& s : io::known_sections())
        if (!headed.count(s)) missing_sections.push_back(s);
    for (const auto& id : order) {
        const auto& [table, key] = id;
        if (table.empty()) continue;  // the sections themselves: headings
        const Seen& s = seen[id];
        const auto t = rows.find(table);
        const Row* row = nullptr;
        if (t != rows.end() && t->second.count(key)) row = &t->second.at(key);
        const std::string unit = unit_of(key);
        if (!row) {
            std::string fallback = s.fallbacks.size() == 1 && s.always_fallback ? *s.fallbacks.begin() : "?";
            missing.push_back("[" + table + "]  | `" + key + "` | " + (unit.empty() ? "?" : unit) + " | " + fallback +
                              " | " + (s.rule.empty() ? "?" : s.rule) + " | ? |  (" +
                              (s.kind.empty() ? "tested for presence" : s.kind) + ")");
            continue;
        }
        auto fail = [&](const std::string& why) { wrong.push_back("[" + table + "] " + key + ": " + why); };
        if (row->unit.empty()) fail("no unit (write - for a count or a ratio)");
        if (!unit.empty() && row->unit != unit) fail("unit '" + row->unit + "', but the key's name says " + unit);
        if (row->fallback.empty()) fail("no default (write required, or what applies when it is absent)");
        if (row->range.empty()) fail("no range");
        if (row->meaning.empty()) fail("no meaning");
        if (s.fallbacks.size() == 1 && s.always_fallback && !states(row->fallback, *s.fallbacks.begin()))
            fail("default '" + row->fallback + "', but the reader's default is " + *s.fallbacks.begin());
    }
    // No row for a key that no reader accepts (in a table the readers know).
    for (const auto& [table, keys] : rows)
        for (const auto& [key, row] : keys)
            if (!seen.count({table, key})) wrong.push_back("[" + table + "] " + key + ": no reader accepts this key");

    auto report = [](const std::string& what, const std::vector<std::string>& lines) {
        std::string all;
        for (const auto& l : lines) all += "\n  " + l;
        if (!lines.empty()) FAIL_CHECK(what << ":" << all);
    };
    report("sections without a heading in docs/configuration.md", missing_sections);
    report("keys without a row in docs/configuration.md (the rows to add, `?` to fill in)", missing);
    report("rows that do not match the readers", wrong);
    CHECK(seen.size() > 100);
}
