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
#include <gearopt/optimize/run.hpp>
#include <gearopt/optimize/surrogate_ga.hpp>
#include <gearopt/reliability/robust.hpp>
#include "io/json_reports.hpp"  // private: the JSON builders (nlohmann)

#include <chrono>
#include <cstdio>
#include <iostream>
#include <numbers>

namespace gearopt::app {

namespace {
struct OptimizeCli {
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

// The command line over the case's [optimizer]/[surrogate]/[polish]/[pipeline] settings.
opt::OptimizeOptions optimize_options(const OptimizeCli& o, io::OptimizeSettings& s) {
    if (o.strategy) {
        require(*o.strategy == "ga" || *o.strategy == "surrogate" || *o.strategy == "pipeline", "--strategy", "STRATEGY",
                *o.strategy, "the rule: must be ga, surrogate or pipeline");
        s.strategy = *o.strategy == "ga" ? io::Strategy::ga : *o.strategy == "surrogate" ? io::Strategy::surrogate : io::Strategy::pipeline;
    }
    require(!(o.polish_on && o.polish_off), "--polish/--no-polish", "both", "given", "the rule: choose one");
    if (o.polish_on) s.polish = true;
    if (o.polish_off) s.polish = false, s.pipeline.polish = opt::PolishKind::none;
    if (o.polish_on && s.pipeline.polish == opt::PolishKind::none) s.pipeline.polish = opt::PolishKind::automatic;
    opt::OptimizeOptions r;
    if (o.seed) {
        require(*o.seed >= 0, "--seed", "N", *o.seed, "the rule: seed >= 0");
        r.seed = static_cast<std::uint64_t>(*o.seed);
    }
    if (o.threads) {
        require(*o.threads >= 0 && *o.threads <= 256, "--threads", "N", *o.threads, "the rule: 0 <= threads <= 256");
        r.threads = static_cast<unsigned>(*o.threads);
    }
    r.strategy = s.strategy == io::Strategy::ga          ? opt::OptimizeStrategy::ga
                 : s.strategy == io::Strategy::surrogate ? opt::OptimizeStrategy::surrogate
                                                         : opt::OptimizeStrategy::pipeline;
    r.polish = s.polish;
    // certify() below re-evaluates the design with its curve (and its robust or load-range statistics) and
    // checks the value: the library's own re-evaluation would be the same work done twice.
    r.certify = false;
    r.ga = s.ga;
    r.surrogate = s.surrogate;
    r.surrogate.ga = s.ga;  // the [optimizer] GA settings drive the surrogate GA too
    r.polish_options = s.polish_options;
    r.pipeline = s.pipeline;
    // Progress: one line per generation on stderr.
    r.on_generation = [](const opt::GenerationRecord& g) {
        std::fprintf(stderr, "gen %4zu  best %9.4f um  exact evals %5zu", g.generation, g.best, g.evaluations);
        if (g.surrogate && g.surrogate->compared > 0) std::fprintf(stderr, "  surrogate rmse %7.3f um", g.surrogate->rmse);
        if (g.surrogate && g.surrogate->spearman) std::fprintf(stderr, "  rank corr %5.2f", *g.surrogate->spearman);
        std::fprintf(stderr, "  %7.2f s\n", g.seconds);
    };
    const std::string polish_name = opt::to_string(s.polish_options.algorithm);
    r.on_polish_start = [polish_name] { std::cerr << "gearopt optimize: NLopt " << polish_name << " polish from the GA champion...\n"; };
    return r;
}

// The problem actually optimised: the nominal STE objective, or its robust or load-range form.
struct Targets {
    std::shared_ptr<const opt::GearReliefProblem> nominal;
    std::shared_ptr<const reliability::RobustReliefProblem> robust;
    std::shared_ptr<const opt::LoadRangeProblem> load_range;
    const opt::Problem& target() const {
        return robust ? static_cast<const opt::Problem&>(*robust)
                      : load_range ? static_cast<const opt::Problem&>(*load_range) : *nominal;
    }
    std::string objective_name(const io::OptimizeSettings& s) const {
        return robust ? "robust_mean_plus_k_std" : load_range ? "load_range_" + opt::to_string(s.load_range->statistic)
                                                              : opt::to_string(s.objective);
    }
};

// The exact re-evaluation of the reported design: its curve and objective value.
struct Certified {
    ReliefDesign design;
    contact::SteEvaluation eval;
    contact::SteSummary sum;
    double objective_value = 0.0;
    std::optional<reliability::RobustValue> robust_value;
    std::optional<std::vector<double>> level_pp;
};

Certified certify(const Targets& t, const contact::MeshModel& model, const PairGeometry& geometry, double torque,
                  const opt::OptimizeSummary& r) {
    if (r.status != opt::OptimizeStatus::completed) throw NumericalError(r.message);
    Certified c;
    c.design = t.nominal->design(r.best_x);
    validate_relief(c.design, geometry, "optimum");
    // Certification: the reported curve and values come from an exact evaluation of the reported design.
    c.eval = model.evaluate(c.design, torque);
    if (!c.eval.ok()) throw NumericalError("the optimum's load sharing did not converge on re-evaluation");
    c.sum = contact::summarize(model, c.eval);
    c.objective_value = t.nominal->objective_of(c.eval);
    if (t.robust) {
        c.robust_value = t.robust->statistics(r.best_x);
        if (!c.robust_value) throw NumericalError("the robust objective of the optimum failed on re-evaluation");
        c.objective_value = t.robust->objective_of(*c.robust_value);
    }
    if (t.load_range) {
        c.level_pp = t.load_range->per_level(r.best_x);
        if (!c.level_pp) throw NumericalError("the load-range objective of the optimum failed on re-evaluation");
        c.objective_value = t.load_range->combine(*c.level_pp);
    }
    if (c.objective_value != r.best_value)
        throw NumericalError("certification failed: re-evaluation gave " + io::num(c.objective_value, 17) + " instead of " +
                             io::num(r.best_value, 17));
    return c;
}

struct RunFacts {  // what result.json reports beside the summary and the certified design
    std::string config, objective_name;
    const io::OptimizeSettings* settings = nullptr;
    const Targets* targets = nullptr;
    double torque = 0.0, baseline_pp = 0.0, reduction = 0.0, wall = 0.0, compliance_s = 0.0;
    std::uint64_t seed = 0;
    std::size_t exact = 0, ste_evaluations = 0;
};

nlohmann::json result_json(const RunFacts& f, const opt::OptimizeSummary& r, const Certified& c, const io::Case& cs) {
    const io::OptimizeSettings& s = *f.settings;
    nlohmann::json j;
    j["relief"] = io::relief_json(c.design, cs.geometry);
    j["objective"] = {{"name", f.objective_name}, {"value", c.objective_value}};
    if (f.targets->robust) {
        j["robust"] = {{"samples", static_cast<long long>(s.robust->samples)}, {"k", s.robust->k},
                       {"seed", static_cast<long long>(s.robust->seed)}, {"mean_um", c.robust_value->mean_um},
                       {"std_um", c.robust_value->std_um}, {"tol_mag_um", s.robust->tolerance.mag_tol_um},
                       {"tol_roll_deg", s.robust->tolerance.roll_tol_deg}, {"within", s.robust->tolerance.within}};
    }
    if (f.targets->load_range)
        j["load_range"] = {{"statistic", opt::to_string(s.load_range->statistic)}, {"from", s.load_range->from},
                           {"to", s.load_range->to}, {"levels", s.load_range->levels}, {"weights", s.load_range->weights},
                           {"torque_Nmm", f.targets->load_range->torques_Nmm()}, {"peak_to_peak_um", *c.level_pp}};
    j["ste_evaluations"] = static_cast<long long>(f.ste_evaluations);
    j["ste_peak_to_peak_um"] = c.sum.peak_to_peak_um;
    j["ste_mean_um"] = c.sum.mean_um;
    j["harmonic_objective_um"] = c.sum.harmonic_objective_um;
    j["baseline_peak_to_peak_um"] = f.baseline_pp;
    j["reduction_percent"] = f.reduction;
    j["exact_evaluations"] = static_cast<long long>(f.exact);
    j["failed_evaluations"] = static_cast<long long>(r.failures);
    j["surrogate_predictions"] = static_cast<long long>(r.surrogate_predictions);
    j["wall_time_s"] = f.wall;
    j["compliance_s"] = f.compliance_s;
    j["seed"] = static_cast<long long>(f.seed);
    j["strategy"] = io::to_string(s.strategy);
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
        j["pipeline"] = {{"budget", static_cast<long long>(s.pipeline.budget)},
                         {"ga_evaluations", static_cast<long long>(pr.ga_evaluations)},
                         {"ga_best_um", pr.ga_evaluations ? nlohmann::json(pr.ga_best) : nlohmann::json(nullptr)},
                         {"cmaes_runs", static_cast<long long>(pr.cmaes_runs)},
                         {"global_evaluations", static_cast<long long>(pr.global_evaluations)},
                         {"global_best_um", pr.global_best},
                         {"polish_evaluations", static_cast<long long>(pr.polish_evaluations)}};
    }
    j["parameters"] = nlohmann::json::object();
    for (size_t i = 0; i < r.best_x.size(); ++i) j["parameters"][opt::GearReliefProblem::parameter_names()[i]] = r.best_x[i];
    j["certified"] = true;
    j["config"] = f.config;
    j["torque_Nmm"] = f.torque;
    j["geometry"] = io::geometry_json(cs.geometry);
    j["warnings"] = cs.geometry.warnings;
    return j;
}

// history.csv and the three plots.
void write_files(io::OutputDir& out, const opt::OptimizeSummary& r, const Certified& c, const contact::MeshModel& model,
                 const contact::SteEvaluation& baseline, double baseline_pp, const PairGeometry& geometry) {
    io::CsvTable hist{{"generation", "best_um", "mean_um", "online_um", "offline_um", "exact_evaluations",
                       "surrogate_predictions", "surrogate_rmse_um", "surrogate_rank_correlation", "wall_time_s"}, {}};
    std::size_t cum_pred = 0;
    for (const auto& h : r.ga.history) {
        if (h.surrogate) cum_pred += h.surrogate->novel_candidates;
        hist.add({std::to_string(h.generation), io::num(h.best), io::num(h.mean), io::num(h.online), io::num(h.offline),
                  std::to_string(h.evaluations), std::to_string(cum_pred),
                  h.surrogate && h.surrogate->compared ? io::num(h.surrogate->rmse) : "",
                  h.surrogate && h.surrogate->spearman ? io::num(*h.surrogate->spearman) : "", io::num(h.seconds)});
    }
    io::write_text(out.file("history.csv"), hist.str());

    io::PlotSpec conv{"Convergence", "exact evaluations", "best exact objective so far [um]", {}, false, false, true, "", 900, 500};
    io::Series tr{"best so far", {}, {}, "lines lw 2"};
    for (const auto& t : r.trace)
        if (std::isfinite(t.best_so_far)) tr.x.push_back(double(t.evaluation)), tr.y.push_back(t.best_so_far);
    conv.series.push_back(tr);
    io::write_plot(out.file("convergence"), conv);

    io::PlotSpec ste{"STE before and after", "pinion roll angle [deg]", "STE [um]", {}, false, false, false, "", 900, 500};
    const io::SteCurve cb = io::ste_curve(model, baseline), ca = io::ste_curve(model, c.eval);
    ste.series = {{"unmodified (p-p " + io::num(baseline_pp, 4) + " um)", cb.roll_deg, cb.ste_um, "lines lw 2"},
                  {"optimized (p-p " + io::num(c.sum.peak_to_peak_um, 4) + " um)", ca.roll_deg, ca.ste_um, "lines lw 2"}};
    io::write_plot(out.file("ste_before_after"), ste);

    io::write_plot(out.file("kchart"), kchart_plot(kchart(c.design, geometry), "K-chart of the optimum"));
}

int run_optimize(const OptimizeCli& o) {
    const auto t_start = std::chrono::steady_clock::now();
    const io::Case c = io::load_case(o.config);
    require_analysable(c.geometry, o.config);
    const contact::EvaluatorSettings es = io::read_evaluator_settings(c.config);
    io::OptimizeSettings s = io::read_optimize_settings(c.config);
    const opt::OptimizeOptions options = optimize_options(o, s);
    print_warnings(c.geometry);
    io::OutputDir out = open_output(o.out, "optimize");

    const contact::MeshModelBuild build = build_model("optimize", c.geometry, es);
    const double torque = c.config.pair.torque_Nmm;
    Targets t;
    t.nominal = std::make_shared<const opt::GearReliefProblem>(build.model, s.shape, s.objective, torque, s.max_magnitude_um);
    if (s.robust) t.robust = std::make_shared<const reliability::RobustReliefProblem>(t.nominal, *s.robust);
    if (s.load_range) t.load_range = std::make_shared<const opt::LoadRangeProblem>(t.nominal, *s.load_range);
    const contact::MeshModel& model = *build.model;

    // Baseline: the unmodified pair (one exact evaluation).
    const contact::SteEvaluation baseline = model.evaluate(no_relief(c.geometry), torque);
    if (!baseline.ok()) throw NumericalError("the unmodified pair's load sharing did not converge");
    const contact::SteSummary base_sum = contact::summarize(model, baseline);

    const bool pipeline = options.strategy == opt::OptimizeStrategy::pipeline;
    RunFacts f{o.config, t.objective_name(s), &s, &t, torque, base_sum.peak_to_peak_um};
    std::cerr << "gearopt optimize: " << (pipeline ? std::string("pipeline") : io::to_string(s.strategy) + " GA")
              << ", objective " << f.objective_name << ", baseline p-p " << base_sum.peak_to_peak_um << " um\n";
    const opt::OptimizeSummary r = opt::optimize(t.target(), options);
    if (r.pipeline && r.status != opt::OptimizeStatus::no_feasible_point) {
        const opt::PipelineResult& pr = *r.pipeline;
        if (pr.ga_evaluations > 0) std::fprintf(stderr, "pipeline: surrogate GA %zu evals (best %.6f um)\n", pr.ga_evaluations, pr.ga_best);
        std::fprintf(stderr, "pipeline: CMA-ES %zu runs, %zu evals (best %.6f um), %s polish %zu evals (%s)\n", pr.cmaes_runs,
                     pr.global_evaluations, pr.global_best, pr.polish_used.c_str(), pr.polish_evaluations,
                     pr.polish_stop_reason.c_str());
    }
    const Certified cert = certify(t, model, c.geometry, torque, r);
    // + baseline and final re-evaluation; a robust evaluation is M exact STE evaluations
    f.exact = r.evaluations + 2;
    f.ste_evaluations = r.evaluations * (t.robust ? s.robust->samples : t.load_range ? s.load_range->levels : 1) + 2;
    f.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    f.reduction = 100.0 * (1.0 - cert.sum.peak_to_peak_um / base_sum.peak_to_peak_um);
    f.compliance_s = build.compliance_seconds;
    f.seed = options.seed.value_or(s.ga.seed);

    std::cout << "gearopt optimize: " << (pipeline ? "pipeline" : io::to_string(s.strategy) + " GA")
              << (r.polished ? " + " + r.polish_used + " polish" : "") << ", seed " << f.seed << "\n\n"
              << table5(cert.design, c.geometry) << "\n";
    char b[300];
    std::snprintf(b, sizeof b,
                  "  STE peak to peak (the paper's Table 4 form)\n           unmodified   optimized   reduction\n"
                  "  p-p [um] %10.4f %11.4f %10.2f %%\n\n",
                  base_sum.peak_to_peak_um, cert.sum.peak_to_peak_um, f.reduction);
    std::cout << b;
    std::snprintf(b, sizeof b, "  objective %s = %.6f um; %zu exact evaluations (polish %zu), %zu surrogate predictions, %.1f s\n",
                  f.objective_name.c_str(), cert.objective_value, f.exact, r.polish_evaluations, r.surrogate_predictions, f.wall);
    std::cout << b;

    io::write_text(out.file("result.json"), result_json(f, r, cert, c).dump(2) + "\n");
    write_files(out, r, cert, model, baseline, base_sum.peak_to_peak_um, c.geometry);
    const auto dir = out.commit();
    std::cout << "\nwrote " << dir.string() << "/{result.json, history.csv, convergence.svg, ste_before_after.svg, kchart.svg}\n";
    return 0;
}
}  // namespace

Command register_optimize(CLI::App& app) {
    auto o = std::make_shared<OptimizeCli>();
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
