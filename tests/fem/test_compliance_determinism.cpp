// The flank compliance is a function of its inputs alone: bit-identical whether the two gears of a
// pair are computed one after the other or at once in two threads, and from one rebuild to the next.
#include <catch2/catch.hpp>

#include <gearopt/fem/flank_compliance.hpp>
#include <gearopt/io/config.hpp>

#include "support/test_support.hpp"

#include <cstring>
#include <thread>

using namespace gearopt;

namespace {
struct PairCompliance {
    fem::FlankCompliance pinion, gear;
};

fem::GearMeshSettings coarse_mesh() {
    fem::GearMeshSettings m;
    m.refinement = 0.3;
    return m;
}

/// Both gears computed from scratch into an empty cache folder (the writes are part of what runs
/// alongside the other gear's ordering), one after the other or in two threads.
PairCompliance build(const PairGeometry& g, bool parallel) {
    const gearopt::test::TempDir cache;
    const std::optional<std::string> dir = cache.path.string();
    PairCompliance out;
    const fem::ComplianceSettings s;
    if (!parallel) {
        out.pinion = fem::compute_flank_compliance(g.pinion, coarse_mesh(), s, dir);
        out.gear = fem::compute_flank_compliance(g.gear, coarse_mesh(), s, dir);
    } else {
        std::thread t([&] { out.gear = fem::compute_flank_compliance(g.gear, coarse_mesh(), s, dir); });
        out.pinion = fem::compute_flank_compliance(g.pinion, coarse_mesh(), s, dir);
        t.join();
    }
    REQUIRE_FALSE(out.pinion.from_cache);
    REQUIRE_FALSE(out.gear.from_cache);
    return out;
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() &&
           std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

/// Every coefficient of `a` and `b` bit for bit.
void require_identical(const fem::FlankCompliance& a, const fem::FlankCompliance& b) {
    REQUIRE(a.nn.size() == b.nn.size());
    for (size_t k = 0; k < a.nn.size(); ++k) {
        INFO("offset index " << k);
        CHECK(same_bits(a.nn[k], b.nn[k]));
        CHECK(same_bits(a.flank_from_tip[k], b.flank_from_tip[k]));
        CHECK(same_bits(a.tip_from_flank[k], b.tip_from_flank[k]));
        CHECK(same_bits(a.tip_from_tip[k], b.tip_from_tip[k]));
    }
}
}  // namespace

TEST_CASE("flank compliance: both gears rebuilt in parallel twice give the same bits", "[fem][compliance][exact]") {
    const io::Case c = io::load_case(gearopt::test::source_path("configs/paper_case_a.toml"));
    const PairCompliance first = build(c.geometry, true), second = build(c.geometry, true);
    require_identical(first.pinion, second.pinion);
    require_identical(first.gear, second.gear);
}

TEST_CASE("flank compliance: serial and parallel builds give the same bits", "[fem][compliance][exact]") {
    const io::Case c = io::load_case(gearopt::test::source_path("configs/paper_case_a.toml"));
    const PairCompliance serial = build(c.geometry, false), parallel = build(c.geometry, true);
    require_identical(serial.pinion, parallel.pinion);
    require_identical(serial.gear, parallel.gear);
}
