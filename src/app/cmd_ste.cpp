// `gearopt ste CONFIG [--relief FILE] [--positions N] [--out DIR]`: the exact evaluator on one design —
// STE over a mesh cycle, its harmonics, the mesh stiffness and ω_n; ste.json, ste.csv and SVG plots.
#include "commands.hpp"
#include "common.hpp"

#include <gearopt/contact/ltca.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>
#include <gearopt/io/report.hpp>
#include <gearopt/io/stiffness_report.hpp>
#include "io/json_reports.hpp"  // private: the JSON builders (nlohmann)

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <numbers>

namespace gearopt::app {

namespace {
struct SteOptions {
    std::string config;
    std::optional<std::string> relief, out;
    std::optional<int> positions;
    std::optional<double> torque;
    bool no_cache = false;
};

int run_ste(const SteOptions& o) {
    io::Case c = io::load_case(o.config);
    require_analysable(c.geometry, o.config);
    contact::EvaluatorSettings settings = io::read_evaluator_settings(c.config);
    if (o.positions) {
        settings.contact.positions = *o.positions;
        settings.contact.validate("--positions", c.geometry.pinion.m);
    }
    if (o.no_cache) settings.use_cache = false;
    const double torque = o.torque ? *o.torque : c.config.pair.torque_Nmm;
    require(torque > 0, "--torque-Nmm", "T", torque, "the rule: torque > 0");
    if (o.torque) check_load(c.geometry, torque, "--torque-Nmm", "T");
    const ReliefDesign relief = o.relief ? io::load_relief_file(*o.relief, c.geometry, o.config) : c.relief;
    if (o.torque || o.relief) {  // the validity warnings of the design at the load analysed
        std::erase_if(c.geometry.warnings, [](const std::string& w) { return w.rfind("relief.", 0) == 0; });
        for (auto& w : relief_warnings(relief, c.geometry, "relief")) c.geometry.warnings.push_back(std::move(w));
    }
    print_warnings(c.geometry);
    io::OutputDir out = open_output(o.out, "ste");

    const contact::MeshModelBuild build = build_model("ste", c.geometry, settings);
    const contact::MeshModel& model = *build.model;
    contact::SteEvaluation e = model.evaluate(relief, torque);
    // Median time of complete evaluations (the first one above warmed the caches).
    std::vector<double> ms;
    for (int r = 0; r < 15; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        e = model.evaluate(relief, torque);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
    if (!e.ok())
        throw NumericalError(std::to_string(e.failed_positions) + " mesh positions did not converge in the load sharing");
    const contact::SteSummary s = contact::summarize(model, e);
    const io::SteTiming timing{build.compliance_seconds, build.compliance_cached, ms[ms.size() / 2], 15};
    std::optional<contact::ToothPairStiffness> pair_stiffness;
    if (torque > 0) pair_stiffness = contact::tooth_pair_stiffness(model, torque);
    const contact::IsoStiffness iso = contact::iso6336_stiffness(c.geometry);
    std::cout << io::ste_report(model, s, timing) << io::stiffness_report(pair_stiffness, iso);

    nlohmann::json j = io::ste_json(model, relief, torque, e, s, timing);
    j["tooth_pair_stiffness"] = io::stiffness_json(pair_stiffness, iso);
    j["config"] = o.config;
    j["warnings"] = c.geometry.warnings;
    io::write_text(out.file("ste.json"), j.dump(2) + "\n");
    io::write_text(out.file("ste.csv"), io::ste_csv(model, e));
    io::write_text(out.file("ste_curve_points.csv"), io::ste_curve_points_csv(model, e));

    constexpr double deg = 180.0 / std::numbers::pi;
    io::PlotSpec ste{"Static transmission error over one mesh cycle", "pinion roll angle [deg]",
                     "STE on the line of action [um]", {}, false, false, false, "", 900, 500};
    const io::SteCurve sc = io::ste_curve(model, e);
    io::Series curve{"STE (p-p " + io::num(s.peak_to_peak_um, 4) + " um)", sc.roll_deg, sc.ste_um, "lines lw 2"};
    io::Series samples{std::to_string(e.positions.size()) + " mesh positions", {}, {}, "points pt 7 ps 0.5"};
    for (size_t i = 0; i < e.positions.size(); ++i) {
        samples.x.push_back(model.pinion_roll(static_cast<int>(i)) * deg);
        samples.y.push_back(e.positions[i].ste_um);
    }
    io::Series located{"located profile ends, contact changes, extrema", {}, {}, "points pt 6 ps 1.2 lw 2"};
    for (const auto& p : e.curve_points) located.x.push_back(p.L0 / c.geometry.pinion.rb * deg), located.y.push_back(1e3 * p.ste_mm);
    ste.series = {curve, samples};
    if (!located.x.empty()) ste.series.push_back(located);
    io::write_plot(out.file("ste"), ste);

    io::PlotSpec load{"Load sharing", "pinion roll angle of pair 0 [deg]", "share of the load T1/r_b1", {}, false, false,
                      false, "set yrange [0:1.05]", 900, 500};
    std::map<int, io::Series> pairs;
    for (size_t i = 0; i < e.positions.size(); ++i) {
        const auto& cands = model.positions()[i].candidates;
        for (size_t k = 0; k < cands.size(); ++k) {
            auto& sr = pairs[cands[k].pair];
            sr.title = "pair " + std::to_string(cands[k].pair);
            sr.style = "lines lw 2";
            sr.x.push_back(model.pinion_roll(static_cast<int>(i)) * deg);
            sr.y.push_back(e.total_load_N > 0 ? e.positions[i].loads_N[k] / e.total_load_N : 0.0);
        }
    }
    for (auto& [n, sr] : pairs) load.series.push_back(sr);
    io::write_plot(out.file("load_sharing"), load);

    io::PlotSpec spec{"STE spectrum", "harmonic of the mesh frequency", "amplitude [um]", {}, false, false, false,
                      "set boxwidth 0.6\nset style fill solid 0.7\nset xtics 1", 900, 500};
    io::Series bars{"STE harmonics", {}, {}, "boxes"};
    for (size_t jh = 0; jh < s.harmonics_um.size(); ++jh) bars.x.push_back(jh + 1.0), bars.y.push_back(s.harmonics_um[jh].amplitude);
    spec.series.push_back(bars);
    io::write_plot(out.file("spectrum"), spec);

    const auto dir = out.commit();
    std::cout << "\nwrote " << dir.string() << "/{ste.json, ste.csv, ste_curve_points.csv, ste.svg, load_sharing.svg, spectrum.svg}\n";
    return 0;
}
}  // namespace

Command register_ste(CLI::App& app) {
    auto o = std::make_shared<SteOptions>();
    auto* sub = app.add_subcommand(
        "ste", "Static transmission error of one design (exact evaluator: FE + Hertz + LTCA). The peak-to-peak is that of "
               "the continuous curve: profile ends, relief starts, contact changes and smooth extremes between the samples "
               "are located and evaluated exactly (ste_curve_points.csv); mean and harmonics come from the samples");
    sub->add_option("config", o->config, "case file (TOML)")->required();
    sub->add_option("--relief", o->relief,
                    "relief to analyse instead of the config's: a TOML file with a [relief] table, or the "
                    "result.json of gearopt optimize for this config's gear pair (one of another pair is refused, exit 2)");
    sub->add_option("--positions", o->positions, "mesh positions over one base pitch (default: [contact] positions, 64); the samples of the mean, the harmonics and ste.csv");
    sub->add_option("--torque-Nmm", o->torque, "pinion torque instead of the config's [N mm]");
    sub->add_flag("--no-cache", o->no_cache, "recompute the FE compliance even if a cached copy exists");
    add_out_option(sub, o->out);
    return {sub, [o] { return run_ste(*o); }};
}

}  // namespace gearopt::app
