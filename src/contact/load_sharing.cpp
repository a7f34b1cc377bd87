// Load sharing at one mesh position by a primal active-set Newton method (see load_sharing.hpp).
//
// Why primal active-set: the conditions are the KKT conditions of the strictly convex energy
// Π(F) = ½FᵀΛF + Σ φ_i(F_i) + gᵀF (φ_i' = δ_i) on {F ≥ 0, cᵀF = W}. Every iterate stays feasible and
// Π decreases along each step (convexity), so a working set is never revisited and the loop ends after
// finitely many changes. On a working set S the equality problem (F_j = 0 off S, no sign condition) is
// solved by Newton on (F_S, Δ). For that, δ_i is extended to F < 0 by the line δ_i'(F_floor)·F (F_floor a tiny fraction
// of W): any increasing extension keeps Π convex (so the problem is well posed even when its minimiser has negative
// loads, which tell which contact to release) and leaves the solution unchanged. The line matters for Newton: an odd
// extension makes Newton flip the sign of a load forever when δ behaves like sqrt(F) (Hertz with a reference depth
// below the half-width). At F = 0 the Hertz slope is infinite; there the Jacobian uses the extension's slope, and a
// contact entering the working set at zero load takes its first step with the slope at an even share of W.
#include <gearopt/contact/load_sharing.hpp>

#include <gearopt/common/error.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory_resource>
#include <optional>

namespace gearopt::contact {

namespace {

constexpr const char* kWhere = "LoadSharingProblem";
constexpr double kEps = std::numeric_limits<double>::epsilon();
// The linear extension of δ_i below F = 0 has the slope at this fraction of W. For Hertz it is steeper
// than at any load that matters (the slope grows only like −ln F), so a Newton step from a negative
// load lands left of the root and then converges monotonically (δ is concave). A user law may be
// singular like a power of F, where so low a floor would make the extension absurdly steep.
constexpr double kHertzSlopeFloor = 1e-30;
constexpr double kUserSlopeFloor = 1e-10;

using Eigen::MatrixXd;
using Eigen::VectorXd;

// A mesh position has at most six candidate contacts (pairs n = -2..3), so the solver's vectors and its
// Newton matrices live on the stack for n <= kSmall (no heap allocation per position: it cost about a
// tenth of an optimization's time); larger problems, which only direct callers pose, use heap storage.
constexpr int kSmall = 8;

// A local term bound for evaluation.
using Law = std::variant<std::monostate, HertzLaw, const LocalLaw*>;

LocalApproach evaluate_law(const Law& law, double f) {
    if (const auto* h = std::get_if<HertzLaw>(&law)) return (*h)(f);
    if (const auto* u = std::get_if<const LocalLaw*>(&law)) return (**u)(f);
    return {0.0, 0.0};
}

std::string index_key(const char* name, int i) { return std::string(name) + "[" + std::to_string(i) + "]"; }

std::string index_key(const char* name, int i, int j) {
    return std::string(name) + "(" + std::to_string(i) + "," + std::to_string(j) + ")";
}

/// MaxN: the largest n the storage holds (Eigen::Dynamic: any).
template <int MaxN>
class Solver {
    static constexpr int MaxJ = MaxN == Eigen::Dynamic ? Eigen::Dynamic : MaxN + 1;  // the Jacobian's rows
    using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxJ, 1>;
    using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxJ, MaxJ>;

public:
    Solver(const LoadSharingProblem& p, const LoadSharingOptions& o) : p_(p), o_(o), n_(int(p.separation.size())) {
        laws_.reserve(n_);
        active_.reserve(n_);
        floor_slope_.assign(std::size_t(n_), 0.0);
        for (int i = 0; i < n_; ++i) {
            if (p.local.empty() || std::holds_alternative<std::monostate>(p.local[i]))
                laws_.emplace_back(std::monostate{});
            else if (const auto* h = std::get_if<HertzContact>(&p.local[i]))
                laws_.emplace_back(HertzLaw(*h));
            else
                laws_.emplace_back(&std::get<LocalLaw>(p.local[i]));
        }
    }

    LoadSharingResult run();

private:
    // Local approach, extended linearly below F = 0 (and at F = 0, where the Hertz slope is infinite).
    LocalApproach local(int i, double f) const {
        if (f <= 0) return {floor_slope_[i] * f, floor_slope_[i]};
        return evaluate_law(laws_[i], f);
    }

    // Residual of the equality problem on the working set at (f, ste): rows of active_, then the
    // torque balance. Returns the scaled squared norm; `slopes` gets dδ/dF per active row; `ok` says
    // whether every row is within tolerance (rounding floor included).
    double residual(const Vec& f, double ste, Vec& r, Vec& slopes, bool& ok) const;

    // Newton on the working set from (f_, ste_); result in (y_, ste_y_). False on failure (status set).
    bool solve_working_set();

    void finish(LoadSharingResult& res) const;

    const LoadSharingProblem& p_;
    const LoadSharingOptions& o_;
    int n_;
    // The three lists below take their memory from this buffer (the heap only beyond it).
    std::array<std::byte, kSmall*(sizeof(Law) + sizeof(double) + sizeof(int)) + 256> buffer_;
    std::pmr::monotonic_buffer_resource memory_{buffer_.data(), buffer_.size()};
    std::pmr::vector<Law> laws_{&memory_};
    double load_ = 0;                                 // W [N]
    double compliance_ = 1;                           // λ_s [mm/N], scale of the Jacobian
    std::pmr::vector<double> floor_slope_{&memory_};  // δ_i'(F_floor) [mm/N]
    std::pmr::vector<int> active_{&memory_};          // working set S
    Vec f_, y_;                                       // feasible iterate, minimiser on S (n, zeros off S)
    double ste_ = 0, ste_y_ = 0;
    int iterations_ = 0;
    LoadSharingStatus status_ = LoadSharingStatus::not_computed;
    std::string message_;
};

template <int MaxN>
double Solver<MaxN>::residual(const Vec& f, double ste, Vec& r, Vec& slopes, bool& ok) const {
    const int m = int(active_.size());
    const MatrixXd& lam = p_.compliance;
    const double approach_scale = compliance_ * load_;
    double norm2 = 0, torque = 0, torque_mag = 0;
    ok = true;
    for (int a = 0; a < m; ++a) {
        const int i = active_[a];
        double sum = 0, mag = 0;
        for (int j : active_) {
            sum += lam(i, j) * f[j];
            mag += std::abs(lam(i, j) * f[j]);
        }
        const LocalApproach loc = local(i, f[i]);
        const double ci = p_.moment_arm_ratio[i];
        r[a] = sum + loc.approach + p_.separation[i] - ci * ste;
        mag += std::abs(loc.approach) + std::abs(p_.separation[i]) + std::abs(ci * ste);
        slopes[a] = loc.slope;
        ok = ok && std::abs(r[a]) <= o_.tolerance * approach_scale + 16 * kEps * mag;
        norm2 += (r[a] / approach_scale) * (r[a] / approach_scale);
        torque += ci * f[i];
        torque_mag += std::abs(ci * f[i]);
    }
    r[m] = torque - load_;
    ok = ok && std::abs(r[m]) <= o_.tolerance * load_ + 16 * kEps * torque_mag;
    norm2 += (r[m] / load_) * (r[m] / load_);
    if (!std::isfinite(norm2)) ok = false;
    return norm2;
}

template <int MaxN>
bool Solver<MaxN>::solve_working_set() {
    const int m = int(active_.size());
    Vec r(m + 1), r_trial(m + 1), slopes(m), slopes_trial(m), step(m + 1), f_trial(n_);
    Mat jac(m + 1, m + 1);
    Vec f = f_;
    double ste = ste_;
    bool ok = false;
    double norm2 = residual(f, ste, r, slopes, ok);
    // A contact entering at zero load would see the extension's slope, far steeper than at its eventual
    // load; its first step uses the slope at an even share of W instead (a secant-like guess).
    for (int a = 0; a < m; ++a)
        if (f[active_[a]] == 0 && !std::holds_alternative<std::monostate>(laws_[active_[a]]))
            slopes[a] = evaluate_law(laws_[active_[a]], load_ / (m * p_.moment_arm_ratio[active_[a]])).slope;
    while (!ok) {
        if (!std::isfinite(norm2)) {
            status_ = LoadSharingStatus::failure;
            message_ = "non-finite residual (check the local laws and the compliance matrix)";
            return false;
        }
        if (iterations_ >= o_.max_iterations) {
            status_ = LoadSharingStatus::max_iterations;
            message_ = "Newton iteration limit reached";
            return false;
        }
        ++iterations_;
        // Scaled unknowns F/W and Δ/(λ_s W) keep every Jacobian entry O(1) for any load and stiffness.
        for (int a = 0; a < m; ++a) {
            for (int b = 0; b < m; ++b) jac(a, b) = p_.compliance(active_[a], active_[b]) / compliance_;
            jac(a, a) += slopes[a] / compliance_;
            jac(a, m) = -p_.moment_arm_ratio[active_[a]];
            jac(m, a) = p_.moment_arm_ratio[active_[a]];
            step[a] = -r[a] / (compliance_ * load_);
        }
        jac(m, m) = 0;
        step[m] = -r[m] / load_;
        const Eigen::PartialPivLU<Mat> lu(jac);
        // Partial pivoting does not reveal rank reliably, but a singular working set shows as a pivot
        // at rounding level against the O(1) entries of the scaled matrix.
        if (!(lu.matrixLU().diagonal().cwiseAbs().minCoeff() > 64 * kEps * jac.cwiseAbs().maxCoeff())) {
            status_ = LoadSharingStatus::failure;
            message_ = "singular working set (contacts without compliance share the load indeterminately)";
            return false;
        }
        step = lu.solve(step);
        // Backtracking on the residual norm: full Newton steps almost always pass.
        double t = 1;
        bool accepted = false;
        for (int halving = 0; halving < 40; ++halving, t *= 0.5) {
            f_trial = f;
            for (int a = 0; a < m; ++a) f_trial[active_[a]] += t * load_ * step[a];
            const double ste_trial = ste + t * compliance_ * load_ * step[m];
            bool trial_ok = false;
            const double trial_norm2 = residual(f_trial, ste_trial, r_trial, slopes_trial, trial_ok);
            if (trial_ok || trial_norm2 <= (1 - 1e-4 * t) * norm2) {
                f.swap(f_trial);
                r.swap(r_trial);
                slopes.swap(slopes_trial);
                ste = ste_trial;
                norm2 = trial_norm2;
                ok = trial_ok;
                accepted = true;
                break;
            }
        }
        if (!accepted) {
            status_ = LoadSharingStatus::failure;
            message_ =
                "line search failed to reduce the residual (scaled norm " + std::to_string(std::sqrt(norm2)) + ")";
            return false;
        }
    }
    y_ = f;
    ste_y_ = ste;
    return true;
}

template <int MaxN>
LoadSharingResult Solver<MaxN>::run() {
    LoadSharingResult res;
    load_ = p_.total_load;
    const VectorXd& g = p_.separation;
    const VectorXd& c = p_.moment_arm_ratio;
    int first = 0;
    for (int i = 1; i < n_; ++i)
        if (g[i] / c[i] < g[first] / c[first]) first = i;

    f_ = Vec::Zero(n_);
    if (load_ == 0) {  // rigid-body contact: the first contact to close just touches
        ste_ = g[first] / c[first];
        status_ = LoadSharingStatus::converged;
        finish(res);
        return res;
    }

    // Scales: compliance of the stiffest-to-load contact path (Λ_ii + slope of δ_i at W).
    compliance_ = 0;
    for (int i = 0; i < n_; ++i) {
        if (std::holds_alternative<std::monostate>(laws_[i])) continue;
        const double floor = (std::holds_alternative<HertzLaw>(laws_[i]) ? kHertzSlopeFloor : kUserSlopeFloor) * load_;
        floor_slope_[i] = evaluate_law(laws_[i], floor).slope;
    }
    for (int i = 0; i < n_; ++i) {
        const double slope =
            std::holds_alternative<std::monostate>(laws_[i]) ? 0.0 : evaluate_law(laws_[i], load_).slope;
        compliance_ = std::max(compliance_, p_.compliance(i, i) + (std::isfinite(slope) ? slope : 0.0));
    }
    if (!(compliance_ > 0)) compliance_ = 1;  // rigid contacts: any unit will do
    const double gap_tol = o_.gap_tolerance * (compliance_ * load_ + g.cwiseAbs().maxCoeff());

    // Initial working set: every contact that closes before the STE of the first contact carrying W
    // alone (an upper bound of Δ when the contacts do not unload each other), with W split evenly.
    // A wrong guess costs one release; a right one saves a working set per contact.
    const double ste_alone =
        (g[first] + p_.compliance(first, first) * load_ / c[first] + local(first, load_ / c[first]).approach) /
        c[first];
    double c_sum = 0;
    for (int i = 0; i < n_; ++i)
        if (i == first || g[i] / c[i] < ste_alone) {
            active_.push_back(i);
            c_sum += c[i];
        }
    for (int i : active_) f_[i] = load_ / c_sum;
    ste_ = ste_alone;

    int changes = 0;
    const int max_changes = 4 * n_ + o_.max_iterations;
    while (status_ == LoadSharingStatus::not_computed) {
        if (changes > max_changes) {
            status_ = LoadSharingStatus::max_iterations;
            message_ = "active-set change limit reached";
            break;
        }
        if (!solve_working_set()) break;
        // Release: step from the feasible iterate towards the minimiser until the first load reaches 0.
        double t = 1;
        int blocking = -1;
        for (int i : active_)
            if (y_[i] < 0 && f_[i] / (f_[i] - y_[i]) < t) {
                t = f_[i] / (f_[i] - y_[i]);
                blocking = i;
            }
        if (blocking >= 0) {
            for (int i : active_) f_[i] = std::max(0.0, f_[i] + t * (y_[i] - f_[i]));
            f_[blocking] = 0;
            ste_ += t * (ste_y_ - ste_);
            const auto before = active_.size();
            std::erase_if(active_, [&](int i) { return f_[i] <= 0; });
            if (active_.empty()) {  // impossible while cᵀF = W > 0; never loop on an empty set
                status_ = LoadSharingStatus::failure;
                message_ = "all contacts released";
                break;
            }
            changes += int(before - active_.size());
            continue;
        }
        f_ = y_;
        ste_ = ste_y_;
        // Add the most penetrating inactive contact, if any.
        int worst = -1;
        double worst_gap = -gap_tol;
        for (int i = 0; i < n_; ++i) {
            if (std::find(active_.begin(), active_.end(), i) != active_.end()) continue;
            double w = g[i] - c[i] * ste_;
            for (int j : active_) w += p_.compliance(i, j) * f_[j];
            if (w < worst_gap) {
                worst_gap = w;
                worst = i;
            }
        }
        if (worst < 0) {
            status_ = LoadSharingStatus::converged;
            break;
        }
        active_.push_back(worst);
        ++changes;
    }
    res.active_set_changes = changes;
    finish(res);
    return res;
}

template <int MaxN>
void Solver<MaxN>::finish(LoadSharingResult& res) const {
    res.status = status_;
    res.message = message_;
    res.iterations = iterations_;
    res.ste = ste_;
    res.loads = f_;
    const VectorXd& c = p_.moment_arm_ratio;
    res.gaps = p_.compliance * f_ + p_.separation - c * ste_;
    for (int i = 0; i < n_; ++i) res.gaps[i] += local(i, f_[i]).approach;
    res.max_penetration = std::max(0.0, -res.gaps.minCoeff());
    if (load_ > 0) {
        res.torque_residual = std::abs(c.dot(f_) - load_) / load_;
        res.max_complementarity = f_.cwiseProduct(res.gaps).cwiseAbs().maxCoeff() / load_;
    }
}

}  // namespace

const char* to_string(LoadSharingStatus s) {
    switch (s) {
        case LoadSharingStatus::not_computed:
            return "not computed";
        case LoadSharingStatus::converged:
            return "converged";
        case LoadSharingStatus::max_iterations:
            return "max iterations";
        case LoadSharingStatus::failure:
            return "failure";
    }
    return "?";
}

void validate_load_sharing_problem(const LoadSharingProblem& p) {
    const auto n = p.separation.size();
    if (n < 1) throw input_error(kWhere, "separation.size()", n, ">= 1 candidate contact");
    if (p.compliance.rows() != n || p.compliance.cols() != n)
        throw input_error(kWhere, "compliance.rows() x cols()",
                          std::to_string(p.compliance.rows()) + " x " + std::to_string(p.compliance.cols()),
                          "n x n with n = separation.size() = " + std::to_string(n));
    if (p.moment_arm_ratio.size() != n)
        throw input_error(kWhere, "moment_arm_ratio.size()", p.moment_arm_ratio.size(),
                          "== separation.size() = " + std::to_string(n));
    if (!p.local.empty() && Eigen::Index(p.local.size()) != n)
        throw input_error(kWhere, "local.size()", p.local.size(), "0 or separation.size() = " + std::to_string(n));
    if (!(std::isfinite(p.total_load) && p.total_load >= 0))
        throw input_error(kWhere, "total_load", p.total_load, "0 <= W < inf [N]");
    const double scale = p.compliance.cwiseAbs().maxCoeff();
    for (int i = 0; i < int(n); ++i) {
        if (!std::isfinite(p.separation[i]))
            throw input_error(kWhere, index_key("separation", i), p.separation[i], "finite [mm]");
        const double ci = p.moment_arm_ratio[i];
        if (!(std::isfinite(ci) && ci > 0))
            throw input_error(kWhere, index_key("moment_arm_ratio", i), ci, "0 < c < inf");
        const double lii = p.compliance(i, i);
        if (!(std::isfinite(lii) && lii >= 0))
            throw input_error(kWhere, index_key("compliance", i, i), lii, "0 <= diagonal < inf [mm/N]");
        for (int j = 0; j < i; ++j) {
            const double lij = p.compliance(i, j), lji = p.compliance(j, i);
            if (!(std::abs(lij - lji) <= 1e-10 * scale))
                throw input_error(kWhere, index_key("compliance", i, j), lij,
                                  "symmetry: |L(i,j) - L(j,i)| <= 1e-10 max|L| (L(j,i) = " + std::to_string(lji) + ")");
            if (!(std::abs(lij) <= std::sqrt(lii * p.compliance(j, j)) + 1e-10 * scale))
                throw input_error(kWhere, index_key("compliance", i, j), lij,
                                  "positive semi-definiteness: |L(i,j)| <= sqrt(L(i,i) L(j,j))");
        }
        if (p.local.empty()) continue;
        if (const auto* h = std::get_if<HertzContact>(&p.local[i]); h && !hertz_contact_is_valid(*h))
            validate_hertz_contact(*h, std::string(kWhere) + "." + index_key("local", i));
        else if (const auto* u = std::get_if<LocalLaw>(&p.local[i]); u && !*u)
            throw input_error(kWhere, index_key("local", i), "empty std::function", "a callable local law");
    }
}

LoadSharingResult solve_load_sharing(const LoadSharingProblem& p, const LoadSharingOptions& options) {
    validate_load_sharing_problem(p);
    if (options.max_iterations < 1)
        throw input_error("LoadSharingOptions", "max_iterations", options.max_iterations, ">= 1");
    if (!(options.tolerance > 0 && options.tolerance <= 1e-3))
        throw input_error("LoadSharingOptions", "tolerance", options.tolerance, "0 < tol <= 1e-3");
    if (!(options.gap_tolerance >= 0 && options.gap_tolerance <= 1e-3))
        throw input_error("LoadSharingOptions", "gap_tolerance", options.gap_tolerance, "0 <= tol <= 1e-3");
    if (p.separation.size() <= kSmall) return Solver<kSmall>(p, options).run();
    return Solver<Eigen::Dynamic>(p, options).run();
}

}  // namespace gearopt::contact
