// `gearopt ste CONFIG [--relief FILE] [--positions N] [--out DIR]`: the exact evaluator on one design —
// STE over a mesh cycle, its harmonics, the mesh stiffness and ω_n; ste.json, ste.csv and SVG plots. The
// figures come from contact::run_ste (contact/ste_run.hpp); this file parses, calls, prints and writes.
#include "commands.hpp"
#include "common.hpp"

#include <gearopt/contact/ltca.hpp>
#include <gearopt/contact/ste_run.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>
#include <gearopt/io/report.hpp>
#include <gearopt/io/stiffness_report.hpp>

#include <iostream>

namespace gearopt::app {

namespace {
struct SteCommandOptions {
    std::string config;
    std::optional<std::string> relief, out;
    std::optional<int> positions;
    std::optional<double> torque;
    bool no_cache = false;
};

int run_ste_command(const SteCommandOptions& o) {
    io::Case c = io::load_case(o.config);
    require_analysable(c.geometry, o.config);
    contact::EvaluatorSettings settings = io::read_evaluator_settings(c.config);
    if (o.positions) {
        settings.contact.positions = *o.positions;
        settings.contact.validate("--positions", c.geometry.pinion.m);
    }
    if (o.no_cache) settings.use_cache = false;
    contact::SteRunOptions options;
    options.torque_Nmm = o.torque ? *o.torque : c.config.pair.torque_Nmm;
    require(options.torque_Nmm > 0, "--torque-Nmm", "T", options.torque_Nmm, "the rule: torque > 0");
    if (o.torque) check_load(c.geometry, options.torque_Nmm, "--torque-Nmm", "T");
    const ReliefDesign relief = o.relief ? io::load_relief_file(*o.relief, c.geometry, o.config) : c.relief;
    if (o.torque || o.relief) replace_relief_warnings(c.geometry, relief);  // the design at the load analysed
    print_warnings(c.geometry);
    io::OutputDir out = open_output(o.out, "ste");

    const contact::SteRunSummary s =
        contact::run_ste(build_model("ste", c.geometry, settings, o.config), relief, options);
    std::cout << io::ste_report(s) << io::stiffness_report(s.pair_stiffness, s.iso, s.pair_stiffness_note);

    io::write_text(out.file("ste.json"), io::ste_json_text(s, o.config));
    io::write_text(out.file("ste.csv"), io::ste_csv(*s.model, s.evaluation));
    io::write_text(out.file("ste_curve_points.csv"), io::ste_curve_points_csv(*s.model, s.evaluation));
    const std::string context = io::case_context(c.config, s.torque_Nmm);
    io::write_plot(out.file("ste"), io::ste_plot(s, context));
    io::write_plot(out.file("load_sharing"), io::load_sharing_plot(s, context));
    io::write_plot(out.file("spectrum"), io::ste_spectrum_plot(s, context));
    io::write_html_report(out.file("report.html"),
                          io::ste_html_report(s, c.config, out.staging_path(), command_line()));

    const auto dir = out.commit();
    std::cout << "\nwrote " << dir.string()
              << "/{report.html, ste.json, ste.csv, ste_curve_points.csv, ste.svg, load_sharing.svg, spectrum.svg}\n";
    return 0;
}
}  // namespace

Command register_ste(CLI::App& app) {
    auto o = std::make_shared<SteCommandOptions>();
    auto* sub = app.add_subcommand(
        "ste",
        "Static transmission error of one design (exact evaluator: FE + Hertz + LTCA). The peak-to-peak is that of "
        "the continuous curve: profile ends, relief starts, contact changes and smooth extremes between the samples "
        "are located and evaluated exactly (ste_curve_points.csv); mean and harmonics come from the samples");
    sub->add_option("config", o->config, "case file (TOML)")->required();
    sub->add_option(
        "--relief", o->relief,
        "relief to analyse instead of the config's: a TOML file with a [relief] table, or the "
        "result.json of gearopt optimize for this config's gear pair (one of another pair is refused, exit 2)");
    sub->add_option("--positions", o->positions,
                    "mesh positions over one base pitch (default: [contact] positions, 64); the samples of the mean, "
                    "the harmonics and ste.csv");
    sub->add_option("--torque-Nmm", o->torque, "pinion torque instead of the config's [N mm]");
    sub->add_flag("--no-cache", o->no_cache, "recompute the FE compliance even if a cached copy exists");
    add_out_option(sub, o->out);
    return {sub, [o] { return run_ste_command(*o); }};
}

}  // namespace gearopt::app
