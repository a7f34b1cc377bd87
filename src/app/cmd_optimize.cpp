// `gearopt optimize CONFIG [--strategy pipeline|surrogate|ga] [--polish|--no-polish] [--seed N] [--out DIR]`:
// the default pipeline (opt::run_pipeline), or the paper's GA or the Kriging-prescreened GA then an NLopt
// polish, on the 8 relief parameters; every reported value is an exact evaluation ("certified"), measured
// against the case's own relief when it has one (else the unmodified pair). Writes result.json,
// history.csv, SVG plots and the manufacturing tables (modification_GEAR.csv). The work is design::optimize_gear; the
// command parses, calls, prints and writes.
#include "commands.hpp"
#include "common.hpp"

#include <gearopt/contact/harris.hpp>
#include <gearopt/contact/load_range.hpp>
#include <gearopt/contact/ltca.hpp>
#include <gearopt/design/gear_optimize.hpp>
#include <gearopt/dynamics/run.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/dynamics_report.hpp>
#include <gearopt/io/harris_report.hpp>
#include <gearopt/io/html_report.hpp>
#include <gearopt/io/modification_report.hpp>
#include <gearopt/io/optimize_config.hpp>
#include <gearopt/io/optimize_report.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>
#include <gearopt/io/reliability_report.hpp>
#include <gearopt/reliability/monte_carlo.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>

namespace gearopt::app {

namespace {
struct OptimizeCli {
    std::string config;
    std::optional<std::string> strategy, out;
    bool polish_on = false, polish_off = false;
    std::optional<long long> seed;
    std::optional<int> threads;
    bool reliability = false, harris = false, dynamics = false;  ///< checks of the optimum for report.html
};

// The command line over the case's [optimizer]/[surrogate]/[polish]/[pipeline] settings.
design::GearOptimizeOptions optimize_options(const OptimizeCli& o, const io::CaseConfig& config) {
    design::GearOptimizeOptions g = io::read_gear_optimize_options(config);
    opt::OptimizeOptions& r = g.optimize;
    if (o.strategy) {
        require(*o.strategy == "ga" || *o.strategy == "surrogate" || *o.strategy == "pipeline", "--strategy",
                "STRATEGY", *o.strategy, "the rule: must be ga, surrogate or pipeline");
        r.strategy = *o.strategy == "ga"          ? opt::OptimizeStrategy::ga
                     : *o.strategy == "surrogate" ? opt::OptimizeStrategy::surrogate
                                                  : opt::OptimizeStrategy::pipeline;
    }
    require(!(o.polish_on && o.polish_off), "--polish/--no-polish", "both", "given", "the rule: choose one");
    if (o.polish_on) r.polish = true;
    if (o.polish_off) r.polish = false, r.pipeline.polish = opt::PolishKind::none;
    if (o.polish_on && r.pipeline.polish == opt::PolishKind::none) r.pipeline.polish = opt::PolishKind::automatic;
    if (o.seed) {
        require(*o.seed >= 0, "--seed", "N", *o.seed, "the rule: seed >= 0");
        r.seed = static_cast<std::uint64_t>(*o.seed);
    }
    if (o.threads) {
        require(*o.threads >= 0 && *o.threads <= 256, "--threads", "N", *o.threads, "the rule: 0 <= threads <= 256");
        r.threads = static_cast<unsigned>(*o.threads);
    }
    // Progress: one line per generation on stderr.
    r.ga.on_generation = [](const opt::GenerationRecord& rec) {
        std::fprintf(stderr, "gen %4zu  best %9.4f um  exact evals %5zu", rec.generation, rec.best, rec.evaluations);
        if (rec.surrogate && rec.surrogate->compared > 0)
            std::fprintf(stderr, "  surrogate rmse %7.3f um", rec.surrogate->rmse);
        if (rec.surrogate && rec.surrogate->spearman)
            std::fprintf(stderr, "  rank corr %5.2f", *rec.surrogate->spearman);
        std::fprintf(stderr, "  %7.2f s\n", rec.seconds);
    };
    const std::string polish_name = opt::to_string(r.polish_options.algorithm);
    r.on_polish_start = [polish_name] {
        std::cerr << "gearopt optimize: NLopt " << polish_name << " polish from the GA champion...\n";
    };
    const bool pipeline = r.strategy == opt::OptimizeStrategy::pipeline;
    const std::string what = pipeline ? std::string("pipeline") : opt::to_string(r.strategy) + " GA";
    g.on_start = [what](const std::string& objective, double baseline_pp) {
        std::cerr << "gearopt optimize: " << what << ", objective " << objective << ", baseline p-p " << baseline_pp
                  << " um\n";
    };
    return g;
}

void print_pipeline_phases(const opt::OptimizeSummary& r) {
    if (!r.pipeline || r.status == opt::OptimizeStatus::no_feasible_point) return;
    const opt::PipelineResult& pr = *r.pipeline;
    for (const opt::SurrogateDecision& d : pr.surrogate_decisions)
        std::fprintf(stderr, "pipeline: surrogate for the %s %s (%s)\n", d.phase.c_str(), d.on ? "on" : "off",
                     d.why.c_str());
    if (pr.ga_evaluations > 0)
        std::fprintf(stderr, "pipeline: surrogate GA %zu evals (best %.6f um)\n", pr.ga_evaluations, pr.ga_best);
    if (pr.cmaes_evaluations > 0)
        std::fprintf(stderr, "pipeline: CMA-ES %zu runs, %zu evals (best %.6f um)\n", pr.cmaes_runs,
                     pr.cmaes_evaluations, pr.cmaes_best);
    const opt::BasinSearchResult& b = pr.basins;
    if (b.starts > 0) {
        std::fprintf(stderr, "pipeline: basin search %zu starts, %zu evals, %zu basins (best %.6f um", b.starts,
                     pr.basin_evaluations, b.basins.size(), pr.basin_best);
        if (!b.basins.empty())
            std::fprintf(stderr, ", reached by %zu starts, %zu of them independent", b.basins.front().hits,
                         b.basins.front().independent_hits);
        std::fprintf(stderr, "); %s\n", b.stop_reason.c_str());
        const std::size_t independent = b.independent_starts();
        std::fprintf(stderr, "pipeline: basins");
        for (std::size_t i = 0; i < std::min<std::size_t>(5, b.basins.size()); ++i)
            std::fprintf(stderr, "%s %.6f (%zu hits)", i ? "," : "", b.basins[i].value, b.basins[i].hits);
        std::fprintf(stderr,
                     "%s; %zu independent starts: a better basin drawing %.3g %% of them or more would have been "
                     "found with 95 %% probability\n",
                     b.basins.size() > 5 ? ", ..." : "", independent, 100 * opt::detectable_share(independent));
    }
    std::fprintf(stderr, "pipeline: %s polish %zu evals (%s); %.2f s\n", pr.polish_used.c_str(), pr.polish_evaluations,
                 pr.polish_stop_reason.c_str(), pr.seconds);
}

/// The checks of the optimum asked for on the command line: each writes the files of its own command into
/// the run's folder and returns its sections of report.html.
std::vector<io::HtmlSection> run_checks(const OptimizeCli& o, const io::Case& c, const contact::EvaluatorSettings& es,
                                        const contact::MeshModelBuild& build, const design::GearOptimizeSummary& r,
                                        const design::GearOptimizeOptions& options, const io::OutputDir& out) {
    std::vector<io::HtmlSection> sections;
    const std::string context = io::case_context(c.config, options.torque_Nmm);
    const ReliefDesign reference = c.config.relief.given ? c.relief : no_relief(c.geometry);
    const std::string reference_name = c.config.relief.given ? "case relief" : "unmodified";
    if (o.reliability) {
        std::cerr << "gearopt optimize: reliability of the optimum (Monte Carlo)...\n";
        reliability::ReliabilityOptions ro;
        ro.tolerance = io::read_tolerance(c.config);
        ro.threads = options.optimize.threads.value_or(0);
        ro.validate("gearopt optimize --reliability");
        const design::GearReliefProblem problem(build.model, r.design.shape, design::GearObjective::peak_to_peak,
                                                options.torque_Nmm);
        const reliability::ReliabilitySummary st = reliability::run_reliability(problem, r.design, ro);
        io::ReliabilityInput in{(out.final_path() / "result.json").string(),
                                o.config,
                                c,
                                r.design,
                                options.torque_Nmm,
                                r.ste.peak_to_peak_um};
        io::write_text(out.file("reliability.json"), io::reliability_json_text(st, in));
        io::write_text(out.file("samples.csv"), io::reliability_samples_csv(st));
        io::write_plot(out.file("histogram"), io::reliability_histogram_plot(st, context));
        io::write_plot(out.file("bands"), io::reliability_bands_plot(st, context));
        io::write_plot(out.file("sensitivity"), io::reliability_sensitivity_plot(st, context));
        for (auto& s : io::reliability_html_sections(st, out.staging_path())) sections.push_back(std::move(s));
    }
    if (o.harris) {
        std::cerr << "gearopt optimize: Harris map of the optimum...\n";
        contact::HarrisOptions ho;
        ho.design_torque_Nmm = c.config.pair.torque_Nmm;
        ho.validate("gearopt optimize --harris");
        std::vector<NamedRelief> designs{{"unmodified", "no relief", no_relief(c.geometry)}};
        if (c.config.relief.given) designs.push_back({"case relief", o.config, c.relief});
        designs.push_back({"optimum", "this run", r.design});
        const contact::HarrisSummary hs = contact::run_harris(build, designs, ho);
        io::write_text(out.file("harris.json"), io::harris_json_text(hs, o.config, 0.0));
        io::write_text(out.file("harris.csv"), io::harris_csv(hs));
        io::write_plot(out.file("harris"), io::harris_plot(hs, context));
        for (auto& s : io::harris_html_sections(hs, out.staging_path())) sections.push_back(std::move(s));
    }
    if (o.dynamics) {
        dyn::DynamicsOptions ds = io::read_dynamics_settings(c.config);
        ds.threads = static_cast<int>(options.optimize.threads.value_or(0));
        contact::EvaluatorSettings evs = es;
        evs.contact.positions = ds.samples;  // the stiffness samples of the dynamic model
        const contact::MeshModelBuild dyn_build = build_model("optimize --dynamics", c.geometry, evs, o.config);
        std::cerr << "gearopt optimize: dynamic check of the optimum against the " << reference_name << "...\n";
        const std::vector<NamedRelief> designs{
            {reference_name, c.config.relief.given ? o.config : "no relief", reference},
            {"optimum", "this run", r.design}};
        const dyn::DynamicsSummary dsum = dyn::run_dynamics(dyn_build, c.config.pair, designs, ds);
        io::write_text(out.file("dynamics.json"), io::dynamics_json_text(dsum, o.config, dsum.sweep_s));
        io::write_text(out.file("sweep.csv"), io::dynamics_csv(dsum));
        io::write_plot(out.file("amplitude_frequency"), io::amplitude_frequency_plot(dsum, context));
        io::write_plot(out.file("mesh_stiffness"), io::mesh_stiffness_plot(dsum, context));
        io::write_plot(out.file("stiffness_spectrum"), io::stiffness_spectrum_plot(dsum, context));
        for (auto& s : io::dynamics_html_sections(dsum, out.staging_path())) sections.push_back(std::move(s));
    }
    return sections;
}

int run_optimize(const OptimizeCli& o) {
    const auto t_start = std::chrono::steady_clock::now();
    io::Case c = io::load_case(o.config);
    require_analysable(c.geometry, o.config);
    const contact::EvaluatorSettings es = io::read_evaluator_settings(c.config);
    const io::OptimizeSettings s = io::read_optimize_settings(c.config);
    if (s.robust)  // the [robust] tolerances against the pair; warnings into result.json
        for (auto& w : s.robust->tolerance.check_against(c.geometry, c.config.pair.torque_Nmm, o.config,
                                                         "robust.tol_mag_um", "robust.tol_roll_deg", "robust.within"))
            c.geometry.warnings.push_back(std::move(w));
    if (s.load_range) {  // every level within the model's load limits; the warnings are the levels'
        const std::vector<double> t = contact::torque_levels(c.config.pair.torque_Nmm, s.load_range->from,
                                                             s.load_range->to, s.load_range->levels, o.config);
        check_load_range(c.geometry, t.front(), t.back(), o.config, "load_range.from", s.load_range->from,
                         "load_range.to", s.load_range->to);
    }
    design::GearOptimizeOptions options = optimize_options(o, c.config);
    if (c.config.relief.given) options.reference = c.relief;  // the drawing's relief is the reference
    print_warnings(c.geometry);
    io::OutputDir out = open_output(o.out, "optimize");

    const contact::MeshModelBuild build = build_model("optimize", c.geometry, es, o.config);
    const design::GearOptimizeSummary r = design::optimize_gear(build.model, c.geometry, options);
    print_pipeline_phases(r.run);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    std::cout << io::optimize_report(r, options, c.geometry, wall);

    const io::OptimizeRunFacts facts{o.config, wall, build.compliance_seconds};
    io::write_text(out.file("result.json"), io::optimize_result_json_text(r, options, facts, c));
    io::write_text(out.file("history.csv"), io::optimize_history_csv(r));
    const std::string context = io::case_context(c.config, options.torque_Nmm);
    io::write_optimize_plots(out, r, *build.model, context);
    io::write_plot(out.file("kchart"),
                   kchart_plot(kchart(r.design, c.geometry), io::plot_title("K-chart of the optimum", context)));
    io::write_modification_files(out, r.design, c.geometry, io::read_tolerance(c.config), "optimum");
    std::vector<io::HtmlSection> checks = run_checks(o, c, es, build, r, options, out);
    io::write_html_report(out.file("report.html"), io::optimize_html_report(r, options, c, out.staging_path(),
                                                                            command_line(), wall, std::move(checks)));
    const auto dir = out.commit();
    std::cout << "\nwrote " << dir.string()
              << "/{report.html, result.json, history.csv, convergence.svg, ste_before_after.svg, "
                 "ste_before_after_mean_removed.svg, harmonics_before_after.svg, kchart.svg, "
                 "modification_pinion.csv/.svg, modification_gear.csv/.svg"
              << (o.reliability ? ", reliability.json, samples.csv, histogram.svg, bands.svg, sensitivity.svg" : "")
              << (o.harris ? ", harris.json, harris.csv, harris.svg" : "")
              << (o.dynamics ? ", dynamics.json, sweep.csv, amplitude_frequency.svg, mesh_stiffness.svg, "
                               "stiffness_spectrum.svg"
                             : "")
              << "}\n";
    return 0;
}
}  // namespace

Command register_optimize(CLI::App& app) {
    auto o = std::make_shared<OptimizeCli>();
    auto* sub = app.add_subcommand(
        "optimize", "Optimise tip and root relief (default pipeline, paper's GA or Kriging-prescreened GA)");
    sub->add_option("config", o->config, "case file (TOML) with optional [optimizer], [surrogate], [polish] sections")
        ->required();
    sub->add_option(
        "--strategy", o->strategy,
        "pipeline (the default): a short CMA-ES whose offspring Kriging pre-selects where the measured rule "
        "says it pays ([optimizer] surrogate = auto, on or off; the decision is printed and in result.json), then "
        "a multistart basin search (starts from the pair's Harris long and short relief, random, recombined and "
        "alternative designs, each with a coarse polish), then the minimax (peak-to-peak) or BOBYQA polish of the "
        "best; it stops at [optimizer] budget or max_seconds, or when independent starts have confirmed the best "
        "basin. ga: the paper's GA, every string evaluated exactly; surrogate: the GA with offspring "
        "prescreened by Kriging, only the best evaluated exactly (default: [optimizer] strategy, else pipeline)");
    sub->add_flag("--polish", o->polish_on,
                  "run the local polish (pipeline: minimax or BOBYQA by objective; ga/surrogate: NLopt "
                  "from the GA champion; default: [optimizer] polish, else on)");
    sub->add_flag("--no-polish", o->polish_off, "skip the polish");
    sub->add_option("--seed", o->seed,
                    "random seed of the run, whatever the strategy (default: [optimizer] seed, else 1); the same seed "
                    "gives the same result for any --threads");
    sub->add_option("--threads", o->threads,
                    "threads for exact evaluations of a population (0 = all cores); results do not depend on it");
    sub->add_flag("--reliability", o->reliability,
                  "also a Monte Carlo of the optimum under manufacturing tolerances (100 samples; the tolerances of "
                  "[robust], else +-1 um and +-0.2 deg for 90 % of the gears): the files of gearopt reliability and "
                  "its section in report.html");
    sub->add_flag(
        "--harris", o->harris,
        "also the Harris map (peak-to-peak against load, 0.1 to 1.5 times the torque) of the unmodified "
        "pair, the case's relief and the optimum: the files of gearopt harris and its section in report.html");
    sub->add_flag("--dynamics", o->dynamics,
                  "also the dynamic check ([dynamics] settings) of the optimum against the case's relief or the "
                  "unmodified pair: the files of gearopt dynamics and its section in report.html");
    add_out_option(sub, o->out);
    return {sub, [o] { return run_optimize(*o); }};
}

}  // namespace gearopt::app
