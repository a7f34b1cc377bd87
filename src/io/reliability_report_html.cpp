// The reliability sections and report.html of `gearopt reliability` (see io/reliability_report.hpp).
#include <gearopt/io/reliability_report.hpp>

#include <gearopt/io/output.hpp>
#include <gearopt/io/report.hpp>

#include <cmath>
#include <cstdio>

namespace gearopt::io {

namespace {
std::string percent(double p) { return decimals(100.0 * p, 1) + " %"; }
}  // namespace

std::vector<HtmlSection> reliability_html_sections(const reliability::ReliabilitySummary& st,
                                                   const std::filesystem::path& dir) {
    const auto& t = st.options.tolerance;
    HtmlTable stats{"Peak-to-peak under the tolerances", {"statistic", "value"}, {}};
    stats.rows = {
        {"tolerances", "±" + decimals(t.mag_tol_um, 3) + " µm on each magnitude, ±" + decimals(t.roll_tol_deg, 3) +
                           "° on each start, for " + decimals(100 * t.within, 1) + " % of the gears"},
        {"σ of the errors", decimals(t.sigma_mag_um(), 4) + " µm, " + decimals(t.sigma_roll_deg(), 4) + "°"},
        {"samples (seed)", std::to_string(st.options.samples) + " (" + std::to_string(st.options.seed) + ")"},
        {"nominal peak-to-peak", decimals(st.nominal_um, 4) + " µm"},
        {"unmodified pair", decimals(st.baseline_um, 4) + " µm"},
        {"mean", decimals(st.mean_um, 4) + " µm (standard error " + decimals(st.sem_um, 4) + " µm)"},
        {"standard deviation", decimals(st.std_um, 4) + " µm"},
        {"smallest / largest", decimals(st.min_um, 4) + " / " + decimals(st.max_um, 4) + " µm"},
        {"samples better than nominal", percent(st.fraction_below_nominal)},
        {"failed samples", std::to_string(st.failed)}};
    HtmlTable bands{"The paper's Table 6 form",
                    {"p-p increase", "max p-p", "probability, empirical", "Gaussian fit", "reduction vs unmodified"},
                    {}};
    for (const auto& b : st.bands)
        bands.rows.push_back({b.label, b.max_peak_to_peak_um ? decimals(*b.max_peak_to_peak_um, 3) + " µm" : "–",
                              percent(b.probability_empirical), percent(b.probability_gaussian),
                              b.reduction_percent ? decimals(*b.reduction_percent, 2) + " %" : "–"});
    HtmlTable sens{"Sensitivity, one parameter at a time",
                   {"parameter", "σ", "p-p change at −σ", "at +σ", "index", "correlation"},
                   {}};
    for (std::size_t i = 0; i < st.sensitivity.size(); ++i) {
        const auto& q = st.sensitivity[i];
        sens.rows.push_back({q.parameter + (i == st.most_sensitive ? " (most sensitive)" : ""), decimals(q.sigma, 4),
                             std::isfinite(q.minus_um) ? decimals(q.minus_um, 4) + " µm" : "–",
                             std::isfinite(q.plus_um) ? decimals(q.plus_um, 4) + " µm" : "–",
                             decimals(q.index_um, 4) + " µm", decimals(q.correlation, 3)});
    }
    std::vector<HtmlSection> out;
    out.push_back({"Reliability under manufacturing tolerances",
                   {HtmlBlock::table_of(stats),
                    HtmlBlock::figure(dir / "histogram.svg",
                                      "Peak-to-peak of the sampled gears with the Gaussian fit; dashed: the nominal."),
                    HtmlBlock::table_of(bands),
                    HtmlBlock::figure(dir / "bands.svg", "Probability of each band of the peak-to-peak increase."),
                    HtmlBlock::table_of(sens),
                    HtmlBlock::figure(dir / "sensitivity.svg",
                                      "Sensitivity index of each of the 8 relief parameters: the root mean square of "
                                      "the p-p changes when that parameter alone moves by −σ and +σ.")}});
    return out;
}

HtmlReport reliability_html_report(const reliability::ReliabilitySummary& s, const ReliabilityInput& in,
                                   const std::filesystem::path& dir, const std::string& command_line) {
    HtmlReport r;
    r.title = "gearopt reliability: the optimum under manufacturing tolerances";
    r.subtitle = case_context(in.config.config, s.torque_Nmm);
    r.facts = run_facts(command_line,
                        {{"result", absolute_path(in.result_path)}, {"case file", absolute_path(in.config_path)}});
    r.warnings = s.warnings;
    r.sections = reliability_html_sections(s, dir);
    r.sections.push_back(
        {"Design studied",
         {HtmlBlock::table_of(relief_drawing_table(s.nominal, in.config.geometry, "Nominal design"))}});
    r.sections.push_back(files_section(dir, {{"reliability.json", "every figure of this page"},
                                             {"samples.csv", "each sample: its errors, its design and its p-p"},
                                             {"histogram.svg", "histogram"},
                                             {"bands.svg", "bands"},
                                             {"sensitivity.svg", "sensitivities"}}));
    return r;
}

}  // namespace gearopt::io
