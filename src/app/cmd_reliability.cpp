// `gearopt reliability RESULT.json [--config CONFIG] [--samples N] [--tol-mag-um T] [--tol-roll-deg T]
// [--within P] [--seed N] [--threads N] [--shard K/N] [--out DIR]`: Monte Carlo of an optimum under manufacturing
// errors (paper §6, Table 6). The command parses its options, reads the inputs, calls the library
// (reliability::run_reliability, reliability/monte_carlo.hpp), prints and writes reliability.json,
// samples.csv and the SVG plots (io/reliability_report.hpp). The result must come from the gear pair of
// CONFIG (its recorded geometry is compared). With --shard K/N it evaluates its block of samples only
// (cmd_reliability_shard.cpp, which also holds the merge).
#include "cmd_reliability.hpp"
#include "commands.hpp"
#include "common.hpp"

#include <gearopt/contact/ltca.hpp>
#include <gearopt/design/gear_problem.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/html_report.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>
#include <gearopt/io/reliability_report.hpp>
#include <gearopt/reliability/monte_carlo.hpp>

#include <iostream>

namespace gearopt::app {

namespace {
// The library's options from the command line (signed values checked before they are converted).
reliability::ReliabilityOptions reliability_options(const ReliabilityArgs& o) {
    reliability::ReliabilityOptions rs;
    rs.tolerance = {o.tol_mag_um, o.tol_roll_deg, o.within};
    const std::string where = "gearopt reliability";
    require(o.samples >= 2, where, "--samples", o.samples,
            "the rule: samples >= 2 (a standard deviation needs two samples)");
    require(o.seed >= 0, where, "--seed", o.seed, "the rule: seed >= 0");
    require(o.threads >= 0 && o.threads <= 256, where, "--threads", o.threads, "the rule: 0 <= threads <= 256");
    rs.samples = static_cast<std::size_t>(o.samples);
    rs.seed = static_cast<std::uint64_t>(o.seed);
    rs.threads = static_cast<unsigned>(o.threads);
    rs.validate(where);
    return rs;
}

}  // namespace

int run_reliability(const ReliabilityArgs& o, const MergedReliability* merged) {
    const reliability::ReliabilityOptions options = reliability_options(o);
    const std::optional<io::Shard> shard =
        o.shard ? std::optional(io::parse_shard(*o.shard, "gearopt reliability", "--shard")) : std::nullopt;
    io::ReliabilityInput in = io::read_reliability_input(o.result, o.config);
    // The tolerances against the pair, before the FE; warnings go with the geometry's into reliability.json.
    for (auto& w : options.tolerance.check_against(in.config.geometry, in.torque_Nmm, "gearopt reliability",
                                                   "--tol-mag-um", "--tol-roll-deg", "--within"))
        in.config.geometry.warnings.push_back(std::move(w));
    const contact::EvaluatorSettings es = io::read_evaluator_settings(in.config.config);
    print_warnings(in.config.geometry);
    io::OutputDir out = open_output(o.out, "reliability");

    const contact::MeshModelBuild build = build_model("reliability", in.config.geometry, es, in.config_path);
    const design::GearReliefProblem problem(build.model, in.nominal.shape, design::GearObjective::peak_to_peak,
                                            in.torque_Nmm);
    if (shard) return run_reliability_shard(o, *shard, options, in, problem, out);
    const reliability::ReliabilitySummary summary =
        merged ? reliability::summarize_reliability(problem, in.nominal, options, merged->evaluations)
               : reliability::run_reliability(problem, in.nominal, options);

    std::cout << io::reliability_statistics_text(summary);
    if (in.recorded_peak_to_peak_um && !summary.reproduces(*in.recorded_peak_to_peak_um))
        std::cerr << "gearopt: warning: the nominal p-p " << summary.nominal_um << " um differs from the result's "
                  << *in.recorded_peak_to_peak_um << " um (other evaluator settings?)\n";
    std::cout << io::reliability_tables_text(summary);
    io::write_text(out.file("reliability.json"),
                   io::reliability_json_text(summary, in, merged ? merged->shards : std::vector<std::string>{}));
    io::write_text(out.file("samples.csv"), io::reliability_samples_csv(summary));
    const std::string context = io::case_context(in.config.config, in.torque_Nmm);
    io::write_plot(out.file("histogram"), io::reliability_histogram_plot(summary, context));
    io::write_plot(out.file("bands"), io::reliability_bands_plot(summary, context));
    io::write_plot(out.file("sensitivity"), io::reliability_sensitivity_plot(summary, context));
    io::write_html_report(out.file("report.html"),
                          io::reliability_html_report(summary, in, out.staging_path(), command_line()));

    const auto dir = out.commit();
    std::cout << "\nwrote " << dir.string()
              << "/{report.html, reliability.json, samples.csv, histogram.svg, bands.svg, sensitivity.svg}\n";
    return 0;
}

Command register_reliability(CLI::App& app) {
    auto o = std::make_shared<ReliabilityArgs>();
    auto* sub = app.add_subcommand(
        "reliability",
        "Monte Carlo of an optimum under manufacturing errors of the 8 relief parameters (paper Table 6)");
    sub->add_option("result", o->result,
                    "result.json of gearopt optimize; its recorded geometry must be that of the config's gear pair "
                    "(another pair is refused, exit 2, naming the differing quantity)")
        ->required();
    sub->add_option("--config", o->config, "case file of the gear pair (default: the config recorded in the result)");
    sub->add_option("--samples", o->samples, "Monte Carlo samples (>= 2; default 100)");
    sub->add_option("--tol-mag-um", o->tol_mag_um, "+- tolerance of each relief magnitude [um] (default 1)");
    sub->add_option("--tol-roll-deg", o->tol_roll_deg,
                    "+- tolerance of each relief start roll angle [deg] (default 0.2)");
    sub->add_option("--within", o->within, "fraction of gears within the tolerances, 0 < p < 1 (default 0.9)");
    sub->add_option("--seed", o->seed, "random seed of the errors (default 1)");
    sub->add_option("--threads", o->threads,
                    "threads for the exact evaluations (0 = all cores); results do not depend on it");
    sub->add_option("--shard", o->shard,
                    "evaluate only shard K of N (0 <= K < N): the block of sample indices floor(K S / N) .. "
                    "floor((K + 1) S / N) - 1 of the S samples (a sample's errors depend on --seed and its index "
                    "alone, so the shards hold exactly the unsharded run's samples); writes shard.json (inputs "
                    "fingerprint and the samples' p-p) into --out, not the report; gearopt merge joins the N shard "
                    "folders into the outputs of the whole study")
        ->type_name("K/N");
    add_out_option(sub, o->out);
    return {sub, [o] { return run_reliability(*o); }};
}

}  // namespace gearopt::app
