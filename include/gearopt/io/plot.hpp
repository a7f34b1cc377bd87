// SVG plots drawn by gnuplot (Debian's gnuplot-nox). Each plot is a gnuplot script with its data inline,
// kept beside the SVG so a user can restyle it. Without gnuplot the script is kept and a warning printed.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace gearopt::io {

struct Series {
    std::string title;  ///< the legend entry, taken literally (a design name or a file path: `_` stays `_`)
    std::vector<double> x, y;
    std::string style = "lines";      ///< gnuplot "with" clause: lines, points, linespoints, boxes, ...
    std::vector<double> y_high = {};  ///< optional upper edge of a band (style "filledcurves ..."); y is the lower
    bool enhanced = false;            ///< read the title as enhanced text (^ superscript, _ subscript) instead
};

/// A secondary x axis along the top: x2 = scale * x, with tics at round values of x2 labelled by `label`.
/// The dynamics plots use it for the pinion speed and the mesh frequency beside Omega.
struct SecondaryAxis {
    std::string title;
    double scale = 0.0;  ///< 0: no secondary axis
    /// The tic label of an x2 value (empty: the value itself); a '\n' in it makes a two-line label.
    std::function<std::string(double)> label = {};
};

struct PlotSpec {
    std::string title, xlabel, ylabel;
    std::vector<Series> series;
    bool equal_axes = false;          ///< same scale on x and y (tooth profiles)
    bool logx = false, logy = false;  ///< log axes get tics at 1, 2, 5 (and 3, 7 on a short range) per decade
    std::string extra;                ///< extra gnuplot commands (ranges, arrows, labels)
    int width = 900, height = 600;
    SecondaryAxis x2 = {};
};

/// A plot title: what it shows, and on a second line the case and load it belongs to (`context`, e.g.
/// io::case_context; nothing when empty). Titles are literal text, as legends are.
std::string plot_title(const std::string& what, const std::string& context);

/// Tic positions of a log axis over [lo, hi] (lo > 0): 1, 2, 5 times the powers of ten, with 3 and 7 too
/// when the range spans less than about a decade and a half, the powers of ten alone beyond 4 decades; always
/// at least two tics inside the range (the ends themselves when nothing round falls inside).
std::vector<double> log_tics(double lo, double hi);

/// Round tic positions of a linear axis over [lo, hi]: steps of 1, 2 or 5 times a power of ten, about
/// `count` of them.
std::vector<double> linear_tics(double lo, double hi, int count = 6);

/// `text` as a gnuplot string literal: single-quoted (taken literally; for file names, tic labels) or
/// double-quoted (backslash escapes, used for titles). Newlines become spaces.
std::string gnuplot_single_quoted(const std::string& text);
std::string gnuplot_double_quoted(const std::string& text);

/// Writes `stem`.gp and renders `stem`.svg (gnuplot runs in the folder of `stem`, without a shell, so any
/// path works). Returns false (with a warning on stderr) if gnuplot is absent
/// or failed.
bool write_plot(const std::filesystem::path& stem, const PlotSpec& spec);

}  // namespace gearopt::io
