// The dynamic check of `gearopt dynamics` (paper §2 and §5, Figs. 5–8): the [dynamics] settings of a
// case, the 1-DOF model data of a design from the exact evaluator's mesh stiffness (k = W/STE, eq. 6),
// and the serialisation of its amplitude–frequency sweeps — dynamics.json (contract "dynamics"),
// sweep.csv, the plots and the printed summary (dynamics.json: dynamics_json in src/io/json_reports.hpp).
//
// [dynamics] keys (all optional):
//   samples      = 15      mesh positions of the STE evaluation per mesh cycle, i.e. DFT samples of k(t)
//                          (paper: n = 15; more samples oversample the stiffness and avoid aliasing)
//   harmonics    = 7       harmonics of k(t) kept in eqs. 8–11 (paper: N = 7); at most (samples − 1)/2,
//                          and by default min(7, (samples − 1)/2)
//   lambda_per_m = 1e8     smoothing parameter λ of the backlash functions, eq. 5 [1/m]
//   from = 0.3, to = 2.5   range of the frequency ratio Ω = ω_m/ω_n swept
//   steps        = 300     frequency steps: the sweep visits steps + 1 equally spaced ratios
//   direction    = "backward" | "forward" | "both"
#pragma once

#include <gearopt/dynamics/sweep.hpp>
#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/relief.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/plot.hpp>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

namespace gearopt::io {

/// Settings of the dynamic check (defaults as the paper; see the top of this file).
struct DynamicsSettings {
    int samples = 15;
    int harmonics = 0;  ///< 0 = min(7, (samples − 1)/2)
    double lambda_per_m = 1e8;
    double from = 0.3, to = 2.5;
    int steps = 300;
    dyn::SweepDirection direction = dyn::SweepDirection::backward;

    [[nodiscard]] int kept_harmonics() const { return harmonics > 0 ? harmonics : std::min(7, (samples - 1) / 2); }
    [[nodiscard]] dyn::SweepOptions sweep_options() const;
};

/// Parses "backward", "forward" or "both"; InputError naming `where` and `key` otherwise.
dyn::SweepDirection parse_sweep_direction(const std::string& text, const std::string& where, const std::string& key);

/// Reads the [dynamics] section of a case (defaults for what is absent; unknown keys are errors).
DynamicsSettings read_dynamics_settings(const CaseConfig& config);

/// Checks every setting and their combinations (from < to, harmonics ≤ (samples − 1)/2). `where`
/// names the source and `key(name)` the spelling of a setting there ("dynamics.steps" or "--steps").
void validate_dynamics_settings(const DynamicsSettings& s, const std::string& where,
                                const std::function<std::string(const std::string&)>& key);

/// The model data of eqs. 1–11 for one design: the pair's base radii, inertias, torque, damping, 2b and
/// back-side phase (PairGeometry::backside_phase, the [pair] override folded in) with the given mesh
/// stiffness samples [N/m] over one mesh cycle.
dyn::GearPairData gear_pair_data(const PairGeometry& g, const PairInput& pair,
                                 std::vector<double> stiffness_N_per_m, const DynamicsSettings& s);

/// One design through the dynamic check.
struct DesignDynamics {
    std::string name;                       ///< "baseline" or "compare"
    std::string source;                     ///< where its relief came from
    ReliefDesign relief;
    double ste_peak_to_peak_um = 0;         ///< of the `samples`-position STE
    std::vector<double> stiffness_N_per_m;  ///< #samples k = W/STE
    dyn::GearDynamicModel model;
    std::vector<dyn::Sweep> sweeps;         ///< one per direction (backward first)
};

/// sweep.csv: one row per design, direction and frequency; units in the column names.
std::string dynamics_csv(const std::vector<DesignDynamics>& designs);

/// The printed summary: per design the model figures and, per sweep, where period doubling, contact
/// loss, back-side impacts and the largest amplitudes occur.
std::string dynamics_summary(const std::vector<DesignDynamics>& designs, const DynamicsSettings& s);

/// Amplitude–frequency diagram: max and min of x̄ = x/b against Ω for every design and sweep on the
/// same axes, period ≥ 2 points marked, contact-loss regions shaded.
PlotSpec amplitude_frequency_plot(const std::vector<DesignDynamics>& designs);
/// Mesh stiffness over one mesh cycle: the samples and the truncated Fourier series of each design.
PlotSpec mesh_stiffness_plot(const std::vector<DesignDynamics>& designs);
/// Spectrum of the mesh stiffness: k_j/k0 of each design.
PlotSpec stiffness_spectrum_plot(const std::vector<DesignDynamics>& designs);

}  // namespace gearopt::io
