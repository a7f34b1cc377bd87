// Tooth-pair stiffness in the terms of the standards (docs/theory.md §7): the single
// pair stiffness c′ at the pitch point and the mean mesh stiffness c_γα, per unit face width
// [N/(mm µm)], from the exact model with the gear bodies down to the clamped bores, and with the body
// separated by Munro's method; beside ISO 6336-1 method B computed from the same geometry.
//
// Separating the body (Munro et al., Proc. IMechE C 215, 2001): at the pitch point one pair carries the
// load W (single contact), δ_s = c_0 W + W/(b c_t); in the middle of double contact two pairs share it,
// δ_d = c_0 W + W/(2 b c_t), with c_0 the compliance common to both — the wind-up of the bodies between
// the rims and the clamped bores, which depends on the torque, not on how many teeth carry it. So
// c_t = W/(2 b (δ_s − δ_d)) is the tooth-pair stiffness without the body, and c_0 = δ_s/W − 1/(b c_t).
// It assumes the two pairs of double contact are as stiff as the one at the pitch point; they are near tip
// and root, so softer, and each carries half the load, where the Hertz law (F ln F) is softer too: δ_d is
// larger than the assumption gives and c_t overestimates the tooth pair alone. c_0 also holds the
// foundation next to the tooth (the rim under it), which ISO's c′ counts as part of the pair: ISO's value
// lies between the two model figures.
//
// The separation needs the pitch point in single contact with one loaded pair there, and two loaded pairs on
// the path in the middle of double contact. It is a diagnostic: where it does not apply (contact ratio ≥ 2,
// the pitch point in double contact, neighbouring pairs loaded at their tip corners outside the path under a
// high load, single contact not softer than double), the model figures are left out with the reason.
#pragma once

#include <gearopt/contact/ltca.hpp>

#include <optional>
#include <string>

namespace gearopt::contact {

/// ISO 6336-1 method B for a spur pair (z_n = z, β = 0), from the geometry's z, x, α and the basic-rack
/// dedendum h_fP (= the hob addendum h_a0); the stiffnesses scaled from steel to the pair's moduli.
struct IsoStiffness {
    double q_prime = 0;         ///< minimum flexibility of a steel tooth pair [mm µm/N] (the regression)
    double modulus_factor = 1;  ///< 2 E1 E2/(E1 + E2)/206000 MPa (iso_modulus_factor; 1 for steel)
    double c_th = 0;            ///< c′_th = modulus_factor/q′ [N/(mm µm)]
    double C_B = 0;             ///< basic-rack factor, the mean of the pinion's and the gear's
    double c_th_CB = 0;         ///< c′_th C_B: the theoretical value a 2D model compares with
    double c_prime = 0;         ///< c′ = c′_th C_M C_R C_B, C_M = 0.8, C_R = 1 (solid discs)
    double c_gamma_th = 0;      ///< c′_th C_B (0.75 ε_α + 0.25)
    double c_gamma = 0;         ///< c_γα = c′ (0.75 ε_α + 0.25)
    bool within_fit = true;     ///< x1 ≥ x2: inside the range of q′'s regression
};
IsoStiffness iso6336_stiffness(const PairGeometry& g);

/// The model's stiffness at torque T (> 0) of the unmodified pair, per unit face width [N/(mm µm)].
struct ToothPairStiffness {
    double torque_Nmm = 0, load_N = 0;
    double delta_single_um = 0;       ///< STE with one pair at the pitch point
    double delta_double_um = 0;       ///< STE with the pairs in the middle of double contact (at (A+B)/2 and (D+E)/2)
    double c_prime_with_body = 0;     ///< W/(b δ_s): single pair at the pitch point, bodies to the clamped bores
    double c_prime_without_body = 0;  ///< Munro's c_t = W/(2 b (δ_s − δ_d))
    double body_compliance_um_mm_per_N = 0;  ///< c_0 b: the common (body) compliance per unit width [µm mm/N]
    double body_share = 0;                   ///< c_0 W / δ_s: the body's share of the single-pair deflection
    double c_gamma_with_body = 0;            ///< mean of W/(b Δ) over the mesh cycle (= k0/b)
    double c_gamma_without_body = 0;         ///< mean of W/(b (Δ − c_0 W)) over the mesh cycle
};

/// The model's stiffness, or why it does not apply to this pair at this load (see the top).
struct ToothPairStiffnessResult {
    std::optional<ToothPairStiffness> stiffness;
    std::string not_applicable;  ///< the reason when `stiffness` is absent, empty otherwise
};

/// Solves the unmodified pair at the pitch point, in the middle of double contact and over the cycle.
/// Throws NumericalError when a solve fails to converge, InputError for T ≤ 0.
ToothPairStiffnessResult tooth_pair_stiffness(const MeshModel& model, double torque_Nmm);

}  // namespace gearopt::contact
