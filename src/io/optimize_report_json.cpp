// result.json of gearopt optimize (declared in json_reports.hpp).
#include "json_reports.hpp"

#include <gearopt/geometry/relief_parameters.hpp>
#include <gearopt/io/output.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace gearopt::io {

nlohmann::json basin_report_json(const opt::BasinSearchResult& b) {
    nlohmann::json j;
    j["found"] = static_cast<long long>(b.basins.size());
    j["starts"] = static_cast<long long>(b.starts);
    j["starts_by_kind"] = nlohmann::json::object();
    for (const opt::StartKind k : {opt::StartKind::initial, opt::StartKind::alternative, opt::StartKind::random,
                                   opt::StartKind::perturbation, opt::StartKind::recombination})
        j["starts_by_kind"][opt::to_string(k)] = static_cast<long long>(b.starts_by_kind[static_cast<int>(k)]);
    j["evaluations"] = static_cast<long long>(b.evaluations);
    j["stop_reason"] = b.stop_reason;
    j["converged"] = b.converged;
    const std::size_t independent = b.independent_starts();
    j["independent_starts"] = static_cast<long long>(independent);
    // What the run can exclude: a better basin drawing this share of the independent starts or more would have
    // been hit with 95 % probability.
    j["detectable_share"] = opt::detectable_share(independent);
    j["best"] = nlohmann::json::array();
    for (std::size_t i = 0; i < std::min<std::size_t>(10, b.basins.size()); ++i) {
        const opt::Basin& x = b.basins[i];
        j["best"].push_back({{"value_um", x.value},
                             {"hits", static_cast<long long>(x.hits)},
                             {"independent_hits", static_cast<long long>(x.independent_hits)},
                             {"found_by", opt::to_string(x.found_by)},
                             {"found_at_evaluation", static_cast<long long>(x.found_at)}});
    }
    // The confidence figure: the share of the independent starts (initial designs and random points) whose
    // polish reached the best basin.
    j["best_basin_share_of_independent_starts"] =
        b.basins.empty() || independent == 0
            ? nlohmann::json(nullptr)
            : nlohmann::json(double(b.basins.front().independent_hits) / double(independent));
    return j;
}

nlohmann::json optimize_result_json(const design::GearOptimizeSummary& s, const design::GearOptimizeOptions& o,
                                    const OptimizeRunFacts& f, const Case& cs) {
    const opt::OptimizeSummary& r = s.run;
    nlohmann::json j;
    j["relief"] = relief_json(s.design, cs.geometry);
    j["objective"] = {{"name", s.objective_name}, {"value", s.objective_value}};
    if (o.robust) {
        j["robust"] = {{"samples", static_cast<long long>(o.robust->samples)},
                       {"k", o.robust->k},
                       {"seed", static_cast<long long>(o.robust->seed)},
                       {"mean_um", s.robust_value->mean_um},
                       {"std_um", s.robust_value->std_um},
                       {"tol_mag_um", o.robust->tolerance.mag_tol_um},
                       {"tol_roll_deg", o.robust->tolerance.roll_tol_deg},
                       {"within", o.robust->tolerance.within}};
    }
    if (o.load_range)
        j["load_range"] = {{"statistic", design::to_string(o.load_range->statistic)},
                           {"from", o.load_range->from},
                           {"to", o.load_range->to},
                           {"levels", o.load_range->levels},
                           {"weights", o.load_range->weights},
                           {"torque_Nmm", s.level_torques_Nmm},
                           {"peak_to_peak_um", *s.level_pp}};
    j["ste_evaluations"] = static_cast<long long>(s.ste_evaluations);
    j["ste_peak_to_peak_um"] = s.ste.peak_to_peak_um;
    j["ste_mean_um"] = s.ste.mean_um;
    if (s.ste.harmonic_objective_um) j["harmonic_objective_um"] = *s.ste.harmonic_objective_um;
    j["baseline_peak_to_peak_um"] = s.baseline_ste.peak_to_peak_um;
    j["reduction_percent"] = s.reduction_percent;
    // What the optimum is measured against: the case's relief (a drawing's) or the unmodified pair.
    j["reference"] = {{"source", s.reference_source},
                      {"peak_to_peak_um", s.reference_ste.peak_to_peak_um},
                      {"objective", {{"name", s.objective_name}, {"value", s.reference_objective_value}}},
                      {"in_search_range", s.reference_in_search_range},
                      {"relief", relief_json(s.reference_design, cs.geometry)}};
    j["reduction_vs_reference_percent"] = s.reduction_vs_reference_percent;
    j["objective_reduction_vs_reference_percent"] = s.objective_reduction_vs_reference_percent;
    j["exact_evaluations"] = static_cast<long long>(s.exact_evaluations);
    j["search_evaluations"] = static_cast<long long>(s.search_evaluations);
    j["bookkeeping_evaluations"] = static_cast<long long>(s.bookkeeping_evaluations);
    j["resolution_evaluations"] = static_cast<long long>(s.resolution_evaluations);
    j["search_best_um"] = s.search_best_value;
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
        j["ga"] = {{"best_um", r.ga.best_value},
                   {"evaluations", static_cast<long long>(r.ga.evaluations)},
                   {"generations", static_cast<long long>(r.ga.history.size())}};
    if (r.pipeline) {
        const opt::PipelineResult& pr = *r.pipeline;
        j["pipeline"] = {
            {"budget", static_cast<long long>(o.optimize.pipeline.budget)},
            {"budget_covers",
             "search_evaluations; the baseline and the certification of the optimum "
             "(bookkeeping_evaluations) come on top"},
            {"max_seconds", o.optimize.pipeline.max_seconds},
            {"ga_evaluations", static_cast<long long>(pr.ga_evaluations)},
            {"ga_best_um", pr.ga_evaluations ? nlohmann::json(pr.ga_best) : nlohmann::json(nullptr)},
            {"cmaes_runs", static_cast<long long>(pr.cmaes_runs)},
            {"cmaes_evaluations", static_cast<long long>(pr.cmaes_evaluations)},
            {"basin_evaluations", static_cast<long long>(pr.basin_evaluations)},
            {"basin_best_um", std::isfinite(pr.basin_best) ? nlohmann::json(pr.basin_best) : nlohmann::json(nullptr)},
            {"polish_evaluations", static_cast<long long>(pr.polish_evaluations)},
            {"stop_reason", pr.stop_reason}};
        // What the surrogate rule decided and on which measured figures: with `[optimizer] surrogate` set to
        // the decision ("on" / "off") and the same seed, the run is reproduced exactly.
        nlohmann::json decisions = nlohmann::json::array();
        for (const opt::SurrogateDecision& d : pr.surrogate_decisions)
            decisions.push_back({{"phase", d.phase},
                                 {"on", d.on},
                                 {"measured", d.measured},
                                 {"exact_evaluation_ms", 1e3 * d.exact_seconds},
                                 {"exact_per_generation", static_cast<long long>(d.exact_per_generation)},
                                 {"model_ms_per_generation", 1e3 * d.model_seconds},
                                 {"ratio", d.measured ? nlohmann::json(d.ratio) : nlohmann::json(nullptr)},
                                 {"break_even", d.threshold},
                                 {"why", d.why}});
        j["pipeline"]["surrogate"] = {{"mode", opt::to_string(o.optimize.pipeline.surrogate)},
                                      {"predictions", static_cast<long long>(pr.surrogate_predictions)},
                                      {"decisions", decisions}};
        j["basins"] = basin_report_json(pr.basins);
    }
    // The certified design's eight parameters (fixed ones included), by name.
    j["parameters"] = nlohmann::json::object();
    {
        const ReliefParameters p = relief_parameters(s.design);
        for (const ReliefParameterInfo& q : relief_parameter_list()) j["parameters"][q.name] = q.of(p);
    }
    j["certified"] = true;
    // The case file as an absolute path (reliability follows it from any folder), and as it was given with
    // the folder it was relative to.
    j["config"] = absolute_path(f.config);
    j["config_as_given"] = f.config;
    std::error_code ec;
    j["working_directory"] = std::filesystem::current_path(ec).string();
    j["torque_Nmm"] = o.torque_Nmm;
    j["geometry"] = geometry_json(cs.geometry);
    j["warnings"] = cs.geometry.warnings;
    return j;
}

std::string optimize_result_json_text(const design::GearOptimizeSummary& s, const design::GearOptimizeOptions& o,
                                      const OptimizeRunFacts& f, const Case& cs) {
    return optimize_result_json(s, o, f, cs).dump(2) + "\n";
}

}  // namespace gearopt::io
