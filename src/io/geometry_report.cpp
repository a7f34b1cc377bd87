// Outputs of `gearopt geometry` (see the header): geometry.json, profile.csv, kchart.csv and the plots.
#include <gearopt/io/geometry_report.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gearopt/common/units.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/report.hpp>
#include <map>
#include <numbers>
#include <sstream>
#include "json_reports.hpp"

namespace gearopt::io {

nlohmann::json to_json(const GeometrySummary& s, const std::string& config) {
    nlohmann::json j = geometry_json(s.geometry);
    j["config"] = absolute_path(config);
    j["relief"] = relief_json(s.relief, s.geometry);
    j["notes"] = s.geometry.notes;
    return j;
}

std::string geometry_json_text(const GeometrySummary& s, const std::string& config) {
    return to_json(s, config).dump(2) + "\n";
}

std::string profile_csv(const GeometrySummary& s) {
    CsvTable t{{"gear", "side", "segment", "x_mm", "y_mm", "roll_angle_deg", "relief_um"}, {}};
    for (int gi = 0; gi < 2; ++gi)
        for (const auto& p : s.profile[gi])
            t.add({gi == 0 ? "pinion" : "gear", p.side < 0 ? "left" : "right", p.segment, num(p.x_mm), num(p.y_mm),
                   num(p.roll_deg), num(p.relief_um)});
    return t.str();
}

std::string kchart_csv(const GeometrySummary& s) {
    CsvTable t{{"gear", "roll_angle_deg", "diameter_mm", "relief_um"}, {}};
    for (const auto& p : s.kchart)
        t.add({p.gear_index == 0 ? "pinion" : "gear", num(p.roll_deg), num(p.diameter_mm), num(p.relief_um)});
    return t.str();
}

PlotSpec kchart_plot(const std::vector<KChartPoint>& points, std::string title) {
    PlotSpec k{std::move(title),
               "roll angle [deg]",
               "deviation from the involute [µm]",
               {},
               false,
               false,
               false,
               "",
               900,
               500};
    // The gear first, dashed, and the pinion drawn over it: where both coincide (often at zero) both show.
    k.series = {{"gear", {}, {}, "lines lw 3 dt 2 lc rgb '#d62728'"},
                {"pinion", {}, {}, "lines lw 2 lc rgb '#1f77b4'"}};
    for (const auto& p : points) {
        Series& s = k.series[p.gear_index == 0 ? 1 : 0];
        s.x.push_back(p.roll_deg), s.y.push_back(-p.relief_um);
    }
    return k;
}

PlotSpec mesh_plot(const GeometrySummary& s) {
    const PairGeometry& g = s.geometry;
    PlotSpec mesh{"Tooth profiles in mesh at the operating pitch point",
                  "x [mm]",
                  "y [mm]",
                  {},
                  true,
                  false,
                  false,
                  "",
                  900,
                  800};
    for (const PlacedTooth& t : s.mesh) {
        const bool pinion = t.gear_index == 0;
        mesh.series.push_back({t.tooth == 0 ? (pinion ? "pinion" : "gear") : "", t.x_mm, t.y_mm,
                               pinion ? "lines lc rgb '#1f77b4' lw 1.5" : "lines lc rgb '#d62728' lw 1.5"});
    }
    const double ymin = g.r_w1 - 1.6 * g.pinion.m * 2.5, ymax = g.r_w1 + 1.6 * g.pinion.m * 2.5;
    mesh.extra = "set xrange [" + num(-(ymax - ymin) / 2) + ":" + num((ymax - ymin) / 2) + "]\nset yrange [" +
                 num(ymin) + ":" + num(ymax) + "]\nset label 'P' at 0.3," + num(g.r_w1) + "\nset object circle at 0," +
                 num(g.r_w1) + " size 0.15 fc rgb 'black' fs solid";
    return mesh;
}

}  // namespace gearopt::io
