// The modification tables and the K-chart on the diameter (see the header).
#include <gearopt/io/modification_report.hpp>

#include <gearopt/io/optimize_config.hpp>

#include <algorithm>
#include <cstdio>

namespace gearopt::io {

std::string modification_csv(const design::ModificationTable& t) {
    CsvTable csv{{"point", "diameter_mm", "roll_angle_deg", "length_on_line_of_action_mm", "roll_length_mm",
                  "relief_um", "relief_min_um", "relief_max_um"},
                 {}};
    for (const auto& r : t.rows)
        csv.add({r.point, num(r.diameter_mm), num(r.roll_angle_deg), num(r.length_mm), num(r.roll_length_mm),
                 num(r.relief_um), num(r.relief_min_um), num(r.relief_max_um)});
    return csv.str();
}

namespace {
std::string printf_num(const char* format, double v) {
    char b[64];
    std::snprintf(b, sizeof b, format, v);
    return b;
}
}  // namespace

PlotSpec modification_plot(const design::ModificationTable& t, const std::string& title) {
    PlotSpec p{title,
               "relief (material removed normal to the involute) [µm]",
               "diameter [mm]",
               {},
               false,
               false,
               false,
               "",
               700,
               800};
    Series nominal{"relief", {}, {}, "lines lw 2 lc rgb '#1f77b4'"};
    Series lo{"tolerance band (" + printf_num("±%g µm", t.tolerance.mag_tol_um) +
                  printf_num(", ±%g°)", t.tolerance.roll_tol_deg),
              {},
              {},
              "lines lw 1 dt 2 lc rgb '#7f7f7f'"};
    Series hi{"", {}, {}, "lines lw 1 dt 2 lc rgb '#7f7f7f'"};
    double xmax = 0;
    for (const auto& r : t.rows) {
        nominal.x.push_back(r.relief_um), nominal.y.push_back(r.diameter_mm);
        lo.x.push_back(r.relief_min_um), lo.y.push_back(r.diameter_mm);
        hi.x.push_back(r.relief_max_um), hi.y.push_back(r.diameter_mm);
        xmax = std::max(xmax, r.relief_max_um);
    }
    p.series = {nominal, lo, hi};
    // The ISO 21771 quantities: start diameters as horizontal lines, amounts at the flank ends, lengths beside.
    std::string e;
    auto hline = [&](double d, const std::string& label, const char* colour) {
        e += "set arrow from graph 0, first " + num(d) + " to graph 1, first " + num(d) + " nohead dt 3 lc rgb '" +
             colour + "'\n";
        e += "set label " + gnuplot_double_quoted(label) + " at graph 0.02, first " + num(d) + " offset 0,0.6\n";
    };
    hline(t.d_a_mm, "d_a = " + printf_num("%.3f mm (tip)", t.d_a_mm), "#000000");
    hline(t.d_Nf_mm, "d_{Nf} = " + printf_num("%.3f mm (start of active profile)", t.d_Nf_mm), "#000000");
    const double x_text = 0.55;
    if (t.C_a_um != 0) {
        hline(t.d_Ca_mm, "d_{Ca} = " + printf_num("%.3f mm", t.d_Ca_mm), "#d62728");
        e += "set label " + gnuplot_double_quoted("C_a = " + printf_num("%.2f µm", t.C_a_um)) + " at first " +
             num(t.C_a_um) + ", first " + num(t.d_a_mm) + " offset 1,-1\n";
        e += "set label " + gnuplot_double_quoted("L_{Ca} = " + printf_num("%.3f mm", t.L_Ca_mm)) + " at graph " +
             num(x_text) + ", first " + num(0.5 * (t.d_Ca_mm + t.d_a_mm)) + "\n";
    }
    if (t.C_f_um != 0) {
        hline(t.d_Cf_mm, "d_{Cf} = " + printf_num("%.3f mm", t.d_Cf_mm), "#2ca02c");
        e += "set label " + gnuplot_double_quoted("C_f = " + printf_num("%.2f µm", t.C_f_um)) + " at first " +
             num(t.C_f_um) + ", first " + num(t.d_Nf_mm) + " offset 1,1\n";
        e += "set label " + gnuplot_double_quoted("L_{Cf} = " + printf_num("%.3f mm", t.L_Cf_mm)) + " at graph " +
             num(x_text) + ", first " + num(0.5 * (t.d_Cf_mm + t.d_Nf_mm)) + "\n";
    }
    const double pad = 0.04 * (t.d_a_mm - t.d_Nf_mm);
    e += "set yrange [" + num(t.d_Nf_mm - pad) + ":" + num(t.d_a_mm + pad) + "]\n";
    e += "set xrange [*:" + num(std::max(1.0, 1.25 * xmax)) + "]";
    p.extra = e;
    return p;
}

void write_modification_files(const OutputDir& out, const ReliefDesign& d, const PairGeometry& g,
                              const design::ToleranceModel& tolerance, const std::string& what) {
    for (int k = 0; k < 2; ++k) {
        const std::string gear = k == 0 ? "pinion" : "gear";
        const design::ModificationTable t = design::modification_table(d, g, k, tolerance);
        write_text(out.file("modification_" + gear + ".csv"), modification_csv(t));
        write_plot(out.file("modification_" + gear),
                   modification_plot(t, gear + " profile modification, " + what + " (" + to_string(d.shape) +
                                            "), relief against diameter"));
    }
}

design::ToleranceModel read_tolerance(const CaseConfig& config) {
    const OptimizeSettings s = read_optimize_settings(config);
    return s.robust ? s.robust->tolerance : design::ToleranceModel{};
}

}  // namespace gearopt::io
