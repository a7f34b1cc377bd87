// Strict reading of one TOML table: every key must be consumed, so a misspelt key is an error
// (a typo must not pass silently). Errors name the file, the key path, the value and the rule.
//
// Private to src/io/: toml++ is a heavy header, so only the .cpp files that read TOML include it. The
// public io/config.hpp holds the parsed document behind an opaque pointer (CaseConfig::document, a
// TomlDocument, defined here).
#pragma once

#include <gearopt/common/error.hpp>
#include <gearopt/geometry/gear.hpp>
#include <gearopt/io/config.hpp>

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace gearopt::io {

/// The problems found in one input file, every one reported at once: one InputError whose message lists
/// them, one line each in the format of InputError ("FILE: KEY = VALUE violates RULE", "FILE: KEY is
/// missing ..."). A reader given a Problems records what it finds and goes on with a neutral value (the
/// default, NaN or nothing), so the rest of the file is still read; the owner throws at the end.
class Problems {
public:
    /// Records `line` (a repeated line once).
    void add(const std::string& line);
    bool empty() const { return lines_.empty(); }
    std::size_t size() const { return lines_.size(); }
    /// Throws one InputError with every problem, one per line; does nothing when there is none.
    void throw_if_any() const;

private:
    std::vector<std::string> lines_;
};

/// Records `line` in `problems`, or throws it as an InputError when there is no Problems.
void report(Problems* problems, const std::string& line);

/// Runs `check` and records the InputError it throws (for validate() functions that stop at their first
/// rule); with no `problems`, the error propagates.
template <class F>
void collect(Problems* problems, F&& check) {
    if (!problems) return check();
    try {
        check();
    } catch (const InputError& e) {
        problems->add(e.what());
    }
}

class TableReader {
public:
    /// `file` is the path shown in messages, `path` the dotted table name ("" for the root). Without
    /// `problems` the first problem throws InputError; with it every problem is recorded there and the
    /// reading goes on (sub-table readers share it).
    TableReader(std::string file, const toml::table& table, std::string path, Problems* problems = nullptr);

    /// Required number (integers accepted). `rule_ok` checks the value; `rule` describes it. NaN when it is
    /// missing or breaks its rule (only with a Problems, which then holds the problem).
    double number(const std::string& key, const std::function<bool(double)>& rule_ok = {},
                  const std::string& rule = "");
    /// Optional number: nothing when absent (or when it breaks its rule, with a Problems).
    std::optional<double> optional_number(const std::string& key, const std::function<bool(double)>& rule_ok = {},
                                          const std::string& rule = "");
    double number_or(const std::string& key, double fallback, const std::function<bool(double)>& rule_ok = {},
                     const std::string& rule = "");
    /// Optional number with the resolution of its printed digits (half a unit of the last digit, read from
    /// the file's text: "2.16" → 0.005, "470000" → 0.5, "1.5e3" → 50). For stated values that are checked.
    std::optional<StatedValue> optional_stated(const std::string& key, const std::function<bool(double)>& rule_ok = {},
                                               const std::string& rule = "");
    /// Optional array of numbers, each checked by `rule_ok`.
    std::optional<std::vector<double>> optional_number_array(const std::string& key,
                                                             const std::function<bool(double)>& rule_ok = {},
                                                             const std::string& rule = "");
    /// Required integer; nothing when it is missing or breaks its rule (only with a Problems).
    std::optional<long long> integer(const std::string& key, const std::function<bool(long long)>& rule_ok = {},
                                     const std::string& rule = "");
    long long integer_or(const std::string& key, long long fallback, const std::function<bool(long long)>& rule_ok = {},
                         const std::string& rule = "");
    /// Required string, optionally one of `choices` ("" when missing or not a choice, with a Problems).
    std::string string(const std::string& key, const std::vector<std::string>& choices = {});
    std::string string_or(const std::string& key, const std::string& fallback,
                          const std::vector<std::string>& choices = {});
    bool boolean_or(const std::string& key, bool fallback);

    /// Whether the table holds `key` (the key counts as known for the hints of finish()).
    bool has(const std::string& key);
    /// Whether `key` is present and an array (not consumed).
    bool holds_array(const std::string& key);
    /// Sub-table reader (required); marks the key as consumed. An empty table when it is missing or not a
    /// table (with a Problems).
    TableReader table(const std::string& key);
    std::optional<TableReader> optional_table(const std::string& key);

    /// A problem found by the caller (a cross-check of several keys): thrown, or recorded with a Problems.
    void problem(const std::string& line);
    /// problem(violation(file, key, value, rule)) unless `ok`.
    template <class Value>
    void check(bool ok, const std::string& key, const Value& value, const std::string& rule) {
        if (!ok) problem(violation(file_, key, value, rule));
    }

    /// Every key that was not read is an unknown key, each with the nearest key the reader knows as a hint
    /// (or the list of its keys).
    void finish();

    const std::string& file() const { return file_; }
    std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
    Problems* problems() const { return problems_; }

private:
    const toml::node* get(const std::string& key, bool required);
    TableReader sub_table(const std::string& key);  ///< table() without recording the look-up
    std::string read_string(const std::string& key, const std::string& fallback,
                            const std::vector<std::string>& choices);
    /// Records the look-up of `key` for record_config_keys (nothing when no recording is on).
    void note(const std::string& key, const char* kind, bool required, std::optional<std::string> fallback = {},
              const std::string& rule = "") const;
    std::string file_;
    const toml::table* table_;
    std::string path_;
    Problems* problems_ = nullptr;
    std::set<std::string> used_;
    std::set<std::string> known_;  ///< every key the reader asked for: the candidates of the hints
};

/// The key of `known` nearest to the unknown `key` when it is close: a prefix of the other (a name cut
/// short, "profile_shift", or a unit cut off, "torque_Nm") or an edit distance of at most 3 or a third of
/// the length.
std::optional<std::string> nearest_key(const std::string& key, const std::set<std::string>& known);
/// The hint for an unknown key: "did you mean 'PATH.K'?" for the nearest key, else the list of `known`.
std::string nearest_key_hint(const std::string& key, const std::set<std::string>& known, const std::string& path);

/// Where TableReader records the keys it looks up while record_config_keys runs (this thread only).
std::vector<ConfigKey>*& config_key_recorder();

/// Parses a TOML file; a syntax error becomes an InputError naming the file, line and column.
toml::table parse_toml_file(const std::string& path);

/// The parsed case file a CaseConfig refers to (io/config.hpp only forward-declares it).
struct TomlDocument {
    toml::table table;
};

/// The parsed file of `config`; an empty table for a CaseConfig that was not read from a file.
const toml::table& document_of(const CaseConfig& config);

/// Reads a [relief] table (type, [relief.pinion], [relief.gear]).
ReliefInput read_relief(TableReader& relief_table);

}  // namespace gearopt::io
