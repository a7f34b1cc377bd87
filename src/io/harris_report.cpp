// Outputs of `gearopt harris` (see the header).
#include <gearopt/io/harris_report.hpp>

#include <gearopt/io/output.hpp>
#include <gearopt/io/report.hpp>

#include "json_reports.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace gearopt::io {

nlohmann::json to_json(const contact::HarrisSummary& s, const std::string& config, double total_s) {
    const PairGeometry& g = s.geometry();
    const double design_torque_Nmm = s.design_torque_Nmm;
    nlohmann::json ds = nlohmann::json::array();
    for (const auto& d : s.designs) {
        nlohmann::json t = nlohmann::json::array(), f = t, pp = t, spp = t, mean = t, ho = t, harm = t;
        for (const auto& l : d.levels) {
            t.push_back(l.torque_Nmm);
            f.push_back(l.torque_Nmm / design_torque_Nmm);
            pp.push_back(l.peak_to_peak_um);
            spp.push_back(l.sampled_peak_to_peak_um);
            mean.push_back(l.mean_um);
            if (l.harmonic_objective_um) ho.push_back(*l.harmonic_objective_um);
            harm.push_back(l.harmonics_um);
        }
        const std::size_t lo = d.min_level, hi = d.max_level;
        ds.push_back({{"name", d.name},
                      {"source", d.source},
                      {"relief", relief_json(d.relief, g)},
                      {"torque_Nmm", t},
                      {"torque_fraction", f},
                      {"peak_to_peak_um", pp},
                      {"sampled_peak_to_peak_um", spp},
                      {"mean_um", mean},
                      {"harmonics_um", harm},
                      {"min_peak_to_peak_um", d.levels[lo].peak_to_peak_um},
                      {"min_at_torque_Nmm", d.levels[lo].torque_Nmm},
                      {"max_peak_to_peak_um", d.levels[hi].peak_to_peak_um},
                      {"max_at_torque_Nmm", d.levels[hi].torque_Nmm}});
        if (!ho.empty()) ds.back()["harmonic_objective_um"] = ho;  // left out when N < 15 cannot resolve it
    }
    return {{"design_torque_Nmm", design_torque_Nmm},
            {"geometry", geometry_json(g)},
            {"designs", ds},
            {"config", absolute_path(config)},
            {"warnings", g.warnings},
            {"positions", s.positions},
            {"timing",
             {{"compliance_s", s.compliance_s},
              {"compliance_cached", s.compliance_cached},
              {"contact_solves_s", s.contact_solves_s},
              {"total_s", total_s}}}};
}

std::string harris_json_text(const contact::HarrisSummary& s, const std::string& config, double total_s) {
    return to_json(s, config, total_s).dump(2) + "\n";
}

std::string harris_csv(const contact::HarrisSummary& s) {
    const auto& designs = s.designs;
    const double design_torque_Nmm = s.design_torque_Nmm;
    CsvTable t;
    t.header = {"design",  "torque_Nmm",           "torque_fraction", "peak_to_peak_um", "sampled_peak_to_peak_um",
                "mean_um", "harmonic_objective_um"};
    size_t nh = 0;
    for (const auto& d : designs)
        for (const auto& l : d.levels) nh = std::max(nh, l.harmonics_um.size());
    for (size_t j = 1; j <= nh; ++j) t.header.push_back("harmonic_" + std::to_string(j) + "_um");
    for (const auto& d : designs)
        for (const auto& l : d.levels) {
            std::vector<std::string> row{d.name,
                                         num(l.torque_Nmm),
                                         num(l.torque_Nmm / design_torque_Nmm),
                                         num(l.peak_to_peak_um),
                                         num(l.sampled_peak_to_peak_um),
                                         num(l.mean_um),
                                         l.harmonic_objective_um ? num(*l.harmonic_objective_um) : ""};
            for (size_t j = 0; j < nh; ++j) row.push_back(j < l.harmonics_um.size() ? num(l.harmonics_um[j]) : "");
            t.add(row);
        }
    return t.str();
}

PlotSpec harris_plot(const contact::HarrisSummary& summary, const std::string& context) {
    const auto& designs = summary.designs;
    const double design_torque_Nmm = summary.design_torque_Nmm;
    PlotSpec p{plot_title("Harris map: STE peak-to-peak against load", context),
               "pinion torque [N·m]",
               "STE peak-to-peak (of the curve) [µm]",
               {},
               false,
               false,
               false,
               "",
               900,
               550};
    const std::string x = num(1e-3 * design_torque_Nmm, 8);
    p.extra = "set yrange [0:*]\nset arrow from " + x + ", graph 0 to " + x +
              ", graph 1 nohead dt 2 lw 1.5 lc rgb 'gray40'\n" + "set label 'design torque " +
              num(1e-3 * design_torque_Nmm, 6) + " N·m' at " + x + ", graph 0.95 left offset 0.5,0 noenhanced";
    static const char* colours[] = {"#7f7f7f", "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};
    for (std::size_t k = 0; k < designs.size(); ++k) {
        const auto& d = designs[k];
        Series s{d.name, {}, {}, "linespoints lw 2 pt 7 ps 0.7 lc rgb '" + std::string(colours[k % 7]) + "'"};
        for (const auto& l : d.levels) s.x.push_back(1e-3 * l.torque_Nmm), s.y.push_back(l.peak_to_peak_um);
        p.series.push_back(std::move(s));
    }
    return p;
}

std::string harris_table(const contact::HarrisSummary& s) {
    const auto& designs = s.designs;
    const double design_torque_Nmm = s.design_torque_Nmm;
    std::ostringstream o;
    char b[256];
    o << "gearopt harris: STE peak-to-peak (of the curve) against load [um]; design torque "
      << num(1e-3 * design_torque_Nmm, 6) << " N m\n\n";
    std::snprintf(b, sizeof b, "  %10s %8s", "torque N m", "x design");
    o << b;
    for (size_t k = 0; k < designs.size(); ++k) {
        std::snprintf(b, sizeof b, " %12s", k == 0 ? "unmodified" : ("design " + std::to_string(k)).c_str());
        o << b;
    }
    o << "\n";
    for (size_t i = 0; i < designs.front().levels.size(); ++i) {
        const double T = designs.front().levels[i].torque_Nmm;
        std::snprintf(b, sizeof b, "  %10.2f %8.3f", 1e-3 * T, T / design_torque_Nmm);
        o << b;
        for (const auto& d : designs) {
            std::snprintf(b, sizeof b, " %12.4f", d.levels[i].peak_to_peak_um);
            o << b;
        }
        o << "\n";
    }
    o << "\n";
    for (size_t k = 0; k < designs.size(); ++k) {
        const auto& d = designs[k];
        const std::size_t lo = d.min_level, hi = d.max_level;
        std::snprintf(b, sizeof b, "  %-12s min %.4f um at %.2f N m (%.3f x design), max %.4f um at %.2f N m  [%s]\n",
                      k == 0 ? "unmodified" : ("design " + std::to_string(k)).c_str(), d.levels[lo].peak_to_peak_um,
                      1e-3 * d.levels[lo].torque_Nmm, d.levels[lo].torque_Nmm / design_torque_Nmm,
                      d.levels[hi].peak_to_peak_um, 1e-3 * d.levels[hi].torque_Nmm, d.source.c_str());
        o << b;
    }
    return o.str();
}

}  // namespace gearopt::io
