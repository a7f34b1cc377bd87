// The files and text of `gearopt reliability` (the study: reliability/monte_carlo.hpp): its inputs read
// from a result.json and a case file, the printed summary, samples.csv and the plots (histogram with
// the Gaussian fit, the Table-6 bands, the sensitivities) and reliability.json (its JSON object:
// reliability_json in src/io/json_reports.hpp).
#pragma once

#include <gearopt/geometry/relief.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/html_report.hpp>
#include <gearopt/io/plot.hpp>
#include <gearopt/reliability/monte_carlo.hpp>

#include <optional>
#include <string>
#include <vector>

namespace gearopt::io {

/// What a reliability study starts from: the optimum of a result.json on the pair of a case file.
struct ReliabilityInput {
    std::string result_path;                         ///< the result.json
    std::string config_path;                         ///< --config, or the config the result records
    Case config;                                     ///< that case, checked analysable
    ReliefDesign nominal;                            ///< the result's relief, validated on the case's pair
    double torque_Nmm = 0;                           ///< the result's torque_Nmm, else the case's pinion torque
    std::optional<double> recorded_peak_to_peak_um;  ///< the result's ste_peak_to_peak_um, if a number
};

/// Reads `result_path` and the case (`config_path`, or the one the result records). InputError naming the
/// file, the key, the value and the rule: no config to be found, a result of another gear pair, a relief
/// out of its ranges, a negative torque.
ReliabilityInput read_reliability_input(const std::string& result_path, const std::optional<std::string>& config_path);

/// The printed summary, first part: settings, tolerances and σ, the p-p statistics, the out-of-range counts.
std::string reliability_statistics_text(const reliability::ReliabilitySummary& s);
/// Second part: the Table-6 bands, the sensitivity table, the most sensitive quantity and the cost.
std::string reliability_tables_text(const reliability::ReliabilitySummary& s);

/// reliability.json (reliability_json of src/io/json_reports.hpp), indented, with a final newline;
/// `merged_from`: the shards a gearopt merge joined (io::shards_used), written as merged_from_shards.
std::string reliability_json_text(const reliability::ReliabilitySummary& s, const ReliabilityInput& input,
                                  const std::vector<std::string>& merged_from = {});

/// samples.csv: per sample the errors, the perturbed design and its p-p (design-vector order).
std::string reliability_samples_csv(const reliability::ReliabilitySummary& s);

/// Histogram of the sampled p-p with the Gaussian fit scaled to counts, the nominal marked.
PlotSpec reliability_histogram_plot(const reliability::ReliabilitySummary& s, const std::string& context = "");
/// Probabilities of the Table-6 bands, empirical and Gaussian fit.
PlotSpec reliability_bands_plot(const reliability::ReliabilitySummary& s, const std::string& context = "");
/// One-at-a-time sensitivity index of each quantity.
PlotSpec reliability_sensitivity_plot(const reliability::ReliabilitySummary& s, const std::string& context = "");

/// The reliability section (the plots histogram.svg, bands.svg, sensitivity.svg in `dir` and the tables);
/// also part of the optimize report.
std::vector<HtmlSection> reliability_html_sections(const reliability::ReliabilitySummary& s,
                                                   const std::filesystem::path& dir);
/// report.html of `gearopt reliability`.
HtmlReport reliability_html_report(const reliability::ReliabilitySummary& s, const ReliabilityInput& in,
                                   const std::filesystem::path& dir, const std::string& command_line);

}  // namespace gearopt::io
