// `gearopt optimize CONFIG [--strategy pipeline|surrogate|ga] [--polish|--no-polish] [--seed N] [--out DIR]`:
// the default pipeline (opt::run_pipeline), or the paper's GA or the Kriging-prescreened GA then an NLopt
// polish, on the 8 relief parameters; every reported value is an exact evaluation ("certified"). Writes result.json, history.csv and SVG plots.
#include "commands.hpp"
#include "common.hpp"

#include <gearopt/contact/ltca.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/optimize_config.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>
#include <gearopt/io/report.hpp>
#include <gearopt/optimize/binary_ga.hpp>
#include <gearopt/optimize/gear_problem.hpp>
#include <gearopt/optimize/pipeline.hpp>
#include <gearopt/optimize/polish.hpp>
#include <gearopt/optimize/surrogate_ga.hpp>
#include <gearopt/reliability/robust.hpp>
#include "io/json_reports.hpp"  // private: the JSON builders (nlohmann)

#include <chrono>
#include <cstdio>
#include <iostream>
#include <numbers>

namespace gearopt::app {

namespace {
struct OptimizeOptions {
    std::string config;
    std::optional<std::string> strategy, out;
    bool polish_on = false, polish_off = false;
    std::optional<long long> seed;
    std::optional<int> threads;
};

std::string table5(const ReliefDesign& d, const PairGeometry& g) {
    constexpr double deg = 180.0 / std::numbers::pi;
    std::string s = "  Optimal profile modifications (" + std::string(to_string(d.shape)) + ", the paper's Table 5 form)\n";
    s += "           alpha_ts [deg]  mag_t [um]  alpha_rs [deg]  mag_r [um]  alpha_re [deg]\n";
    char b[200];
    for (int k = 0; k < 2; ++k) {
        const FlankRelief& f = k == 0 ? d.pinion : d.gear;
        std::snprintf(b, sizeof b, "  %-8s %14.4f %11.3f %15.4f %11.3f %15.4f\n", k == 0 ? "pinion" : "gear",
                      f.tip_start_roll * deg, f.tip_mag_um, f.root_start_roll * deg, f.root_mag_um,
                      (k == 0 ? g.roll1.sap : g.roll2.sap) * deg);
        s += b;
    }
    return s + io::relief_units_table(d, g);
}

int run_optimize(const OptimizeOptions& o) {
    const auto t_start = std::chrono::steady_clock::now();
    const io::Case c = io::load_case(o.config);
    require_analysable(c.geometry, o.config);
    const contact::EvaluatorSettings es = io::read_evaluator_settings(c.config);
    io::OptimizeSettings s = io::read_optimize_settings(c.config);
    if (o.strategy) {
        require(*o.strategy == "ga" || *o.strategy == "surrogate" || *o.strategy == "pipeline", "--strategy", "STRATEGY",
                *o.strategy, "the rule: must be ga, surrogate or pipeline");
        s.strategy = *o.strategy == "ga" ? io::Strategy::ga : *o.strategy == "surrogate" ? io::Strategy::surrogate : io::Strategy::pipeline;
    }
    require(!(o.polish_on && o.polish_off), "--polish/--no-polish", "both", "given", "the rule: choose one");
    if (o.polish_on) s.polish = true;
    if (o.polish_off) s.polish = false, s.pipeline.polish = opt::PolishKind::none;
    if (o.polish_on && s.pipeline.polish == opt::PolishKind::none) s.pipeline.polish = opt::PolishKind::automatic;
    if (o.seed) {
        require(*o.seed >= 0, "--seed", "N", *o.seed, "the rule: seed >= 0");
        s.ga.seed = static_cast<std::uint64_t>(*o.seed);
        s.pipeline.seed = s.ga.seed;
    }
    if (o.threads) {
        require(*o.threads >= 0 && *o.threads <= 256, "--threads", "N", *o.threads, "the rule: 0 <= threads <= 256");
        s.ga.threads = static_cast<unsigned>(*o.threads);
        s.pipeline.threads = s.ga.threads;
    }
    s.surrogate.ga = s.ga;
    print_warnings(c.geometry);
    io::OutputDir out = open_output(o.out, "optimize");

    const contact::MeshModelBuild build = build_model("optimize", c.geometry, es);
    const double torque = c.config.pair.torque_Nmm;
    const auto nominal = std::make_shared<const opt::GearReliefProblem>(build.model, s.shape, s.objective, torque, s.max_magnitude_um);
    const opt::GearReliefProblem& problem = *nominal;
    std::shared_ptr<const reliability::RobustReliefProblem> robust;
    if (s.robust) robust = std::make_shared<const reliability::RobustReliefProblem>(nominal, *s.robust);
    std::shared_ptr<const opt::LoadRangeProblem> load_range;
    if (s.load_range) load_range = std::make_shared<const opt::LoadRangeProblem>(nominal, *s.load_range);
    const opt::Problem& target = robust       ? static_cast<const opt::Problem&>(*robust)
                                 : load_range ? static_cast<const opt::Problem&>(*load_range)
                                              : problem;
    const std::string objective_name = robust       ? "robust_mean_plus_k_std"
                                       : load_range ? "load_range_" + opt::to_string(s.load_range->statistic)
                                                    : opt::to_string(s.objective);
    const contact::MeshModel& model = *build.model;

    // Baseline: the unmodified pair (one exact evaluation).
    const ReliefDesign baseline_design = no_relief(c.geometry);
    const contact::SteEvaluation baseline = model.evaluate(baseline_design, torque);
    if (!baseline.ok()) throw NumericalError("the unmodified pair's load sharing did not converge");
    const contact::SteSummary base_sum = contact::summarize(model, baseline);

    // Progress: one line per generation on stderr.
    s.ga.on_generation = [&](const opt::GenerationRecord& r) {
        std::fprintf(stderr, "gen %4zu  best %9.4f um  exact evals %5zu", r.generation, r.best, r.evaluations);
        if (r.surrogate && r.surrogate->compared > 0) std::fprintf(stderr, "  surrogate rmse %7.3f um", r.surrogate->rmse);
        if (r.surrogate && r.surrogate->spearman) std::fprintf(stderr, "  rank corr %5.2f", *r.surrogate->spearman);
        std::fprintf(stderr, "  %7.2f s\n", r.seconds);
    };
    s.surrogate.ga = s.ga;
    s.pipeline.surrogate.ga.on_generation = s.ga.on_generation;
    const bool pipeline = s.strategy == io::Strategy::pipeline;
    std::cerr << "gearopt optimize: " << (pipeline ? std::string("pipeline") : io::to_string(s.strategy) + " GA")
              << ", objective " << objective_name << ", baseline p-p " << base_sum.peak_to_peak_um << " um\n";
    opt::EvaluationRecorder recorder(target);
    opt::PipelineResult pr;
    opt::GaResult ga;
    std::vector<double> best_x;
    double best = 0.0;
    opt::PolishResult pol;
    std::string polish_name = s.polish ? opt::to_string(s.polish_options.algorithm) : "";
    std::size_t polish_evaluations = 0;
    if (pipeline) {
        pr = opt::run_pipeline(recorder, s.pipeline);
        if (pr.status != opt::RunStatus::completed)
            throw NumericalError("the pipeline found no design whose evaluation succeeded (" + opt::to_string(pr.status) + ")");
        ga = pr.ga;
        best_x = pr.best_x, best = pr.best_value;
        polish_name = pr.polish_used, polish_evaluations = pr.polish_evaluations, pol.stop_reason = pr.polish_stop_reason;
        if (pr.ga_evaluations > 0) std::fprintf(stderr, "pipeline: surrogate GA %zu evals (best %.6f um)\n", pr.ga_evaluations, pr.ga_best);
        std::fprintf(stderr, "pipeline: CMA-ES %zu runs, %zu evals (best %.6f um), %s polish %zu evals (%s)\n", pr.cmaes_runs,
                     pr.global_evaluations, pr.global_best, pr.polish_used.c_str(), pr.polish_evaluations,
                     pr.polish_stop_reason.c_str());
    } else {
        ga = s.strategy == io::Strategy::ga ? opt::run_ga(recorder, s.ga) : opt::run_surrogate_ga(recorder, s.surrogate);
        if (ga.status != opt::RunStatus::completed || ga.best_x.empty())
            throw NumericalError("the GA found no design whose evaluation succeeded (" + opt::to_string(ga.status) + ")");
        best_x = ga.best_x, best = ga.best_value;
        if (s.polish) {
            std::cerr << "gearopt optimize: NLopt " << polish_name << " polish from the GA champion...\n";
            pol = opt::polish(recorder, ga.best_x, s.polish_options);
            polish_evaluations = pol.evaluations;
            if (pol.best_value < best) best = pol.best_value, best_x = pol.best_x;
        }
    }
    const bool polished = pipeline ? polish_name != "none" : s.polish;
    const ReliefDesign design = problem.design(best_x);
    validate_relief(design, c.geometry, "optimum");
    // Certification: the reported curve and values come from an exact evaluation of the reported design.
    const contact::SteEvaluation final_e = model.evaluate(design, torque);
    if (!final_e.ok()) throw NumericalError("the optimum's load sharing did not converge on re-evaluation");
    const contact::SteSummary fin = contact::summarize(model, final_e);
    std::optional<reliability::RobustValue> robust_value;
    double objective_value = problem.objective_of(final_e);
    if (robust) {
        robust_value = robust->statistics(best_x);
        if (!robust_value) throw NumericalError("the robust objective of the optimum failed on re-evaluation");
        objective_value = robust->objective_of(*robust_value);
    }
    std::optional<std::vector<double>> level_pp;
    if (load_range) {
        level_pp = load_range->per_level(best_x);
        if (!level_pp) throw NumericalError("the load-range objective of the optimum failed on re-evaluation");
        objective_value = load_range->combine(*level_pp);
    }
    if (objective_value != best)
        throw NumericalError("certification failed: re-evaluation gave " + io::num(objective_value, 17) + " instead of " +
                             io::num(best, 17));
    std::size_t predictions = 0;
    for (const auto& h : ga.history)
        if (h.surrogate) predictions += h.surrogate->novel_candidates;
    // + baseline and final re-evaluation; a robust evaluation is M exact STE evaluations
    const std::size_t exact = recorder.evaluations() + 2;
    const std::size_t ste_evaluations =
        recorder.evaluations() * (robust ? s.robust->samples : load_range ? s.load_range->levels : 1) + 2;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    const double reduction = 100.0 * (1.0 - fin.peak_to_peak_um / base_sum.peak_to_peak_um);

    std::cout << "gearopt optimize: " << (pipeline ? "pipeline" : io::to_string(s.strategy) + " GA")
              << (polished ? " + " + polish_name + " polish" : "") << ", seed "
              << s.ga.seed << "\n\n"
              << table5(design, c.geometry) << "\n";
    char b[300];
    std::snprintf(b, sizeof b,
                  "  STE peak to peak (the paper's Table 4 form)\n           unmodified   optimized   reduction\n"
                  "  p-p [um] %10.4f %11.4f %10.2f %%\n\n",
                  base_sum.peak_to_peak_um, fin.peak_to_peak_um, reduction);
    std::cout << b;
    std::snprintf(b, sizeof b, "  objective %s = %.6f um; %zu exact evaluations (polish %zu), %zu surrogate predictions, %.1f s\n",
                  objective_name.c_str(), objective_value, exact, polish_evaluations, predictions, wall);
    std::cout << b;

    nlohmann::json j;
    j["relief"] = io::relief_json(design, c.geometry);
    j["objective"] = {{"name", objective_name}, {"value", objective_value}};
    if (robust) {
        j["robust"] = {{"samples", static_cast<long long>(s.robust->samples)}, {"k", s.robust->k},
                       {"seed", static_cast<long long>(s.robust->seed)}, {"mean_um", robust_value->mean_um},
                       {"std_um", robust_value->std_um}, {"tol_mag_um", s.robust->tolerance.mag_tol_um},
                       {"tol_roll_deg", s.robust->tolerance.roll_tol_deg}, {"within", s.robust->tolerance.within}};
    }
    if (load_range)
        j["load_range"] = {{"statistic", opt::to_string(s.load_range->statistic)}, {"from", s.load_range->from},
                           {"to", s.load_range->to}, {"levels", s.load_range->levels}, {"weights", s.load_range->weights},
                           {"torque_Nmm", load_range->torques_Nmm()}, {"peak_to_peak_um", *level_pp}};
    j["ste_evaluations"] = static_cast<long long>(ste_evaluations);
    j["ste_peak_to_peak_um"] = fin.peak_to_peak_um;
    j["ste_mean_um"] = fin.mean_um;
    j["harmonic_objective_um"] = fin.harmonic_objective_um;
    j["baseline_peak_to_peak_um"] = base_sum.peak_to_peak_um;
    j["reduction_percent"] = reduction;
    j["exact_evaluations"] = static_cast<long long>(exact);
    j["failed_evaluations"] = static_cast<long long>(recorder.failures());
    j["surrogate_predictions"] = static_cast<long long>(predictions);
    j["wall_time_s"] = wall;
    j["compliance_s"] = build.compliance_seconds;
    j["seed"] = static_cast<long long>(s.ga.seed);
    j["strategy"] = io::to_string(s.strategy);
    const double before_polish = pipeline ? pr.global_best : ga.best_value;
    j["polish"] = {{"used", polished},
                   {"algorithm", polished ? polish_name : ""},
                   {"evaluations", static_cast<long long>(polish_evaluations)},
                   {"improvement_um", polished ? std::max(0.0, before_polish - best) : 0.0},
                   {"stop_reason", polished ? pol.stop_reason : "not used"}};
    if (!ga.history.empty())
        j["ga"] = {{"best_um", ga.best_value}, {"evaluations", static_cast<long long>(ga.evaluations)},
                   {"generations", static_cast<long long>(ga.history.size())}};
    if (pipeline)
        j["pipeline"] = {{"budget", static_cast<long long>(s.pipeline.budget)},
                         {"ga_evaluations", static_cast<long long>(pr.ga_evaluations)},
                         {"ga_best_um", pr.ga_evaluations ? nlohmann::json(pr.ga_best) : nlohmann::json(nullptr)},
                         {"cmaes_runs", static_cast<long long>(pr.cmaes_runs)},
                         {"global_evaluations", static_cast<long long>(pr.global_evaluations)},
                         {"global_best_um", pr.global_best},
                         {"polish_evaluations", static_cast<long long>(pr.polish_evaluations)}};
    j["parameters"] = nlohmann::json::object();
    for (size_t i = 0; i < best_x.size(); ++i) j["parameters"][opt::GearReliefProblem::parameter_names()[i]] = best_x[i];
    j["certified"] = true;
    j["config"] = o.config;
    j["torque_Nmm"] = torque;
    j["geometry"] = io::geometry_json(c.geometry);
    j["warnings"] = c.geometry.warnings;
    io::write_text(out.file("result.json"), j.dump(2) + "\n");

    io::CsvTable hist{{"generation", "best_um", "mean_um", "online_um", "offline_um", "exact_evaluations",
                       "surrogate_predictions", "surrogate_rmse_um", "surrogate_rank_correlation", "wall_time_s"}, {}};
    std::size_t cum_pred = 0;
    for (const auto& h : ga.history) {
        if (h.surrogate) cum_pred += h.surrogate->novel_candidates;
        hist.add({std::to_string(h.generation), io::num(h.best), io::num(h.mean), io::num(h.online), io::num(h.offline),
                  std::to_string(h.evaluations), std::to_string(cum_pred),
                  h.surrogate && h.surrogate->compared ? io::num(h.surrogate->rmse) : "",
                  h.surrogate && h.surrogate->spearman ? io::num(*h.surrogate->spearman) : "", io::num(h.seconds)});
    }
    io::write_text(out.file("history.csv"), hist.str());

    io::PlotSpec conv{"Convergence", "exact evaluations", "best exact objective so far [um]", {}, false, false, true, "", 900, 500};
    io::Series tr{"best so far", {}, {}, "lines lw 2"};
    for (const auto& t : recorder.trace())
        if (std::isfinite(t.best_so_far)) tr.x.push_back(double(t.evaluation)), tr.y.push_back(t.best_so_far);
    conv.series.push_back(tr);
    io::write_plot(out.file("convergence"), conv);

    io::PlotSpec ste{"STE before and after", "pinion roll angle [deg]", "STE [um]", {}, false, false, false, "", 900, 500};
    const io::SteCurve cb = io::ste_curve(model, baseline), ca = io::ste_curve(model, final_e);
    ste.series = {{"unmodified (p-p " + io::num(base_sum.peak_to_peak_um, 4) + " um)", cb.roll_deg, cb.ste_um, "lines lw 2"},
                  {"optimized (p-p " + io::num(fin.peak_to_peak_um, 4) + " um)", ca.roll_deg, ca.ste_um, "lines lw 2"}};
    io::write_plot(out.file("ste_before_after"), ste);

    io::write_plot(out.file("kchart"), kchart_plot(kchart(design, c.geometry), "K-chart of the optimum"));

    const auto dir = out.commit();
    std::cout << "\nwrote " << dir.string() << "/{result.json, history.csv, convergence.svg, ste_before_after.svg, kchart.svg}\n";
    return 0;
}
}  // namespace

Command register_optimize(CLI::App& app) {
    auto o = std::make_shared<OptimizeOptions>();
    auto* sub = app.add_subcommand("optimize", "Optimise tip and root relief (default pipeline, paper's GA or Kriging-prescreened GA)");
    sub->add_option("config", o->config, "case file (TOML) with optional [optimizer], [surrogate], [polish] sections")->required();
    sub->add_option("--strategy", o->strategy,
                    "pipeline: surrogate GA screening, CMA-ES multi-start and the minimax polish on one exact-evaluation "
                    "budget; ga: the paper's GA, every string evaluated exactly; surrogate: offspring prescreened by "
                    "Kriging, only the best evaluated exactly (default: [optimizer] strategy, else pipeline)");
    sub->add_flag("--polish", o->polish_on, "run the local polish (pipeline: minimax or BOBYQA by objective; ga/surrogate: NLopt "
                                            "from the GA champion; default: [optimizer] polish, else on)");
    sub->add_flag("--no-polish", o->polish_off, "skip the polish");
    sub->add_option("--seed", o->seed, "random seed of the GA (default: [optimizer] seed, else 1)");
    sub->add_option("--threads", o->threads, "threads for exact evaluations of a population (0 = all cores); results do not depend on it");
    add_out_option(sub, o->out);
    return {sub, [o] { return run_optimize(*o); }};
}

}  // namespace gearopt::app
