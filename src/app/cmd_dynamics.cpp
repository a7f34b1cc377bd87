// `gearopt dynamics CONFIG [--relief FILE] [--compare RESULT.json] [--sweep backward|forward|both]
// [--from X --to Y --steps N] [--samples N] [--out DIR]`: the dynamic check of paper §2 and §5. The mesh
// stiffness k = W/STE of each design (exact evaluator, `samples` positions per mesh cycle) drives the 1-DOF
// model with backlash (eqs. 1–11); frequency sweeps give the amplitude–frequency diagram (Figs. 5–8) with
// every steady state classified by shooting and Floquet multipliers. Writes dynamics.json, sweep.csv and
// SVG plots; prints where period doubling, contact loss and the largest amplitudes occur.
#include "commands.hpp"
#include "common.hpp"

#include <gearopt/contact/ltca.hpp>
#include <gearopt/contact/ste_analysis.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/dynamics_report.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>
#include "io/json_reports.hpp"  // private: the JSON builders (nlohmann)

#include <chrono>
#include <iostream>

namespace gearopt::app {

namespace {
struct DynamicsOptions {
    std::string config;
    std::optional<std::string> relief, compare, out, sweep;
    std::optional<double> from, to, lambda;
    std::optional<int> steps, samples, harmonics;
    int threads = 0;
    bool no_cache = false;
};

/// [dynamics] of the config with the command-line options on top, validated.
io::DynamicsSettings settings_of(const DynamicsOptions& o, const io::CaseConfig& config) {
    io::DynamicsSettings s = io::read_dynamics_settings(config);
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
    // A value from the command line is named by its option, one from the file by its key.
    const bool any_cli = o.from || o.to || o.steps || o.samples || o.harmonics || o.lambda;
    auto key = [&](const std::string& k) {
        const bool from_cli = (k == "from" && o.from) || (k == "to" && (o.to || o.from)) || (k == "steps" && o.steps) ||
                              (k == "samples" && o.samples) || (k == "harmonics" && o.harmonics) ||
                              (k == "lambda_per_m" && o.lambda);
        return from_cli ? (k == "lambda_per_m" ? std::string("--lambda-per-m") : "--" + k) : "dynamics." + k;
    };
    io::validate_dynamics_settings(s, any_cli ? cli : config.path, key);
    return s;
}

io::DesignDynamics analyse_design(const std::string& name, const std::string& source, const ReliefDesign& relief,
                                  const contact::MeshModel& mesh, const io::Case& c, const io::DynamicsSettings& s) {
    const contact::SteEvaluation e = mesh.evaluate(relief, c.config.pair.torque_Nmm);
    if (!e.ok())
        throw NumericalError(name + ": " + std::to_string(e.failed_positions) +
                             " mesh positions did not converge in the load sharing");
    contact::SteRequest req;
    req.mesh_stiffness = true;
    req.harmonic_count = s.kept_harmonics();
    const contact::SteAnalysis a = contact::analyze_ste(e.ste_mm, e.total_load_N, req);
    std::vector<double> k;
    for (double v : a.mesh_stiffness->samples_n_per_mm) k.push_back(1e3 * v);  // N/mm → N/m
    dyn::GearDynamicModel model(io::gear_pair_data(c.geometry, c.config.pair, k, s));
    return {name, source, relief, e.peak_to_peak_um(), std::move(k), std::move(model), {}};
}

int run_dynamics(const DynamicsOptions& o) {
    io::Case c = io::load_case(o.config);
    require_analysable(c.geometry, o.config);
    const io::DynamicsSettings s = settings_of(o, c.config);
    require(c.config.pair.torque_Nmm > 0, o.config, "pair.torque_Nmm", c.config.pair.torque_Nmm,
            "the rule: torque > 0 for the dynamic check (the preload keeps the flanks in contact)");
    contact::EvaluatorSettings evs = io::read_evaluator_settings(c.config);
    evs.contact.positions = s.samples;
    evs.contact.validate("--samples", c.geometry.pinion.m);
    if (o.no_cache) evs.use_cache = false;
    const ReliefDesign baseline = o.relief ? io::load_relief_file(*o.relief, c.geometry, o.config) : c.relief;
    std::optional<ReliefDesign> compare;
    if (o.compare) compare = io::load_relief_file(*o.compare, c.geometry, o.config);
    print_warnings(c.geometry);
    io::OutputDir out = open_output(o.out, "dynamics");

    const auto t0 = std::chrono::steady_clock::now();
    const contact::MeshModelBuild build = build_model("dynamics", c.geometry, evs);
    std::cerr << "gearopt dynamics: mesh stiffness from the STE at " << s.samples << " positions per mesh cycle\n";
    std::vector<io::DesignDynamics> designs;
    designs.push_back(analyse_design("baseline", o.relief ? *o.relief : (c.config.relief.given ? "config relief" : "no relief"),
                                     baseline, *build.model, c, s));
    if (compare) designs.push_back(analyse_design("compare", *o.compare, *compare, *build.model, c, s));

    const dyn::SweepOptions sweep = s.sweep_options();
    std::vector<dyn::GearDynamicModel> models;
    for (const auto& d : designs) models.push_back(d.model);
    std::cerr << "gearopt dynamics: sweep running (" << designs.size() << " design(s), "
              << dyn::to_string(s.direction) << ", " << sweep.points << " frequencies from " << s.from << " to "
              << s.to << ")...\n";
    const auto ts = std::chrono::steady_clock::now();
    std::vector<std::vector<dyn::Sweep>> sweeps = dyn::run_sweeps(models, sweep, o.threads);
    const double sweep_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
    for (std::size_t k = 0; k < designs.size(); ++k) designs[k].sweeps = std::move(sweeps[k]);
    std::cerr << "gearopt dynamics: sweeps done in " << io::num(sweep_s, 3) << " s\n";

    std::cout << io::dynamics_summary(designs, s);
    nlohmann::json j = io::dynamics_json(designs, c.geometry, s);
    j["config"] = o.config;
    j["warnings"] = c.geometry.warnings;
    j["timing"] = {{"compliance_s", build.compliance_seconds},
                   {"compliance_cached", build.compliance_cached},
                   {"sweep_wall_s", sweep_s},
                   {"total_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
    io::write_text(out.file("dynamics.json"), j.dump(2) + "\n");
    io::write_text(out.file("sweep.csv"), io::dynamics_csv(designs));
    io::write_plot(out.file("amplitude_frequency"), io::amplitude_frequency_plot(designs));
    io::write_plot(out.file("mesh_stiffness"), io::mesh_stiffness_plot(designs));
    io::write_plot(out.file("stiffness_spectrum"), io::stiffness_spectrum_plot(designs));
    const auto dir = out.commit();
    std::cout << "\nwrote " << dir.string()
              << "/{dynamics.json, sweep.csv, amplitude_frequency.svg, mesh_stiffness.svg, stiffness_spectrum.svg}\n";
    return 0;
}
}  // namespace

Command register_dynamics(CLI::App& app) {
    auto o = std::make_shared<DynamicsOptions>();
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
    sub->add_option("--relief", o->relief,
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
    sub->add_option("--steps", o->steps, "frequency steps; the sweep visits steps+1 equally spaced ratios (default 300)");
    sub->add_option("--samples", o->samples,
                    "mesh positions per mesh cycle for the STE, i.e. DFT samples of k(t) (default 15 as the paper; "
                    "more oversample it)");
    sub->add_option("--harmonics", o->harmonics,
                    "harmonics of k(t) kept (default min(7, (samples-1)/2); 7 as the paper)");
    sub->add_option("--lambda-per-m", o->lambda, "smoothing parameter lambda of the backlash functions, eq. 5 [1/m] "
                                                 "(default 1e8)");
    sub->add_option("--threads", o->threads, "threads for the sweeps (designs x directions); 0 = all cores (default)");
    sub->add_flag("--no-cache", o->no_cache, "recompute the FE compliance even if a cached copy exists");
    add_out_option(sub, o->out);
    return {sub, [o] { return run_dynamics(*o); }};
}

}  // namespace gearopt::app
