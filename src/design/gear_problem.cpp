// The 8-parameter relief design problem (see the header).
#include <gearopt/design/gear_problem.hpp>

#include <gearopt/common/units.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/geometry/relief_parameters.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

namespace gearopt::design {

namespace {}  // namespace

std::string to_string(GearObjective o) { return o == GearObjective::peak_to_peak ? "peak_to_peak" : "harmonics"; }

GearReliefProblem::GearReliefProblem(std::shared_ptr<const contact::MeshModel> model, ReliefShape shape,
                                     GearObjective objective, double torque_Nmm, double max_magnitude_um)
    : GearReliefProblem(model, shape, objective, torque_Nmm,
                        (require(max_magnitude_um > 0 && max_magnitude_um <= 500, "optimizer", "max_magnitude_um",
                                 max_magnitude_um, "the rule: 0 < magnitude <= 500 um"),
                         DesignSpace::table1(model->geometry(), max_magnitude_um))) {}

GearReliefProblem::GearReliefProblem(std::shared_ptr<const contact::MeshModel> model, ReliefShape shape,
                                     GearObjective objective, double torque_Nmm, DesignSpace space)
    : model_(std::move(model)), shape_(shape), objective_(objective), torque_(torque_Nmm), space_(std::move(space)) {
    require(torque_Nmm > 0 && std::isfinite(torque_Nmm), "optimizer", "pair.torque_Nmm", torque_Nmm,
            "the rule: torque > 0 (unloaded, the STE is only the separation, and its extremes are not located)");
    if (objective_ == GearObjective::harmonics && model_->positions().size() < 15)
        throw input_error("optimizer", "contact.positions", model_->positions().size(),
                          "the rule: the harmonic objective needs at least 15 positions (7 harmonics)");
    if (objective_ == GearObjective::harmonics) dft_ = std::make_shared<const RealDft>(int(model_->positions().size()));
}

const std::vector<std::string>& GearReliefProblem::parameter_names() {
    static const std::vector<std::string> n{
        "pinion.tip_start_roll_deg", "pinion.tip_mag_um", "pinion.root_start_roll_deg", "pinion.root_mag_um",
        "gear.tip_start_roll_deg",   "gear.tip_mag_um",   "gear.root_start_roll_deg",   "gear.root_mag_um"};
    return n;
}

std::vector<unsigned> GearReliefProblem::paper_bits() { return {11, 6, 11, 6, 11, 6, 11, 6}; }

std::vector<std::string> GearReliefProblem::free_parameter_names() const {
    static const std::vector<std::string> positions{
        "pinion.tip_length_position", "", "pinion.root_length_position", "",
        "gear.tip_length_position",   "", "gear.root_length_position",   ""};
    std::vector<std::string> n;
    for (std::size_t k : space_.free_indices())
        n.push_back(space_.limited() && k % 2 == 0 ? positions[k] : parameter_names()[k]);
    return n;
}

ReliefDesign GearReliefProblem::reported_design(std::span<const double> x) const {
    const std::vector<double> f = space_.reported(space_.full(x));
    ReliefDesign d;
    d.shape = shape_;
    d.pinion = {f[0] * kRadPerDeg, f[1], f[2] * kRadPerDeg, f[3]};
    d.gear = {f[4] * kRadPerDeg, f[5], f[6] * kRadPerDeg, f[7]};
    return d;
}

std::vector<unsigned> GearReliefProblem::ga_bits(unsigned roll_bits, unsigned magnitude_bits) const {
    std::vector<unsigned> b;
    for (std::size_t k : space_.free_indices()) b.push_back(k % 2 == 0 ? roll_bits : magnitude_bits);
    return b;
}

std::vector<std::size_t> GearReliefProblem::ga_string_order() const {
    // The paper's order of the full vector, restricted to the free parameters (their positions in x).
    const std::vector<std::size_t>& f = space_.free_indices();
    std::vector<std::size_t> order;
    for (std::size_t k : paper_string_order()) {
        const auto it = std::find(f.begin(), f.end(), k);
        if (it != f.end()) order.push_back(static_cast<std::size_t>(it - f.begin()));
    }
    return order;
}

std::vector<std::vector<double>> GearReliefProblem::resolution_choices(std::span<const double> x) const {
    const double res = space_.limited() ? space_.resolution_um() : 0.0;
    const opt::Bounds b = space_.bounds();
    const std::vector<std::size_t>& f = space_.free_indices();
    std::vector<std::size_t> small;  // free coordinates of the magnitudes strictly between 0 and the resolution
    for (std::size_t j = 0; j < f.size(); ++j)
        if (f[j] % 2 == 1 && x[j] > 0.0 && x[j] < res) small.push_back(j);
    std::vector<std::vector<double>> out;
    for (std::size_t mask = 0; mask < (std::size_t{1} << small.size()); ++mask) {
        std::vector<double> y(x.begin(), x.end());
        for (std::size_t i = 0; i < small.size(); ++i)
            y[small[i]] = (mask >> i) & 1 ? std::min(res, b.upper[small[i]]) : 0.0;
        out.push_back(std::move(y));
    }
    return out;
}

std::vector<double> GearReliefProblem::canonical(std::span<const double> x) const {
    std::vector<double> f = space_.full(x);
    const opt::Bounds& b = space_.full_bounds();
    const double ends[4] = {model_->geometry().roll1.tip, model_->geometry().roll1.sap, model_->geometry().roll2.tip,
                            model_->geometry().roll2.sap};
    // A relief of no magnitude (to a nanometre, far below any resolution) has no start: it is set to the flank's
    // end, so designs that differ only there are one design.
    constexpr double kNoMagnitudeUm = 1e-3;
    for (std::size_t r = 0; r < 4; ++r)
        if (f[2 * r + 1] <= kNoMagnitudeUm) {
            f[2 * r + 1] = 0.0;
            f[2 * r] = std::clamp(ends[r] * kDegPerRad, b.lower[2 * r], b.upper[2 * r]);
        }
    return space_.free(f);
}

std::vector<int> GearReliefProblem::parameter_groups() const {
    static constexpr int kGroups[8] = {1, 1, 0, 0, 0, 0, 1, 1};
    std::vector<int> g;
    for (std::size_t k : space_.free_indices()) g.push_back(kGroups[k]);
    return g;
}

std::vector<std::size_t> GearReliefProblem::paper_string_order() {
    // Correlated groups act at the same end of the path of contact: the pinion tip with the gear root
    // (recess), the pinion root with the gear tip (approach). Fig. 3's order puts the second pair side by
    // side; this order (pinion tip, pinion root, gear root, gear tip) sets both pairs two groups apart,
    // the largest distance both can have at once in a string of four groups.
    return {0, 1, 2, 3, 6, 7, 4, 5};
}

namespace {
// One end of the path of contact: the tip relief of one gear and the root relief of its mate meet there
// (recess, E: pinion tip and gear root; approach, A: gear tip and pinion root). Lengths on the line of
// action from that end: L_Ca = r_b (ξ_tip − ξ_ts) from the tip, L_Cf = r_b (ξ_rs − ξ_sap) from the start of
// active profile.
struct PathEnd {
    FlankReliefParameters ReliefParameters::*tip_flank;   // the gear whose tip acts here
    FlankReliefParameters ReliefParameters::*root_flank;  // its mate, whose root acts here
    double tip_rb, tip_roll, root_rb, root_sap;

    double tip_length(const ReliefParameters& p) const {
        return tip_rb * (tip_roll - (p.*tip_flank).tip_start_roll_deg * kRadPerDeg);
    }
    double root_length(const ReliefParameters& p) const {
        return root_rb * ((p.*root_flank).root_start_roll_deg * kRadPerDeg - root_sap);
    }
    void set_tip_length(ReliefParameters& p, double L) const {
        (p.*tip_flank).tip_start_roll_deg = (tip_roll - L / tip_rb) * kDegPerRad;
    }
    void set_root_length(ReliefParameters& p, double L) const {
        (p.*root_flank).root_start_roll_deg = (root_sap + L / root_rb) * kDegPerRad;
    }
    double& tip_mag(ReliefParameters& p) const { return (p.*tip_flank).tip_mag_um; }
    double& root_mag(ReliefParameters& p) const { return (p.*root_flank).root_mag_um; }
    double tip_mag(const ReliefParameters& p) const { return (p.*tip_flank).tip_mag_um; }
    double root_mag(const ReliefParameters& p) const { return (p.*root_flank).root_mag_um; }
};
}  // namespace

std::vector<std::vector<double>> GearReliefProblem::alternative_designs(std::span<const double> xv) const {
    const opt::Bounds& fb = space_.full_bounds();
    const ReliefParameters x = from_design_vector(space_.full(xv));
    const ReliefParameters lo = from_design_vector(fb.lower), hi = from_design_vector(fb.upper);
    const PairGeometry& g = model_->geometry();
    const PathEnd recess{
        &ReliefParameters::pinion, &ReliefParameters::gear, g.pinion.rb, g.roll1.tip, g.gear.rb, g.roll2.sap};
    const PathEnd approach{
        &ReliefParameters::gear, &ReliefParameters::pinion, g.gear.rb, g.roll2.tip, g.pinion.rb, g.roll1.sap};
    // A magnitude below 1 % of its range counts as no relief: a transfer of it would be x itself.
    const double negligible = 0.01 * (hi.pinion.tip_mag_um - lo.pinion.tip_mag_um);
    std::vector<std::vector<double>> out;
    const std::vector<double> here = space_.free(to_design_vector(x));
    auto keep = [&](const ReliefParameters& p) {
        std::vector<double> y = to_design_vector(p);
        for (std::size_t k = 0; k < y.size(); ++k) y[k] = std::clamp(y[k], fb.lower[k], fb.upper[k]);
        std::vector<double> f = space_.free(y);
        if (f != here) out.push_back(std::move(f));  // a move that a fixed parameter undoes is no alternative
    };
    // Mate transfers: both reliefs of an end onto one gear, magnitude = the sum, length = the larger one's;
    // the emptied relief's start goes back to its end (zero length), the other end stays as it is.
    for (const PathEnd* e : {&recess, &approach}) {
        const double sum = e->tip_mag(x) + e->root_mag(x);
        const double L = e->tip_mag(x) >= e->root_mag(x) ? e->tip_length(x) : e->root_length(x);
        if (e->tip_mag(x) > negligible) {  // onto the root
            ReliefParameters r = x;
            e->tip_mag(r) = 0.0, e->set_tip_length(r, 0.0);
            e->root_mag(r) = sum, e->set_root_length(r, L);
            keep(r);
        }
        if (e->root_mag(x) > negligible) {  // onto the tip
            ReliefParameters t = x;
            e->root_mag(t) = 0.0, e->set_root_length(t, 0.0);
            e->tip_mag(t) = sum, e->set_tip_length(t, L);
            keep(t);
        }
    }
    // Long and short relief: each relieved end's reliefs (both gears) 1.5 times longer, and 1.5 times
    // shorter, on the line of action, magnitudes kept. Chosen on case D, seeds 1-60: factor 1.2 / 1.35 /
    // 1.5 / 1.8 gave 65 / 73 / 77 / 78 % of the runs within 1 % of the best-known (58 % without these
    // moves; README).
    constexpr double kLengthFactor = 1.5;
    for (const double f : {kLengthFactor, 1.0 / kLengthFactor}) {
        for (const PathEnd* e : {&recess, &approach}) {
            if (e->tip_mag(x) + e->root_mag(x) <= negligible) continue;  // no relief at that end
            ReliefParameters p = x;
            e->set_tip_length(p, f * e->tip_length(x));
            e->set_root_length(p, f * e->root_length(x));
            keep(p);
        }
    }
    // The two reliefs of an end swapped (each one's length and magnitude onto the other gear): the same
    // separation along the path, a different contact beyond it. And a single relief split into two, a
    // longer one of half the magnitude on its gear and a shorter one of half on the mate (a two-slope
    // separation, which approximates a curved relief: the basins the single reliefs do not reach).
    for (const PathEnd* e : {&recess, &approach}) {
        const double ct = e->tip_mag(x), cr = e->root_mag(x);
        if (ct <= negligible && cr <= negligible) continue;
        if (ct > negligible && cr > negligible) {
            ReliefParameters p = x;
            e->tip_mag(p) = cr, e->root_mag(p) = ct;
            e->set_tip_length(p, e->root_length(x));
            e->set_root_length(p, e->tip_length(x));
            keep(p);
            continue;
        }
        const double c = ct + cr, L = ct > cr ? e->tip_length(x) : e->root_length(x);
        for (const bool long_on_tip : {true, false}) {
            ReliefParameters p = x;
            e->tip_mag(p) = 0.5 * c, e->root_mag(p) = 0.5 * c;
            e->set_tip_length(p, long_on_tip ? kLengthFactor * L : L / kLengthFactor);
            e->set_root_length(p, long_on_tip ? L / kLengthFactor : kLengthFactor * L);
            keep(p);
        }
    }
    return out;
}

std::vector<std::vector<double>> GearReliefProblem::initial_designs() const {
    const PairGeometry& g = model_->geometry();
    const PathEnd recess{
        &ReliefParameters::pinion, &ReliefParameters::gear, g.pinion.rb, g.roll1.tip, g.gear.rb, g.roll2.sap};
    const PathEnd approach{
        &ReliefParameters::gear, &ReliefParameters::pinion, g.gear.rb, g.roll2.tip, g.pinion.rb, g.roll1.sap};
    // The double-contact zone at each end on the line of action: A..B at approach, D..E at recess.
    const double zone_approach = std::max(g.B - g.A, 0.0), zone_recess = std::max(g.E - g.D, 0.0);
    const double delta = nominal_load(g, torque_).deflection_um;
    const opt::Bounds& fb = space_.full_bounds();
    const ReliefParameters lo = from_design_vector(fb.lower);
    // One end's relief: kind 0 tip long, 1 root long, 2 tip short, 3 root short, 4 tip long + root short,
    // 5 root long + tip short (half the magnitude each).
    auto set_end = [&](ReliefParameters& p, const PathEnd& e, double zone, int kind, double c) {
        const double tip_L = kind == 0 || kind == 4 ? zone : kind == 2 || kind == 5 ? 0.5 * zone : 0.0;
        const double root_L = kind == 1 || kind == 5 ? zone : kind == 3 || kind == 4 ? 0.5 * zone : 0.0;
        const double share = kind >= 4 ? 0.5 : 1.0;
        e.set_tip_length(p, tip_L);
        e.set_root_length(p, root_L);
        e.tip_mag(p) = tip_L > 0 ? share * c : 0.0;
        e.root_mag(p) = root_L > 0 ? share * c : 0.0;
    };
    std::vector<std::vector<double>> out;
    auto add = [&](int kind_approach, int kind_recess, double factor) {
        ReliefParameters p = lo;
        const double c = std::min(factor * delta, fb.upper[1]);
        set_end(p, approach, zone_approach, kind_approach, c);
        set_end(p, recess, zone_recess, kind_recess, c);
        std::vector<double> y = to_design_vector(p);
        for (std::size_t k = 0; k < y.size(); ++k) y[k] = std::clamp(y[k], fb.lower[k], fb.upper[k]);
        out.push_back(space_.free(y));
    };
    for (const double f : {1.0, 0.6, 1.5})
        for (int k = 0; k < 6; ++k) add(k, k, f);
    for (int a = 0; a < 6; ++a)
        for (int r = 0; r < 6; ++r)
            if (a != r) add(a, r, 1.0);
    return out;
}

namespace {
ReliefDesign design_of(std::span<const double> x, ReliefShape shape) {
    ReliefDesign d;
    d.shape = shape;
    // The same degree-to-radian product as the config reader, so a result file reproduces exactly.
    d.pinion = {x[0] * kRadPerDeg, x[1], x[2] * kRadPerDeg, x[3]};
    d.gear = {x[4] * kRadPerDeg, x[5], x[6] * kRadPerDeg, x[7]};
    return d;
}
}  // namespace

ReliefDesign GearReliefProblem::design(std::span<const double> x) const { return design_of(space_.full(x), shape_); }

std::vector<double> GearReliefProblem::parameters(const ReliefDesign& d) const {
    return space_.free(std::vector<double>{d.pinion.tip_start_roll * kDegPerRad, d.pinion.tip_mag_um,
                                           d.pinion.root_start_roll * kDegPerRad, d.pinion.root_mag_um,
                                           d.gear.tip_start_roll * kDegPerRad, d.gear.tip_mag_um,
                                           d.gear.root_start_roll * kDegPerRad, d.gear.root_mag_um});
}

double GearReliefProblem::objective_of(const contact::SteEvaluation& e) const {
    if (objective_ == GearObjective::peak_to_peak) {
        if (!e.extrema_located)
            throw InputError("GearReliefProblem: the peak-to-peak objective needs an evaluation with located extrema");
        return e.peak_to_peak_um();
    }
    contact::SteRequest rq;
    rq.mean = false;
    rq.peak_to_peak = false;
    rq.harmonic_objective = true;
    return *contact::analyze_ste(e.ste_mm, e.total_load_N, rq, *dft_).harmonic_objective_um;
}

std::optional<double> GearReliefProblem::evaluate(std::span<const double> x) const {
    return evaluate_full(space_.full(x));
}

std::optional<double> GearReliefProblem::evaluate_full(std::span<const double> full_design) const {
    if (full_design.size() != 8)
        throw InputError("GearReliefProblem: a full design has 8 parameters, got " +
                         std::to_string(full_design.size()));
    contact::EvaluateOptions options;
    options.locate_extrema = objective_ == GearObjective::peak_to_peak;  // the harmonics need the samples only
    const contact::SteEvaluation e = model_->evaluate(design_of(full_design, shape_), torque_, options);
    if (!e.ok()) return std::nullopt;
    const double v = objective_of(e);
    if (!std::isfinite(v)) return std::nullopt;
    return v;
}

std::optional<opt::CurveEvaluation> GearReliefProblem::evaluate_curve(std::span<const double> x) const {
    if (!has_curve()) return opt::Problem::evaluate_curve(x);
    const contact::SteEvaluation e = model_->evaluate(design(x), torque_);
    if (!e.ok() || !e.extrema_located) return std::nullopt;
    opt::CurveEvaluation c;
    c.value = e.peak_to_peak_um();
    if (!std::isfinite(c.value)) return std::nullopt;
    // The samples (group 0, at fixed positions), then every located curve point (group 1 + its kind, at
    // its L0): all local extremes of the continuous curve, not only the global ones, so a minimax step
    // that lowers one maximum sees the others rise (the exchange of extreme positions).
    auto add = [&c](double ste_mm, int group, double position) {
        c.curve.push_back(1e3 * ste_mm);
        c.group.push_back(group);
        c.position.push_back(position);
    };
    for (Eigen::Index i = 0; i < e.ste_mm.size(); ++i) add(e.ste_mm[i], 0, static_cast<double>(i));
    for (const contact::CurvePoint& p : e.curve_points) add(p.ste_mm, 1 + static_cast<int>(p.kind), p.L0);
    return c;
}

}  // namespace gearopt::design
