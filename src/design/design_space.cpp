// The relief design space and its manufacturing limits (see the header).
#include <gearopt/design/design_space.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/common/units.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace gearopt::design {

namespace {
constexpr const char* kReliefKeys[4] = {"pinion.tip", "pinion.root", "gear.tip", "gear.root"};

std::string key_of(std::size_t r, const char* what) {
    return std::string("design_space.") + kReliefKeys[r] + "_" + what;
}
}  // namespace

void DesignSpaceSettings::validate(const std::string& where) const {
    if (min_length_mm)
        require(std::isfinite(*min_length_mm) && *min_length_mm >= 0, where, "design_space.min_length_mm",
                *min_length_mm, "the rule: min_length_mm >= 0");
    require(std::isfinite(max_slope_um_per_mm) && max_slope_um_per_mm > 0, where, "design_space.max_slope_um_per_mm",
            max_slope_um_per_mm, "the rule: max_slope_um_per_mm > 0");
    require(std::isfinite(magnitude_resolution_um) && magnitude_resolution_um >= 0, where,
            "design_space.magnitude_resolution_um", magnitude_resolution_um, "the rule: magnitude_resolution_um >= 0");
    for (std::size_t r = 0; r < 4; ++r) {
        const ReliefRangeSettings& s = reliefs[r];
        if (s.magnitude_um)
            require(
                (*s.magnitude_um)[0] >= 0 && (*s.magnitude_um)[0] < (*s.magnitude_um)[1] && (*s.magnitude_um)[1] <= 500,
                where, key_of(r, "magnitude_um"), (*s.magnitude_um)[1], "the rule: [lo, hi] with 0 <= lo < hi <= 500");
        if (s.fixed_magnitude_um)
            require(*s.fixed_magnitude_um >= 0 && *s.fixed_magnitude_um <= 500, where, key_of(r, "magnitude_um"),
                    *s.fixed_magnitude_um, "the rule: 0 <= magnitude <= 500 um");
        if (s.length_mm)
            require((*s.length_mm)[0] >= 0 && (*s.length_mm)[0] < (*s.length_mm)[1], where, key_of(r, "length_mm"),
                    (*s.length_mm)[1], "the rule: [lo, hi] with 0 <= lo < hi");
        if (s.fixed_length_mm)
            require(*s.fixed_length_mm >= 0, where, key_of(r, "length_mm"), *s.fixed_length_mm,
                    "the rule: length >= 0");
    }
}

DesignSpace DesignSpace::table1(const PairGeometry& g, double max_magnitude_um) {
    DesignSpace d;
    d.ends_ = {End{g.pinion.rb, g.roll1.tip, true, "pinion tip"}, End{g.pinion.rb, g.roll1.sap, false, "pinion root"},
               End{g.gear.rb, g.roll2.tip, true, "gear tip"}, End{g.gear.rb, g.roll2.sap, false, "gear root"}};
    for (const RollAngles* ra : {&g.roll1, &g.roll2}) {
        d.full_.lower.insert(d.full_.lower.end(), {ra->pitch * kDegPerRad, 0.0, ra->sap * kDegPerRad, 0.0});
        d.full_.upper.insert(d.full_.upper.end(),
                             {ra->tip * kDegPerRad, max_magnitude_um, ra->pitch * kDegPerRad, max_magnitude_um});
    }
    d.fixed_ = d.full_.lower;
    for (std::size_t k = 0; k < 8; ++k) d.free_.push_back(k);
    return d;
}

DesignSpace DesignSpace::resolve(const PairGeometry& g, const DesignSpaceSettings& s, double max_magnitude_um) {
    s.validate("design space");
    DesignSpace d = table1(g, max_magnitude_um);
    // The boundary point between the tip and root ranges: the pitch point moved into single contact.
    const double split = g.B <= g.D ? std::clamp(g.C, g.B, g.D) : g.C;
    const double split1 = split / g.pinion.rb, split2 = (g.T1T2 - split) / g.gear.rb;
    d.full_.lower = {split1 * kDegPerRad, 0.0, g.roll1.sap * kDegPerRad, 0.0,
                     split2 * kDegPerRad, 0.0, g.roll2.sap * kDegPerRad, 0.0};
    d.full_.upper = {g.roll1.tip * kDegPerRad, max_magnitude_um, split1 * kDegPerRad, max_magnitude_um,
                     g.roll2.tip * kDegPerRad, max_magnitude_um, split2 * kDegPerRad, max_magnitude_um};
    const double flank_lo[4] = {g.roll1.sap, g.roll1.sap, g.roll2.sap, g.roll2.sap};
    const double flank_hi[4] = {g.roll1.tip, g.roll1.tip, g.roll2.tip, g.roll2.tip};
    std::vector<bool> fixed(8, false);
    for (std::size_t r = 0; r < 4; ++r) {
        const ReliefRangeSettings& rs = s.reliefs[r];
        const std::size_t is = 2 * r, im = 2 * r + 1;
        const End& e = d.ends_[r];
        const double flank_length = e.rb * (flank_hi[r] - flank_lo[r]);
        auto check_length = [&](double L, const char* what) {
            require(
                L <= flank_length * (1 + 1e-12), "design space", key_of(r, what), L,
                "the rule: at most the active flank, " + std::to_string(flank_length) + " mm on the line of action");
        };
        if (!rs.allowed) {
            d.full_.lower[im] = d.full_.upper[im] = 0.0;
            d.full_.lower[is] = d.full_.upper[is] = e.end * kDegPerRad;
            fixed[is] = fixed[im] = true;
            continue;
        }
        if (rs.length_mm) {
            check_length((*rs.length_mm)[1], "length_mm");
            const double a = d.start_of(r, (*rs.length_mm)[0]), b = d.start_of(r, (*rs.length_mm)[1]);
            d.full_.lower[is] = std::min(a, b);
            d.full_.upper[is] = std::max(a, b);
        }
        if (rs.fixed_length_mm) {
            check_length(*rs.fixed_length_mm, "length_mm");
            d.full_.lower[is] = d.full_.upper[is] = d.start_of(r, *rs.fixed_length_mm);
            fixed[is] = true;
        }
        if (rs.magnitude_um) d.full_.lower[im] = (*rs.magnitude_um)[0], d.full_.upper[im] = (*rs.magnitude_um)[1];
        if (rs.fixed_magnitude_um) {
            d.full_.lower[im] = d.full_.upper[im] = *rs.fixed_magnitude_um;
            fixed[im] = true;
        }
    }
    d.free_.clear();
    for (std::size_t k = 0; k < 8; ++k)
        if (!fixed[k]) d.free_.push_back(k);
    d.fixed_ = d.full_.lower;
    d.limited_ = s.manufacturing_limits;
    d.min_length_ = s.min_length_mm.value_or(DesignSpaceSettings::kMinLengthShare * (g.E - g.A));
    d.max_slope_ = s.max_slope_um_per_mm;
    d.resolution_ = s.magnitude_resolution_um;
    for (std::size_t r = 0; r < 4 && d.limited_; ++r)  // a fixed relief must obey the limits itself
        if (fixed[2 * r] && fixed[2 * r + 1] && d.full_.lower[2 * r + 1] > 0) {
            const double L = d.length_of(r, d.full_.lower[2 * r]), C = d.full_.lower[2 * r + 1];
            require(L >= d.min_length_ * (1 - 1e-12) && C <= d.max_slope_ * L * (1 + 1e-12), "design space",
                    key_of(r, "length_mm"), L,
                    "the rule: a fixed relief of " + std::to_string(C) + " um needs a length >= min_length_mm and " +
                        "magnitude / length <= max_slope_um_per_mm");
        }
    require(!d.free_.empty(), "design space", "design_space", "every parameter fixed",
            "the rule: at least one relief parameter to optimise");
    return d;
}

opt::Bounds DesignSpace::bounds() const {
    opt::Bounds b;
    for (std::size_t k : free_) {
        if (limited_ && k % 2 == 0) {  // a length position
            b.lower.push_back(0.0), b.upper.push_back(1.0);
        } else if (limited_) {  // a magnitude: at most what the slope allows at the longest length
            b.lower.push_back(full_.lower[k]), b.upper.push_back(magnitude_max(k / 2));
        } else {
            b.lower.push_back(full_.lower[k]), b.upper.push_back(full_.upper[k]);
        }
    }
    return b;
}

void DesignSpace::length_range(std::size_t r, double& lo, double& hi) const {
    const double a = length_of(r, full_.lower[2 * r]), b = length_of(r, full_.upper[2 * r]);
    lo = std::min(a, b), hi = std::max(a, b);
}

double DesignSpace::magnitude_max(std::size_t r) const {
    double lo = 0, hi = 0;
    length_range(r, lo, hi);
    if (hi < min_length_) return full_.lower[2 * r + 1];  // no room for a relief of the minimum length
    return std::max(full_.lower[2 * r + 1], std::min(full_.upper[2 * r + 1], max_slope_ * hi));
}

double DesignSpace::shortest(std::size_t r, double C) const {
    double lo = 0, hi = 0;
    length_range(r, lo, hi);
    return C > 0 ? std::min(hi, std::max({lo, min_length_, C / max_slope_})) : lo;
}

double DesignSpace::length_of(std::size_t r, double start_deg) const {
    const End& e = ends_[r];
    const double xi = start_deg * kRadPerDeg;
    return e.tip ? e.rb * (e.end - xi) : e.rb * (xi - e.end);
}

double DesignSpace::start_of(std::size_t r, double length_mm) const {
    const End& e = ends_[r];
    return (e.tip ? e.end - length_mm / e.rb : e.end + length_mm / e.rb) * kDegPerRad;
}

std::vector<double> DesignSpace::full(std::span<const double> x) const {
    if (x.size() != free_.size())
        throw InputError("DesignSpace: a design has " + std::to_string(free_.size()) + " free parameters, got " +
                         std::to_string(x.size()));
    std::vector<double> v = fixed_;
    for (std::size_t i = 0; i < free_.size(); ++i) v[free_[i]] = x[i];
    // Without limits a design is taken as it is (also outside the box: the reliability study's perturbed
    // designs).
    if (!limited_) return v;
    // With them each relief is (magnitude C, length position u): the length runs from the shortest the limits
    // allow for C to the longest of its range as u runs from 0 to 1; a fixed length is kept.
    for (std::size_t r = 0; r < 4; ++r) {
        const std::size_t is = 2 * r, im = 2 * r + 1;
        const double C = std::clamp(v[im], full_.lower[im], magnitude_max(r));
        v[im] = C;
        if (full_.lower[is] == full_.upper[is]) continue;  // a fixed start (length)
        double lo = 0, hi = 0;
        length_range(r, lo, hi);
        const double L_min = shortest(r, C);
        v[is] = start_of(r, L_min + std::clamp(v[is], 0.0, 1.0) * (hi - L_min));
    }
    return v;
}

std::vector<double> DesignSpace::free(std::span<const double> full_design) const {
    if (full_design.size() != 8)
        throw InputError("DesignSpace: a full design has 8 parameters, got " + std::to_string(full_design.size()));
    std::vector<double> x;
    for (std::size_t k : free_) {
        if (!limited_) {
            x.push_back(full_design[k]);
            continue;
        }
        const std::size_t r = k / 2;
        const double C = std::clamp(full_design[2 * r + 1], full_.lower[2 * r + 1], magnitude_max(r));
        if (k % 2 == 1) {
            x.push_back(C);
            continue;
        }
        double lo = 0, hi = 0;
        length_range(r, lo, hi);
        const double L_min = shortest(r, C), L = length_of(r, full_design[k]);
        x.push_back(hi > L_min ? std::clamp((L - L_min) / (hi - L_min), 0.0, 1.0) : 0.0);
    }
    return x;
}

std::vector<double> DesignSpace::reported(std::span<const double> full_design) const {
    std::vector<double> v(full_design.begin(), full_design.end());
    if (!limited_) return v;
    for (std::size_t r = 0; r < 4; ++r)
        if (v[2 * r + 1] < resolution_) {  // no relief: its start goes to its end (zero length)
            v[2 * r + 1] = 0.0;
            v[2 * r] = ends_[r].end * kDegPerRad;
        }
    return v;
}

std::string DesignSpace::describe() const {
    std::ostringstream o;
    char b[200];
    for (std::size_t r = 0; r < 4; ++r) {
        const double L_a = length_of(r, full_.lower[2 * r]), L_b = length_of(r, full_.upper[2 * r]);
        std::snprintf(b, sizeof b, "  %-12s magnitude %7.2f .. %7.2f um, length %7.3f .. %7.3f mm\n", ends_[r].name,
                      full_.lower[2 * r + 1], full_.upper[2 * r + 1], std::min(L_a, L_b), std::max(L_a, L_b));
        o << b;
    }
    if (limited_) {
        std::snprintf(b, sizeof b,
                      "  limits: length >= %.3f mm, slope <= %.3g um/mm, magnitudes below %.3g um are no relief\n",
                      min_length_, max_slope_, resolution_);
        o << b;
    } else {
        o << "  no manufacturing limits\n";
    }
    return o.str();
}

}  // namespace gearopt::design
