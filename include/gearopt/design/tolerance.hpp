// Manufacturing tolerance model of the reliability analysis (paper §6): each of the 8 relief parameters
// gets an independent normal error whose σ puts the fraction `within` of the gears inside ± the
// tolerance, σ = tol / z with z = Φ⁻¹((1 + within)/2) (1 µm and 0.2° at 90 %: z = 1.6449, σ = 0.6080 µm
// and 0.1216°).
//
// Errors are drawn from one seeded Rng (common/random.hpp) in the calling thread with a Box–Muller transform written
// out here (std::normal_distribution is implementation-defined), so a seed gives the same samples on every platform and
// for every thread count.
//
// Designs, σ and errors are ReliefParameters (geometry/relief_parameters.hpp: deg, µm, by name).
// Out-of-range perturbations:
//  - A negative magnitude is excess material: kept as a negative relief, i.e. the same relief law with a
//    negative C (relief_um and the LTCA separations are linear in C and accept it).
//  - A tip relief starting beyond the tip (ξ_ts > ξ_tip) or a root relief starting below the start of
//    active profile (ξ_rs < ξ_sap) leaves nothing on the active flank: the start is set to the flank end,
//    which relief_um evaluates identically (a zero-length relief removes nothing) — recorded, not hidden.
//  - Crossing the pitch point is physical (a ground relief may start anywhere on the flank): kept. Only
//    if the tip start falls below the root start (the two ramps would overlap) do both starts move to
//    their midpoint: the unmodified band shrinks to a point where the two ramps meet.
#pragma once

#include <gearopt/common/random.hpp>
#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/relief_parameters.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace gearopt::design {

/// Tolerances of the 8 relief parameters and the fraction of gears they must hold.
struct ToleranceModel {
    double mag_tol_um = 1.0;    ///< ± tolerance of each magnitude [µm]
    double roll_tol_deg = 0.2;  ///< ± tolerance of each start roll angle [deg]
    double within = 0.9;        ///< fraction of gears within ± the tolerance, 0 < within < 1

    /// Throws InputError naming `where` unless tolerances > 0 and 0 < within < 1.
    void validate(const std::string& where) const;
    /// The tolerances against the pair (docs/theory.md §12, §14): InputError naming `where` and the key of the
    /// culprit (`within_key` when the tolerance itself would pass at within = 0.9) when 3σ of a magnitude
    /// exceeds half the tooth thickness at a flank end (the hard limit of a relief magnitude: an error band that
    /// removes or adds more than the tooth) or 3σ of a start angle exceeds the smallest span of the start ranges
    /// (pitch point to tip, start of active profile to pitch point); returns a warning when σ of a magnitude
    /// exceeds both 1 µm and the estimated deflection at `torque_Nmm` (the error outweighs the deflection the
    /// relief is matched to).
    [[nodiscard]] std::vector<std::string> check_against(const PairGeometry& g, double torque_Nmm,
                                                         const std::string& where, const std::string& mag_key,
                                                         const std::string& roll_key,
                                                         const std::string& within_key) const;
    double z() const { return normal_quantile(0.5 * (1.0 + within)); }
    double sigma_mag_um() const { return mag_tol_um / z(); }
    double sigma_roll_deg() const { return roll_tol_deg / z(); }
    /// σ of each quantity: sigma_roll_deg() for the start roll angles, sigma_mag_um() for the magnitudes.
    ReliefParameters sigmas() const;
};

/// `count` standard normal error sets, sample-major: sample k takes draws 8k..8k+7 of the seed's stream in
/// design-vector order (relief_parameter_list()), so the first samples of a larger run equal a smaller run
/// with the same seed; with `first`, samples first .. first + count - 1 (the stream skipped to draw 8 first):
/// a sample depends on the seed and its index alone, so a shard of a study draws exactly its samples.
std::vector<ReliefParameters> draw_standard_errors(std::size_t count, std::uint64_t seed, std::size_t first = 0);

/// Each quantity of `e` times the σ of the same quantity.
ReliefParameters scaled(const ReliefParameters& e, const ReliefParameters& sigma);

/// A perturbed parameter vector and what the out-of-range model changed.
struct PerturbedParameters {
    ReliefParameters relief;      ///< the perturbed design (deg, µm)
    int ends_clamped = 0;         ///< starts moved to the flank end (no relief left on the flank)
    int overlaps_merged = 0;      ///< flanks whose tip and root ramps would have overlapped
    int negative_magnitudes = 0;  ///< magnitudes below zero (excess material)
};

/// nominal + error, quantity by quantity, then the out-of-range model above with the pair's roll angles.
PerturbedParameters perturb(const ReliefParameters& nominal, const ReliefParameters& error, const PairGeometry& g);

}  // namespace gearopt::design
