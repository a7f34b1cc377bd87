// `gearopt geometry CONFIG [--out DIR]`: calculation sheet, geometry.json, profile.csv, kchart.csv and
// SVG plots (tooth profiles in mesh at the pitch point, K-chart).
#include "commands.hpp"
#include "common.hpp"

#include <gearopt/geometry/profile.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>
#include <gearopt/io/report.hpp>
#include "io/json_reports.hpp"  // private: the JSON builders (nlohmann)

#include <cmath>
#include <iostream>
#include <numbers>

namespace gearopt::app {

namespace {
struct GeometryOptions {
    std::string config;
    std::optional<std::string> out;
};

/// Profile points of tooth `k` of gear `gi`, placed in the global frame with the pinion centre at the
/// origin, the gear centre at (0, a_w) and the right pinion flank touching the gear at the pitch point.
io::Series placed_tooth(const PairGeometry& g, int gi, const std::vector<ProfilePoint>& pts, int k, const std::string& title) {
    const GearGeometry& gear = gi == 0 ? g.pinion : g.gear;
    const double rw = gi == 0 ? g.r_w1 : g.r_w2;
    const double theta = gear.involute_half_angle(rw) + k * gear.angular_pitch();
    io::Series s{title, {}, {}, "lines"};
    for (const auto& p : pts) {
        const double x = p.x_mm * std::cos(theta) - p.y_mm * std::sin(theta);
        const double y = p.x_mm * std::sin(theta) + p.y_mm * std::cos(theta);
        s.x.push_back(gi == 0 ? x : -x);
        s.y.push_back(gi == 0 ? y : g.a_w - y);
    }
    return s;
}

int run_geometry(const GeometryOptions& o) {
    const io::Case c = io::load_case(o.config);
    const PairGeometry& g = c.geometry;
    io::OutputDir out = open_output(o.out, "geometry");
    print_warnings(g);
    std::cout << io::calculation_sheet(g, c.relief, c.config.title);

    nlohmann::json j = io::geometry_json(g);
    j["config"] = o.config;
    j["relief"] = io::relief_json(c.relief, g);
    io::write_text(out.file("geometry.json"), j.dump(2) + "\n");

    io::CsvTable profile{{"gear", "side", "segment", "x_mm", "y_mm", "roll_angle_deg", "relief_um"}, {}};
    std::vector<ProfilePoint> pts[2];
    for (int gi = 0; gi < 2; ++gi) {
        pts[gi] = generate_tooth_profile(g, gi, c.relief);
        for (const auto& p : pts[gi])
            profile.add({gi == 0 ? "pinion" : "gear", p.side < 0 ? "left" : "right", p.segment, io::num(p.x_mm),
                         io::num(p.y_mm), io::num(p.roll_deg), io::num(p.relief_um)});
    }
    io::write_text(out.file("profile.csv"), profile.str());

    io::CsvTable kc{{"gear", "roll_angle_deg", "diameter_mm", "relief_um"}, {}};
    const std::vector<KChartPoint> kpoints = kchart(c.relief, g);
    for (const auto& p : kpoints)
        kc.add({p.gear_index == 0 ? "pinion" : "gear", io::num(p.roll_deg), io::num(p.diameter_mm), io::num(p.relief_um)});
    io::write_text(out.file("kchart.csv"), kc.str());
    io::write_plot(out.file("kchart"), kchart_plot(kpoints, "K-chart (" + std::string(to_string(c.relief.shape)) + " relief)"));

    io::PlotSpec mesh{"Tooth profiles in mesh at the operating pitch point", "x [mm]", "y [mm]", {}, true, false,
                      false, "", 900, 800};
    for (int k = -1; k <= 1; ++k) {
        mesh.series.push_back(placed_tooth(g, 0, pts[0], k, k == 0 ? "pinion" : ""));
        mesh.series.push_back(placed_tooth(g, 1, pts[1], -k, k == 0 ? "gear" : ""));
    }
    mesh.series[0].style = mesh.series[2].style = mesh.series[4].style = "lines lc rgb '#1f77b4' lw 1.5";
    mesh.series[1].style = mesh.series[3].style = mesh.series[5].style = "lines lc rgb '#d62728' lw 1.5";
    const double ymin = g.r_w1 - 1.6 * g.pinion.m * 2.5, ymax = g.r_w1 + 1.6 * g.pinion.m * 2.5;
    mesh.extra = "set xrange [" + io::num(-(ymax - ymin) / 2) + ":" + io::num((ymax - ymin) / 2) + "]\nset yrange [" +
                 io::num(ymin) + ":" + io::num(ymax) + "]\nset label 'P' at 0.3," + io::num(g.r_w1) +
                 "\nset object circle at 0," + io::num(g.r_w1) + " size 0.15 fc rgb 'black' fs solid";
    io::write_plot(out.file("mesh"), mesh);

    const auto final_dir = out.commit();
    std::cout << "\nwrote " << final_dir.string() << "/{geometry.json, profile.csv, kchart.csv, mesh.svg, kchart.svg}\n";
    return 0;
}
}  // namespace

Command register_geometry(CLI::App& app) {
    auto o = std::make_shared<GeometryOptions>();
    auto* sub = app.add_subcommand("geometry", "Gear geometry: calculation sheet, geometry.json, tooth profiles, K-chart");
    sub->add_option("config", o->config, "case file (TOML), e.g. configs/paper_case_a.toml")->required();
    add_out_option(sub, o->out);
    return {sub, [o] { return run_geometry(*o); }};
}

}  // namespace gearopt::app
