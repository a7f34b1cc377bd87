// Shards of a campaign (io/shard.hpp, bench/shard.hpp): the partitions are partitions, a set of shards is
// refused unless it is one complete split of one campaign, the shard file reads back exactly, and a bench
// merged from shards equals the unsharded bench on the Branin function (its runs, the best-known
// refinement and every statistic that is not a timing). `gearopt merge` refuses mismatched shards with
// exit 2, naming the shard folder.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <gearopt/bench/benchmark.hpp>
#include <gearopt/bench/shard.hpp>
#include <gearopt/common/error.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/shard.hpp>
#include <gearopt/optimize/test_problems.hpp>

#include <filesystem>
#include <string>
#include <vector>

using Catch::Matchers::Contains;
namespace bench = gearopt::bench;
namespace io = gearopt::io;
namespace test = gearopt::test;

namespace {
io::ShardHeader shard_header(std::size_t k, std::size_t n, const std::string& file, std::string budget = "150") {
    return {"bench", {k, n}, {{"budget", std::move(budget)}, {"methods", "random-search"}}, "test", file};
}

std::string refusal(const std::vector<io::ShardHeader>& shards) {
    try {
        io::check_shard_set(shards);
    } catch (const gearopt::InputError& e) {
        return e.what();
    }
    return "accepted";
}

bench::BenchOptions branin_options() {
    bench::BenchOptions o;
    o.methods = {"random-search", "nlopt-direct-l"};
    o.seeds = 3;
    o.first_seed = 4;
    o.budget = 120;
    o.report_evaluations = {50, 120};
    return o;
}
}  // namespace

TEST_CASE("shard: the strided and the block partitions put every item in exactly one shard", "[bench][shard]") {
    for (std::size_t n = 1; n <= 5; ++n)
        for (std::size_t total : {0, 1, 7, 24}) {
            std::vector<int> strided(total, 0), block(total, 0);
            std::size_t next = 0;  // blocks follow one another in shard order
            for (std::size_t k = 0; k < n; ++k) {
                const io::Shard s{k, n};
                for (std::size_t i = 0; i < total; ++i) strided[i] += io::shard_owns(s, i);
                const io::ShardBlock b = io::shard_block(s, total);
                CHECK(b.first == next);
                CHECK(b.end - b.first <= total / n + 1);  // balanced
                for (std::size_t i = b.first; i < b.end; ++i) ++block[i];
                next = b.end;
            }
            CHECK(next == total);
            for (std::size_t i = 0; i < total; ++i) {
                CHECK(strided[i] == 1);
                CHECK(block[i] == 1);
            }
        }
}

TEST_CASE("shard: K/N parsed from the command line, anything else refused with the rule", "[bench][shard][input]") {
    const io::Shard s = io::parse_shard("1/4", "gearopt bench", "--shard");
    CHECK(s.index == 1);
    CHECK(s.count == 4);
    CHECK(s.str() == "1/4");
    for (const char* bad : {"4/4", "1", "a/b", "-1/2", "1/0", "1/2x", "/2", "1/", ""})
        CHECK_THROWS_WITH(io::parse_shard(bad, "gearopt bench", "--shard"),
                          Contains("gearopt bench: --shard = ") && Contains("violates the rule: K/N"));
}

TEST_CASE("shard: a merge refuses shards of other inputs, another N, a duplicate or a missing shard",
          "[bench][shard][input]") {
    CHECK(refusal({shard_header(1, 2, "b"), shard_header(0, 2, "a")}) == "accepted");  // any order
    CHECK_THAT(refusal({shard_header(0, 2, "a"), shard_header(1, 2, "b", "300")}),
               Contains("b: inputs.budget = 300 violates the rule: the inputs of every shard equal (a: budget = 150)"));
    CHECK_THAT(refusal({shard_header(0, 2, "a"), shard_header(1, 3, "b")}),
               Contains("b: shard = 1/3 violates the rule: shards of one split into N parts"));
    CHECK_THAT(refusal({shard_header(0, 2, "a"), shard_header(1, 2, "b"), shard_header(0, 2, "c")}),
               Contains("c: shard = 0/2 violates the rule: each shard once (a is 0/2 too)"));
    CHECK_THAT(refusal({shard_header(0, 3, "a"), shard_header(2, 3, "c")}),
               Contains("missing shards = 1/3 violates the rule: every shard K/3"));
    io::ShardHeader other = shard_header(1, 2, "b");
    other.command = "reliability";
    CHECK_THAT(refusal({shard_header(0, 2, "a"), other}), Contains("b: command = reliability violates"));
    other = shard_header(1, 2, "b");
    other.inputs.emplace_back("seeds", "3");
    CHECK_THAT(refusal({shard_header(0, 2, "a"), other}), Contains("b: inputs.seeds = 3 violates"));
    CHECK(shard_header(0, 2, "a").fingerprint() == shard_header(1, 3, "b").fingerprint());  // inputs only
    CHECK(shard_header(0, 2, "a").fingerprint() != shard_header(0, 2, "a", "300").fingerprint());
}

TEST_CASE("shard: a bench merged from shards equals the unsharded bench on Branin", "[bench][shard]") {
    const gearopt::opt::Branin p;
    const bench::BenchOptions o = branin_options();
    constexpr double kEvalSeconds = 1e-6;  // the measured cost is a timing: the same for both here
    const bench::BenchSummary whole = bench::summarize_benchmark(bench::run_benchmark_runs(p, o), p, o, kEvalSeconds);

    // Three shards through their shard.json files, given to the merge out of order.
    test::TempDir tmp;
    std::vector<bench::BenchShard> read;
    for (std::size_t k : {2, 0, 1}) {
        bench::BenchShard s;
        s.header = shard_header(k, 3, "");
        s.campaign.methods = o.methods;
        s.campaign.configs = {"branin"};
        bench::BenchShardPair& pair = s.pairs.emplace_back();
        pair.config = "branin";
        pair.eval_seconds = kEvalSeconds;
        pair.runs = bench::run_benchmark_runs(p, o, [&](std::size_t i) { return io::shard_owns(s.header.shard, i); });
        CHECK(pair.runs.size() == 2);  // 6 runs in 3 shards
        const auto dir = tmp.path / ("shard" + std::to_string(k));
        std::filesystem::create_directories(dir);
        io::write_text(dir / "shard.json", bench::bench_shard_json_text(s));
        read.push_back(bench::read_bench_shard(dir));
        CHECK(read.back().header.file == dir / "shard.json");
        REQUIRE(read.back().pairs.at(0).runs.size() == 2);
        const bench::BenchRun &a = pair.runs[0], &b = read.back().pairs[0].runs[0];
        CHECK(a.method == b.method);
        CHECK(a.best_x == b.best_x);  // bit for bit through the JSON
        CHECK(a.best_value == b.best_value);
        REQUIRE(a.trace.size() == b.trace.size());
        for (std::size_t i = 0; i < a.trace.size(); ++i) {
            CHECK(a.trace[i].value == b.trace[i].value);
            CHECK(a.trace[i].best_so_far == b.trace[i].best_so_far);
            CHECK(a.trace[i].seconds == b.trace[i].seconds);
            CHECK(a.trace[i].ok == b.trace[i].ok);
        }
    }
    const std::vector<bench::BenchShardPair> merged = bench::merge_bench_shards(read);
    REQUIRE(merged.size() == 1);
    CHECK(merged[0].runs.size() == 6);
    CHECK(merged[0].eval_seconds == kEvalSeconds);
    const bench::BenchSummary joined = bench::summarize_benchmark(merged[0].runs, p, o, merged[0].eval_seconds);

    CHECK(joined.best_known.value == whole.best_known.value);
    CHECK(joined.best_known.over_runs == whole.best_known.over_runs);
    CHECK(joined.best_known.x == whole.best_known.x);
    CHECK(joined.best_known.method == whole.best_known.method);
    CHECK(joined.best_known.seed == whole.best_known.seed);
    REQUIRE(joined.methods.size() == whole.methods.size());
    for (std::size_t m = 0; m < whole.methods.size(); ++m) {
        const bench::BenchMethodSummary &a = whole.methods[m], &b = joined.methods[m];
        CHECK(a.name == b.name);
        CHECK(a.median_final_value == b.median_final_value);
        REQUIRE(a.runs.size() == b.runs.size());
        for (std::size_t r = 0; r < a.runs.size(); ++r) {
            CHECK(a.runs[r].seed == b.runs[r].seed);
            CHECK(a.runs[r].best_value == b.runs[r].best_value);
            CHECK(a.runs[r].best_x == b.runs[r].best_x);
        }
        for (std::size_t i = 0; i < a.at_evaluations.size(); ++i) {
            REQUIRE(a.at_evaluations[i].error);
            CHECK(a.at_evaluations[i].error->median == b.at_evaluations[i].error->median);
            CHECK(a.at_evaluations[i].error->q25 == b.at_evaluations[i].error->q25);
            CHECK(a.at_evaluations[i].error->q75 == b.at_evaluations[i].error->q75);
        }
        for (std::size_t i = 0; i < a.targets.size(); ++i) {
            CHECK(a.targets[i].stats.median_evaluations == b.targets[i].stats.median_evaluations);
            CHECK(a.targets[i].stats.success_rate == b.targets[i].stats.success_rate);
        }
        for (std::size_t i = 0; i < a.data_profiles.size(); ++i)
            CHECK(a.data_profiles[i].fraction == b.data_profiles[i].fraction);
    }

    // A missing shard: refused before any statistic.
    read.pop_back();
    CHECK_THROWS_WITH(bench::merge_bench_shards(read), Contains("missing shards = 1/3"));
}

TEST_CASE("gearopt merge refuses mismatched, duplicated and missing shards with exit 2, naming the folder",
          "[bench][shard][cli][input]") {
    test::TempDir tmp;
    auto shard_dir = [&](const std::string& name, std::size_t k, std::size_t n, const std::string& budget) {
        bench::BenchShard s;
        s.header = shard_header(k, n, "", budget);
        const auto dir = tmp.path / name;
        std::filesystem::create_directories(dir);
        io::write_text(dir / "shard.json", bench::bench_shard_json_text(s));
        return dir.string();
    };
    const std::string a = shard_dir("a", 0, 2, "150"), b = shard_dir("b", 1, 2, "300"), c = shard_dir("c", 0, 2, "150"),
                      d = shard_dir("d", 1, 3, "150");
    std::string out;
    CHECK(test::run_gearopt("merge " + a + " " + b, out, tmp) == 2);
    CHECK_THAT(out, Contains("gearopt: error: " + b + "/shard.json: inputs.budget = 300 violates the rule"));
    CHECK(test::run_gearopt("merge " + a + " " + c, out, tmp) == 2);
    CHECK_THAT(out, Contains(c + "/shard.json: shard = 0/2 violates the rule: each shard once"));
    CHECK(test::run_gearopt("merge " + a, out, tmp) == 2);
    CHECK_THAT(out, Contains("missing shards = 1/2 violates the rule"));
    CHECK(test::run_gearopt("merge " + a + " " + d, out, tmp) == 2);
    CHECK_THAT(out, Contains(d + "/shard.json: shard = 1/3 violates the rule: shards of one split into N parts"));
    CHECK(test::run_gearopt("merge " + (tmp.path / "nowhere").string(), out, tmp) == 2);
    CHECK_THAT(out, Contains("nowhere: shard file = missing violates the rule"));
    tmp.write("e.json", "{\"format\": \"something else\"}");
    CHECK(test::run_gearopt("merge " + (tmp.path / "e.json").string(), out, tmp) == 2);
    CHECK_THAT(out, Contains("e.json: format = something else violates the rule"));
}
