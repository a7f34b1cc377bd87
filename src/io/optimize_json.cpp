// result.json of gearopt optimize and bench.json of gearopt bench (declared in json_reports.hpp).
#include "json_reports.hpp"

#include <gearopt/io/bench_report.hpp>
#include <gearopt/io/output.hpp>

#include <algorithm>

namespace gearopt::io {

namespace {
nlohmann::json json_or_null(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json optimize_result_json(const opt::GearOptimizeSummary& s, const opt::GearOptimizeOptions& o,
                                    const OptimizeRunFacts& f, const Case& cs) {
    const opt::OptimizeSummary& r = s.run;
    nlohmann::json j;
    j["relief"] = relief_json(s.design, cs.geometry);
    j["objective"] = {{"name", s.objective_name}, {"value", s.objective_value}};
    if (o.robust) {
        j["robust"] = {{"samples", static_cast<long long>(o.robust->samples)}, {"k", o.robust->k},
                       {"seed", static_cast<long long>(o.robust->seed)}, {"mean_um", s.robust_value->mean_um},
                       {"std_um", s.robust_value->std_um}, {"tol_mag_um", o.robust->tolerance.mag_tol_um},
                       {"tol_roll_deg", o.robust->tolerance.roll_tol_deg}, {"within", o.robust->tolerance.within}};
    }
    if (o.load_range)
        j["load_range"] = {{"statistic", opt::to_string(o.load_range->statistic)}, {"from", o.load_range->from},
                           {"to", o.load_range->to}, {"levels", o.load_range->levels}, {"weights", o.load_range->weights},
                           {"torque_Nmm", s.level_torques_Nmm}, {"peak_to_peak_um", *s.level_pp}};
    j["ste_evaluations"] = static_cast<long long>(s.ste_evaluations);
    j["ste_peak_to_peak_um"] = s.ste.peak_to_peak_um;
    j["ste_mean_um"] = s.ste.mean_um;
    j["harmonic_objective_um"] = s.ste.harmonic_objective_um;
    j["baseline_peak_to_peak_um"] = s.baseline_ste.peak_to_peak_um;
    j["reduction_percent"] = s.reduction_percent;
    j["exact_evaluations"] = static_cast<long long>(s.exact_evaluations);
    j["failed_evaluations"] = static_cast<long long>(r.failures);
    j["surrogate_predictions"] = static_cast<long long>(r.surrogate_predictions);
    j["wall_time_s"] = f.wall_s;
    j["compliance_s"] = f.compliance_s;
    j["seed"] = static_cast<long long>(s.seed);
    j["strategy"] = opt::to_string(o.optimize.strategy);
    j["polish"] = {{"used", r.polished},
                   {"algorithm", r.polished ? r.polish_used : ""},
                   {"evaluations", static_cast<long long>(r.polish_evaluations)},
                   {"improvement_um", r.polished ? std::max(0.0, r.before_polish - r.best_value) : 0.0},
                   {"stop_reason", r.polished ? r.polish_stop_reason : "not used"}};
    if (!r.ga.history.empty())
        j["ga"] = {{"best_um", r.ga.best_value}, {"evaluations", static_cast<long long>(r.ga.evaluations)},
                   {"generations", static_cast<long long>(r.ga.history.size())}};
    if (r.pipeline) {
        const opt::PipelineResult& pr = *r.pipeline;
        j["pipeline"] = {{"budget", static_cast<long long>(o.optimize.pipeline.budget)},
                         {"ga_evaluations", static_cast<long long>(pr.ga_evaluations)},
                         {"ga_best_um", pr.ga_evaluations ? nlohmann::json(pr.ga_best) : nlohmann::json(nullptr)},
                         {"cmaes_runs", static_cast<long long>(pr.cmaes_runs)},
                         {"global_evaluations", static_cast<long long>(pr.global_evaluations)},
                         {"global_best_um", pr.global_best},
                         {"hop_evaluations", static_cast<long long>(pr.hop_evaluations)},
                         {"hops", static_cast<long long>(pr.hops)},
                         {"hops_from_alternatives", static_cast<long long>(pr.hops_alternative)},
                         {"hops_improved", static_cast<long long>(pr.hops_improved)},
                         {"polish_evaluations", static_cast<long long>(pr.polish_evaluations)}};
    }
    j["parameters"] = nlohmann::json::object();
    for (size_t i = 0; i < r.best_x.size(); ++i) j["parameters"][opt::GearReliefProblem::parameter_names()[i]] = r.best_x[i];
    j["certified"] = true;
    j["config"] = f.config;
    j["torque_Nmm"] = o.torque_Nmm;
    j["geometry"] = geometry_json(cs.geometry);
    j["warnings"] = cs.geometry.warnings;
    return j;
}

namespace {
// One method's entry of bench.json.
nlohmann::json bench_method_json(const opt::BenchMethodSummary& m) {
    nlohmann::json mj;
    mj["name"] = m.name;
    mj["seeds"] = static_cast<long long>(m.runs.size());
    auto quart = [](const std::optional<opt::Quartiles>& q) {
        return q ? nlohmann::json({q->q25, q->median, q->q75}) : nlohmann::json(nullptr);
    };
    auto median = [](const std::optional<opt::Quartiles>& q) { return q ? nlohmann::json(q->median) : nlohmann::json(nullptr); };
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
        mj["evals_to_" + tag] = {{"median", json_or_null(t.stats.median_evaluations)}, {"success_rate", t.stats.success_rate}};
        mj["seconds_to_" + tag] = {{"median", json_or_null(t.stats.median_seconds)}, {"success_rate", t.stats.success_rate}};
    }
    nlohmann::json dp = nlohmann::json::array();
    for (const auto& p : m.data_profiles) dp.push_back({{"tau", p.tau}, {"kappa", p.kappas}, {"fraction", p.fraction}});
    mj["data_profile"] = dp;
    mj["median_final_value_um"] = m.median_final_value;
    mj["runs"] = nlohmann::json::array();  // each run's best design: reproducible best-known points
    for (const auto& r : m.runs)
        mj["runs"].push_back({{"seed", static_cast<long long>(r.seed)}, {"best_um", r.best_value}, {"best_x", r.best_x}});
    mj["median_run_seconds"] = m.median_run_seconds;
    return mj;
}

void bench_break_even_json(const opt::BenchSummary& s, nlohmann::json& j) {
    if (!s.break_even) {
        j["break_even_eval_ms"] = nullptr;
        j["break_even"] = {{"note", "needs both surrogate-ga and paper-ga in --methods"}};
        return;
    }
    const opt::BreakEven& be = *s.break_even;
    const opt::BreakEvenCheck& c = *s.break_even_check;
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

nlohmann::json bench_json(const opt::BenchSummary& s, const BenchFacts& f) {
    const opt::BenchBestKnown& bk = s.best_known;
    nlohmann::json j;
    j["best_known"] = bk.value;
    j["best_known_how"] = best_known_how(s);
    j["best_known_before_refinement"] = bk.over_runs;
    j["best_known_found_here"] = bk.found;
    j["best_known_x"] = bk.x;
    j["error_definition"] = "relative error = (best-so-far exact objective - best_known) / best_known (a fraction, not %)";
    j["config"] = f.config;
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
    return j;
}

std::string optimize_result_json_text(const opt::GearOptimizeSummary& s, const opt::GearOptimizeOptions& o,
                                     const OptimizeRunFacts& f, const Case& cs) {
    return optimize_result_json(s, o, f, cs).dump(2) + "\n";
}

std::string bench_json_text(const opt::BenchSummary& s, const BenchFacts& f) { return bench_json(s, f).dump(2) + "\n"; }

}  // namespace gearopt::io
