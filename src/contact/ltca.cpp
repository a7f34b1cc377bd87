// Loaded tooth contact analysis over a mesh cycle (see the header).
#include <gearopt/contact/ltca.hpp>
#include <gearopt/common/units.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/geometry/profile.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <limits>
#include <dlfcn.h>
#include <cmath>
#include <exception>
#include <sstream>
#include <thread>
#include <numbers>
#include <optional>

namespace gearopt::contact {

namespace {

/// Clockwise rotation by ψ (tooth frame → global for the pinion).
Eigen::Vector2d rot_cw(const Eigen::Vector2d& v, double psi) {
    return {v.x() * std::cos(psi) + v.y() * std::sin(psi), -v.x() * std::sin(psi) + v.y() * std::cos(psi)};
}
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

ContactSettings ContactSettings::resolved(double module_mm) const {
    ContactSettings r = *this;
    if (!r.tip_edge_radius_mm) r.tip_edge_radius_mm = module_mm / kTipEdgeRadiusModules;
    if (!r.max_rigid_gap_mm) r.max_rigid_gap_mm = module_mm / kMaxRigidGapModules;
    return r;
}

void ContactSettings::validate(const std::string& where, double module_mm) const {
    require(positions >= 8 && positions <= 4096, where, "contact.positions", positions, "the rule: 8 <= positions <= 4096");
    std::ostringstream m;
    m << " (module " << module_mm << " mm)";
    // Below 1 µm an edge round is smaller than the surface roughness and its Hertz term has no meaning
    // (a denormal radius made the load sharing fail; docs/theory.md §14).
    if (tip_edge_radius_mm)
        require(*tip_edge_radius_mm >= 1e-3 && *tip_edge_radius_mm <= 5 * module_mm / 3, where,
                "contact.tip_edge_radius_mm", *tip_edge_radius_mm,
                "the rule: 0.001 mm <= radius <= 5/3 module" + m.str());
    if (max_rigid_gap_mm)
        require(*max_rigid_gap_mm > 0 && *max_rigid_gap_mm <= 5 * module_mm / 3, where, "contact.max_rigid_gap_mm",
                *max_rigid_gap_mm, "the rule: 0 < gap <= 5/3 module" + m.str());
}

MeshModel::MeshModel(const PairGeometry& g, fem::FlankCompliance pinion, fem::FlankCompliance gear,
                     const ContactSettings& settings)
    : geometry_(g), c1_(std::move(pinion)), c2_(std::move(gear)), settings_(settings.resolved(g.pinion.m)),
      length_scale_(g.pinion.m / 3.0) {
    settings.validate("contact settings", g.pinion.m);
    const GearGeometry &g1 = g.pinion, &g2 = g.gear;
    frame_.u = {std::cos(g.alpha_w), std::sin(g.alpha_w)};
    frame_.T1 = g1.rb * Eigen::Vector2d(-std::sin(g.alpha_w), std::cos(g.alpha_w));
    frame_.O2 = {0, g.a_w};
    frame_.b = std::min(g1.face_width, g2.face_width);
    frame_.xi_tip1 = g1.roll_angle(g1.ra);
    frame_.xi_tip2 = g2.roll_angle(g2.ra);
    frame_.tip1 = g1.involute_point(g1.ra);
    frame_.tip2 = g2.involute_point(g2.ra);
    frame_.tip_normal1 = involute_normal(g1, g1.ra);
    frame_.tip_normal2 = involute_normal(g2, g2.ra);
    const int N = settings.positions;
    positions_.reserve(N);
    for (int i = 0; i < N; ++i) positions_.push_back(position_at(g.A + g.p_b * i / N, Limit::right));
    const double frac = std::fmod(g.E - g.A, g.p_b);
    const double end_tol = profile_end_tolerance();
    if (frac > end_tol && g.p_b - frac > end_tol) {
        L0_E_ = g.A + frac;
        profile_ends_.push_back({position_at(L0_E_, Limit::left), Limit::left, 0});
        const bool sampled = std::any_of(positions_.begin(), positions_.end(), [&](const MeshPosition& p) {
            return std::abs(p.L0 - L0_E_) <= end_tol;
        });
        if (!sampled) profile_ends_.push_back({position_at(L0_E_, Limit::right), Limit::right, 1});
    }
    profile_ends_.push_back({position_at(g.A + g.p_b, Limit::left), Limit::left, segment_of(g.A + g.p_b)});
}

MeshPosition MeshModel::position_at(double L0, Limit limit) const {
    const PairGeometry& g = geometry_;
    const GearGeometry& g1 = g.pinion;
    const GearGeometry& g2 = g.gear;
    const double rb1 = g1.rb, rb2 = g2.rb;
    const Eigen::Vector2d &u = frame_.u, &T1 = frame_.T1, &O2 = frame_.O2;
    const double b = frame_.b, xi_tip1 = frame_.xi_tip1, xi_tip2 = frame_.xi_tip2;
    const double end_tol = profile_end_tolerance();

    auto place = [&](double L) -> std::optional<Placement> {
        if (L <= end_tol || g.T1T2 - L <= end_tol) return std::nullopt;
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
    auto kind_at = [&](double L) {
        if (std::abs(L - g.A) <= end_tol) return limit == Limit::right ? ContactKind::on_path : ContactKind::gear_tip;
        if (std::abs(L - g.E) <= end_tol) return limit == Limit::left ? ContactKind::on_path : ContactKind::pinion_tip;
        if (L < g.A) return ContactKind::gear_tip;
        return L > g.E ? ContactKind::pinion_tip : ContactKind::on_path;
    };

    MeshPosition mp;
    mp.L0 = L0;
    for (int n = -2; n <= 3; ++n) {
        const double L = mp.L0 + n * g.p_b;
        const auto pl = place(L);
        if (!pl) continue;
        Candidate c;
        c.pair = n;
        c.L = L;
        c.kind = kind_at(L);
        if (c.kind == ContactKind::on_path) {
            c.xi1 = L / rb1;
            c.xi2 = (g.T1T2 - L) / rb2;
            c.point = pl->X;
            c.hertz = hertz(L, g.T1T2 - L);
        } else if (c.kind == ContactKind::pinion_tip) {
            // Recess: the pinion tip corner against the gear flank.
            const Eigen::Vector2d Xc = rot_cw(frame_.tip1, pl->psi1);
            const Eigen::Vector2d Xg = rot_cw(-(Xc - O2), -pl->psi2);  // gear tooth frame: p_g = O2 − R(ψ2) p
            const auto foot = flank_foot(g2, Xg);
            if (!foot || !c2_.covers(foot->roll)) continue;
            c.rigid_gap = foot->gap;
            c.xi1 = xi_tip1;
            c.xi2 = foot->roll;
            const Eigen::Vector2d N2 = -rot_cw(foot->normal, pl->psi2);  // gear outward normal, global
            c.c = cross(Xc, N2) / rb1;
            c.d1 = rot_cw(N2, -pl->psi1);                 // force on the pinion tip (pinion tooth frame)
            const Eigen::Vector2d n1tip = rot_cw(frame_.tip_normal1, pl->psi1);
            c.tip_relief_factor = -n1tip.dot(N2);
            c.point = Xc;
            c.hertz = hertz(*settings_.tip_edge_radius_mm, rb2 * foot->roll);
        } else {
            // Approach: the gear tip corner against the pinion flank.
            const Eigen::Vector2d Xg = O2 - rot_cw(frame_.tip2, pl->psi2);  // global
            const auto foot = flank_foot(g1, rot_cw(Xg, -pl->psi1));
            if (!foot || !c1_.covers(foot->roll)) continue;
            c.rigid_gap = foot->gap;
            c.xi1 = foot->roll;
            c.xi2 = xi_tip2;
            const Eigen::Vector2d n1 = rot_cw(foot->normal, pl->psi1);  // pinion outward normal, global
            const Eigen::Vector2d Q1 = rot_cw(g1.involute_point(g1.radius_at_roll(foot->roll)), pl->psi1);
            c.c = cross(Q1, -n1) / rb1;
            c.d2 = rot_cw(-n1, -pl->psi2);  // force +n1 on the gear tip, in its tooth frame (v_t = −R(ψ2)ᵀ v)
            const Eigen::Vector2d n2tip = -rot_cw(frame_.tip_normal2, pl->psi2);
            c.tip_relief_factor = -n2tip.dot(n1);
            c.point = Xg;
            c.hertz = hertz(rb1 * foot->roll, *settings_.tip_edge_radius_mm);
        }
        if (c.rigid_gap > *settings_.max_rigid_gap_mm) continue;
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
    return mp;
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

namespace {
void fill_problem(const MeshModel& model, const MeshPosition& mp, const ReliefDesign& relief, LoadSharingProblem& prob) {
    const int m = static_cast<int>(mp.candidates.size());
    prob.compliance = mp.compliance;
    prob.local.resize(m);
    prob.separation.resize(m);
    prob.moment_arm_ratio.resize(m);
    for (int p = 0; p < m; ++p) {
        const Candidate& c = mp.candidates[p];
        prob.local[p] = c.hertz;
        prob.separation[p] = model.separation(c, relief);
        prob.moment_arm_ratio[p] = c.c;
    }
}

bool converged(const LoadSharingResult& r) { return r.status == LoadSharingStatus::converged && std::isfinite(r.ste); }

// ---- Extrema of the STE curve between the samples ----------------------------------------------------
//
// Δ(L0) is smooth between breakpoints of three kinds: the profile ends (a contact passes between the
// involute and a tip corner at L = A or E; the Hertz curvature changes there, so Δ may jump), the
// relief starts (a contact on the path crosses the start of a relief, where the separation's slope jumps
// for a linear relief and its curvature, often by a lot, for a parabolic one), and the contact changes
// (a candidate starts or stops carrying load; Δ is continuous, C¹ with Hertz contacts). Sampling misses a
// kink or a jump by O(h), a smooth extremum by O(h²). So the locator (1) evaluates both one-sided limits
// at the profile ends and the curve at the relief starts, which the design fixes; (2) brackets every
// contact change seen between two samples of one segment to event_tolerance_mm (a one-sided secant on a
// signed contact measure that is continuous through the change); (3) probes beside the breakpoints near
// the extremes and refines the local extremes of each smooth piece by successive parabolic
// interpolation. Every value it adds is an exact evaluation. A contact that starts and stops between
// two samples is not seen (resolution p_b / N).

constexpr int kPairLo = -2, kPairs = 6;  // candidate pairs n = −2..3

/// One exact evaluation of the curve, reduced to what the locator needs.
struct CurveState {
    double L0 = 0, ste = 0;
    int segment = 0;           ///< index of the profile-end interval
    int piece = 0;             ///< smooth piece of the segment: index of the relief-start interval
    bool kink = false;         ///< at a relief start (on the closure of the pieces either side)
    unsigned loaded = 0;       ///< bit n − kPairLo: pair n carries load
    std::array<double, kPairs> measure{};  ///< (Λ_ii F + δ_i(F))/(Λ_ii W) when loaded, −w/(Λ_ii W) when open, −1 when absent
    double L_min = std::numeric_limits<double>::infinity(), L_max = -std::numeric_limits<double>::infinity();
    bool ok = true;
};

CurveState state_of(const MeshPosition& mp, const LoadSharingResult& r, double W, int segment) {
    CurveState st;
    st.L0 = mp.L0;
    st.ste = r.ste;
    st.segment = segment;
    st.ok = converged(r);
    st.measure.fill(-1.0);
    for (size_t k = 0; k < mp.candidates.size(); ++k) {
        const Candidate& c = mp.candidates[k];
        const int bit = c.pair - kPairLo;
        const double F = r.loads[Eigen::Index(k)];
        const double scale = std::max(mp.compliance(Eigen::Index(k), Eigen::Index(k)) * W, 1e-300);
        if (F > 0) {
            // The contact's own approach, which (unlike F, whose Hertz law has an infinite slope at 0) is
            // about linear in L0 through the change, as the opening gap is on the other side.
            st.loaded |= 1u << bit;
            st.measure[bit] = (mp.compliance(Eigen::Index(k), Eigen::Index(k)) * F + hertz_approach(c.hertz, F).approach) / scale;
            st.L_min = std::min(st.L_min, c.L);
            st.L_max = std::max(st.L_max, c.L);
        } else {
            st.measure[bit] = -std::max(0.0, r.gaps[Eigen::Index(k)]) / scale;
        }
    }
    return st;
}

class ExtremaLocator {
public:
    ExtremaLocator(const MeshModel& model, const ReliefDesign& relief, double W, const EvaluateOptions& options)
        : model_(model), relief_(relief), W_(W), options_(options), end_tol_(model.profile_end_tolerance()),
          len_(model.length_scale()) {
        // Relief starts: where a contact on the path meets the start of a relief; a linear relief kinks
        // the curve there, a parabolic one (zero slope at its start) jumps its curvature, so no parabola
        // may be fitted across either. Mapped into the cycle [A, A + p_b).
        const PairGeometry& g = model.geometry();
        auto add_kink = [&](double L, double mag) {
            if (mag == 0 || L < g.A || L > g.E) return;
            const double L0 = g.A + std::fmod(L - g.A, g.p_b);
            if (L0 - g.A > end_tol_ && g.A + g.p_b - L0 > end_tol_) kinks_.push_back(L0);
        };
        add_kink(relief.pinion.tip_start_roll * g.pinion.rb, relief.pinion.tip_mag_um);
        add_kink(relief.pinion.root_start_roll * g.pinion.rb, relief.pinion.root_mag_um);
        add_kink(g.T1T2 - relief.gear.tip_start_roll * g.gear.rb, relief.gear.tip_mag_um);
        add_kink(g.T1T2 - relief.gear.root_start_roll * g.gear.rb, relief.gear.root_mag_um);
        std::sort(kinks_.begin(), kinks_.end());
    }

    void add_sample(const MeshPosition& mp, const LoadSharingResult& r) {
        states_.push_back(place(state_of(mp, r, W_, model_.segment_of(mp.L0))));
    }

    /// Runs the three steps and writes the curve points and extrema into `out`.
    void run(SteEvaluation& out) {
        // (1) profile ends: both one-sided limits (precomputed positions).
        for (const ProfileEndPosition& p : model_.profile_ends()) {
            const LoadSharingResult r = model_.solve(p.position, relief_, W_);
            ++solved_;
            CurveState st = place(state_of(p.position, r, W_, p.segment));
            if (!st.ok) {
                ++failed_;
                continue;
            }
            add(st, CurvePointKind::profile_end);
        }
        for (double L0 : kinks_) {
            const bool sampled = std::any_of(states_.begin(), states_.end(),
                                             [&](const CurveState& s) { return std::abs(s.L0 - L0) <= end_tol_; });
            if (sampled) continue;
            const CurveState st = evaluate(L0, Limit::right, model_.segment_of(L0));
            if (st.ok) add(st, CurvePointKind::relief_start);
        }
        sort();
        // (2) contact changes between neighbours of one segment.
        const std::vector<CurveState> base = states_;
        for (size_t j = 0; j + 1 < base.size() && failed_ == 0; ++j)
            if (base[j].segment == base[j + 1].segment) locate_changes(base[j], base[j + 1], 0);
        sort();
        // (3) smooth extrema: probes next to the breakpoints near the extremes, then the local extremes.
        if (failed_ == 0) probe_breakpoints();
        sort();
        if (failed_ == 0) refine_extremum(+1);
        sort();
        if (failed_ == 0) refine_extremum(-1);

        out.failed_positions += failed_;
        out.extrema_located = failed_ == 0;
        out.located_positions = solved_;
        out.curve_points = std::move(points_);
        std::stable_sort(out.curve_points.begin(), out.curve_points.end(),
                  [](const CurvePoint& a, const CurvePoint& b) { return a.L0 < b.L0; });
        for (const CurveState& s : states_) {
            if (s.ste > out.ste_max_mm) out.ste_max_mm = s.ste, out.max_L0 = s.L0;
            if (s.ste < out.ste_min_mm) out.ste_min_mm = s.ste, out.min_L0 = s.L0;
            out.loaded_L_min = std::min(out.loaded_L_min, s.L_min);
            out.loaded_L_max = std::max(out.loaded_L_max, s.L_max);
        }
    }

private:

    CurveState evaluate(double L0, Limit limit, int segment) {
        // A point a hair below a segment's upper end (L0_E or A + p_b) still belongs to that segment.
        const PairGeometry& g = model_.geometry();
        if (model_.segment_of(L0) != segment || L0 > g.A + g.p_b - end_tol_) limit = Limit::left;
        const MeshPosition mp = model_.position_at(L0, limit);
        const LoadSharingResult r = model_.solve(mp, relief_, W_);
        ++solved_;
        CurveState st = place(state_of(mp, r, W_, segment));
        if (!st.ok) ++failed_;
        return st;
    }
    /// Sets the piece of a state (and whether it sits at a relief start).
    CurveState place(CurveState st) const {
        st.piece = 0;
        for (double k : kinks_) {
            if (std::abs(st.L0 - k) <= end_tol_) st.kink = true;
            else if (k < st.L0) ++st.piece;
        }
        return st;
    }
    void add(const CurveState& s, CurvePointKind kind) {
        states_.push_back(s);
        points_.push_back({s.L0, s.ste, kind});
    }
    void sort() {
        std::stable_sort(states_.begin(), states_.end(), [](const CurveState& a, const CurveState& b) {
            return a.segment != b.segment ? a.segment < b.segment : a.L0 < b.L0;
        });
    }

    /// Brackets the contact changes between a and b (one segment) and recurses on both sides.
    void locate_changes(const CurveState& a, const CurveState& b, int depth) {
        if (a.loaded == b.loaded || depth > 2 * kPairs || failed_ > 0) return;
        const unsigned diff = a.loaded ^ b.loaded;
        int bit = 0;
        while (!(diff & (1u << bit))) ++bit;
        // The measure is smooth on each side of the change but kinked at it, so a secant through two
        // points of one side finds the change quickly where regula falsi across the kink would crawl.
        // Once it does, the next point is set just past the estimate, onto the side still far away, so
        // that the bracket closes to the tolerance in a step or two.
        const double tol = *options_.event_tolerance_mm;
        auto f = [&](const CurveState& s) { return s.measure[bit]; };
        CurveState lo = a, hi = b;              // lo has pair `bit` in a's state, hi in b's
        std::optional<CurveState> lo2, hi2;     // the previous point on each side
        bool last_lo = false;                   // which side the last point fell on
        for (int it = 0; it < 60 && hi.L0 - lo.L0 > tol; ++it) {
            auto secant = [&](const CurveState& p, const std::optional<CurveState>& q) -> std::optional<double> {
                if (!q || f(p) == f(*q)) return std::nullopt;
                const double x = p.L0 - f(p) * (p.L0 - q->L0) / (f(p) - f(*q));
                if (!(x > lo.L0 && x < hi.L0)) return std::nullopt;
                return x;
            };
            std::optional<double> est = last_lo ? secant(lo, lo2) : secant(hi, hi2);
            if (!est) est = last_lo ? secant(hi, hi2) : secant(lo, lo2);
            double x;
            if (it >= 12)
                x = 0.5 * (lo.L0 + hi.L0);  // safeguard: bisection
            else if (est)
                x = *est + (*est - lo.L0 < hi.L0 - *est ? 0.4 : -0.4) * tol;
            else
                x = (lo.L0 * f(hi) - hi.L0 * f(lo)) / (f(hi) - f(lo));  // regula falsi
            if (!(x > lo.L0 + 0.05 * tol && x < hi.L0 - 0.05 * tol) || !std::isfinite(x)) x = 0.5 * (lo.L0 + hi.L0);
            const CurveState s = evaluate(x, Limit::right, a.segment);
            if (!s.ok) return;
            last_lo = ((s.loaded >> bit) & 1u) == ((a.loaded >> bit) & 1u);
            if (last_lo)
                lo2 = lo, lo = s;
            else
                hi2 = hi, hi = s;
        }
        if (lo.L0 != a.L0) add(lo, CurvePointKind::contact_change);
        if (hi.L0 != b.L0) add(hi, CurvePointKind::contact_change);
        locate_changes(a, lo, depth + 1);
        locate_changes(hi, b, depth + 1);
    }

    /// Next to a contact change the curve is C¹ but not C² (the Hertz law's F ln F makes the vanishing
    /// pair infinitely soft), so a maximum or minimum can sit a hair inside the loaded side, where no
    /// parabola through the neighbouring samples points; near a relief start or a profile end the same
    /// can happen in a short piece. So each breakpoint whose value is within 5 % of the peak-to-peak of
    /// an extreme gets a probe 1 % of the way to its neighbour in each adjoining piece; a probe above (below)
    /// both ends exposes an extreme in between for the parabolic refinement.
    void probe_breakpoints() {
        double hi = -std::numeric_limits<double>::infinity(), lo = std::numeric_limits<double>::infinity();
        for (const CurveState& s : states_) hi = std::max(hi, s.ste), lo = std::min(lo, s.ste);
        const double margin = 0.05 * (hi - lo);
        const std::vector<CurveState> base = states_;
        auto same_piece = [](const CurveState& p, const CurveState& q) {
            return p.segment == q.segment && p.loaded == q.loaded && (p.kink || q.kink || p.piece == q.piece);
        };
        for (size_t j = 0; j < base.size() && failed_ == 0; ++j) {
            const CurveState& p = base[j];
            if (!(p.ste >= hi - margin || p.ste <= lo + margin)) continue;
            const bool breakpoint = p.kink || j == 0 || j + 1 == base.size() || !same_piece(base[j - 1], p) ||
                                    !same_piece(p, base[j + 1]);
            if (!breakpoint) continue;
            for (int side : {-1, +1}) {
                const long k = long(j) + side;
                if (k < 0 || k >= long(base.size()) || !same_piece(p, base[size_t(k)])) continue;
                const CurveState& q = base[size_t(k)];
                if (std::abs(q.L0 - p.L0) < 100 * *options_.event_tolerance_mm) continue;
                const CurveState r = evaluate(p.L0 + 0.01 * (q.L0 - p.L0), Limit::right, p.segment);
                if (!r.ok) return;
                // an exact value either way; kept when it exposes an extreme or a change the samples missed
                if (r.loaded != p.loaded || r.ste > std::max(p.ste, q.ste) || r.ste < std::min(p.ste, q.ste))
                    add(r, CurvePointKind::extremum);
            }
        }
    }

    /// Refines the smooth local maxima (sign +1) or minima (−1) between samples that could beat the
    /// current extreme.
    void refine_extremum(int sign) {
        auto y = [&](const CurveState& s) { return sign * s.ste; };
        struct Bracket {
            CurveState a, m, b;
            double predicted;  ///< the parabola's vertex value
        };
        // Candidates: three consecutive points of one smooth piece (the ends may be its breakpoints) whose
        // parabola has its vertex between the outer two: a local extreme between samples, also one next to
        // a breakpoint that is itself the largest of the three. Neither the vertex value nor the neighbours
        // bound the curve between lopsided points, so the three most promising are refined, whatever the
        // extreme found so far.
        std::vector<Bracket> todo;
        for (size_t j = 1; j + 1 < states_.size(); ++j) {
            const CurveState &a = states_[j - 1], &m = states_[j], &b = states_[j + 1];
            if (a.segment != m.segment || b.segment != m.segment || a.loaded != m.loaded || b.loaded != m.loaded) continue;
            // m inside a smooth piece; a and b in it or at its ends (a start is on the closure of both sides)
            if (m.kink || (!a.kink && a.piece != m.piece) || (!b.kink && b.piece != m.piece)) continue;
            if (!(m.L0 - a.L0 > end_tol_ && b.L0 - m.L0 > end_tol_)) continue;
            const auto v = vertex(a, m, b, y);
            if (v && v->first > a.L0 && v->first < b.L0 && v->second > std::max({y(a), y(m), y(b)}))
                todo.push_back({a, m, b, v->second});
        }
        std::sort(todo.begin(), todo.end(), [](const Bracket& p, const Bracket& q) { return p.predicted > q.predicted; });
        std::vector<std::pair<double, double>> done;  // refined intervals: overlapping candidates are one extreme
        for (const Bracket& br : todo) {
            if (done.size() == 3) break;
            if (std::any_of(done.begin(), done.end(), [&](const auto& d) { return br.a.L0 < d.second && br.b.L0 > d.first; }))
                continue;
            done.emplace_back(br.a.L0, br.b.L0);
            // Successive parabolic interpolation on the points of the bracket (in L0 order): fit through
            // the best point and its neighbours (or the three at the nearer end when the best is an end).
            std::vector<CurveState> pts{br.a, br.m, br.b};
            auto argmax = [&] {
                return size_t(std::max_element(pts.begin(), pts.end(), [&](const CurveState& p, const CurveState& q) {
                                  return y(p) < y(q);
                              }) - pts.begin());
            };
            bool found = false;
            for (int it = 0; it < 8; ++it) {
                const size_t k = std::clamp<size_t>(argmax(), 1, pts.size() - 2);
                const auto v = vertex(pts[k - 1], pts[k], pts[k + 1], y);
                if (!v || !(v->first > pts.front().L0 && v->first < pts.back().L0)) break;
                const bool close = std::any_of(pts.begin(), pts.end(),
                                               [&](const CurveState& p) { return std::abs(p.L0 - v->first) < 1e-7 * len_; });
                if (close) break;
                const double before = y(pts[argmax()]);
                const CurveState s = evaluate(v->first, Limit::right, br.m.segment);
                if (!s.ok) return;
                if (s.loaded != br.m.loaded || s.piece != br.m.piece) {  // a change inside: keep the value, stop
                    add(s, CurvePointKind::extremum);
                    break;
                }
                pts.insert(std::upper_bound(pts.begin(), pts.end(), s.L0,
                                            [](double x, const CurveState& p) { return x < p.L0; }),
                           s);
                found = true;
                // converged: the best no longer improves and the new point is next to it
                const CurveState& now = pts[argmax()];
                if (std::abs(y(now) - before) < 1e-10 * len_ && std::abs(now.L0 - s.L0) < 1e-4 * len_) break;  // [mm]
            }
            const CurveState& top = pts[argmax()];
            if (found && top.L0 != br.a.L0 && top.L0 != br.m.L0 && top.L0 != br.b.L0) {
                states_.push_back(top);
                points_.push_back({top.L0, top.ste, CurvePointKind::extremum});
            }
        }
    }

    /// Vertex (L0, value) of the parabola through three points, if it is a maximum of y.
    template <class Y>
    static std::optional<std::pair<double, double>> vertex(const CurveState& a, const CurveState& m,
                                                           const CurveState& b, Y y) {
        const double x0 = a.L0, x1 = m.L0, x2 = b.L0, y0 = y(a), y1 = y(m), y2 = y(b);
        const double d01 = (y1 - y0) / (x1 - x0), d12 = (y2 - y1) / (x2 - x1);
        const double c2 = (d12 - d01) / (x2 - x0);  // second divided difference
        if (!(c2 < 0)) return std::nullopt;
        const double xv = 0.5 * (x0 + x1) - d01 / (2 * c2);
        const double yv = y0 + d01 * (xv - x0) + c2 * (xv - x0) * (xv - x1);
        return std::pair{xv, yv};
    }

    const MeshModel& model_;
    const ReliefDesign& relief_;
    double W_;
    const EvaluateOptions& options_;  ///< event_tolerance_mm resolved
    const double end_tol_;             ///< MeshModel::profile_end_tolerance()
    const double len_;                 ///< MeshModel::length_scale(): tolerances below are per 3 mm of module
    std::vector<double> kinks_;  ///< relief starts [L0, mm], sorted
    std::vector<CurveState> states_;
    std::vector<CurvePoint> points_;
    int failed_ = 0, solved_ = 0;
};
}  // namespace

const char* to_string(CurvePointKind k) {
    switch (k) {
        case CurvePointKind::profile_end: return "profile_end";
        case CurvePointKind::relief_start: return "relief_start";
        case CurvePointKind::contact_change: return "contact_change";
        case CurvePointKind::extremum: return "extremum";
    }
    return "?";
}

LoadSharingResult MeshModel::solve(const MeshPosition& mp, const ReliefDesign& relief, double W) const {
    LoadSharingProblem prob;
    prob.total_load = W;
    fill_problem(*this, mp, relief, prob);
    return solve_load_sharing(prob);
}

SteEvaluation MeshModel::evaluate(const ReliefDesign& relief, double torque_Nmm, const EvaluateOptions& options) const {
    if (!(torque_Nmm >= 0) || !std::isfinite(torque_Nmm))
        throw input_error("evaluate", "torque_Nmm", torque_Nmm, "the rule: torque >= 0 and finite");
    EvaluateOptions resolved = options;
    if (!resolved.event_tolerance_mm) resolved.event_tolerance_mm = 1e-6 * length_scale_;
    require(*resolved.event_tolerance_mm >= 1e-8 * length_scale_ && *resolved.event_tolerance_mm < 0.01 * geometry_.p_b,
            "evaluate", "event_tolerance_mm", *resolved.event_tolerance_mm,
            "the rule: 1e-8 mm × m/3 <= tolerance < p_b / 100");
    SteEvaluation out;
    out.total_load_N = torque_Nmm / geometry_.pinion.rb;
    const int N = static_cast<int>(positions_.size());
    out.positions.resize(N);
    out.ste_mm.resize(N);
    std::optional<ExtremaLocator> locator;
    if (options.locate_extrema) locator.emplace(*this, relief, out.total_load_N, resolved);
    LoadSharingProblem prob;
    prob.total_load = out.total_load_N;
    out.ste_max_mm = -std::numeric_limits<double>::infinity();
    out.ste_min_mm = std::numeric_limits<double>::infinity();
    out.loaded_L_min = std::numeric_limits<double>::infinity();
    out.loaded_L_max = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < N; ++i) {
        const MeshPosition& mp = positions_[i];
        fill_problem(*this, mp, relief, prob);
        const LoadSharingResult r = solve_load_sharing(prob);
        PositionResult& pr = out.positions[i];
        pr.status = r.status;
        pr.ste_um = 1e3 * r.ste;
        pr.loads_N.assign(r.loads.data(), r.loads.data() + r.loads.size());
        pr.torque_residual = r.torque_residual;
        pr.max_penetration_um = 1e3 * r.max_penetration;
        pr.iterations = r.iterations;
        out.ste_mm[i] = r.ste;
        if (!converged(r)) ++out.failed_positions;
        if (r.ste > out.ste_max_mm) out.ste_max_mm = r.ste, out.max_L0 = mp.L0;
        if (r.ste < out.ste_min_mm) out.ste_min_mm = r.ste, out.min_L0 = mp.L0;
        for (size_t k = 0; k < mp.candidates.size(); ++k)
            if (r.loads[Eigen::Index(k)] > 0) {
                out.loaded_L_min = std::min(out.loaded_L_min, mp.candidates[k].L);
                out.loaded_L_max = std::max(out.loaded_L_max, mp.candidates[k].L);
            }
        if (locator) locator->add_sample(mp, r);
    }
    // Unloaded, no pair carries load and the contact changes cannot be told: the samples' extremes stand.
    if (locator && out.ok() && out.total_load_N > 0) locator->run(out);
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
    s.peak_to_peak_um = e.peak_to_peak_um();
    s.sampled_peak_to_peak_um = *a.peak_to_peak_um;
    s.extrema_located = e.extrema_located;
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
        }
        s.max_pairs_in_contact = std::max(s.max_pairs_in_contact, loaded);
        s.min_pairs_in_contact = std::min(s.min_pairs_in_contact, loaded);
        s.max_torque_residual = std::max(s.max_torque_residual, pr.torque_residual);
        s.max_penetration_um = std::max(s.max_penetration_um, pr.max_penetration_um);
        if (loaded == 0 || pr.status != LoadSharingStatus::converged) s.contact_loss = true;
    }
    if (s.max_load_share == 0) s.min_load_share = 0;
    // Loaded contact beyond the theoretical path, over the samples and the located curve points.
    if (std::isfinite(e.loaded_L_max)) s.recess_extension_mm = std::max(0.0, e.loaded_L_max - g.E);
    if (std::isfinite(e.loaded_L_min)) s.approach_extension_mm = std::max(0.0, g.A - e.loaded_L_min);
    return s;
}

}  // namespace gearopt::contact
