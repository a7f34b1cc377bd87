// `gearopt geometry CONFIG [--relief FILE] [--out DIR]`: calculation sheet, geometry.json, profile.csv,
// kchart.csv, the manufacturing tables modification_GEAR.csv and SVG plots (tooth profiles in mesh at the
// pitch point, K-chart on the roll angle and on the diameter). The figures come from run_geometry
// (geometry/run.hpp) and design::modification_table; this file parses, calls, prints and writes.
#include "commands.hpp"
#include "common.hpp"

#include <gearopt/geometry/run.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/geometry_report.hpp>
#include <gearopt/io/html_report.hpp>
#include <gearopt/io/modification_report.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>
#include <gearopt/io/report.hpp>

#include <algorithm>
#include <iostream>

namespace gearopt::app {

namespace {
struct GeometryCommandOptions {
    std::string config;
    std::optional<std::string> relief, out;
};

int run_geometry_command(const GeometryCommandOptions& o) {
    io::Case c = io::load_case(o.config);
    if (o.relief) {
        // The design of FILE replaces the case's: its notes and warnings replace those of the case's relief.
        std::erase_if(c.geometry.notes, [](const std::string& n) { return n.rfind("relief.", 0) == 0; });
        c.relief = io::load_relief_file(*o.relief, c.geometry, o.config, &c.geometry.notes);
        replace_relief_warnings(c.geometry, c.relief);
    }
    io::OutputDir out = open_output(o.out, "geometry");
    print_warnings(c.geometry);
    const GeometrySummary s = run_geometry(c.geometry, c.relief);
    std::cout << io::calculation_sheet(s.geometry, s.relief, c.config.title);

    io::write_text(out.file("geometry.json"), io::geometry_json_text(s, o.config));
    io::write_text(out.file("profile.csv"), io::profile_csv(s));
    io::write_text(out.file("kchart.csv"), io::kchart_csv(s));
    const std::string context = io::case_context(c.config, c.config.pair.torque_Nmm);
    io::write_plot(
        out.file("kchart"),
        io::kchart_plot(s.kchart,
                        io::plot_title("K-chart (" + std::string(to_string(s.relief.shape)) + " relief)", context)));
    io::write_plot(out.file("mesh"), io::mesh_plot(s));
    io::write_modification_files(
        out, s.relief, s.geometry, io::read_tolerance(c.config),
        o.relief ? "relief of " + std::filesystem::path(*o.relief).filename().string() : std::string("case relief"));

    io::write_html_report(out.file("report.html"),
                          io::geometry_html_report(s, c.config, out.staging_path(), command_line()));

    const auto final_dir = out.commit();
    std::cout
        << "\nwrote " << final_dir.string()
        << "/{report.html, geometry.json, profile.csv, kchart.csv, mesh.svg, kchart.svg, modification_pinion.csv/.svg, "
           "modification_gear.csv/.svg}\n";
    return 0;
}
}  // namespace

Command register_geometry(CLI::App& app) {
    auto o = std::make_shared<GeometryCommandOptions>();
    auto* sub = app.add_subcommand(
        "geometry",
        "Gear geometry: calculation sheet, geometry.json, tooth profiles, K-chart, manufacturing tables of the relief");
    sub->add_option("config", o->config, "case file (TOML), e.g. configs/paper_case_a.toml")->required();
    sub->add_option(
        "--relief", o->relief,
        "relief to show instead of the config's: a TOML file with a [relief] table, or the result.json of "
        "gearopt optimize for this config's gear pair (its optimum; one of another pair is refused, exit 2)");
    add_out_option(sub, o->out);
    return {sub, [o] { return run_geometry_command(*o); }};
}

}  // namespace gearopt::app
