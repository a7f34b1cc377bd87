// The dynamic check of `gearopt dynamics` (paper §2 and §5, Figs. 5–8) on the io side: the [dynamics]
// settings of a case (keys and defaults in dynamics/run.hpp) and the serialisation of its summary —
// dynamics.json (contract "dynamics"), sweep.csv, the plots and the printed report. The JSON is built by
// to_json in src/io/json_reports.hpp (nlohmann stays out of public headers) and handed out as text.
#pragma once

#include <gearopt/dynamics/run.hpp>
#include <gearopt/dynamics/sweep.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/html_report.hpp>
#include <gearopt/io/plot.hpp>

#include <string>

namespace gearopt::io {

/// Parses "backward", "forward" or "both"; InputError naming `where` and `key` otherwise.
dyn::SweepDirection parse_sweep_direction(const std::string& text, const std::string& where, const std::string& key);

/// Reads the [dynamics] section of a case (defaults for what is absent; unknown keys are errors), validated.
dyn::DynamicsOptions read_dynamics_settings(const CaseConfig& config, Problems* problems = nullptr);

/// dynamics.json as written: the settings, per design the model figures and the stiffness, every sweep and
/// the ranges found; `config` (the case file read), the geometry's warnings and the timing (`total_s`: the
/// command's wall time).
std::string dynamics_json_text(const dyn::DynamicsSummary& s, const std::string& config, double total_s);

/// sweep.csv: one row per design, direction and frequency; units in the column names.
std::string dynamics_csv(const dyn::DynamicsSummary& s);

/// The printed report: per design the model figures and, per sweep, where period doubling, contact
/// loss, back-side impacts and the largest amplitudes occur.
std::string dynamics_report(const dyn::DynamicsSummary& s);

/// Amplitude–frequency diagram: max and min of x̄ = x/b against Ω for every design and sweep on the
/// same axes, period ≥ 2 points marked, contact-loss regions shaded.
/// The top axis gives the pinion speed and the mesh frequency of the first design (speed_axis).
PlotSpec amplitude_frequency_plot(const dyn::DynamicsSummary& s, const std::string& context = "");
/// Omega of the first design as pinion speed [rpm] and mesh frequency [Hz]: f = Omega omega_n / 2 pi,
/// n1 = 60 f / z1.
SecondaryAxis speed_axis(const dyn::DynamicsSummary& s);
/// Mesh stiffness over one mesh cycle: the samples and the truncated Fourier series of each design.
PlotSpec mesh_stiffness_plot(const dyn::DynamicsSummary& s, const std::string& context = "");
/// Spectrum of the mesh stiffness: k_j/k0 of each design.
PlotSpec stiffness_spectrum_plot(const dyn::DynamicsSummary& s, const std::string& context = "");

/// The dynamic-check section (the plots of `gearopt dynamics` in `dir` and the tables); also part of the
/// optimize report.
std::vector<HtmlSection> dynamics_html_sections(const dyn::DynamicsSummary& s, const std::filesystem::path& dir);
/// report.html of `gearopt dynamics`.
HtmlReport dynamics_html_report(const dyn::DynamicsSummary& s, const CaseConfig& config,
                                const std::filesystem::path& dir, const std::string& command_line);

}  // namespace gearopt::io
