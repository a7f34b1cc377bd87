// bench.json of gearopt bench (declared in bench/report.hpp): built with nlohmann here, so neither the
// public header nor the command includes a JSON header.
#include <gearopt/bench/report.hpp>

#include <gearopt/io/output.hpp>

#include <nlohmann/json.hpp>

namespace gearopt::bench {

namespace {
nlohmann::json json_or_null(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

// One method's entry of bench.json.
nlohmann::json bench_method_json(const BenchMethodSummary& m) {
    nlohmann::json mj;
    mj["name"] = m.name;
    mj["seeds"] = static_cast<long long>(m.runs.size());
    auto quart = [](const std::optional<Quartiles>& q) {
        return q ? nlohmann::json({q->q25, q->median, q->q75}) : nlohmann::json(nullptr);
    };
    auto median = [](const std::optional<Quartiles>& q) {
        return q ? nlohmann::json(q->median) : nlohmann::json(nullptr);
    };
    for (const auto& e : m.at_evaluations) {
        const std::string k = std::to_string(e.evaluations);
        mj["median_error_at_evals"][k] = median(e.error);
        mj["quartiles_error_at_evals"][k] = quart(e.error);
    }
    for (const auto& e : m.at_seconds) {
        const std::string k = seconds_label(e.seconds);
        mj["median_error_at_seconds"][k] = median(e.error);
        mj["quartiles_error_at_seconds"][k] = quart(e.error);
        mj["median_error_at_seconds_final_carried"][k] = median(e.error_final_carried);
    }
    for (const auto& t : m.targets) {
        const std::string tag = target_label(t.target);
        mj["evals_to_" + tag] = {{"median", json_or_null(t.stats.median_evaluations)},
                                 {"success_rate", t.stats.success_rate}};
        mj["seconds_to_" + tag] = {{"median", json_or_null(t.stats.median_seconds)},
                                   {"success_rate", t.stats.success_rate}};
    }
    nlohmann::json dp = nlohmann::json::array();
    for (const auto& p : m.data_profiles) dp.push_back({{"tau", p.tau}, {"kappa", p.kappas}, {"fraction", p.fraction}});
    mj["data_profile"] = dp;
    mj["median_final_value_um"] = m.median_final_value;
    mj["runs"] = nlohmann::json::array();  // each run's best design: reproducible best-known points
    for (const auto& r : m.runs)
        mj["runs"].push_back(
            {{"seed", static_cast<long long>(r.seed)}, {"best_um", r.best_value}, {"best_x", r.best_x}});
    mj["median_run_seconds"] = m.median_run_seconds;
    return mj;
}

void bench_break_even_json(const BenchSummary& s, nlohmann::json& j) {
    if (!s.break_even) {
        j["break_even_eval_ms"] = nullptr;
        j["break_even"] = {{"note", "needs both surrogate-ga and paper-ga in --methods"}};
        return;
    }
    const BreakEven& be = *s.break_even;
    const BreakEvenCheck& c = *s.break_even_check;
    nlohmann::json bj;
    bj["target"] = be.target;
    bj["target_rule"] = be.target_rule;
    bj["eval_ms_measured"] = 1e3 * s.eval_seconds;
    bj["surrogate_evals_to_target"] = json_or_null(be.surrogate_evaluations);
    bj["ga_evals_to_target"] = json_or_null(be.ga_evaluations);
    bj["surrogate_overhead_to_target_s"] = json_or_null(be.surrogate_overhead_s);
    bj["ga_overhead_to_target_s"] = json_or_null(be.ga_overhead_s);
    bj["surrogate_overhead_per_generation_ms"] = json_or_null(be.surrogate_overhead_per_generation_ms);
    bj["break_even_eval_ms"] = json_or_null(be.eval_ms);
    bj["note"] = be.note;
    bj["check"] = {{"surrogate_seconds_to_target", json_or_null(c.surrogate_seconds)},
                   {"ga_seconds_to_target", json_or_null(c.ga_seconds)},
                   {"predicted_faster", c.predicted_faster},
                   {"observed_faster", c.observed_faster}};
    j["break_even"] = bj;
    j["break_even_eval_ms"] = json_or_null(be.eval_ms);
}
}  // namespace

nlohmann::json bench_json_object(const BenchSummary& s, const BenchFacts& f) {
    const BenchBestKnown& bk = s.best_known;
    nlohmann::json j;
    j["best_known"] = bk.value;
    j["best_known_how"] = best_known_how(s);
    j["best_known_before_refinement"] = bk.over_runs;
    j["best_known_found_here"] = bk.found;
    j["best_known_x"] = bk.x;
    j["error_definition"] =
        "relative error = (best-so-far exact objective - best_known) / best_known (a fraction, not %)";
    j["config"] = io::absolute_path(f.config);
    j["objective"] = f.objective;
    j["seeds"] = static_cast<long long>(s.seeds);
    j["first_seed"] = static_cast<long long>(s.first_seed);
    j["budget"] = static_cast<long long>(s.budget);
    j["extra_cost_ms"] = f.extra_cost_ms;
    j["eval_ms"] = 1e3 * s.eval_seconds;
    j["threads"] = f.threads;
    j["hardware_threads"] = f.hardware_threads;
    j["compliance_s"] = f.compliance_s;
    j["skipped_methods"] = nlohmann::json::array();
    for (const auto& [m, why] : s.skipped) j["skipped_methods"].push_back({{"name", m}, {"reason", why}});
    j["methods"] = nlohmann::json::array();
    for (const auto& m : s.methods) j["methods"].push_back(bench_method_json(m));
    bench_break_even_json(s, j);
    j["wall_time_s"] = f.wall_s;
    j["warnings"] = f.warnings;
    if (!f.merged_from.empty()) j["merged_from_shards"] = f.merged_from;
    return j;
}

std::string panel_json_text(const std::vector<std::string>& pairs, const std::vector<const BenchSummary*>& summaries,
                            const std::vector<BenchFacts>& facts, const std::vector<PanelProfile>& profiles,
                            double target, const std::string& best_known_file, double wall_s) {
    nlohmann::json j;
    j["panel"] = true;
    j["best_known_file"] = best_known_file;
    j["target_relative_error"] = target;
    j["pairs"] = nlohmann::json::array();
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        nlohmann::json p = bench_json_object(*summaries[i], facts[i]);
        p["name"] = pairs[i];
        j["pairs"].push_back(std::move(p));
    }
    j["profiles"] = nlohmann::json::array();
    for (const PanelProfile& p : profiles) {
        nlohmann::json q;
        q["method"] = p.method;
        q["runs"] = static_cast<long long>(p.runs);
        q["evaluations"] = p.evaluations;
        q["fraction_within_at_evaluations"] = p.at_evaluations;
        q["seconds"] = p.seconds;
        q["fraction_within_at_seconds"] = p.at_seconds;
        j["profiles"].push_back(std::move(q));
    }
    j["wall_time_s"] = wall_s;
    return j.dump(2) + "\n";
}

std::string bench_json_text(const BenchSummary& s, const BenchFacts& f) {
    return bench_json_object(s, f).dump(2) + "\n";
}

}  // namespace gearopt::bench
