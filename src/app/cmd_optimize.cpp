// `gearopt optimize CONFIG [--strategy pipeline|surrogate|ga] [--polish|--no-polish] [--seed N] [--out DIR]`:
// the default pipeline (opt::run_pipeline), or the paper's GA or the Kriging-prescreened GA then an NLopt
// polish, on the 8 relief parameters; every reported value is an exact evaluation ("certified"), measured
// against the case's own relief when it has one (else the unmodified pair). Writes result.json,
// history.csv, SVG plots and the manufacturing tables (modification_GEAR.csv). The work is design::optimize_gear; the
// command parses, calls, prints and writes.
#include "commands.hpp"
#include "common.hpp"

#include <gearopt/contact/load_range.hpp>
#include <gearopt/contact/ltca.hpp>
#include <gearopt/design/gear_optimize.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/modification_report.hpp>
#include <gearopt/io/optimize_config.hpp>
#include <gearopt/io/optimize_report.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>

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
    }
    std::fprintf(stderr, "pipeline: %s polish %zu evals (%s); %.2f s\n", pr.polish_used.c_str(),
                 pr.polish_evaluations, pr.polish_stop_reason.c_str(), pr.seconds);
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
    io::write_text(out.file("history.csv"), io::optimize_history_csv(r.run));
    io::write_optimize_plots(out, r, *build.model);
    io::write_plot(out.file("kchart"), kchart_plot(kchart(r.design, c.geometry), "K-chart of the optimum"));
    io::write_modification_files(out, r.design, c.geometry, io::read_tolerance(c.config), "optimum");
    const auto dir = out.commit();
    std::cout << "\nwrote " << dir.string()
              << "/{result.json, history.csv, convergence.svg, ste_before_after.svg, kchart.svg, "
                 "modification_pinion.csv/.svg, modification_gear.csv/.svg}\n";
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
        "pipeline: CMA-ES, basin hopping from the design's alternatives (peak-to-peak) and the minimax or "
        "BOBYQA polish on one exact-evaluation budget (a surrogate GA screening first for other objectives); ga: the "
        "paper's GA, every string evaluated exactly; surrogate: offspring prescreened by "
        "Kriging, only the best evaluated exactly (default: [optimizer] strategy, else pipeline)");
    sub->add_flag("--polish", o->polish_on,
                  "run the local polish (pipeline: minimax or BOBYQA by objective; ga/surrogate: NLopt "
                  "from the GA champion; default: [optimizer] polish, else on)");
    sub->add_flag("--no-polish", o->polish_off, "skip the polish");
    sub->add_option("--seed", o->seed, "random seed of the GA (default: [optimizer] seed, else 1)");
    sub->add_option("--threads", o->threads,
                    "threads for exact evaluations of a population (0 = all cores); results do not depend on it");
    add_out_option(sub, o->out);
    return {sub, [o] { return run_optimize(*o); }};
}

}  // namespace gearopt::app
