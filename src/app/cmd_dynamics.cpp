// `gearopt dynamics CONFIG [--relief FILE] [--compare RESULT.json] [--sweep backward|forward|both]
// [--from X --to Y --steps N] [--samples N] [--out DIR]`: the dynamic check of paper §2 and §5. The mesh
// stiffness k = W/STE of each design (exact evaluator, `samples` positions per mesh cycle) drives the 1-DOF
// model with backlash (eqs. 1–11); frequency sweeps give the amplitude–frequency diagram (Figs. 5–8) with
// every steady state classified by shooting and Floquet multipliers. Writes dynamics.json, sweep.csv and
// SVG plots; prints where period doubling, contact loss and the largest amplitudes occur. The figures come
// from dyn::run_dynamics (dynamics/run.hpp); this file parses, calls, prints and writes.
#include "commands.hpp"
#include "common.hpp"

#include <gearopt/contact/ltca.hpp>
#include <gearopt/dynamics/run.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/dynamics_report.hpp>
#include <gearopt/io/html_report.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>

#include <algorithm>
#include <chrono>
#include <functional>
#include <iostream>

namespace gearopt::app {

namespace {
struct DynamicsCommandOptions {
    std::string config;
    std::optional<std::string> relief, compare, out, sweep;
    std::optional<double> from, to, lambda;
    std::optional<int> steps, samples, harmonics;
    int threads = 0;
    bool no_cache = false;
};

/// The settings with where each one's name comes from (for the messages of the later checks).
struct Settings {
    dyn::DynamicsOptions options;
    std::string where;
    std::function<std::string(const std::string&)> key;
};

/// [dynamics] of the config with the command-line options on top, validated.
Settings settings_of(const DynamicsCommandOptions& o, const io::CaseConfig& config) {
    dyn::DynamicsOptions s = io::read_dynamics_settings(config);
    const std::string cli = "gearopt dynamics";
    if (o.sweep) s.direction = io::parse_sweep_direction(*o.sweep, cli, "--sweep");
    if (o.from) s.from = *o.from;
    if (o.to) s.to = *o.to;
    if (o.steps) s.steps = *o.steps;
    if (o.samples) s.samples = *o.samples;
    if (o.harmonics) {
        require(*o.harmonics >= 1, cli, "--harmonics", *o.harmonics, "the rule: harmonics >= 1");
        s.harmonics = *o.harmonics;
    }
    if (o.lambda) s.lambda_per_m = *o.lambda;
    require(o.threads >= 0, cli, "--threads", o.threads, "the rule: threads >= 0 (0 = all cores)");
    s.threads = o.threads;
    // A value from the command line is named by its option, one from the file by its key.
    const bool any_cli = o.from || o.to || o.steps || o.samples || o.harmonics || o.lambda;
    auto key = [&](const std::string& k) {
        const bool from_cli = (k == "from" && o.from) || (k == "to" && (o.to || o.from)) || (k == "steps" && o.steps) ||
                              (k == "samples" && o.samples) || (k == "harmonics" && o.harmonics) ||
                              (k == "lambda_per_m" && o.lambda) || k == "threads";
        return from_cli ? (k == "lambda_per_m" ? std::string("--lambda-per-m") : "--" + k) : "dynamics." + k;
    };
    const std::string where = any_cli ? cli : config.path;
    s.validate(where, key);
    return {s, where, key};
}

int run_dynamics_command(const DynamicsCommandOptions& o) {
    io::Case c = io::load_case(o.config);
    require_analysable(c.geometry, o.config);
    const Settings settings = settings_of(o, c.config);
    dyn::DynamicsOptions s = settings.options;
    require(c.config.pair.torque_Nmm > 0, o.config, "pair.torque_Nmm", c.config.pair.torque_Nmm,
            "the rule: torque > 0 for the dynamic check (the preload keeps the flanks in contact)");
    // Before the FE build: the inputs the dynamic model cannot answer for (damping, backlash, smoothing).
    const std::vector<std::string> upfront =
        dyn::check_dynamics_inputs(c.geometry, c.config.pair, s, o.config, settings.where, settings.key);
    for (const auto& w : upfront) std::cerr << "gearopt: warning: " << w << "\n";
    contact::EvaluatorSettings evs = io::read_evaluator_settings(c.config);
    evs.contact.positions = s.samples;
    evs.contact.validate("--samples", c.geometry.pinion.m);
    if (o.no_cache) evs.use_cache = false;
    std::vector<NamedRelief> designs;
    designs.push_back({"baseline", o.relief ? *o.relief : (c.config.relief.given ? "config relief" : "no relief"),
                       o.relief ? io::load_relief_file(*o.relief, c.geometry, o.config) : c.relief});
    if (o.compare) designs.push_back({"compare", *o.compare, io::load_relief_file(*o.compare, c.geometry, o.config)});
    print_warnings(c.geometry);
    io::OutputDir out = open_output(o.out, "dynamics");

    const auto t0 = std::chrono::steady_clock::now();
    const contact::MeshModelBuild build = build_model("dynamics", c.geometry, evs, o.config);
    std::cerr << "gearopt dynamics: mesh stiffness from the STE at " << s.samples << " positions per mesh cycle\n";
    s.on_sweeps_start = [&] {
        std::cerr << "gearopt dynamics: sweep running (" << designs.size() << " design(s), "
                  << dyn::to_string(s.direction) << ", " << s.steps + 1 << " frequencies from " << s.from << " to "
                  << s.to << ")...\n";
    };
    const dyn::DynamicsSummary r = dyn::run_dynamics(build, c.config.pair, designs, s);
    std::cerr << "gearopt dynamics: sweeps done in " << io::num(r.sweep_s, 3) << " s\n";
    for (const auto& w : r.warnings)  // those known up front were printed then
        if (std::find(upfront.begin(), upfront.end(), w) == upfront.end())
            std::cerr << "gearopt: warning: " << w << "\n";

    std::cout << io::dynamics_report(r);
    const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    io::write_text(out.file("dynamics.json"), io::dynamics_json_text(r, o.config, total_s));
    io::write_text(out.file("sweep.csv"), io::dynamics_csv(r));
    const std::string context = io::case_context(c.config, c.config.pair.torque_Nmm);
    io::write_plot(out.file("amplitude_frequency"), io::amplitude_frequency_plot(r, context));
    io::write_plot(out.file("mesh_stiffness"), io::mesh_stiffness_plot(r, context));
    io::write_plot(out.file("stiffness_spectrum"), io::stiffness_spectrum_plot(r, context));
    io::write_html_report(out.file("report.html"),
                          io::dynamics_html_report(r, c.config, out.staging_path(), command_line()));
    const auto dir = out.commit();
    std::cout << "\nwrote " << dir.string()
              << "/{report.html, dynamics.json, sweep.csv, amplitude_frequency.svg, mesh_stiffness.svg, "
                 "stiffness_spectrum.svg}\n";
    return 0;
}
}  // namespace

Command register_dynamics(CLI::App& app) {
    auto o = std::make_shared<DynamicsCommandOptions>();
    auto* sub = app.add_subcommand(
        "dynamics",
        "Dynamic check (paper sec. 2, 5): amplitude-frequency diagram of the 1-DOF gear model with backlash, "
        "driven by the mesh stiffness k = W/STE of the design");
    sub->footer(
        "Settings also come from an optional [dynamics] section of CONFIG (keys samples, harmonics, lambda_per_m,\n"
        "from, to, steps, direction); a command-line option overrides its key. x = x/b is the dynamic transmission\n"
        "error over half the backlash: x < 1 means contact loss, x < -1 back-side impact. Each frequency's steady\n"
        "state is found by shooting; period >= 2 is reported only for a stable orbit of that minimal period.");
    sub->add_option("config", o->config, "case file (TOML)")->required();
    sub->add_option(
        "--relief", o->relief,
        "relief of the baseline design instead of the config's: a TOML file with a [relief] table, or "
        "the result.json of gearopt optimize for this config's gear pair (another pair is refused, exit 2)");
    sub->add_option("--compare", o->compare,
                    "a second design on the same axes (\"compare\"): the result.json of gearopt optimize for this "
                    "config's gear pair (another pair is refused, exit 2), or a TOML file with a [relief] table");
    sub->add_option("--sweep", o->sweep,
                    "direction of the frequency sweep: backward (decreasing omega_m/omega_n, the paper's; default), "
                    "forward, or both");
    sub->add_option("--from", o->from, "lowest frequency ratio omega_m/omega_n (default 0.3)");
    sub->add_option("--to", o->to, "highest frequency ratio omega_m/omega_n (default 2.5)");
    sub->add_option("--steps", o->steps,
                    "frequency steps; the sweep visits steps+1 equally spaced ratios (default 300)");
    sub->add_option("--samples", o->samples,
                    "mesh positions per mesh cycle for the STE, i.e. DFT samples of k(t) (default 15 as the paper; "
                    "more oversample it)");
    sub->add_option("--harmonics", o->harmonics,
                    "harmonics of k(t) kept (default min(7, (samples-1)/2); 7 as the paper)");
    sub->add_option("--lambda-per-m", o->lambda,
                    "smoothing parameter lambda of the backlash functions, eq. 5 [1/m] "
                    "(default 1e8)");
    sub->add_option("--threads", o->threads, "threads for the sweeps (designs x directions); 0 = all cores (default)");
    sub->add_flag("--no-cache", o->no_cache, "recompute the FE compliance even if a cached copy exists");
    add_out_option(sub, o->out);
    return {sub, [o] { return run_dynamics_command(*o); }};
}

}  // namespace gearopt::app
