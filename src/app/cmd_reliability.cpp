// `gearopt reliability RESULT.json [--config CONFIG] [--samples N] [--tol-mag-um T] [--tol-roll-deg T]
// [--within P] [--seed N] [--threads N] [--out DIR]`: Monte Carlo of an optimum under manufacturing
// errors (paper §6, Table 6; model in reliability/tolerance.hpp and reliability/monte_carlo.hpp).
// Writes reliability.json, samples.csv and SVG plots (histogram with the Gaussian fit, the bands,
// the sensitivity). The result must come from the gear pair of CONFIG (its recorded geometry is compared).
#include "commands.hpp"
#include "common.hpp"

#include <gearopt/contact/ltca.hpp>
#include <gearopt/io/config.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>
#include <gearopt/io/report.hpp>
#include <gearopt/optimize/gear_problem.hpp>
#include <gearopt/reliability/monte_carlo.hpp>
#include "io/json_reports.hpp"  // private: the JSON builders (nlohmann)

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>

namespace gearopt::app {

namespace {
struct ReliabilityOptions {
    std::string result;
    std::optional<std::string> config, out;
    long long samples = 100;
    double tol_mag_um = 1.0, tol_roll_deg = 0.2, within = 0.9;
    long long seed = 1;
    int threads = 0;
};

std::string pct(double p) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f", 100.0 * p);
    return b;
}

std::string table6(const reliability::ReliabilityStudy& st) {
    std::string s = "  Reliability analysis (the paper's Table 6 form)\n"
                    "  max p-p increase (%)  max p-p (um)  probability: empirical (%)  Gaussian fit (%)  p-p reduction (%)\n";
    char b[200];
    for (const auto& band : st.bands) {
        std::snprintf(b, sizeof b, "  %-20s %13s %28s %17s %18s\n", band.label.c_str(),
                      band.max_peak_to_peak_um ? io::num(*band.max_peak_to_peak_um, 4).c_str() : "-",
                      pct(band.probability_empirical).c_str(), pct(band.probability_gaussian).c_str(),
                      band.reduction_percent ? io::num(*band.reduction_percent, 4).c_str() : "-");
        s += b;
    }
    return s;
}

void write_plots(const io::OutputDir& out, const reliability::ReliabilityStudy& st) {
    // Histogram of the sampled p-p with the Gaussian fit scaled to counts.
    std::vector<double> pp;
    for (const auto& s : st.samples)
        if (s.peak_to_peak_um) pp.push_back(*s.peak_to_peak_um);
    const int bins = std::max(5, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(pp.size())))));
    const double lo = std::min(st.min_um, st.nominal_um), hi = st.max_um;
    const double w = hi > lo ? (hi - lo) / bins : 1e-3;
    io::Series hist{"samples (" + std::to_string(pp.size()) + ")", {}, {}, "boxes"};
    std::vector<double> counts(bins, 0.0);
    for (double v : pp) counts[std::min(bins - 1, static_cast<int>((v - lo) / w))] += 1;
    for (int i = 0; i < bins; ++i) hist.x.push_back(lo + (i + 0.5) * w), hist.y.push_back(counts[i]);
    io::Series fit{"Gaussian fit (mean " + io::num(st.mean_um, 4) + ", std " + io::num(st.std_um, 3) + " um)", {}, {},
                   "lines lw 2"};
    for (int i = 0; i <= 200 && st.std_um > 0; ++i) {
        const double x = st.mean_um - 4 * st.std_um + 8 * st.std_um * i / 200.0;
        const double z = (x - st.mean_um) / st.std_um;
        fit.x.push_back(x);
        fit.y.push_back(static_cast<double>(pp.size()) * w * std::exp(-0.5 * z * z) / (st.std_um * std::sqrt(2 * std::numbers::pi)));
    }
    io::PlotSpec h{"STE peak to peak under manufacturing errors", "STE peak to peak [um]", "samples per bin", {hist},
                   false, false, false,
                   "set style fill solid 0.5\nset boxwidth " + io::num(0.9 * w, 6) + "\nset arrow from " +
                       io::num(st.nominal_um, 8) + ", graph 0 to " + io::num(st.nominal_um, 8) +
                       ", graph 1 nohead lw 2 dt 2\nset label 'nominal' at " + io::num(st.nominal_um, 8) +
                       ", graph 0.95 offset 0.5,0",
                   900, 500};
    if (!fit.x.empty()) h.series.push_back(fit);
    io::write_plot(out.file("histogram"), h);

    io::Series emp{"empirical", {}, {}, "boxes"}, gau{"Gaussian fit", {}, {}, "boxes"};
    std::string tics = "set xtics (";
    for (std::size_t i = 0; i < st.bands.size(); ++i) {
        emp.x.push_back(i - 0.18), emp.y.push_back(100 * st.bands[i].probability_empirical);
        gau.x.push_back(i + 0.18), gau.y.push_back(100 * st.bands[i].probability_gaussian);
        tics += (i ? ", " : "") + io::gnuplot_single_quoted(st.bands[i].label) + " " + std::to_string(i);
    }
    io::PlotSpec bp{"Probability of the p-p increase bands (Table 6)", "p-p increase over the nominal [%]", "probability [%]",
                    {emp, gau}, false, false, false,
                    "set style fill solid 0.7\nset boxwidth 0.35\nset yrange [0:*]\n" + tics + ")", 900, 500};
    io::write_plot(out.file("bands"), bp);

    io::Series sens{"sqrt((d-^2 + d+^2)/2) at +-sigma", {}, {}, "boxes"};
    std::string stics = "set xtics noenhanced rotate by -30 (";
    for (std::size_t i = 0; i < st.sensitivity.size(); ++i) {
        sens.x.push_back(static_cast<double>(i)), sens.y.push_back(st.sensitivity[i].index_um);
        stics += (i ? ", " : "") + io::gnuplot_single_quoted(st.sensitivity[i].parameter) + " " + std::to_string(i);
    }
    io::PlotSpec sp{"Sensitivity of the p-p to each tolerance (one at a time, +-sigma)", "", "p-p change [um]", {sens},
                    false, false, false, "set style fill solid 0.7\nset boxwidth 0.6\nset yrange [0:*]\n" + stics + ")",
                    1000, 550};
    io::write_plot(out.file("sensitivity"), sp);
}

// The console summary: settings, p-p statistics, Table 6 and the sensitivity table.
void print_reliability_summary(const reliability::ReliabilitySettings& rs, const reliability::ReliabilityStudy& st,
                               const nlohmann::json& result) {
    const auto& t = rs.tolerance;
    char b[400];
    std::snprintf(b, sizeof b,
                  "gearopt reliability: %zu samples, seed %llu; tolerances +-%g um, +-%g deg for %g %% of the gears "
                  "(z = %.4f, sigma %.4f um, %.4f deg)\n\n",
                  rs.samples, static_cast<unsigned long long>(rs.seed), t.mag_tol_um, t.roll_tol_deg, 100 * t.within, t.z(),
                  t.sigma_mag_um(), t.sigma_roll_deg());
    std::cout << b;
    std::snprintf(b, sizeof b,
                  "  p-p [um]: nominal %.4f (unmodified %.4f), mean %.4f, std %.4f, min %.4f, max %.4f\n"
                  "  standard error of the mean %.4f um; %.1f %% of the samples better than nominal, %.1f %% equal to it; %zu failed\n"
                  "  out-of-range model: %d starts at a flank end, %d overlapping ramps merged, %d negative magnitudes\n\n",
                  st.nominal_um, st.baseline_um, st.mean_um, st.std_um, st.min_um, st.max_um, st.sem_um,
                  100 * st.fraction_below_nominal, 100 * st.fraction_at_nominal, st.failed, st.ends_clamped, st.overlaps_merged, st.negative_magnitudes);
    std::cout << b;
    if (result.contains("ste_peak_to_peak_um") && result["ste_peak_to_peak_um"].is_number() &&
        std::abs(result["ste_peak_to_peak_um"].get<double>() - st.nominal_um) > 1e-6 * std::max(1.0, st.nominal_um))
        std::cerr << "gearopt: warning: the nominal p-p " << st.nominal_um << " um differs from the result's "
                  << result["ste_peak_to_peak_um"].get<double>() << " um (other evaluator settings?)\n";
    std::cout << table6(st) << "\n";
    std::cout << "  Sensitivity (one parameter at a time, +-sigma; correlation over the samples)\n"
                 "  parameter                     sigma   d(-sigma) [um]  d(+sigma) [um]  index [um]  correlation\n";
    for (std::size_t i = 0; i < st.sensitivity.size(); ++i) {
        const auto& s = st.sensitivity[i];
        std::snprintf(b, sizeof b, "  %-27s %7.4f %15.4f %15.4f %11.4f %12.3f%s\n", s.parameter.c_str(), s.sigma,
                      s.minus_um, s.plus_um, s.index_um, s.correlation, i == st.most_sensitive ? "  <- most sensitive" : "");
        std::cout << b;
    }
    std::snprintf(b, sizeof b, "\n  most sensitive parameter: %s; %zu exact evaluations in %.2f s\n",
                  st.sensitivity[st.most_sensitive].parameter.c_str(), rs.samples + 18, st.seconds);
    std::cout << b;
}

// reliability.json.
nlohmann::json reliability_json(const ReliabilityOptions& o, const std::string& config, const reliability::ReliabilitySettings& rs,
                                const reliability::ReliabilityStudy& st, const io::Case& c, const ReliefDesign& nominal,
                                double torque) {
    const auto& t = rs.tolerance;
    nlohmann::json j;
    j["result"] = o.result;
    j["config"] = config;
    j["samples"] = static_cast<long long>(rs.samples);
    j["seed"] = static_cast<long long>(rs.seed);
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
                              {"max_peak_to_peak_um", band.max_peak_to_peak_um ? nlohmann::json(*band.max_peak_to_peak_um) : nlohmann::json()},
                              {"probability_empirical", band.probability_empirical},
                              {"probability_gaussian", band.probability_gaussian},
                              {"reduction_percent", band.reduction_percent ? nlohmann::json(*band.reduction_percent) : nlohmann::json()}});
    j["sensitivity"] = nlohmann::json::array();
    for (const auto& s : st.sensitivity)
        j["sensitivity"].push_back({{"parameter", s.parameter}, {"sigma", s.sigma},
                                    {"minus_sigma_um", std::isfinite(s.minus_um) ? nlohmann::json(s.minus_um) : nlohmann::json()},
                                    {"plus_sigma_um", std::isfinite(s.plus_um) ? nlohmann::json(s.plus_um) : nlohmann::json()},
                                    {"index_um", s.index_um}, {"correlation", s.correlation}});
    j["most_sensitive_parameter"] = st.sensitivity[st.most_sensitive].parameter;
    j["relief"] = io::relief_json(nominal, c.geometry);
    j["torque_Nmm"] = torque;
    j["wall_time_s"] = st.seconds;
    j["warnings"] = c.geometry.warnings;
    return j;

}

// samples.csv: the errors, the perturbed parameters and the p-p of every sample.
std::string samples_csv(const reliability::ReliabilityStudy& st) {
    const auto& names = opt::GearReliefProblem::parameter_names();
    io::CsvTable csv;
    csv.header.push_back("sample");
    for (const auto& n : names) csv.header.push_back("error." + n);
    for (const auto& n : names) csv.header.push_back(n);
    for (const char* h : {"peak_to_peak_um", "increase_percent", "ok"}) csv.header.push_back(h);
    for (std::size_t k = 0; k < st.samples.size(); ++k) {
        const auto& s = st.samples[k];
        std::vector<std::string> row{std::to_string(k)};
        for (double e : s.error) row.push_back(io::num(e));
        for (double x : s.parameters.x) row.push_back(io::num(x));
        row.push_back(s.peak_to_peak_um ? io::num(*s.peak_to_peak_um, 17) : "");
        row.push_back(s.peak_to_peak_um ? io::num(100 * (*s.peak_to_peak_um / st.nominal_um - 1)) : "");
        row.push_back(s.peak_to_peak_um ? "1" : "0");
        csv.add(row);
    }
    return csv.str();

}

int run_reliability(const ReliabilityOptions& o) {
    reliability::ReliabilitySettings rs;
    rs.tolerance = {o.tol_mag_um, o.tol_roll_deg, o.within};
    const std::string where = "gearopt reliability";
    require(o.samples >= 2, where, "--samples", o.samples, "the rule: samples >= 2 (a standard deviation needs two samples)");
    require(o.seed >= 0, where, "--seed", o.seed, "the rule: seed >= 0");
    require(o.threads >= 0 && o.threads <= 256, where, "--threads", o.threads, "the rule: 0 <= threads <= 256");
    rs.samples = static_cast<std::size_t>(o.samples);
    rs.seed = static_cast<std::uint64_t>(o.seed);
    rs.threads = static_cast<unsigned>(o.threads);
    rs.validate(where);

    const nlohmann::json result = io::read_json_file(o.result);
    std::string config = o.config ? *o.config : "";
    if (!o.config) {
        if (!result.is_object() || !result.contains("config") || !result["config"].is_string())
            throw InputError(o.result + ": config is missing (not a result.json of gearopt optimize?); give --config");
        config = result["config"].get<std::string>();
    }
    const io::Case c = io::load_case(config);
    require_analysable(c.geometry, config);
    const ReliefDesign nominal = io::load_relief_file(o.result, c.geometry, config);  // refuses another pair
    const double torque = result.contains("torque_Nmm") && result["torque_Nmm"].is_number()
                              ? result["torque_Nmm"].get<double>()
                              : c.config.pair.torque_Nmm;
    require(torque >= 0, o.result, "torque_Nmm", torque, "the rule: torque >= 0");
    const contact::EvaluatorSettings es = io::read_evaluator_settings(c.config);
    print_warnings(c.geometry);
    io::OutputDir out = open_output(o.out, "reliability");

    const contact::MeshModelBuild build = build_model("reliability", c.geometry, es);
    const opt::GearReliefProblem problem(build.model, nominal.shape, opt::GearObjective::peak_to_peak, torque);
    const reliability::ReliabilityStudy st = reliability::run_reliability(problem, nominal, rs);

    print_reliability_summary(rs, st, result);
    io::write_text(out.file("reliability.json"), reliability_json(o, config, rs, st, c, nominal, torque).dump(2) + "\n");
    io::write_text(out.file("samples.csv"), samples_csv(st));
    write_plots(out, st);

    const auto dir = out.commit();
    std::cout << "\nwrote " << dir.string() << "/{reliability.json, samples.csv, histogram.svg, bands.svg, sensitivity.svg}\n";
    return 0;
}
}  // namespace

Command register_reliability(CLI::App& app) {
    auto o = std::make_shared<ReliabilityOptions>();
    auto* sub = app.add_subcommand("reliability",
                                   "Monte Carlo of an optimum under manufacturing errors of the 8 relief parameters (paper Table 6)");
    sub->add_option("result", o->result,
                    "result.json of gearopt optimize; its recorded geometry must be that of the config's gear pair "
                    "(another pair is refused, exit 2, naming the differing quantity)")
        ->required();
    sub->add_option("--config", o->config, "case file of the gear pair (default: the config recorded in the result)");
    sub->add_option("--samples", o->samples, "Monte Carlo samples (>= 2; default 100)");
    sub->add_option("--tol-mag-um", o->tol_mag_um, "+- tolerance of each relief magnitude [um] (default 1)");
    sub->add_option("--tol-roll-deg", o->tol_roll_deg, "+- tolerance of each relief start roll angle [deg] (default 0.2)");
    sub->add_option("--within", o->within, "fraction of gears within the tolerances, 0 < p < 1 (default 0.9)");
    sub->add_option("--seed", o->seed, "random seed of the errors (default 1)");
    sub->add_option("--threads", o->threads, "threads for the exact evaluations (0 = all cores); results do not depend on it");
    add_out_option(sub, o->out);
    return {sub, [o] { return run_reliability(*o); }};
}

}  // namespace gearopt::app
