// The design space ([design_space]): every kind of limit honoured by every design the optimizer can reach
// (least length, largest slope, the flank, ranges, fixed values, forbidden reliefs, the resolution of the
// report), the free <-> full round trip, and bad settings refused with the key.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <gearopt/common/error.hpp>
#include <gearopt/common/random.hpp>
#include <gearopt/design/design_space.hpp>
#include <gearopt/io/config.hpp>

#include <cmath>

// Inside the namespace, not `using namespace`: the unity batch of this folder must not see gearopt's names.
namespace gearopt {

namespace {

const PairGeometry& pair_d() {
    static const io::Case c = io::load_case(test::source_path("configs/paper_case_d.toml"));
    return c.geometry;
}

/// Length on the line of action [mm] of relief r (pinion tip, pinion root, gear tip, gear root) of a full design.
double length_mm(const PairGeometry& g, const std::vector<double>& f, std::size_t r) {
    const double xi = f[2 * r] * kRadPerDeg;
    switch (r) {
        case 0:
            return g.pinion.rb * (g.roll1.tip - xi);
        case 1:
            return g.pinion.rb * (xi - g.roll1.sap);
        case 2:
            return g.gear.rb * (g.roll2.tip - xi);
        default:
            return g.gear.rb * (xi - g.roll2.sap);
    }
}

/// Active flank length on the line of action of relief r's flank [mm].
double flank_mm(const PairGeometry& g, std::size_t r) {
    return r < 2 ? g.pinion.rb * (g.roll1.tip - g.roll1.sap) : g.gear.rb * (g.roll2.tip - g.roll2.sap);
}

/// `n` seeded uniform points of the space's box, its corners first.
std::vector<std::vector<double>> points(const design::DesignSpace& s, std::size_t n) {
    const opt::Bounds b = s.bounds();
    std::vector<std::vector<double>> p{b.lower, b.upper};
    Rng rng(7);
    while (p.size() < n) {
        std::vector<double> x(b.lower.size());
        for (std::size_t k = 0; k < x.size(); ++k) x[k] = b.lower[k] + rng.uniform() * (b.upper[k] - b.lower[k]);
        p.push_back(x);
    }
    return p;
}

}  // namespace

TEST_CASE("design space: every design obeys the least length, the largest slope and the flank", "[design][exact]") {
    const PairGeometry& g = pair_d();
    const design::DesignSpace s = design::DesignSpace::resolve(g, design::DesignSpaceSettings{}, 40.0);
    REQUIRE(s.limited());
    REQUIRE(s.dimension() == 8);
    CHECK(s.min_length_mm() == Approx(0.08 * (g.E - g.A)).epsilon(1e-12));  // the default: 8 % of the path
    CHECK(s.max_slope_um_per_mm() == 20.0);
    for (const auto& x : points(s, 400)) {
        const std::vector<double> f = s.full(x);
        for (std::size_t r = 0; r < 4; ++r) {
            const double C = f[2 * r + 1], L = length_mm(g, f, r);
            INFO("relief " << r << ": C = " << C << " um over L = " << L << " mm");
            CHECK(C >= 0.0);
            CHECK(C <= 40.0);
            CHECK(L <= flank_mm(g, r) * (1 + 1e-12));
            if (C > 0.0) {
                CHECK(L >= s.min_length_mm() * (1 - 1e-9));
                CHECK(C / L <= s.max_slope_um_per_mm() * (1 + 1e-9));
            }
        }
        // The round trip: the free parameters of a design of the space are the ones it came from.
        const std::vector<double> back = s.free(f);
        for (std::size_t k = 0; k < x.size(); ++k) CHECK(back[k] == Approx(x[k]).margin(1e-9));
    }
}

TEST_CASE("design space: ranges, fixed values and forbidden reliefs in drawing units", "[design][exact]") {
    const PairGeometry& g = pair_d();
    design::DesignSpaceSettings set;
    set.reliefs[0].allowed = false;                                 // no pinion tip relief
    set.reliefs[1].fixed_magnitude_um = 12.0;                       // pinion root magnitude fixed
    set.reliefs[2].magnitude_um = std::array<double, 2>{2.0, 6.0};  // gear tip magnitude range
    set.reliefs[3].length_mm = std::array<double, 2>{2.0, 3.0};     // gear root length range
    const design::DesignSpace s = design::DesignSpace::resolve(g, set, 40.0);
    CHECK(s.dimension() == 8 - 2 - 1);
    for (const auto& x : points(s, 300)) {
        const std::vector<double> f = s.full(x);
        CHECK(f[1] == 0.0);   // forbidden: no magnitude
        CHECK(f[3] == 12.0);  // fixed
        CHECK(f[5] >= 2.0);
        CHECK(f[5] <= 6.0);
        const double L = length_mm(g, f, 3);
        if (f[7] > 0.0) {
            CHECK(L >= 2.0 - 1e-9);
            CHECK(L <= 3.0 + 1e-9);
        }
    }
    // A fixed length: every design has it.
    design::DesignSpaceSettings fixed_length;
    fixed_length.reliefs[2].fixed_length_mm = 2.5;
    const design::DesignSpace t = design::DesignSpace::resolve(g, fixed_length, 40.0);
    CHECK(t.dimension() == 7);
    for (const auto& x : points(t, 50)) CHECK(length_mm(g, t.full(x), 2) == Approx(2.5).epsilon(1e-12));
}

TEST_CASE("design space: a magnitude below the resolution is reported as no relief", "[design][exact]") {
    const PairGeometry& g = pair_d();
    const design::DesignSpace s = design::DesignSpace::resolve(g, design::DesignSpaceSettings{}, 40.0);
    std::vector<double> f = s.full(s.bounds().upper);
    f[1] = 0.6;  // pinion tip: below 1 um
    f[5] = 1.4;  // gear tip: above
    const std::vector<double> r = s.reported(f);
    CHECK(r[1] == 0.0);
    CHECK(r[0] == Approx(g.roll1.tip * kDegPerRad).epsilon(1e-12));  // no relief: its start at the tip
    CHECK(r[5] == 1.4);
    CHECK(r[4] == f[4]);
}

TEST_CASE("design space: without the limits, the paper's Table 1 box, taken as it is", "[design][exact]") {
    const PairGeometry& g = pair_d();
    design::DesignSpaceSettings set;
    set.manufacturing_limits = false;
    const design::DesignSpace s = design::DesignSpace::resolve(g, set, 40.0);
    const design::DesignSpace t1 = design::DesignSpace::table1(g, 40.0);
    CHECK_FALSE(s.limited());
    // The boundary point is the operating pitch point (in single contact on this pair): Table 1's ranges.
    for (std::size_t k = 0; k < 8; ++k) {
        CHECK(s.bounds().lower[k] == Approx(t1.bounds().lower[k]).epsilon(1e-12));
        CHECK(s.bounds().upper[k] == Approx(t1.bounds().upper[k]).epsilon(1e-12));
    }
    for (const auto& x : points(s, 20)) {
        CHECK(s.full(x) == x);
        CHECK(s.reported(x) == x);
    }
}

TEST_CASE("design space: bad settings are refused with the key and the rule", "[design][input]") {
    const PairGeometry& g = pair_d();
    auto refused = [&](const design::DesignSpaceSettings& set, const std::string& key) {
        try {
            (void)design::DesignSpace::resolve(g, set, 40.0);
            FAIL("accepted: " << key);
        } catch (const InputError& e) {
            CHECK_THAT(std::string(e.what()), Catch::Matchers::Contains(key));
        }
    };
    design::DesignSpaceSettings slope;
    slope.max_slope_um_per_mm = 0.0;
    refused(slope, "max_slope_um_per_mm");
    design::DesignSpaceSettings too_long;
    too_long.reliefs[0].length_mm = std::array<double, 2>{1.0, 1000.0};
    refused(too_long, "pinion.tip_length_mm");
    design::DesignSpaceSettings steep;  // a fixed relief of 30 um over 0.5 mm: 60 um/mm
    steep.reliefs[3].fixed_magnitude_um = 30.0;
    steep.reliefs[3].fixed_length_mm = 0.5;
    refused(steep, "gear.root_length_mm");
    design::DesignSpaceSettings none;
    for (auto& r : none.reliefs) r.allowed = false;
    refused(none, "design_space");
}

}  // namespace gearopt
