// STE against load on one compliance: the "Harris map" (STE peak-to-peak against torque, one line per
// design; docs/theory.md §3.4) and the per-level figures the load-range
// objective combines. The FE compliance does not depend on the load, so one MeshModel serves every level;
// only the contact (Hertz law, load sharing, contact extent) is solved again at each torque.
#pragma once

#include <gearopt/contact/ltca.hpp>
#include <gearopt/geometry/relief.hpp>

#include <optional>
#include <string_view>
#include <vector>

namespace gearopt::contact {

/// `steps` torques equally spaced from `from`·T to `to`·T (T = `design_torque_Nmm`), both ends included.
/// Requires T > 0, 0 < from ≤ to, steps ≥ 1, and from = to exactly when steps = 1. `where` and the key
/// names go into the InputError.
std::vector<double> torque_levels(double design_torque_Nmm, double from, double to, int steps, std::string_view where,
                                  std::string_view from_key = "from", std::string_view to_key = "to",
                                  std::string_view steps_key = "steps");

/// The figures of one design at one torque.
struct LoadLevel {
    double torque_Nmm = 0;
    double peak_to_peak_um = 0;          ///< of the curve (extrema located)
    double sampled_peak_to_peak_um = 0;  ///< of the N samples alone
    double mean_um = 0;
    std::optional<double> harmonic_objective_um;  ///< mean of the first seven amplitudes (absent when N < 15)
    std::vector<double> harmonics_um;             ///< amplitudes of harmonics 1..K of the mesh frequency
};

/// Evaluates `relief` at every torque of `torques` (> 0). `harmonics`: how many harmonics to report (0 for
/// none: the load-range objective needs only the peak-to-peak); at most (N − 1)/2 of the model's N
/// positions. Throws NumericalError naming `design` when a load sharing does not converge.
std::vector<LoadLevel> load_line(const MeshModel& model, const ReliefDesign& relief, const std::vector<double>& torques,
                                 int harmonics, std::string_view design);

}  // namespace gearopt::contact
