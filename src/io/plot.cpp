// gnuplot SVG plots (see the header). gnuplot runs without a shell: fork, chdir to the plot's folder
// and exec with an argument vector, so no path (quotes, spaces, `;`, newlines) is ever parsed as a command.
#include <gearopt/io/plot.hpp>

#include <gearopt/io/output.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>

namespace gearopt::io {

std::string gnuplot_single_quoted(const std::string& text) {
    // In a single-quoted gnuplot string nothing is special but the quote itself, written twice. A newline
    // cannot appear inside any gnuplot string literal, so it becomes a space (titles and names only).
    std::string s = "'";
    for (char ch : text) s += ch == '\'' ? std::string("''") : ch == '\n' ? std::string(" ") : std::string(1, ch);
    return s + "'";
}

std::string gnuplot_double_quoted(const std::string& text) {
    // Double-quoted strings take backslash escapes; the enhanced-text markup (^, _, {}) is kept on purpose,
    // it is how the titles write exponents.
    std::string s = "\"";
    for (char ch : text) {
        if (ch == '"' || ch == '\\') s += '\\';
        s += ch == '\n' ? ' ' : ch;
    }
    return s + "\"";
}

namespace {

/// The gnuplot executable on PATH (the same search a shell does), or nothing.
std::optional<std::string> find_gnuplot() {
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
    std::size_t begin = 0;
    while (begin <= dirs.size()) {
        const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
        const std::string dir = end > begin ? dirs.substr(begin, end - begin) : ".";  // empty entry: the cwd
        const std::string candidate = dir + "/gnuplot";
        struct stat st {};
        if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
            return candidate;
        begin = end + 1;
    }
    return std::nullopt;
}

/// Runs `gnuplot ./SCRIPT` in `dir`; true when it exited with status 0. Between fork and exec the child
/// calls only async-signal-safe functions (the parent may have other threads).
bool run_gnuplot(const std::string& gnuplot, const std::filesystem::path& dir, const std::string& script) {
    const std::string dir_s = dir.empty() ? "." : dir.string();
    const std::string arg = "./" + script;  // never read as an option, whatever the name
    char* const argv[] = {const_cast<char*>("gnuplot"), const_cast<char*>(arg.c_str()), nullptr};
    const pid_t pid = ::fork();
    if (pid < 0) return false;
    if (pid == 0) {
        if (::chdir(dir_s.c_str()) != 0) ::_exit(126);
        const int null_fd = ::open("/dev/null", O_RDWR);
        if (null_fd >= 0) {
            ::dup2(null_fd, STDIN_FILENO);
            ::dup2(null_fd, STDERR_FILENO);  // gnuplot's warnings (as before: `2>/dev/null`)
        }
        ::execv(gnuplot.c_str(), argv);
        ::_exit(127);
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return false;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace

std::string plot_title(const std::string& what, const std::string& context) {
    return context.empty() ? what : what + "\n" + context;
}

std::vector<double> log_tics(double lo, double hi) {
    std::vector<double> tics;
    if (!(lo > 0) || !(hi >= lo) || !std::isfinite(hi)) return tics;
    const double decades = std::log10(hi / lo);
    const std::vector<double> mantissas = decades < 1.5   ? std::vector<double>{1, 1.5, 2, 3, 5, 7}
                                          : decades < 4.0 ? std::vector<double>{1, 2, 5}
                                                          : std::vector<double>{1};
    for (int e = static_cast<int>(std::floor(std::log10(lo))) - 1; e <= static_cast<int>(std::ceil(std::log10(hi)));
         ++e)
        for (double m : mantissas) {
            const double v = m * std::pow(10.0, e);
            if (v >= lo * (1 - 1e-12) && v <= hi * (1 + 1e-12)) tics.push_back(v);
        }
    if (tics.size() < 2) tics = {lo, hi};
    return tics;
}

std::vector<double> linear_tics(double lo, double hi, int count) {
    std::vector<double> tics;
    if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || count < 1) return tics;
    const double raw = (hi - lo) / count, p = std::pow(10.0, std::floor(std::log10(raw)));
    const double step = raw / p < 1.5 ? p : raw / p < 3.5 ? 2 * p : raw / p < 7.5 ? 5 * p : 10 * p;
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
        tics.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
    return tics;
}

namespace {

/// A double-quoted gnuplot string in which '\n' breaks the line (titles and tic labels).
std::string multiline(const std::string& text) {
    std::string s = "\"";
    for (char ch : text) {
        if (ch == '\n') {
            s += "\\n";
            continue;
        }
        if (ch == '"' || ch == '\\') s += '\\';
        s += ch;
    }
    return s + "\"";
}

/// "set Xtics (...)" with the given positions, each labelled by its value.
std::string tics_command(const char* axis, const std::vector<double>& tics) {
    std::string c = std::string("set ") + axis + "tics (";
    for (std::size_t i = 0; i < tics.size(); ++i)
        c += (i ? ", " : "") + multiline(num(tics[i], 6)) + " " + num(tics[i], 12);
    return c + ")\n";
}

}  // namespace

bool write_plot(const std::filesystem::path& stem, const PlotSpec& spec) {
    std::ostringstream gp;
    std::filesystem::path svg = stem;
    svg += ".svg";
    gp << "set terminal svg size " << spec.width << "," << spec.height << " dynamic enhanced font 'Helvetica,13'\n";
    gp << "set encoding utf8\n";  // µm, Ω, σ, ± as written
    gp << "set output " << gnuplot_single_quoted(svg.filename().string()) << "\n";
    gp << "set title " << multiline(spec.title) << " noenhanced\nset xlabel " << gnuplot_double_quoted(spec.xlabel)
       << "\nset ylabel " << gnuplot_double_quoted(spec.ylabel) << "\n";
    gp << "set grid\nset key below\n";
    if (spec.equal_axes) gp << "set size ratio -1\n";
    // The data range of each axis (positive values only for a log axis), for the tics of log axes and of x2.
    double xlo = HUGE_VAL, xhi = -HUGE_VAL, ylo = HUGE_VAL, yhi = -HUGE_VAL;
    for (const auto& s : spec.series)
        for (size_t i = 0; i < s.x.size(); ++i) {
            const double x = s.x[i];
            if (std::isfinite(x) && (!spec.logx || x > 0)) xlo = std::min(xlo, x), xhi = std::max(xhi, x);
            for (double y : {s.y[i], s.y_high.empty() ? s.y[i] : s.y_high[i]})
                if (std::isfinite(y) && (!spec.logy || y > 0)) ylo = std::min(ylo, y), yhi = std::max(yhi, y);
        }
    // A log axis spans its data (5 % beyond, not to the next decade) with round tics inside: a range of
    // 1.4 to 11 shows 1.5, 2, 3, 5, 7, 10, not 1 and 10 alone.
    if (spec.logx) {
        gp << "set logscale x\nset mxtics 10\n";
        if (xlo <= xhi)
            gp << tics_command("x", log_tics(xlo / 1.05, xhi * 1.05)) << "set xrange [" << num(xlo / 1.05, 9) << ":"
               << num(xhi * 1.05, 9) << "]\n";
    }
    if (spec.logy) {
        gp << "set logscale y\nset mytics 10\n";
        if (ylo <= yhi)
            gp << tics_command("y", log_tics(ylo / 1.05, yhi * 1.05)) << "set yrange [" << num(ylo / 1.05, 9) << ":"
               << num(yhi * 1.05, 9) << "]\n";
    }
    if (spec.x2.scale != 0.0 && xlo < xhi) {
        // The top axis is linked to x (x2 = scale x), its tics at round values of x2.
        const double a = spec.x2.scale;
        gp << "set link x2 via x*" << num(a, 12) << " inverse x/" << num(a, 12) << "\n";
        gp << "set x2label " << gnuplot_double_quoted(spec.x2.title) << "\nset xtics nomirror\nset x2tics (";
        const std::vector<double> t = linear_tics(std::min(a * xlo, a * xhi), std::max(a * xlo, a * xhi), 6);
        for (std::size_t i = 0; i < t.size(); ++i)
            gp << (i ? ", " : "") << multiline(spec.x2.label ? spec.x2.label(t[i]) : num(t[i], 6)) << " "
               << num(t[i], 12);
        gp << ")\n";
    }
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
    if (!(xlo <= xhi)) {
        // Nothing to draw (e.g. every run ended before the first wall time): an empty frame that says so,
        // rather than a gnuplot error and no plot.
        gp << "unset logscale\nset xrange [0:1]\nset yrange [0:1]\nunset xtics\nunset ytics\n"
           << "set label 'no data to plot' at graph 0.5, graph 0.5 center noenhanced\nplot NaN notitle\n";
    } else {
        gp << "plot ";
        for (size_t k = 0; k < spec.series.size(); ++k) {
            const Series& s = spec.series[k];
            gp << (k ? ", " : "") << "$d" << k << (s.y_high.empty() ? " using 1:2" : " using 1:2:3") << " with "
               << s.style;
            // A legend is literal text (design names and file paths hold underscores); an empty one is no entry.
            if (s.title.empty())
                gp << " notitle";
            else
                gp << " title " << gnuplot_double_quoted(s.title) << (s.enhanced ? "" : " noenhanced");
        }
        gp << "\n";
    }
    std::filesystem::path script = stem;
    script += ".gp";
    write_text(script, gp.str());
    const std::optional<std::string> gnuplot = find_gnuplot();
    if (!gnuplot) {
        std::cerr << "gearopt: warning: gnuplot not found; kept " << script << " without rendering it\n";
        return false;
    }
    if (!run_gnuplot(*gnuplot, script.parent_path(), script.filename().string())) {
        std::cerr << "gearopt: warning: gnuplot failed on " << script << "\n";
        return false;
    }
    return true;
}

}  // namespace gearopt::io
