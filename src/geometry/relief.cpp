// Tip and root relief as functions of the roll angle (see the header).
#include <gearopt/geometry/relief.hpp>

#include <gearopt/common/error.hpp>

#include <cmath>
#include <numbers>
#include <sstream>

namespace gearopt {

const char* to_string(ReliefShape s) { return s == ReliefShape::linear ? "linear" : "parabolic"; }

ReliefDesign no_relief(const PairGeometry& g) {
    ReliefDesign d;
    d.pinion = {g.roll1.pitch, 0.0, g.roll1.pitch, 0.0};
    d.gear = {g.roll2.pitch, 0.0, g.roll2.pitch, 0.0};
    return d;
}

double relief_um(const FlankRelief& f, ReliefShape shape, double xi, double root_end_roll, double tip_roll) {
    const double p = shape == ReliefShape::linear ? 1.0 : 2.0;
    if (xi > f.tip_start_roll && f.tip_mag_um != 0.0) {
        const double len = tip_roll - f.tip_start_roll;
        if (len <= 1e-12) return 0.0;  // a relief of zero length removes nothing from the profile
        return f.tip_mag_um * std::pow((xi - f.tip_start_roll) / len, p);
    }
    if (xi < f.root_start_roll && f.root_mag_um != 0.0) {
        const double len = f.root_start_roll - root_end_roll;
        if (len <= 1e-12) return 0.0;
        return f.root_mag_um * std::pow((f.root_start_roll - xi) / len, p);
    }
    return 0.0;
}

double relief_um(const ReliefDesign& d, const PairGeometry& g, int gear_index, double xi) {
    const RollAngles& ra = gear_index == 0 ? g.roll1 : g.roll2;
    return relief_um(gear_index == 0 ? d.pinion : d.gear, d.shape, xi, ra.sap, ra.tip);
}

void validate_relief(const ReliefDesign& d, const PairGeometry& g, const std::string& where) {
    constexpr double deg = 180.0 / std::numbers::pi;
    constexpr double tol = 1e-9;
    auto range = [](double lo, double hi) {
        std::ostringstream s;
        s.precision(6);
        s << std::fixed << "the allowed range [" << lo * deg << ", " << hi * deg << "] deg";
        return s.str();
    };
    for (int k = 0; k < 2; ++k) {
        const FlankRelief& f = k == 0 ? d.pinion : d.gear;
        const RollAngles& ra = k == 0 ? g.roll1 : g.roll2;
        const std::string name = k == 0 ? "relief.pinion" : "relief.gear";
        require(f.tip_start_roll >= ra.pitch - tol && f.tip_start_roll <= ra.tip + tol, where, name + ".tip_start_roll_deg",
                f.tip_start_roll * deg,
                range(ra.pitch, ra.tip) + " (from the operating pitch point to the tip)");
        require(f.root_start_roll >= ra.sap - tol && f.root_start_roll <= ra.pitch + tol, where,
                name + ".root_start_roll_deg", f.root_start_roll * deg,
                range(ra.sap, ra.pitch) + " (from the start of active profile to the operating pitch point)");
        require(f.tip_mag_um >= 0, where, name + ".tip_mag_um", f.tip_mag_um, "the rule: magnitude >= 0 um");
        require(f.root_mag_um >= 0, where, name + ".root_mag_um", f.root_mag_um, "the rule: magnitude >= 0 um");
    }
}

double start_roll(const ReliefStart& s, bool tip, const GearGeometry& gg, const RollAngles& ra) {
    switch (s.form) {
        case StartForm::roll_deg: return s.value * std::numbers::pi / 180.0;
        case StartForm::length_mm: return tip ? ra.tip - s.value / gg.rb : ra.sap + s.value / gg.rb;
        case StartForm::diameter_mm: {
            const double q = 0.5 * s.value / gg.rb;
            return q >= 1.0 ? std::sqrt(q * q - 1.0) : std::nan("");
        }
    }
    return std::nan("");
}

ReliefStartForms start_forms(const FlankRelief& f, const GearGeometry& gg, const RollAngles& ra) {
    constexpr double deg = 180.0 / std::numbers::pi;
    return {f.tip_start_roll * deg,  gg.rb * (ra.tip - f.tip_start_roll),  2.0 * gg.radius_at_roll(f.tip_start_roll),
            f.root_start_roll * deg, gg.rb * (f.root_start_roll - ra.sap), 2.0 * gg.radius_at_roll(f.root_start_roll)};
}

std::vector<KChartPoint> kchart(const ReliefDesign& d, const PairGeometry& g, int n) {
    std::vector<KChartPoint> out;
    out.reserve(2 * n);
    for (int k = 0; k < 2; ++k) {
        const RollAngles& ra = k == 0 ? g.roll1 : g.roll2;
        const GearGeometry& gg = k == 0 ? g.pinion : g.gear;
        for (int i = 0; i < n; ++i) {
            const double xi = ra.sap + (ra.tip - ra.sap) * i / (n - 1);
            out.push_back({k, xi * 180.0 / std::numbers::pi, 2.0 * gg.radius_at_roll(xi), relief_um(d, g, k, xi)});
        }
    }
    return out;
}

}  // namespace gearopt
