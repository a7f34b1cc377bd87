// `gearopt harris CONFIG [--relief FILE]... [--compare RESULT.json]... [--from F] [--to F] [--steps N]
// [--out DIR]`: the Harris map — STE peak-to-peak (of the curve), mean and harmonics against torque, from
// F to F times the design torque, for the unmodified pair and every design given. One FE compliance; the
// contact is solved again at each load (docs/theory.md §3.4). Writes
// harris.json, harris.csv and harris.svg. The figures come from contact::run_harris (contact/harris.hpp);
// this file parses, calls, prints and writes.
#include "commands.hpp"
#include "common.hpp"

#include <gearopt/contact/harris.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/harris_report.hpp>
#include <gearopt/io/html_report.hpp>
#include <gearopt/io/output.hpp>

#include <algorithm>
#include <chrono>
#include <iostream>

namespace gearopt::app {

namespace {
struct HarrisCommandOptions {
    std::string config;
    std::vector<std::string> relief, compare;
    double from = 0.1, to = 1.5;
    int steps = 15;
    std::optional<std::string> out;
    bool no_cache = false;
};

/// The designs of the map: the unmodified pair first, then the config's relief, then every file given.
std::vector<NamedRelief> designs_of(const HarrisCommandOptions& o, const io::Case& c) {
    std::vector<NamedRelief> d;
    d.push_back({"unmodified", "no relief", no_relief(c.geometry)});
    if (c.config.relief.given) d.push_back({"config relief", o.config, c.relief});
    std::vector<std::string> files = o.relief;
    files.insert(files.end(), o.compare.begin(), o.compare.end());
    for (const auto& f : files) {
        std::string name = f;
        for (int n = 2; std::any_of(d.begin(), d.end(), [&](const auto& x) { return x.name == name; }); ++n)
            name = f + " (" + std::to_string(n) + ")";
        d.push_back({name, f, io::load_relief_file(f, c.geometry, o.config)});
    }
    return d;
}

int run_harris_command(const HarrisCommandOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    io::Case c = io::load_case(o.config);
    require_analysable(c.geometry, o.config);
    contact::EvaluatorSettings settings = io::read_evaluator_settings(c.config);
    if (o.no_cache) settings.use_cache = false;
    contact::HarrisOptions options;
    options.design_torque_Nmm = c.config.pair.torque_Nmm;
    options.from = o.from, options.to = o.to, options.steps = o.steps;
    options.validate("gearopt harris", "--from", "--to", "--steps");
    // Every load of the map within the model's load limits, its warnings those of the extreme loads.
    const std::vector<double> loads =
        contact::torque_levels(options.design_torque_Nmm, options.from, options.to, options.steps, "gearopt harris");
    check_load_range(c.geometry, loads.front(), loads.back(), "gearopt harris", "--from", options.from, "--to",
                     options.to);
    const std::vector<NamedRelief> designs = designs_of(o, c);
    print_warnings(c.geometry);
    io::OutputDir out = open_output(o.out, "harris");

    const contact::HarrisSummary s =
        contact::run_harris(build_model("harris", c.geometry, settings, o.config), designs, options);
    std::cout << io::harris_table(s);
    const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    io::write_text(out.file("harris.json"), io::harris_json_text(s, o.config, total_s));
    io::write_text(out.file("harris.csv"), io::harris_csv(s));
    io::write_plot(out.file("harris"), io::harris_plot(s, io::case_context(c.config, c.config.pair.torque_Nmm)));
    io::write_html_report(out.file("report.html"),
                          io::harris_html_report(s, c.config, out.staging_path(), command_line()));
    const auto dir = out.commit();
    std::cout << "\n"
              << s.designs.size() << " design(s) x " << s.torques.size() << " loads in "
              << io::num(s.contact_solves_s, 3) << " s (compliance " << io::num(s.compliance_s, 3) << " s"
              << (s.compliance_cached ? ", cached" : "") << ")\nwrote " << dir.string()
              << "/{report.html, harris.json, harris.csv, harris.svg}\n";
    return 0;
}
}  // namespace

Command register_harris(CLI::App& app) {
    auto o = std::make_shared<HarrisCommandOptions>();
    auto* sub = app.add_subcommand(
        "harris",
        "Harris map: STE peak-to-peak (of the curve), mean and harmonics against load for the unmodified pair "
        "and every design given, on one FE compliance (the contact is solved at each load)");
    sub->footer(
        "Designs: \"unmodified\" first, then the config's [relief] if it has one, then each --relief and "
        "--compare file\nin order. The loads are --steps torques equally spaced from --from to --to times "
        "the design torque\n[pair] torque_Nmm, both ends included.");
    sub->add_option("config", o->config, "case file (TOML)")->required();
    sub->add_option("--relief", o->relief,
                    "a design: a TOML file with a [relief] table, or a result.json (repeatable)");
    sub->add_option("--compare", o->compare,
                    "a design: the result.json of gearopt optimize, or a TOML [relief] file (repeatable)");
    sub->add_option("--from", o->from, "lowest load as a fraction of the design torque (default 0.1)");
    sub->add_option("--to", o->to, "highest load as a fraction of the design torque (default 1.5)");
    sub->add_option("--steps", o->steps, "number of loads, both ends included (default 15)");
    sub->add_flag("--no-cache", o->no_cache, "recompute the FE compliance even if a cached copy exists");
    add_out_option(sub, o->out);
    return {sub, [o] { return run_harris_command(*o); }};
}

}  // namespace gearopt::app
