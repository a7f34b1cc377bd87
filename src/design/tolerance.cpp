// Tolerance model (see the header).
#include <gearopt/design/tolerance.hpp>

#include <gearopt/common/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace gearopt::design {

void ToleranceModel::validate(const std::string& where) const {
    require(std::isfinite(mag_tol_um) && mag_tol_um > 0, where, "--tol-mag-um", mag_tol_um,
            "the rule: tolerance > 0 um");
    require(std::isfinite(roll_tol_deg) && roll_tol_deg > 0, where, "--tol-roll-deg", roll_tol_deg,
            "the rule: tolerance > 0 deg");
    require(within > 0 && within < 1, where, "--within", within,
            "the rule: 0 < within < 1 (fraction of gears within the tolerance)");
}

std::vector<std::string> ToleranceModel::check_against(const PairGeometry& g, double torque_Nmm,
                                                       const std::string& where, const std::string& mag_key,
                                                       const std::string& roll_key,
                                                       const std::string& within_key) const {
    constexpr double deg = 180.0 / std::numbers::pi;
    auto num = [](double v) {
        std::ostringstream s;
        s.precision(4);
        s << v;
        return s.str();
    };
    // The hard limits of a relief (geometry/relief.hpp validate_relief): half the tooth thickness at each flank
    // end, in µm; the start ranges, in degrees.
    double mag_limit = std::numeric_limits<double>::infinity(), roll_span = mag_limit;
    for (int k = 0; k < 2; ++k) {
        const GearGeometry& gg = k == 0 ? g.pinion : g.gear;
        const RollAngles& ra = k == 0 ? g.roll1 : g.roll2;
        mag_limit = std::min({mag_limit, 500.0 * gg.tip_thickness, 500.0 * gg.thickness_at(gg.radius_at_roll(ra.sap))});
        roll_span = std::min({roll_span, (ra.tip - ra.pitch) * deg, (ra.pitch - ra.sap) * deg});
    }
    const double z_ref = ToleranceModel{}.z();  // the default within = 0.9
    const std::string sigma_of = " (sigma = tol/z, z = Phi^-1((1 + within)/2) = " + num(z()) + ")";
    if (!(3 * sigma_mag_um() <= mag_limit)) {
        const bool within_culprit = 3 * mag_tol_um / z_ref <= mag_limit;
        throw input_error(where, within_culprit ? within_key : mag_key, within_culprit ? within : mag_tol_um,
                          "the rule: 3 sigma of a relief magnitude, 3 x " + num(sigma_mag_um()) + " um" + sigma_of +
                              ", must not exceed half the tooth thickness at a flank end, " + num(mag_limit) +
                              " um: such an error band removes or adds more than the tooth");
    }
    if (!(3 * sigma_roll_deg() <= roll_span)) {
        const bool within_culprit = 3 * roll_tol_deg / z_ref <= roll_span;
        throw input_error(where, within_culprit ? within_key : roll_key, within_culprit ? within : roll_tol_deg,
                          "the rule: 3 sigma of a relief start, 3 x " + num(sigma_roll_deg()) + " deg" + sigma_of +
                              ", must not exceed the smallest span of the start ranges, " + num(roll_span) +
                              " deg (operating pitch point to tip, start of active profile to pitch point)");
    }
    std::vector<std::string> w;
    const double defl = nominal_load(g, torque_Nmm).deflection_um;
    if (sigma_mag_um() > std::max(1.0, defl))
        w.push_back("tolerance: sigma of a relief magnitude " + num(sigma_mag_um()) + " um (" + mag_key + " = " +
                    num(mag_tol_um) + ", " + within_key + " = " + num(within) +
                    ") exceeds the estimated deflection of one tooth pair, " + num(defl) +
                    " um: the manufacturing error outweighs the deflection the relief is matched to");
    return w;
}

ReliefParameters ToleranceModel::sigmas() const {
    const FlankReliefParameters f{sigma_roll_deg(), sigma_mag_um(), sigma_roll_deg(), sigma_mag_um()};
    return {f, f};
}

std::vector<ReliefParameters> draw_standard_errors(std::size_t count, std::uint64_t seed, std::size_t first) {
    NormalSource source(seed);
    // The draws of the samples before `first`, skipped (far cheaper than their evaluations).
    for (std::size_t k = 0; k < first * relief_parameter_list().size(); ++k) (void)source.next();
    std::vector<ReliefParameters> out(count);
    for (ReliefParameters& e : out)
        for (const ReliefParameterInfo& q : relief_parameter_list()) q.of(e) = source.next();
    return out;
}

ReliefParameters scaled(const ReliefParameters& e, const ReliefParameters& sigma) {
    ReliefParameters out;
    for (const ReliefParameterInfo& q : relief_parameter_list()) q.of(out) = q.of(e) * q.of(sigma);
    return out;
}

namespace {
// One flank: nominal + error, then the flank ends and the overlap rule of the header.
void perturb_flank(const FlankReliefParameters& nominal, const FlankReliefParameters& error, const RollAngles& ra,
                   FlankReliefParameters& x, PerturbedParameters& p) {
    constexpr double deg = 180.0 / std::numbers::pi;
    x.tip_start_roll_deg = nominal.tip_start_roll_deg + error.tip_start_roll_deg;
    x.tip_mag_um = nominal.tip_mag_um + error.tip_mag_um;
    x.root_start_roll_deg = nominal.root_start_roll_deg + error.root_start_roll_deg;
    x.root_mag_um = nominal.root_mag_um + error.root_mag_um;
    p.negative_magnitudes += (x.tip_mag_um < 0) + (x.root_mag_um < 0);
    double& tip_start = x.tip_start_roll_deg;
    double& root_start = x.root_start_roll_deg;
    if (tip_start > ra.tip * deg) tip_start = ra.tip * deg, ++p.ends_clamped;
    if (root_start < ra.sap * deg) root_start = ra.sap * deg, ++p.ends_clamped;
    if (tip_start < root_start) {
        const double mid = 0.5 * (tip_start + root_start);
        tip_start = root_start = mid;
        ++p.overlaps_merged;
    }
}
}  // namespace

PerturbedParameters perturb(const ReliefParameters& nominal, const ReliefParameters& error, const PairGeometry& g) {
    PerturbedParameters p;
    perturb_flank(nominal.pinion, error.pinion, g.roll1, p.relief.pinion, p);
    perturb_flank(nominal.gear, error.gear, g.roll2, p.relief.gear, p);
    return p;
}

}  // namespace gearopt::design
