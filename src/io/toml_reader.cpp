// Strict TOML table reader (see the header).
#include "toml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace gearopt::io {

namespace {
/// Levenshtein distance, to point a missing key at its likely misspelling.
size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}
}  // namespace

void Problems::add(const std::string& line) {
    if (std::find(lines_.begin(), lines_.end(), line) == lines_.end()) lines_.push_back(line);
}

void Problems::throw_if_any() const {
    if (lines_.empty()) return;
    std::string all;
    for (const auto& l : lines_) all += (all.empty() ? "" : "\n") + l;
    throw InputError(all);
}

std::optional<std::string> nearest_key(const std::string& key, const std::set<std::string>& known) {
    std::optional<std::string> best;
    double best_score = 1e300;
    for (const auto& k : known) {
        const bool prefix = k.rfind(key, 0) == 0 || key.rfind(k, 0) == 0;
        const double score = prefix ? 0.5 : static_cast<double>(edit_distance(key, k));
        if (score < best_score) best_score = score, best = k;
    }
    if (best && best_score <= std::max<double>(3.0, key.size() / 3.0)) return best;
    return std::nullopt;
}

std::string nearest_key_hint(const std::string& key, const std::set<std::string>& known, const std::string& path) {
    if (const auto k = nearest_key(key, known)) return "did you mean '" + (path.empty() ? *k : path + "." + *k) + "'?";
    if (known.empty()) return "this table takes no keys";
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    return "its keys are: " + list;
}

std::vector<ConfigKey>*& config_key_recorder() {
    thread_local std::vector<ConfigKey>* recorder = nullptr;
    return recorder;
}

void TableReader::note(const std::string& key, const char* kind, bool required, std::optional<std::string> fallback,
                       const std::string& rule) const {
    std::vector<ConfigKey>* keys = config_key_recorder();
    if (!keys) return;
    for (ConfigKey& k : *keys)
        if (k.table == path_ && k.key == key) {
            if (k.kind.empty()) k.kind = kind;
            k.required = k.required || required;
            if (!k.fallback) k.fallback = std::move(fallback);
            if (k.rule.empty()) k.rule = rule;
            return;
        }
    keys->push_back({path_, key, kind, required, std::move(fallback), rule});
}

namespace {
std::string fallback_text(double v) {
    std::ostringstream s;
    s.precision(12);
    s << v;
    return s.str();
}
std::string choices_text(const std::vector<std::string>& choices) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : " | ") + ("\"" + c + "\"");
    return list;
}
}  // namespace

TableReader::TableReader(std::string file, const toml::table& table, std::string path, Problems* problems)
    : file_(std::move(file)), table_(&table), path_(std::move(path)), problems_(problems) {}

bool TableReader::has(const std::string& key) {
    note(key, "", false);
    known_.insert(key);
    return table_->contains(key);
}

bool TableReader::holds_array(const std::string& key) {
    known_.insert(key);
    const toml::node* n = table_->get(key);
    return n && n->is_array();
}

void report(Problems* problems, const std::string& line) {
    if (!problems) throw InputError(line);
    problems->add(line);
}

void TableReader::problem(const std::string& line) { report(problems_, line); }

const toml::node* TableReader::get(const std::string& key, bool required) {
    known_.insert(key);
    const toml::node* node = table_->get(key);
    if (!node) {
        if (required) {
            std::string hint;
            for (const auto& [k, v] : *table_) {
                const std::string other(k.str());
                if (!used_.count(other) && edit_distance(other, key) <= 3) {
                    hint.append(hint.empty() ? "; the table has an unknown key '" : ", '");
                    hint.append(key_path(other));
                    hint.push_back('\'');
                }
            }
            problem(file_ + ": " + key_path(key) + " is missing (required key)" +
                    (hint.empty() ? "" : hint + " (a typo?)"));
        }
        return nullptr;
    }
    used_.insert(key);
    return node;
}

namespace {
std::string describe(const toml::node& node) {
    std::ostringstream s;
    s.precision(12);  // as violation() prints numbers: 0.3, not 0.29999999999999999
    if (node.is_string())
        s << '"' << node.as_string()->get() << '"';
    else if (node.is_table())
        s << "(a table)";
    else if (node.is_array())
        s << "(an array)";
    else if (auto f = node.as_floating_point())
        s << f->get();
    else
        node.visit([&](auto&& v) { s << v; });
    return s.str();
}
}  // namespace

std::optional<double> TableReader::optional_number(const std::string& key, const std::function<bool(double)>& ok,
                                                   const std::string& rule) {
    note(key, "number", false, {}, rule);
    const toml::node* node = get(key, false);
    if (!node) return std::nullopt;
    double v;
    if (auto f = node->as_floating_point())
        v = f->get();
    else if (auto i = node->as_integer())
        v = static_cast<double>(i->get());
    else {
        problem(violation(file_, key_path(key), describe(*node), "the rule: must be a number"));
        return std::nullopt;
    }
    if (!std::isfinite(v)) {
        problem(violation(file_, key_path(key), v, "the rule: must be finite"));
        return std::nullopt;
    }
    if (ok && !ok(v)) {
        problem(violation(file_, key_path(key), v, "the rule: " + rule));
        return std::nullopt;
    }
    return v;
}

namespace {
/// Half a unit of the last digit of the number token that starts at `column` (1-based) of line `line` of
/// `file`; 0 when the text cannot be read.
double half_unit_of_token(const std::string& file, std::size_t line, std::size_t column) {
    std::ifstream in(file);
    std::string text;
    for (std::size_t i = 0; i < line && std::getline(in, text); ++i) {}
    if (!in || column == 0 || column > text.size()) return 0.0;
    std::size_t e = column - 1;
    while (e < text.size() && (std::isalnum(static_cast<unsigned char>(text[e])) || std::strchr("+-._", text[e]))) ++e;
    std::string tok;
    for (char ch : text.substr(column - 1, e - (column - 1)))
        if (ch != '_') tok.push_back(ch);
    const auto ep = tok.find_first_of("eE");
    const std::string mant = tok.substr(0, ep);
    int exponent = 0;
    if (ep != std::string::npos) {
        try {
            exponent = std::stoi(tok.substr(ep + 1));
        } catch (const std::exception&) {
            return 0.0;
        }
    }
    const auto dot = mant.find('.');
    const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mant.size() - dot - 1);
    return 0.5 * std::pow(10.0, exponent - decimals);
}
}  // namespace

std::optional<StatedValue> TableReader::optional_stated(const std::string& key, const std::function<bool(double)>& ok,
                                                        const std::string& rule) {
    const std::optional<double> v = optional_number(key, ok, rule);
    if (!v) return std::nullopt;
    const auto& src = table_->get(key)->source();
    return StatedValue{*v, half_unit_of_token(file_, src.begin.line, src.begin.column)};
}

std::optional<std::vector<double>> TableReader::optional_number_array(const std::string& key,
                                                                      const std::function<bool(double)>& ok,
                                                                      const std::string& rule) {
    note(key, "numbers", false, {}, rule);
    const toml::node* node = get(key, false);
    if (!node) return std::nullopt;
    const toml::array* a = node->as_array();
    if (!a) {
        problem(violation(file_, key_path(key), describe(*node), "the rule: must be an array of numbers"));
        return std::nullopt;
    }
    std::vector<double> out;
    for (const auto& e : *a) {
        std::optional<double> v;
        if (auto f = e.as_floating_point())
            v = f->get();
        else if (auto i = e.as_integer())
            v = static_cast<double>(i->get());
        if (!v || !std::isfinite(*v)) {
            problem(violation(file_, key_path(key), describe(e), "the rule: must be a finite number"));
            return std::nullopt;
        }
        if (ok && !ok(*v)) {
            problem(violation(file_, key_path(key), *v, "the rule: " + rule));
            return std::nullopt;
        }
        out.push_back(*v);
    }
    return out;
}

double TableReader::number(const std::string& key, const std::function<bool(double)>& ok, const std::string& rule) {
    note(key, "number", true, {}, rule);
    if (!get(key, true)) return std::nan("");
    return optional_number(key, ok, rule).value_or(std::nan(""));
}

double TableReader::number_or(const std::string& key, double fallback, const std::function<bool(double)>& ok,
                              const std::string& rule) {
    note(key, "number", false, fallback_text(fallback), rule);
    auto v = optional_number(key, ok, rule);
    return v ? *v : fallback;
}

long long TableReader::integer_or(const std::string& key, long long fallback, const std::function<bool(long long)>& ok,
                                  const std::string& rule) {
    note(key, "integer", false, std::to_string(fallback), rule);
    const toml::node* node = get(key, false);
    if (!node) return fallback;
    auto i = node->as_integer();
    if (!i) {
        problem(violation(file_, key_path(key), describe(*node), "the rule: must be an integer"));
        return fallback;
    }
    if (ok && !ok(i->get())) {
        problem(violation(file_, key_path(key), i->get(), "the rule: " + rule));
        return fallback;
    }
    return i->get();
}

std::optional<long long> TableReader::integer(const std::string& key, const std::function<bool(long long)>& ok,
                                              const std::string& rule) {
    note(key, "integer", true, {}, rule);
    if (!get(key, true)) return std::nullopt;
    const toml::node* node = table_->get(key);
    auto i = node->as_integer();
    if (!i) {
        problem(violation(file_, key_path(key), describe(*node), "the rule: must be an integer"));
        return std::nullopt;
    }
    if (ok && !ok(i->get())) {
        problem(violation(file_, key_path(key), i->get(), "the rule: " + rule));
        return std::nullopt;
    }
    return i->get();
}

std::string TableReader::string_or(const std::string& key, const std::string& fallback,
                                   const std::vector<std::string>& choices) {
    note(key, "string", false, "\"" + fallback + "\"", choices_text(choices));
    return read_string(key, fallback, choices);
}

std::string TableReader::read_string(const std::string& key, const std::string& fallback,
                                     const std::vector<std::string>& choices) {
    const toml::node* node = get(key, false);
    if (!node) return fallback;
    auto s = node->as_string();
    if (!s) {
        problem(violation(file_, key_path(key), describe(*node), "the rule: must be a string"));
        return fallback;
    }
    std::string v = s->get();
    if (!choices.empty()) {
        bool found = false;
        std::string list;
        for (const auto& c : choices) {
            found = found || c == v;
            list += (list.empty() ? "" : " | ") + ("\"" + c + "\"");
        }
        if (!found) {
            problem(violation(file_, key_path(key), "\"" + v + "\"", "the rule: must be one of " + list));
            return fallback;
        }
    }
    return v;
}

std::string TableReader::string(const std::string& key, const std::vector<std::string>& choices) {
    note(key, "string", true, {}, choices_text(choices));
    if (!get(key, true)) return "";
    return read_string(key, "", choices);
}

bool TableReader::boolean_or(const std::string& key, bool fallback) {
    note(key, "boolean", false, fallback ? "true" : "false");
    const toml::node* node = get(key, false);
    if (!node) return fallback;
    auto b = node->as_boolean();
    if (!b) {
        problem(violation(file_, key_path(key), describe(*node), "the rule: must be true or false"));
        return fallback;
    }
    return b->get();
}

TableReader TableReader::table(const std::string& key) {
    note(key, "table", true);
    return sub_table(key);
}

TableReader TableReader::sub_table(const std::string& key) {
    static const toml::table empty;
    const toml::node* node = get(key, true);
    if (!node) return TableReader(file_, empty, key_path(key), problems_);
    auto t = node->as_table();
    if (!t) {
        problem(violation(file_, key_path(key), describe(*node), "the rule: must be a table [" + key_path(key) + "]"));
        return TableReader(file_, empty, key_path(key), problems_);
    }
    return TableReader(file_, *t, key_path(key), problems_);
}

std::optional<TableReader> TableReader::optional_table(const std::string& key) {
    note(key, "table", false);
    if (!has(key)) return std::nullopt;
    return sub_table(key);
}

void TableReader::finish() {
    for (const auto& [k, v] : *table_) {
        std::string key(k.str());
        if (!used_.count(key))
            problem(violation(file_, key_path(key), describe(v),
                              "the rule: unknown key (not part of the " +
                                  (path_.empty() ? std::string("top level") : "[" + path_ + "] table") + "; " +
                                  nearest_key_hint(key, known_, path_) + ")"));
    }
}

toml::table parse_toml_file(const std::string& path) {
    if (!std::filesystem::exists(path)) throw InputError(path + ": file not found");
    try {
        return toml::parse_file(path);
    } catch (const toml::parse_error& e) {
        std::ostringstream s;
        s << path << ":" << e.source().begin.line << ":" << e.source().begin.column
          << ": TOML syntax error: " << e.description();
        throw InputError(s.str());
    }
}

const toml::table& document_of(const CaseConfig& config) {
    static const toml::table empty;
    return config.document ? config.document->table : empty;
}

}  // namespace gearopt::io
