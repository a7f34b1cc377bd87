// Loaded tooth contact analysis over a mesh cycle (see the header).
#include <gearopt/contact/ltca.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/geometry/profile.hpp>

#include <chrono>
#include <dlfcn.h>
#include <cmath>
#include <exception>
#include <thread>
#include <numbers>
#include <optional>

namespace gearopt::contact {

namespace {
constexpr double pi = std::numbers::pi;

/// Clockwise rotation by ψ (tooth frame → global for the pinion).
Eigen::Vector2d rot_cw(const Eigen::Vector2d& v, double psi) {
    return {v.x() * std::cos(psi) + v.y() * std::sin(psi), -v.x() * std::sin(psi) + v.y() * std::cos(psi)};
}
double polar_angle(const Eigen::Vector2d& p) { return std::atan2(p.x(), p.y()); }
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Signed gap from an external point (tooth frame) to the right-hand involute along its normal, and the
/// roll angle of the foot point. Closed form: the normal through the point is tangent to the base circle
/// at the polar angle β = ψ(X) − acos(r_b/|X|); the foot point has roll t = ψ0 − β.
struct FlankFoot {
    double gap = 0;   ///< > 0 outside the material [mm]
    double roll = 0;  ///< ξ of the foot point
    Eigen::Vector2d normal{0, 0};  ///< outward unit normal at the foot point (tooth frame)
};
std::optional<FlankFoot> flank_foot(const GearGeometry& g, const Eigen::Vector2d& X) {
    const double R = X.norm();
    if (R <= g.rb) return std::nullopt;
    const double psi0 = g.s / (2 * g.r) + involute_function(g.alpha);
    const double beta = polar_angle(X) - std::acos(g.rb / R);
    const double t = psi0 - beta;
    if (t <= 0) return std::nullopt;
    const Eigen::Vector2d n(std::cos(beta), -std::sin(beta));
    return FlankFoot{X.dot(n) - g.rb * t, t, n};
}

/// One body's share of the coupling between contact a (read) and contact b (loaded) on teeth k apart:
/// flank or tip-corner points of that body; zero beyond the modelled neighbours.
double body_compliance(const fem::FlankCompliance& C, int k, bool tip_a, bool tip_b, double xi_a, double xi_b,
                       const Eigen::Vector2d& d_a, const Eigen::Vector2d& d_b) {
    if (std::abs(k) > C.max_offset) return 0.0;
    if (!tip_a && !tip_b) return C.normal(k, xi_a, xi_b);
    if (!tip_a) return C.flank_per_tip(k, xi_a, d_b);
    if (!tip_b) return C.tip_per_flank(k, d_a, xi_b);
    return C.tip_per_tip(k, d_a, d_b);
}

/// Clockwise angle of the pinion tooth whose right involute passes through the line-of-action point at L.
struct Placement {
    double psi1 = 0, psi2 = 0;
    Eigen::Vector2d X{0, 0};
};
}  // namespace

const char* to_string(ContactKind k) {
    switch (k) {
        case ContactKind::on_path: return "on_path";
        case ContactKind::pinion_tip: return "pinion_tip";
        case ContactKind::gear_tip: return "gear_tip";
    }
    return "?";
}

void ContactSettings::validate(const std::string& where) const {
    require(positions >= 8 && positions <= 4096, where, "contact.positions", positions, "the rule: 8 <= positions <= 4096");
    require(tip_edge_radius_mm > 0 && tip_edge_radius_mm <= 5, where, "contact.tip_edge_radius_mm", tip_edge_radius_mm,
            "the rule: 0 < radius <= 5 mm");
    require(max_rigid_gap_mm > 0 && max_rigid_gap_mm <= 5, where, "contact.max_rigid_gap_mm", max_rigid_gap_mm,
            "the rule: 0 < gap <= 5 mm");
}

MeshModel::MeshModel(const PairGeometry& g, fem::FlankCompliance pinion, fem::FlankCompliance gear,
                     const ContactSettings& settings)
    : geometry_(g), c1_(std::move(pinion)), c2_(std::move(gear)), settings_(settings) {
    settings.validate("contact settings");
    const GearGeometry& g1 = g.pinion;
    const GearGeometry& g2 = g.gear;
    const double rb1 = g1.rb, rb2 = g2.rb;
    const Eigen::Vector2d u(std::cos(g.alpha_w), std::sin(g.alpha_w));
    const Eigen::Vector2d T1 = rb1 * Eigen::Vector2d(-std::sin(g.alpha_w), std::cos(g.alpha_w));
    const Eigen::Vector2d O2(0, g.a_w);
    const double b = std::min(g1.face_width, g2.face_width);
    const double xi_tip1 = g1.roll_angle(g1.ra), xi_tip2 = g2.roll_angle(g2.ra);

    auto place = [&](double L) -> std::optional<Placement> {
        if (L <= 1e-9 || g.T1T2 - L <= 1e-9) return std::nullopt;
        Placement p;
        p.X = T1 + L * u;
        p.psi1 = polar_angle(p.X) - g1.involute_half_angle(p.X.norm());
        const Eigen::Vector2d Y = O2 - p.X;
        p.psi2 = polar_angle(Y) - g2.involute_half_angle(Y.norm());
        return p;
    };
    auto hertz = [&](double rho1, double rho2) {
        return HertzContact{b, {g1.E, g1.nu, rho1, c1_.depth}, {g2.E, g2.nu, rho2, c2_.depth}};
    };

    const int N = settings.positions;
    positions_.resize(N);
    for (int i = 0; i < N; ++i) {
        MeshPosition& mp = positions_[i];
        mp.L0 = g.A + g.p_b * i / N;
        for (int n = -2; n <= 3; ++n) {
            const double L = mp.L0 + n * g.p_b;
            const auto pl = place(L);
            if (!pl) continue;
            Candidate c;
            c.pair = n;
            c.L = L;
            if (L >= g.A - 1e-12 && L <= g.E + 1e-12) {
                c.kind = ContactKind::on_path;
                c.xi1 = L / rb1;
                c.xi2 = (g.T1T2 - L) / rb2;
                c.point = pl->X;
                c.hertz = hertz(L, g.T1T2 - L);
            } else if (L > g.E) {
                // Recess: the pinion tip corner against the gear flank.
                c.kind = ContactKind::pinion_tip;
                const Eigen::Vector2d Xc = rot_cw(g1.involute_point(g1.ra), pl->psi1);
                const Eigen::Vector2d Xg = rot_cw(-(Xc - O2), -pl->psi2);  // gear tooth frame: p_g = O2 − R(ψ2) p
                const auto foot = flank_foot(g2, Xg);
                if (!foot || !c2_.covers(foot->roll)) continue;
                c.rigid_gap = foot->gap;
                c.xi1 = xi_tip1;
                c.xi2 = foot->roll;
                const Eigen::Vector2d N2 = -rot_cw(foot->normal, pl->psi2);  // gear outward normal, global
                c.c = cross(Xc, N2) / rb1;
                c.d1 = rot_cw(N2, -pl->psi1);                 // force on the pinion tip (pinion tooth frame)
                const Eigen::Vector2d n1tip = rot_cw(involute_normal(g1, g1.ra), pl->psi1);
                c.tip_relief_factor = -n1tip.dot(N2);
                c.point = Xc;
                c.hertz = hertz(settings.tip_edge_radius_mm, rb2 * foot->roll);
            } else {
                // Approach: the gear tip corner against the pinion flank.
                c.kind = ContactKind::gear_tip;
                const Eigen::Vector2d Xg = O2 - rot_cw(g2.involute_point(g2.ra), pl->psi2);  // global
                const auto foot = flank_foot(g1, rot_cw(Xg, -pl->psi1));
                if (!foot || !c1_.covers(foot->roll)) continue;
                c.rigid_gap = foot->gap;
                c.xi1 = foot->roll;
                c.xi2 = xi_tip2;
                const Eigen::Vector2d n1 = rot_cw(foot->normal, pl->psi1);  // pinion outward normal, global
                const Eigen::Vector2d Q1 = rot_cw(g1.involute_point(g1.radius_at_roll(foot->roll)), pl->psi1);
                c.c = cross(Q1, -n1) / rb1;
                c.d2 = rot_cw(-n1, -pl->psi2);  // force +n1 on the gear tip, in its tooth frame (v_t = −R(ψ2)ᵀ v)
                const Eigen::Vector2d n2tip = -rot_cw(involute_normal(g2, g2.ra), pl->psi2);
                c.tip_relief_factor = -n2tip.dot(n1);
                c.point = Xg;
                c.hertz = hertz(rb1 * foot->roll, settings.tip_edge_radius_mm);
            }
            if (c.rigid_gap > settings.max_rigid_gap_mm) continue;
            if (!(c.c > 0)) throw NumericalError("LTCA: non-positive moment arm at L = " + std::to_string(L) + " mm");
            mp.candidates.push_back(c);
        }
        if (mp.candidates.empty()) throw NumericalError("LTCA: no contact candidate at L0 = " + std::to_string(mp.L0));
        // Global compliance: both bodies, with tooth-to-tooth coupling (pinion tooth n, gear tooth −n).
        const int m = static_cast<int>(mp.candidates.size());
        mp.compliance.resize(m, m);
        for (int p = 0; p < m; ++p) {
            for (int q = 0; q < m; ++q) {
                const Candidate &a = mp.candidates[p], &bq = mp.candidates[q];
                const int k1 = a.pair - bq.pair, k2 = -k1;
                const double lam =
                    body_compliance(c1_, k1, a.kind == ContactKind::pinion_tip, bq.kind == ContactKind::pinion_tip,
                                    a.xi1, bq.xi1, a.d1, bq.d1) +
                    body_compliance(c2_, k2, a.kind == ContactKind::gear_tip, bq.kind == ContactKind::gear_tip,
                                    a.xi2, bq.xi2, a.d2, bq.d2);
                mp.compliance(p, q) = lam / b;
            }
        }
        mp.compliance = 0.5 * (mp.compliance + mp.compliance.transpose()).eval();
    }
}

double MeshModel::separation(const Candidate& c, const ReliefDesign& d) const {
    const PairGeometry& g = geometry_;
    switch (c.kind) {
        case ContactKind::on_path:
            return 1e-3 * (relief_um(d, g, 0, c.xi1) + relief_um(d, g, 1, c.xi2));
        case ContactKind::pinion_tip:
            return c.rigid_gap + 1e-3 * (relief_um(d, g, 1, c.xi2) + c.tip_relief_factor * relief_um(d, g, 0, c.xi1));
        case ContactKind::gear_tip:
            return c.rigid_gap + 1e-3 * (relief_um(d, g, 0, c.xi1) + c.tip_relief_factor * relief_um(d, g, 1, c.xi2));
    }
    return 0;
}

SteEvaluation MeshModel::evaluate(const ReliefDesign& relief, double torque_Nmm) const {
    if (!(torque_Nmm >= 0) || !std::isfinite(torque_Nmm))
        throw input_error("evaluate", "torque_Nmm", torque_Nmm, "the rule: torque >= 0 and finite");
    SteEvaluation out;
    out.total_load_N = torque_Nmm / geometry_.pinion.rb;
    const int N = static_cast<int>(positions_.size());
    out.positions.resize(N);
    out.ste_mm.resize(N);
    LoadSharingProblem prob;
    prob.total_load = out.total_load_N;
    for (int i = 0; i < N; ++i) {
        const MeshPosition& mp = positions_[i];
        const int m = static_cast<int>(mp.candidates.size());
        prob.compliance = mp.compliance;
        prob.local.resize(m);
        prob.separation.resize(m);
        prob.moment_arm_ratio.resize(m);
        for (int p = 0; p < m; ++p) {
            const Candidate& c = mp.candidates[p];
            prob.local[p] = c.hertz;
            prob.separation[p] = separation(c, relief);
            prob.moment_arm_ratio[p] = c.c;
        }
        const LoadSharingResult r = solve_load_sharing(prob);
        PositionResult& pr = out.positions[i];
        pr.status = r.status;
        pr.ste_um = 1e3 * r.ste;
        pr.loads_N.assign(r.loads.data(), r.loads.data() + r.loads.size());
        pr.torque_residual = r.torque_residual;
        pr.max_penetration_um = 1e3 * r.max_penetration;
        pr.iterations = r.iterations;
        out.ste_mm[i] = r.ste;
        if (r.status != LoadSharingStatus::converged || !std::isfinite(r.ste)) ++out.failed_positions;
    }
    return out;
}

namespace {
/// The two gears are factorized in two threads; a multithreaded BLAS (OpenBLAS) would start its own
/// threads inside each and oversubscribe the cores. Ask it for one thread when it offers the call
/// (looked up at run time, so the reference BLAS, which has no threads, works the same).
void use_single_threaded_blas() {
    using SetThreads = void (*)(int);
    static const auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    if (set) set(1);
}
}  // namespace

MeshModelBuild build_mesh_model(const PairGeometry& g, const EvaluatorSettings& s) {
    const auto t0 = std::chrono::steady_clock::now();
    use_single_threaded_blas();
    const std::optional<std::string> cache = s.use_cache ? std::optional<std::string>(s.cache_dir) : std::nullopt;
    fem::FlankCompliance c1, c2;
    std::exception_ptr error;
    std::thread gear_thread([&] {
        try {
            c2 = fem::compute_flank_compliance(g.gear, s.mesh, s.compliance, cache);
        } catch (...) {
            error = std::current_exception();
        }
    });
    try {
        c1 = fem::compute_flank_compliance(g.pinion, s.mesh, s.compliance, cache);
    } catch (...) {
        gear_thread.join();
        throw;
    }
    gear_thread.join();
    if (error) std::rethrow_exception(error);
    MeshModelBuild out;
    out.compliance_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.compliance_cached = c1.from_cache && c2.from_cache;
    out.model = std::make_shared<const MeshModel>(g, std::move(c1), std::move(c2), s.contact);
    return out;
}

}  // namespace gearopt::contact

namespace gearopt::contact {

double pitch_point_pair_compliance(const PairGeometry& g, const fem::FlankCompliance& c1,
                                   const fem::FlankCompliance& c2, double W) {
    const double b = std::min(g.pinion.face_width, g.gear.face_width);
    const double xi1 = g.C / g.pinion.rb, xi2 = (g.T1T2 - g.C) / g.gear.rb;
    const double fe = (c1.normal(0, xi1, xi1) + c2.normal(0, xi2, xi2)) / b;
    const HertzContact h{b, {g.pinion.E, g.pinion.nu, g.C, c1.depth}, {g.gear.E, g.gear.nu, g.T1T2 - g.C, c2.depth}};
    return fe + hertz_approach(h, W).approach / W;
}

SteSummary summarize(const MeshModel& model, const SteEvaluation& e, int harmonic_count) {
    const PairGeometry& g = model.geometry();
    SteSummary s;
    const int N = static_cast<int>(e.positions.size());
    SteRequest rq;
    rq.harmonics = true;
    rq.harmonic_count = std::min(harmonic_count, (N - 1) / 2);
    rq.harmonic_objective = N >= 15;
    rq.mesh_stiffness = e.total_load_N > 0 && e.ste_mm.minCoeff() > 0;
    const SteAnalysis a = analyze_ste(e.ste_mm, e.total_load_N, rq);
    s.peak_to_peak_um = *a.peak_to_peak_um;
    s.mean_um = *a.mean_um;
    s.harmonics_um = *a.harmonics_um;
    if (a.harmonic_objective_um) s.harmonic_objective_um = *a.harmonic_objective_um;
    s.equivalent_mass_kg = equivalent_mass_kg(g.pinion.rb, g.gear.rb, g.pinion.inertia, g.gear.inertia);
    if (a.mesh_stiffness) {
        s.stiffness = *a.mesh_stiffness;
        s.omega_n_rad_s = natural_frequency_rad_s(s.stiffness.mean_n_per_mm, s.equivalent_mass_kg);
    }
    s.min_pairs_in_contact = 1 << 20;
    for (int i = 0; i < N; ++i) {
        const auto& pr = e.positions[i];
        const auto& cands = model.positions()[i].candidates;
        int loaded = 0;
        for (size_t k = 0; k < cands.size(); ++k) {
            const double F = pr.loads_N[k];
            if (F <= 0) continue;
            ++loaded;
            if (e.total_load_N > 0) {
                s.max_load_share = std::max(s.max_load_share, F / e.total_load_N);
                s.min_load_share = std::min(s.min_load_share, F / e.total_load_N);
            }
            if (cands[k].L > g.E) s.recess_extension_mm = std::max(s.recess_extension_mm, cands[k].L - g.E);
            if (cands[k].L < g.A) s.approach_extension_mm = std::max(s.approach_extension_mm, g.A - cands[k].L);
        }
        s.max_pairs_in_contact = std::max(s.max_pairs_in_contact, loaded);
        s.min_pairs_in_contact = std::min(s.min_pairs_in_contact, loaded);
        s.max_torque_residual = std::max(s.max_torque_residual, pr.torque_residual);
        s.max_penetration_um = std::max(s.max_penetration_um, pr.max_penetration_um);
        if (loaded == 0 || pr.status != LoadSharingStatus::converged) s.contact_loss = true;
    }
    if (s.max_load_share == 0) s.min_load_share = 0;
    return s;
}

}  // namespace gearopt::contact
