// gnuplot SVG plots (see the header).
#include <gearopt/io/plot.hpp>

#include <gearopt/io/output.hpp>

#include <cstdlib>
#include <iostream>
#include <sstream>

namespace gearopt::io {

bool write_plot(const std::filesystem::path& stem, const PlotSpec& spec) {
    std::ostringstream gp;
    std::filesystem::path svg = stem;
    svg += ".svg";
    gp << "set terminal svg size " << spec.width << "," << spec.height << " dynamic enhanced font 'Helvetica,13'\n";
    gp << "set output '" << svg.filename().string() << "'\n";
    gp << "set title \"" << spec.title << "\"\nset xlabel \"" << spec.xlabel << "\"\nset ylabel \"" << spec.ylabel << "\"\n";
    gp << "set grid\nset key below\n";
    if (spec.equal_axes) gp << "set size ratio -1\n";
    if (spec.logx) gp << "set logscale x\n";
    if (spec.logy) gp << "set logscale y\n";
    gp << spec.extra << "\n";
    for (size_t k = 0; k < spec.series.size(); ++k) {
        gp << "$d" << k << " << EOD\n";
        const auto& s = spec.series[k];
        for (size_t i = 0; i < s.x.size(); ++i) {
            gp << num(s.x[i], 9) << " " << num(s.y[i], 9);
            if (!s.y_high.empty()) gp << " " << num(s.y_high[i], 9);
            gp << "\n";
        }
        gp << "EOD\n";
    }
    gp << "plot ";
    for (size_t k = 0; k < spec.series.size(); ++k)
        gp << (k ? ", " : "") << "$d" << k << (spec.series[k].y_high.empty() ? " using 1:2" : " using 1:2:3") << " with "
           << spec.series[k].style << " title \""
           << spec.series[k].title << "\"";
    gp << "\n";
    std::filesystem::path script = stem;
    script += ".gp";
    write_text(script, gp.str());
    const std::string cmd = "cd '" + script.parent_path().string() + "' && gnuplot '" + script.filename().string() +
                            "' 2>/dev/null";
    if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
        std::cerr << "gearopt: warning: gnuplot not found; kept " << script << " without rendering it\n";
        return false;
    }
    if (std::system(cmd.c_str()) != 0) {
        std::cerr << "gearopt: warning: gnuplot failed on " << script << "\n";
        return false;
    }
    return true;
}

}  // namespace gearopt::io
