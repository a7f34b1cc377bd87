// The best-known values files of gearopt bench: the reader's rules, and the shipped files name every pair of
// their folder with a value and how it was found.
#include <catch2/catch.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/io/best_known.hpp>

#include "support/test_support.hpp"

#include <filesystem>

using Catch::Matchers::Contains;
using namespace gearopt;

TEST_CASE("best-known file: values per pair and objective, every bad entry named in one error", "[io][input]") {
    const test::TempDir tmp;
    const std::string good = tmp.write("good.toml",
                                       "[p01]\npeak_to_peak_um = 1.5\nhow = \"a run\"\n"
                                       "[p02]\npeak_to_peak_um = 0.25\nharmonics_um = 0.1\n");
    const io::BestKnownTable t = io::read_best_known(good);
    CHECK(io::best_known_value(t, "configs/panel/p01.toml", "peak_to_peak") == 1.5);
    CHECK(io::best_known_value(t, "p02", "harmonics") == 0.1);
    CHECK_FALSE(io::best_known_value(t, "p01", "harmonics"));
    CHECK_FALSE(io::best_known_value(t, "p03", "peak_to_peak"));
    CHECK(t.at("p01").how == "a run");

    const std::string bad = tmp.write("bad.toml", "x = 1\n[p01]\npeak_to_peak = 1.5\nload_um = -2.0\nhow = 3\n");
    try {
        (void)io::read_best_known(bad);
        FAIL("no error");
    } catch (const InputError& e) {
        const std::string m = e.what();
        CHECK_THAT(m, Contains("x violates the rule: a table per pair") && Contains("p01.peak_to_peak violates") &&
                          Contains("p01.load_um violates") && Contains("p01.how violates the rule: a string"));
    }
}

TEST_CASE("the shipped best-known files give every pair of their folder a value and how it was found", "[io][bench]") {
    for (const std::string folder : {"configs", "configs/panel"}) {
        INFO(folder);
        const io::BestKnownTable t = io::read_best_known(test::source_path(folder + "/best_known.toml"));
        std::size_t pairs = 0;
        for (const auto& e : std::filesystem::directory_iterator(test::source_path(folder))) {
            if (e.path().extension() != ".toml" || e.path().filename() == "best_known.toml") continue;
            if (folder == "configs") continue;  // the cases: only those with a recorded value are listed
            ++pairs;
            INFO(e.path().filename().string());
            CHECK(io::best_known_value(t, e.path().string(), "peak_to_peak"));
        }
        for (const auto& [name, entry] : t) {
            INFO(name);
            CHECK(!entry.values.empty());
            CHECK(entry.how.size() > 20);
            CHECK(std::filesystem::exists(test::source_path(folder + "/" + name + ".toml")));
        }
        if (folder == "configs/panel") CHECK(pairs >= 8);
    }
}
