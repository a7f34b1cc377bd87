// The inputs, text, CSV, plots and JSON of `gearopt reliability` (see reliability_report.hpp and
// json_reports.hpp).
#include <gearopt/io/reliability_report.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/common/units.hpp>
#include <gearopt/geometry/relief_parameters.hpp>
#include <gearopt/io/output.hpp>

#include "json_reports.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

namespace gearopt::io {

namespace {
std::string percent_1(double p) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f", 100.0 * p);
    return b;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
nlohmann::json number_or_null(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

// The sampled p-p of the successful samples.
std::vector<double> sampled_peak_to_peak(const reliability::ReliabilitySummary& s) {
    std::vector<double> pp;
    for (const auto& smp : s.samples)
        if (smp.peak_to_peak_um) pp.push_back(*smp.peak_to_peak_um);
    return pp;
}
}  // namespace

namespace {
/// The case file a result.json records: absolute since results record it so; a relative one (an older
/// result) against the working_directory the result records, else against this folder. InputError naming
/// the result and its key when the file is not there.
std::string config_of_result(const nlohmann::json& result, const std::string& result_path) {
    const std::string given = result["config"].get<std::string>();
    std::filesystem::path p = given;
    const bool has_cwd = result.contains("working_directory") && result["working_directory"].is_string();
    if (p.is_relative() && has_cwd) p = std::filesystem::path(result["working_directory"].get<std::string>()) / p;
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec)) return p.lexically_normal().string();
    throw input_error(result_path, "config", "\"" + given + "\"",
                      std::string("the rule: the case file the result records must exist (file not found") +
                          (p.is_relative() ? ": the path is relative to the folder gearopt optimize ran in, which "
                                             "this result does not record; run from that folder"
                                           : "") +
                          "); give --config CONFIG");
}
}  // namespace

ReliabilityInput read_reliability_input(const std::string& result_path, const std::optional<std::string>& config_path) {
    ReliabilityInput in;
    in.result_path = result_path;
    const nlohmann::json result = read_json_file(result_path);
    if (config_path) {
        in.config_path = *config_path;
        in.config = load_case(in.config_path);
    } else {
        if (!result.is_object() || !result.contains("config") || !result["config"].is_string())
            throw InputError(result_path +
                             ": config is missing (not a result.json of gearopt optimize?); give --config");
        in.config_path = config_of_result(result, result_path);
        try {
            in.config = load_case(in.config_path);
        } catch (const InputError& e) {
            // Say where the path came from: the case may have moved or changed since the optimisation.
            throw InputError(result_path + ": config = \"" + in.config_path +
                             "\" is the case file recorded in the result (give --config CONFIG to use another):\n" +
                             e.what());
        }
    }
    require_analysable(in.config.geometry, in.config_path);
    in.nominal = load_relief_file(result_path, in.config.geometry, in.config_path);  // refuses another pair
    in.torque_Nmm = result.contains("torque_Nmm") && result["torque_Nmm"].is_number()
                        ? result["torque_Nmm"].get<double>()
                        : in.config.config.pair.torque_Nmm;
    require(in.torque_Nmm >= 0, result_path, "torque_Nmm", in.torque_Nmm, "the rule: torque >= 0");
    if (result.contains("ste_peak_to_peak_um") && result["ste_peak_to_peak_um"].is_number())
        in.recorded_peak_to_peak_um = result["ste_peak_to_peak_um"].get<double>();
    return in;
}

std::string reliability_statistics_text(const reliability::ReliabilitySummary& st) {
    const auto& t = st.options.tolerance;
    char b[400];
    std::snprintf(b, sizeof b,
                  "gearopt reliability: %zu samples, seed %llu; tolerances +-%g um, +-%g deg for %g %% of the gears "
                  "(z = %.4f, sigma %.4f um, %.4f deg)\n\n",
                  st.options.samples, static_cast<unsigned long long>(st.options.seed), t.mag_tol_um, t.roll_tol_deg,
                  100 * t.within, t.z(), t.sigma_mag_um(), t.sigma_roll_deg());
    std::string text = b;
    std::snprintf(
        b, sizeof b,
        "  p-p [um]: nominal %.4f (unmodified %.4f), mean %.4f, std %.4f, min %.4f, max %.4f\n"
        "  standard error of the mean %.4f um; %.1f %% of the samples better than nominal, %.1f %% equal to it; %zu "
        "failed\n"
        "  out-of-range model: %d starts at a flank end, %d overlapping ramps merged, %d negative magnitudes\n\n",
        st.nominal_um, st.baseline_um, st.mean_um, st.std_um, st.min_um, st.max_um, st.sem_um,
        100 * st.fraction_below_nominal, 100 * st.fraction_at_nominal, st.failed, st.ends_clamped, st.overlaps_merged,
        st.negative_magnitudes);
    return text + b;
}

std::string reliability_tables_text(const reliability::ReliabilitySummary& st) {
    std::string s =
        "  Reliability analysis (the paper's Table 6 form)\n"
        "  max p-p increase (%)  max p-p (um)  probability: empirical (%)  Gaussian fit (%)  p-p reduction (%)\n";
    char b[400];
    for (const auto& band : st.bands) {
        std::snprintf(b, sizeof b, "  %-20s %13s %28s %17s %18s\n", band.label.c_str(),
                      band.max_peak_to_peak_um ? num(*band.max_peak_to_peak_um, 4).c_str() : "-",
                      percent_1(band.probability_empirical).c_str(), percent_1(band.probability_gaussian).c_str(),
                      band.reduction_percent ? num(*band.reduction_percent, 4).c_str() : "-");
        s += b;
    }
    s += "\n  Sensitivity (one parameter at a time, +-sigma; correlation over the samples)\n"
         "  parameter                     sigma   d(-sigma) [um]  d(+sigma) [um]  index [um]  correlation\n";
    for (std::size_t i = 0; i < st.sensitivity.size(); ++i) {
        const auto& q = st.sensitivity[i];
        std::snprintf(b, sizeof b, "  %-27s %7.4f %15.4f %15.4f %11.4f %12.3f%s\n", q.parameter.c_str(), q.sigma,
                      q.minus_um, q.plus_um, q.index_um, q.correlation,
                      i == st.most_sensitive ? "  <- most sensitive" : "");
        s += b;
    }
    std::snprintf(b, sizeof b, "\n  most sensitive parameter: %s; %zu exact evaluations in %.2f s\n",
                  st.most_sensitive_parameter().parameter.c_str(), st.exact_evaluations, st.seconds);
    return s + b;
}

std::string reliability_samples_csv(const reliability::ReliabilitySummary& st) {
    CsvTable csv;
    csv.header.push_back("sample");
    for (const auto& q : relief_parameter_list()) csv.header.push_back(std::string("error.") + q.name);
    for (const auto& q : relief_parameter_list()) csv.header.push_back(q.name);
    for (const char* h : {"peak_to_peak_um", "increase_percent", "ok"}) csv.header.push_back(h);
    for (std::size_t k = 0; k < st.samples.size(); ++k) {
        const auto& s = st.samples[k];
        std::vector<std::string> row{std::to_string(k)};
        for (double e : to_design_vector(s.error)) row.push_back(num(e));
        for (double x : to_design_vector(s.parameters.relief)) row.push_back(num(x));
        row.push_back(s.peak_to_peak_um ? num(*s.peak_to_peak_um, 17) : "");
        row.push_back(s.peak_to_peak_um ? num(100 * (*s.peak_to_peak_um / st.nominal_um - 1)) : "");
        row.push_back(s.peak_to_peak_um ? "1" : "0");
        csv.add(row);
    }
    return csv.str();
}

PlotSpec reliability_histogram_plot(const reliability::ReliabilitySummary& st, const std::string& context) {
    const std::vector<double> pp = sampled_peak_to_peak(st);
    const int bins = std::max(5, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(pp.size())))));
    const double lo = std::min(st.min_um, st.nominal_um), hi = st.max_um;
    const double w = hi > lo ? (hi - lo) / bins : 1e-3;
    Series hist{"samples (" + std::to_string(pp.size()) + ")", {}, {}, "boxes lc rgb '#1f77b4'"};
    std::vector<double> counts(bins, 0.0);
    for (double v : pp) counts[std::min(bins - 1, static_cast<int>((v - lo) / w))] += 1;
    for (int i = 0; i < bins; ++i) hist.x.push_back(lo + (i + 0.5) * w), hist.y.push_back(counts[i]);
    Series fit{"Gaussian fit (mean " + num(st.mean_um, 4) + " µm, std " + num(st.std_um, 3) + " µm)",
               {},
               {},
               "lines lw 2 lc rgb '#d62728'"};
    for (int i = 0; i <= 200 && st.std_um > 0; ++i) {
        const double x = st.mean_um - 4 * st.std_um + 8 * st.std_um * i / 200.0;
        const double z = (x - st.mean_um) / st.std_um;
        fit.x.push_back(x);
        fit.y.push_back(static_cast<double>(pp.size()) * w * std::exp(-0.5 * z * z) / (st.std_um * std::sqrt(2 * kPi)));
    }
    const auto& t = st.options.tolerance;
    PlotSpec h{plot_title("STE peak-to-peak under manufacturing errors (±" + num(t.mag_tol_um, 4) + " µm, ±" +
                              num(t.roll_tol_deg, 4) + "° for " + num(100 * t.within, 4) + " % of the gears)",
                          context),
               "STE peak-to-peak [µm]",
               "samples per bin",
               {hist},
               false,
               false,
               false,
               "set style fill solid 0.5\nset boxwidth " + num(0.9 * w, 6) + "\nset arrow from " +
                   num(st.nominal_um, 8) + ", graph 0 to " + num(st.nominal_um, 8) +
                   ", graph 1 nohead lw 2 dt 2\nset label 'nominal " + num(st.nominal_um, 5) + " µm' at " +
                   num(st.nominal_um, 8) + ", graph 0.95 offset 0.5,0 noenhanced",
               900,
               500};
    if (!fit.x.empty()) h.series.push_back(fit);
    return h;
}

PlotSpec reliability_bands_plot(const reliability::ReliabilitySummary& st, const std::string& context) {
    Series emp{"empirical", {}, {}, "boxes lc rgb '#1f77b4'"}, gau{"Gaussian fit", {}, {}, "boxes lc rgb '#ff7f0e'"};
    std::string tics = "set xtics noenhanced (";
    for (std::size_t i = 0; i < st.bands.size(); ++i) {
        emp.x.push_back(i - 0.18), emp.y.push_back(100 * st.bands[i].probability_empirical);
        gau.x.push_back(i + 0.18), gau.y.push_back(100 * st.bands[i].probability_gaussian);
        tics += (i ? ", " : "") + gnuplot_single_quoted(st.bands[i].label) + " " + std::to_string(i);
    }
    return {plot_title("Probability of the p-p increase bands (the paper's Table 6)", context),
            "p-p increase over the nominal [%]",
            "probability [%]",
            {emp, gau},
            false,
            false,
            false,
            "set style fill solid 0.7\nset boxwidth 0.35\nset yrange [0:*]\n" + tics + ")",
            900,
            500};
}

PlotSpec reliability_sensitivity_plot(const reliability::ReliabilitySummary& st, const std::string& context) {
    // d₋, d₊: the p-p change when the parameter alone moves by −σ, +σ.
    Series sens{"index √((d₋² + d₊²)/2): d₋, d₊ = p-p change at −σ, +σ of that parameter alone",
                {},
                {},
                "boxes lc rgb '#1f77b4'"};
    std::string stics = "set xtics noenhanced rotate by -30 (";
    for (std::size_t i = 0; i < st.sensitivity.size(); ++i) {
        sens.x.push_back(static_cast<double>(i)), sens.y.push_back(st.sensitivity[i].index_um);
        stics += (i ? ", " : "") + gnuplot_single_quoted(st.sensitivity[i].parameter) + " " + std::to_string(i);
    }
    return {plot_title("Sensitivity of the p-p to each tolerance (one at a time, ±σ)", context),
            "",
            "p-p change [µm]",
            {sens},
            false,
            false,
            false,
            "set style fill solid 0.7\nset boxwidth 0.6\nset yrange [0:*]\n" + stics + ")",
            1000,
            550};
}

nlohmann::json reliability_json(const reliability::ReliabilitySummary& st, const ReliabilityInput& input) {
    const auto& t = st.options.tolerance;
    nlohmann::json j;
    j["result"] = absolute_path(input.result_path);
    j["config"] = absolute_path(input.config_path);
    j["samples"] = static_cast<long long>(st.options.samples);
    j["seed"] = static_cast<long long>(st.options.seed);
    j["evaluated_samples"] = static_cast<long long>(st.evaluated);
    j["failed_samples"] = static_cast<long long>(st.failed);
    j["nominal_um"] = st.nominal_um;
    j["baseline_peak_to_peak_um"] = st.baseline_um;
    j["mean_um"] = st.mean_um;
    j["std_um"] = st.std_um;
    j["min_um"] = st.min_um;
    j["max_um"] = st.max_um;
    j["standard_error_of_mean_um"] = st.sem_um;
    j["fraction_below_nominal"] = st.fraction_below_nominal;
    j["fraction_at_nominal"] = st.fraction_at_nominal;
    j["tolerance"] = {{"mag_um", t.mag_tol_um}, {"roll_deg", t.roll_tol_deg}, {"within", t.within}, {"z", t.z()}};
    j["sigma"] = {{"mag_um", t.sigma_mag_um()}, {"roll_deg", t.sigma_roll_deg()}};
    j["gaussian_fit_increase_percent"] = {{"mean", st.mean_increase_percent}, {"std", st.std_increase_percent}};
    j["out_of_range"] = {{"starts_at_flank_end", st.ends_clamped},
                         {"overlapping_ramps_merged", st.overlaps_merged},
                         {"negative_magnitudes", st.negative_magnitudes}};
    j["bands"] = nlohmann::json::array();
    for (const auto& band : st.bands)
        j["bands"].push_back({{"increase_percent", band.label},
                              {"max_peak_to_peak_um", number_or_null(band.max_peak_to_peak_um)},
                              {"probability_empirical", band.probability_empirical},
                              {"probability_gaussian", band.probability_gaussian},
                              {"reduction_percent", number_or_null(band.reduction_percent)}});
    j["sensitivity"] = nlohmann::json::array();
    for (const auto& s : st.sensitivity)
        j["sensitivity"].push_back({{"parameter", s.parameter},
                                    {"sigma", s.sigma},
                                    {"minus_sigma_um", number_or_null(s.minus_um)},
                                    {"plus_sigma_um", number_or_null(s.plus_um)},
                                    {"index_um", s.index_um},
                                    {"correlation", s.correlation}});
    j["most_sensitive_parameter"] = st.most_sensitive_parameter().parameter;
    j["relief"] = relief_json(st.nominal, input.config.geometry);
    j["torque_Nmm"] = st.torque_Nmm;
    j["wall_time_s"] = st.seconds;
    j["warnings"] = st.warnings;
    return j;
}

std::string reliability_json_text(const reliability::ReliabilitySummary& s, const ReliabilityInput& input,
                                  const std::vector<std::string>& merged_from) {
    nlohmann::json j = reliability_json(s, input);
    if (!merged_from.empty()) j["merged_from_shards"] = merged_from;
    return j.dump(2) + "\n";
}

}  // namespace gearopt::io
