// Tooth-pair stiffness against ISO 6336-1 method B (see the header).
#include <gearopt/contact/stiffness.hpp>

#include <gearopt/common/error.hpp>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

namespace gearopt::contact {

IsoStiffness iso6336_stiffness(const PairGeometry& g) {
    // q′ regression of ISO 6336-1 method B (docs/theory.md §7).
    constexpr double C[9] = {0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182};
    const double z1 = g.pinion.z, z2 = g.gear.z, x1 = g.pinion.x, x2 = g.gear.x;
    IsoStiffness s;
    s.q_prime = C[0] + C[1] / z1 + C[2] / z2 + C[3] * x1 + C[4] * x1 / z1 + C[5] * x2 + C[6] * x2 / z2 +
                C[7] * x1 * x1 + C[8] * x2 * x2;
    s.modulus_factor = iso_modulus_factor(g);  // the standard's scaling from steel (docs/theory.md §7)
    s.c_th = s.modulus_factor / s.q_prime;
    auto cb = [](const GearGeometry& gg) {
        const double alpha_deg = gg.alpha * 180.0 / std::numbers::pi;
        return (1.0 + 0.5 * (1.2 - gg.h_a0 / gg.m)) * (1.0 - 0.02 * (20.0 - alpha_deg));
    };
    s.C_B = 0.5 * (cb(g.pinion) + cb(g.gear));
    s.c_th_CB = s.c_th * s.C_B;
    s.c_prime = s.c_th_CB * 0.8;
    const double f = 0.75 * g.contact_ratio + 0.25;
    s.c_gamma_th = s.c_th_CB * f;
    s.c_gamma = s.c_prime * f;
    s.within_fit = x1 >= x2;
    return s;
}

namespace {
std::string fmt(double v, int digits = 4) {
    std::ostringstream s;
    s.precision(digits);
    s << v;
    return s.str();
}

/// The unmodified pair's load sharing with pair 0 at L0, and how many contacts carry load (on the path, off it).
struct StateAt {
    double ste_mm = 0;
    int loaded_on_path = 0, loaded_off_path = 0;
};
StateAt ste_at(const MeshModel& model, double L0, double W, const char* what) {
    const ReliefDesign none = no_relief(model.geometry());
    const MeshPosition pos = model.position_at(L0, Limit::right);
    const LoadSharingResult r = model.solve(pos, none, W);
    if (r.status != LoadSharingStatus::converged || !std::isfinite(r.ste))
        throw NumericalError(std::string("tooth-pair stiffness: the load sharing ") + what +
                             " did not converge: " + r.message);
    StateAt s{r.ste, 0, 0};
    for (std::size_t i = 0; i < pos.candidates.size(); ++i)
        if (r.loads[static_cast<Eigen::Index>(i)] > 1e-9 * W)
            ++(pos.candidates[i].kind == ContactKind::on_path ? s.loaded_on_path : s.loaded_off_path);
    return s;
}
}  // namespace

ToothPairStiffnessResult tooth_pair_stiffness(const MeshModel& model, double T) {
    const PairGeometry& g = model.geometry();
    require(T > 0, "tooth-pair stiffness", "torque_Nmm", T, "the rule: torque > 0");
    ToothPairStiffnessResult out;
    if (!(g.B < g.D)) {
        out.not_applicable = "contact ratio " + fmt(g.contact_ratio) +
                             " >= 2: no single-contact zone, so no single-pair stiffness at the pitch point";
        return out;
    }
    if (!(g.C > g.B && g.C < g.D)) {
        out.not_applicable = "the operating pitch point lies in double contact (AC = " + fmt(g.C - g.A) +
                             " mm, single contact from AB = " + fmt(g.B - g.A) + " to AD = " + fmt(g.D - g.A) +
                             " mm): the single-pair stiffness at the pitch point is not defined for this pair";
        return out;
    }
    const double b = g.pinion.face_width, W = T / g.pinion.rb;
    const StateAt single = ste_at(model, g.C, W, "at the pitch point");
    const StateAt dbl = ste_at(model, 0.5 * (g.A + g.B), W, "in the middle of double contact");
    if (single.loaded_on_path != 1 || single.loaded_off_path != 0 || dbl.loaded_on_path != 2 ||
        dbl.loaded_off_path != 0) {
        out.not_applicable =
            "at T = " + fmt(T) + " N mm " + std::to_string(single.loaded_on_path + single.loaded_off_path) +
            " contacts carry load at the pitch point (" + std::to_string(single.loaded_off_path) +
            " outside the path of contact) and " + std::to_string(dbl.loaded_on_path + dbl.loaded_off_path) +
            " in the middle of double contact (" + std::to_string(dbl.loaded_off_path) +
            " outside): the single- and double-pair states of the separation do not exist at this load";
        return out;
    }
    const double ds = single.ste_mm, dd = dbl.ste_mm;
    if (!(ds > dd)) {
        out.not_applicable = "single contact (" + fmt(1e3 * ds) + " um) is not softer than double contact (" +
                             fmt(1e3 * dd) + " um) at T = " + fmt(T) + " N mm: the separation does not apply";
        return out;
    }
    ToothPairStiffness s;
    s.torque_Nmm = T;
    s.load_N = W;
    s.delta_single_um = 1e3 * ds;
    s.delta_double_um = 1e3 * dd;
    s.c_prime_with_body = 1e-3 * W / (b * ds);
    s.c_prime_without_body = 1e-3 * W / (2.0 * b * (ds - dd));
    const double c0 = ds / W - 1.0 / (b * 1e3 * s.c_prime_without_body);  // [mm/N]
    s.body_compliance_um_mm_per_N = 1e3 * c0 * b;
    s.body_share = c0 * W / ds;
    const SteEvaluation e =
        model.evaluate(no_relief(g), T, EvaluateOptions{.locate_extrema = false, .event_tolerance_mm = std::nullopt});
    if (!e.ok()) throw NumericalError("tooth-pair stiffness: the load sharing over the cycle did not converge");
    double with = 0, without = 0;
    for (int i = 0; i < e.ste_mm.size(); ++i) {
        with += W / (b * e.ste_mm[i]);
        without += W / (b * (e.ste_mm[i] - c0 * W));
    }
    s.c_gamma_with_body = 1e-3 * with / e.ste_mm.size();
    s.c_gamma_without_body = 1e-3 * without / e.ste_mm.size();
    out.stiffness = s;
    return out;
}

}  // namespace gearopt::contact
