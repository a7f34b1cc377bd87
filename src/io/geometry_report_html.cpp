// report.html of `gearopt geometry` (see io/geometry_report.hpp).
#include <gearopt/io/geometry_report.hpp>

#include <gearopt/io/output.hpp>
#include <gearopt/io/report.hpp>

namespace gearopt::io {

HtmlReport geometry_html_report(const GeometrySummary& s, const CaseConfig& config, const std::filesystem::path& dir,
                                const std::string& command_line) {
    HtmlReport r;
    r.title = "gearopt geometry: calculation sheet";
    r.subtitle = case_context(config, config.pair.torque_Nmm);
    r.facts = run_facts(command_line, {{"case file", absolute_path(config.path)}});
    r.warnings = s.geometry.warnings;
    r.sections.push_back(
        {"Calculation sheet", {HtmlBlock::preformatted(calculation_sheet(s.geometry, s.relief, config.title))}});
    r.sections.push_back(
        {"Relief",
         {HtmlBlock::table_of(relief_drawing_table(s.relief, s.geometry, "The relief shown")),
          HtmlBlock::figure(dir / "modification_pinion.svg",
                            "Pinion: relief against the diameter with the tolerance band (modification_pinion.csv)."),
          HtmlBlock::figure(dir / "modification_gear.svg",
                            "Gear: relief against the diameter with the tolerance band (modification_gear.csv)."),
          HtmlBlock::figure(dir / "kchart.svg", "K-chart: deviation from the involute against the roll angle.")}});
    r.sections.push_back(
        {"Teeth in mesh", {HtmlBlock::figure(dir / "mesh.svg", "The teeth in mesh at the operating pitch point P.")}});
    r.sections.push_back(files_section(dir, {{"geometry.json", "every value of the sheet"},
                                             {"profile.csv", "both tooth outlines"},
                                             {"kchart.csv", "the K-chart: relief against roll angle and diameter"},
                                             {"modification_pinion.csv", "the pinion's manufacturing table"},
                                             {"modification_gear.csv", "the gear's manufacturing table"},
                                             {"mesh.svg", "teeth in mesh"},
                                             {"kchart.svg", "K-chart"},
                                             {"modification_pinion.svg", "pinion K-chart on the diameter"},
                                             {"modification_gear.svg", "gear K-chart on the diameter"}}));
    return r;
}

}  // namespace gearopt::io
