// report.html of `gearopt bench` (see the header).
#include <gearopt/bench/html_report.hpp>

#include <gearopt/io/output.hpp>

namespace gearopt::bench {

io::HtmlReport bench_html_report(const BenchSummary& s, const BenchFacts& facts, const BenchTables& tables,
                                 const std::filesystem::path& dir, const std::string& command_line) {
    using io::HtmlBlock;
    io::HtmlReport r;
    r.title = "gearopt bench: the optimizers on the exact evaluator";
    r.subtitle = facts.config + ", objective " + facts.objective;
    r.facts = io::run_facts(
        command_line,
        {{"case file", io::absolute_path(facts.config)},
         {"runs", std::to_string(s.methods.size()) + " methods x " + std::to_string(s.seeds) + " seeds (first seed " +
                      std::to_string(s.first_seed) + "), budget " + std::to_string(s.budget) + " exact evaluations"},
         {"best-known", io::num(s.best_known.value, 9) + " (" + best_known_how(s) + ")"},
         {"one exact evaluation", io::decimals(1e3 * s.eval_seconds, 3) + " ms"},
         {"wall time", io::decimals(facts.wall_s, 1) + " s"}});
    r.warnings = facts.warnings;
    r.sections.push_back(
        {"Error against exact evaluations",
         {HtmlBlock::figure(dir / "error_vs_evaluations.svg",
                            "Relative error of the best-so-far against the best-known: median and quartile band "
                            "over the seeds, per method."),
          HtmlBlock::paragraph("Median [q25, q75] relative error in % at exact-evaluation budgets:"),
          HtmlBlock::preformatted(tables.evals)}});
    r.sections.push_back({"Error against wall time",
                          {HtmlBlock::figure(dir / "error_vs_seconds.svg", "The same against wall time."),
                           HtmlBlock::paragraph("Median [q25, q75] relative error in % at wall times:"),
                           HtmlBlock::preformatted(tables.time)}});
    io::HtmlSection targets{"Evaluations and seconds to the targets",
                            {HtmlBlock::preformatted(tables.target), HtmlBlock::preformatted(break_even_text(s))}};
    for (const auto& [m, why] : s.skipped) targets.blocks.push_back(HtmlBlock::warning("skipped " + m + ": " + why));
    r.sections.push_back(targets);
    r.sections.push_back(io::files_section(dir, {{"bench.json", "every figure of the run"},
                                                 {"summary.csv", "one row per method: the tables above"},
                                                 {"traces.csv", "every exact evaluation of every run"},
                                                 {"error_vs_evaluations.svg", "error against exact evaluations"},
                                                 {"error_vs_seconds.svg", "error against wall time"}}));
    return r;
}

io::HtmlReport bench_panel_html_report(const std::vector<std::string>& pairs, const std::string& pair_table,
                                       const PanelTables& tables, const std::string& best_known_source, double wall_s,
                                       const std::filesystem::path& dir, const std::string& command_line) {
    using io::HtmlBlock;
    io::HtmlReport r;
    r.title = "gearopt bench: the optimizers on a panel of gear pairs";
    r.subtitle = std::to_string(pairs.size()) + " pairs, each on its own objective";
    std::string names;
    for (const std::string& p : pairs) names += (names.empty() ? "" : ", ") + p;
    r.facts = io::run_facts(
        command_line,
        {{"pairs", names}, {"best-known values", best_known_source}, {"wall time", io::decimals(wall_s, 1) + " s"}});
    r.sections.push_back(
        {"Data profiles (Moré and Wild)",
         {HtmlBlock::figure(dir / "profile_vs_evaluations.svg",
                            "Fraction of the pair x seed runs within 1 % of each pair's best-known value, against "
                            "the exact evaluations spent."),
          HtmlBlock::preformatted(tables.evals),
          HtmlBlock::figure(dir / "profile_vs_seconds.svg", "The same against wall time."),
          HtmlBlock::preformatted(tables.time)}});
    r.sections.push_back({"Per pair",
                          {HtmlBlock::paragraph("Median final relative error and runs within 1 % of the best-known "
                                                "(each pair's own page: pairs/NAME/report.html):"),
                           HtmlBlock::preformatted(pair_table)}});
    r.sections.push_back(io::files_section(dir, {{"bench.json", "every figure of the run"},
                                                 {"profiles.csv", "the data profiles"},
                                                 {"profile_vs_evaluations.svg", "profile against evaluations"},
                                                 {"profile_vs_seconds.svg", "profile against wall time"}}));
    return r;
}

}  // namespace gearopt::bench
