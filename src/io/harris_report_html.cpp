// The Harris-map sections and report.html of `gearopt harris` (see io/harris_report.hpp).
#include <gearopt/io/harris_report.hpp>

#include <gearopt/io/output.hpp>
#include <gearopt/io/report.hpp>

#include <cstdio>

namespace gearopt::io {

std::vector<HtmlSection> harris_html_sections(const contact::HarrisSummary& s, const std::filesystem::path& dir) {
    HtmlTable t{"STE peak-to-peak (of the curve) [µm] at each load", {"torque [N·m]", "of the design torque"}, {}};
    for (const auto& d : s.designs) t.header.push_back(d.name);
    for (std::size_t i = 0; !s.designs.empty() && i < s.designs.front().levels.size(); ++i) {
        const double T = s.designs.front().levels[i].torque_Nmm;
        std::vector<std::string> row{decimals(1e-3 * T, 2), decimals(100.0 * T / s.design_torque_Nmm, 1) + " %"};
        for (const auto& d : s.designs) row.push_back(decimals(d.levels[i].peak_to_peak_um, 4));
        t.rows.push_back(row);
    }
    HtmlTable m{"Smallest and largest peak-to-peak of each design",
                {"design", "source", "smallest", "at", "largest", "at"},
                {}};
    for (const auto& d : s.designs) {
        const auto &lo = d.levels[d.min_level], &hi = d.levels[d.max_level];
        m.rows.push_back({d.name, d.source, decimals(lo.peak_to_peak_um, 4) + " µm",
                          decimals(1e-3 * lo.torque_Nmm, 2) + " N·m", decimals(hi.peak_to_peak_um, 4) + " µm",
                          decimals(1e-3 * hi.torque_Nmm, 2) + " N·m"});
    }
    std::vector<HtmlSection> out;
    out.push_back({"Harris map: peak-to-peak against load",
                   {HtmlBlock::figure(dir / "harris.svg",
                                      "STE peak-to-peak of each design against the pinion torque; dashed: the design "
                                      "torque. A relief is exact for one load: below it the relief leaves a gap, "
                                      "above it the deflection shows again."),
                    HtmlBlock::table_of(t), HtmlBlock::table_of(m)}});
    return out;
}

HtmlReport harris_html_report(const contact::HarrisSummary& s, const CaseConfig& config,
                              const std::filesystem::path& dir, const std::string& command_line) {
    HtmlReport r;
    r.title = "gearopt harris: STE against load";
    r.subtitle = case_context(config, s.design_torque_Nmm);
    r.facts = run_facts(command_line, {{"case file", absolute_path(config.path)}});
    r.warnings = s.geometry().warnings;
    r.sections = harris_html_sections(s, dir);
    HtmlSection designs{"Designs", {}};
    for (const auto& d : s.designs)
        designs.blocks.push_back(HtmlBlock::table_of(relief_drawing_table(d.relief, s.geometry(), d.name)));
    r.sections.push_back(designs);
    r.sections.push_back(files_section(dir, {{"harris.json", "every figure of this page, with mean and harmonics"},
                                             {"harris.csv", "one row per design and load"},
                                             {"harris.svg", "the Harris map"}}));
    return r;
}

}  // namespace gearopt::io
