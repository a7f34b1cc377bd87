// [dynamics] settings, model data and outputs of the dynamic check (see the header).
#include <gearopt/io/dynamics_report.hpp>

#include <gearopt/common/units.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/report.hpp>

#include "json_reports.hpp"
#include "toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

namespace gearopt::io {

namespace {

std::string fmt(const char* format, double v) {
    // Sized by snprintf itself: "%.3f" of a large number has more digits than any fixed buffer.
    const int n = std::snprintf(nullptr, 0, format, v);
    std::string out(static_cast<std::size_t>(std::max(n, 0)) + 1, '\0');
    std::snprintf(out.data(), out.size(), format, v);
    out.resize(static_cast<std::size_t>(std::max(n, 0)));
    return out;
}

std::string ranges_text(const std::vector<dyn::OmegaRange>& r) {
    if (r.empty()) return "none";
    std::string s;
    for (std::size_t i = 0; i < r.size(); ++i) {
        if (i) s += ", ";
        s += r[i].from == r[i].to ? fmt("%.3f", r[i].from) : fmt("%.3f", r[i].from) + " -> " + fmt("%.3f", r[i].to);
    }
    return s;
}

/// The `count` largest local maxima of the peak-to-peak of x̄ along a sweep (by increasing Ω), bounded points only.
std::vector<const dyn::SweepPoint*> amplitude_peaks(const dyn::Sweep& sw, std::size_t count) {
    std::vector<const dyn::SweepPoint*> p;
    for (const auto& q : sw.points)
        if (q.bounded()) p.push_back(&q);
    std::sort(p.begin(), p.end(), [](auto a, auto b) { return a->omega < b->omega; });
    std::vector<const dyn::SweepPoint*> peaks;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double a = p[i]->stats.peak_to_peak();
        const bool left = i == 0 || a >= p[i - 1]->stats.peak_to_peak();
        const bool right = i + 1 == p.size() || a > p[i + 1]->stats.peak_to_peak();
        if (left && right) peaks.push_back(p[i]);
    }
    std::sort(peaks.begin(), peaks.end(),
              [](auto a, auto b) { return a->stats.peak_to_peak() > b->stats.peak_to_peak(); });
    if (peaks.size() > count) peaks.resize(count);
    return peaks;
}

double max_multiplier_modulus(const dyn::SweepPoint& p) {
    return std::max(std::abs(p.multipliers[0]), std::abs(p.multipliers[1]));
}

const char* design_colour(std::size_t d) { return d == 0 ? "#8c8c8c" : "#1f77b4"; }
const char* region_colour(std::size_t d) { return d == 0 ? "#f4a582" : "#92c5de"; }

/// One sweep of dynamics.json: per frequency the statistics of x/b, the period and the classification; null
/// in the statistics of an unbounded frequency (it has none).
nlohmann::json sweep_json(const std::string& design, const dyn::Sweep& sw) {
    nlohmann::json ratio = nlohmann::json::array(), mx = ratio, mn = ratio, mean = ratio, rms = ratio, frms = ratio,
                   period = ratio, status = ratio, loss = ratio, back = ratio, mu = ratio;
    for (const auto& p : sw.points) {
        auto stat = [&](auto v) { return p.bounded() ? nlohmann::json(v) : nlohmann::json(); };
        ratio.push_back(p.omega);
        mx.push_back(stat(p.stats.x_max));
        mn.push_back(stat(p.stats.x_min));
        mean.push_back(stat(p.stats.x_mean));
        rms.push_back(stat(p.stats.x_rms));
        frms.push_back(stat(p.stats.fluctuation_rms()));
        period.push_back(p.period);
        status.push_back(dyn::to_string(p.status));
        loss.push_back(stat(p.stats.contact_loss));
        back.push_back(stat(p.stats.backside_impact));
        mu.push_back(p.multipliers_available ? nlohmann::json(max_multiplier_modulus(p)) : nlohmann::json());
    }
    return {{"design", design},
            {"direction", dyn::to_string(sw.direction)},
            {"seconds", sw.seconds},
            {"ratio", ratio},
            {"max", mx},
            {"min", mn},
            {"mean", mean},
            {"rms", rms},
            {"fluctuation_rms", frms},
            {"period", period},
            {"status", status},
            {"contact_loss", loss},
            {"backside_impact", back},
            {"max_multiplier_modulus", mu}};
}

}  // namespace

dyn::SweepDirection parse_sweep_direction(const std::string& text, const std::string& where, const std::string& key) {
    if (text == "backward") return dyn::SweepDirection::backward;
    if (text == "forward") return dyn::SweepDirection::forward;
    if (text == "both") return dyn::SweepDirection::both;
    throw input_error(where, key, "\"" + text + "\"", "the rule: one of backward, forward, both");
}

dyn::DynamicsOptions read_dynamics_settings(const CaseConfig& config, Problems* problems) {
    dyn::DynamicsOptions s;
    const toml::table* t = document_of(config)["dynamics"].as_table();
    if (!t) {
        if (document_of(config).contains("dynamics"))
            throw input_error(config.path, "dynamics", "(not a table)", "the rule: [dynamics] must be a table");
        return s;
    }
    TableReader r(config.path, *t, "dynamics", problems);
    s.samples = static_cast<int>(r.integer_or(
        "samples", s.samples, [](long long v) { return v >= 8 && v <= 4096; }, "8 <= samples <= 4096"));
    s.harmonics = static_cast<int>(r.integer_or(
        "harmonics", 0, [](long long v) { return v >= 1; }, "harmonics >= 1"));
    s.lambda_per_m = r.number_or(
        "lambda_per_m", s.lambda_per_m, [](double v) { return v > 0 && std::isfinite(v); }, "lambda_per_m > 0");
    s.from = r.number_or(
        "from", s.from, [](double v) { return v > 0; }, "from > 0");
    s.to = r.number_or(
        "to", s.to, [](double v) { return v > 0 && std::isfinite(v); }, "to > 0");
    s.steps = static_cast<int>(r.integer_or(
        "steps", s.steps, [](long long v) { return v >= 2 && v <= 100000; }, "2 <= steps <= 100000"));
    s.direction = parse_sweep_direction(r.string_or("direction", "backward", {"backward", "forward", "both"}),
                                        config.path, "dynamics.direction");
    r.finish();
    collect(problems, [&] { s.validate(config.path, [](const std::string& k) { return "dynamics." + k; }); });
    return s;
}

nlohmann::json to_json(const dyn::DynamicsSummary& summary, const std::string& config, double total_s) {
    const auto& designs = summary.designs;
    const PairGeometry& g = summary.geometry;
    const dyn::DynamicsOptions& s = summary.options;
    nlohmann::json j;
    const auto& base = designs.front().model;
    j["omega_n_rad_s"] = base.scales().natural_frequency_rad_s;
    j["b_mm"] = 0.5 * g.backlash_loa;
    j["settings"] = {{"samples", s.samples},
                     {"harmonics", s.kept_harmonics()},
                     {"lambda_per_m", s.lambda_per_m},
                     {"lambda_bar", base.parameters().lambda_bar},
                     {"from", s.from},
                     {"to", s.to},
                     {"steps", s.steps},
                     {"direction", dyn::to_string(s.direction)},
                     {"damping_ratio", base.parameters().damping_ratio},
                     {"backside_phase_rad", base.parameters().backside_phase_rad},
                     {"equivalent_mass_kg", base.scales().equivalent_mass_kg},
                     {"preload_N", base.scales().preload_N},
                     {"validity_bound_x_over_b", base.parameters().runaway_bound}};
    j["designs"] = nlohmann::json::array();
    j["sweeps"] = nlohmann::json::array();
    j["period_doubling"] = nlohmann::json::array();
    j["contact_loss_ranges"] = nlohmann::json::array();
    j["backside_impact_ranges"] = nlohmann::json::array();
    j["not_periodic_ranges"] = nlohmann::json::array();
    j["unbounded_ranges"] = nlohmann::json::array();
    j["jumps"] = nlohmann::json::array();
    for (const auto& d : designs) {
        const auto& sc = d.model.scales();
        nlohmann::json harm = nlohmann::json::array();
        for (std::size_t h = 0; h < sc.stiffness.harmonics.size(); ++h)
            harm.push_back({{"order", h + 1},
                            {"amplitude_N_per_m", sc.stiffness.harmonics[h].amplitude},
                            {"relative", d.model.parameters().kbar[h]},
                            {"phase_rad", sc.stiffness.harmonics[h].phase}});
        j["designs"].push_back({{"design", d.name},
                                {"source", d.source},
                                {"relief", relief_json(d.relief, g)},
                                {"ste_peak_to_peak_um", d.ste_peak_to_peak_um},
                                {"omega_n_rad_s", sc.natural_frequency_rad_s},
                                {"mean_stiffness_N_per_m", sc.mean_stiffness_N_per_m},
                                {"force_bar", d.model.parameters().force},
                                {"stiffness_samples_N_per_m", d.stiffness_N_per_m},
                                {"stiffness_harmonics", harm}});
        for (const auto& sw : d.sweeps) {
            const char* dir = dyn::to_string(sw.direction);
            j["sweeps"].push_back(sweep_json(d.name, sw));
            auto add = [&](const char* key, const std::vector<dyn::OmegaRange>& rs) {
                for (const auto& r : rs)
                    j[key].push_back({{"design", d.name}, {"direction", dir}, {"from", r.from}, {"to", r.to}});
            };
            add("period_doubling", dyn::period_doubling_ranges(sw));
            add("contact_loss_ranges", dyn::contact_loss_ranges(sw));
            add("backside_impact_ranges", dyn::backside_impact_ranges(sw));
            add("not_periodic_ranges", dyn::not_periodic_ranges(sw));
            add("unbounded_ranges", dyn::unbounded_ranges(sw));
            for (const auto& jp : dyn::find_jumps(sw))
                j["jumps"].push_back({{"design", d.name},
                                      {"direction", dir},
                                      {"from", jp.omega_before},
                                      {"to", jp.omega_after},
                                      {"ptp_before", jp.ptp_before},
                                      {"ptp_after", jp.ptp_after}});
        }
    }
    if (!summary.comparisons.empty()) {
        j["comparison"] = nlohmann::json::array();
        for (const auto& c : summary.comparisons)
            j["comparison"].push_back({{"direction", dyn::to_string(c.direction)},
                                       {"baseline_max_peak_to_peak", c.baseline_ptp},
                                       {"baseline_ratio", c.baseline_omega},
                                       {"compare_max_peak_to_peak", c.compare_ptp},
                                       {"compare_ratio", c.compare_omega},
                                       {"frequencies_compared", c.compared},
                                       {"frequencies_left_out", c.left_out}});
    }
    j["config"] = absolute_path(config);
    j["warnings"] = g.warnings;
    for (const auto& w : summary.warnings) j["warnings"].push_back(w);
    j["timing"] = {{"compliance_s", summary.compliance_s},
                   {"compliance_cached", summary.compliance_cached},
                   {"sweep_wall_s", summary.sweep_s},
                   {"total_s", total_s}};
    return j;
}

std::string dynamics_json_text(const dyn::DynamicsSummary& s, const std::string& config, double total_s) {
    return to_json(s, config, total_s).dump(2) + "\n";
}

std::string dynamics_csv(const dyn::DynamicsSummary& summary) {
    const auto& designs = summary.designs;
    CsvTable t;
    t.header = {"design",       "direction",     "ratio",           "mesh_frequency_Hz",         "x_max_over_b",
                "x_min_over_b", "x_mean_over_b", "x_rms_over_b",    "dte_peak_to_peak_um",       "period_T",
                "status",       "contact_loss",  "backside_impact", "max_floquet_multiplier_abs"};
    for (const auto& d : designs) {
        const double wn = d.model.scales().natural_frequency_rad_s;
        const double b_um = d.model.scales().half_backlash_m * 1e6;
        for (const auto& sw : d.sweeps)
            for (const auto& p : sw.points) {
                // An unbounded frequency has no statistics: empty cells.
                auto stat = [&](double v) { return p.bounded() ? num(v) : std::string(); };
                auto flag = [&](bool v) { return p.bounded() ? std::string(v ? "1" : "0") : std::string(); };
                t.add({d.name, dyn::to_string(sw.direction), num(p.omega), num(p.omega * wn / kTwoPi),
                       stat(p.stats.x_max), stat(p.stats.x_min), stat(p.stats.x_mean), stat(p.stats.x_rms),
                       stat(p.stats.peak_to_peak() * b_um), std::to_string(p.period), dyn::to_string(p.status),
                       flag(p.stats.contact_loss), flag(p.stats.backside_impact),
                       p.multipliers_available ? num(max_multiplier_modulus(p)) : ""});
            }
    }
    return t.str();
}

std::string dynamics_report(const dyn::DynamicsSummary& summary) {
    const auto& designs = summary.designs;
    const dyn::DynamicsOptions& s = summary.options;
    std::ostringstream o;
    const auto& p0 = designs.front().model.parameters();
    o << "gearopt dynamics: 1-DOF model (paper eqs. 1-11), " << s.samples << " stiffness samples, "
      << s.kept_harmonics() << " harmonics, zeta = " << p0.damping_ratio << ", lambda = " << s.lambda_per_m
      << " 1/m (lambda*b = " << fmt("%.4g", p0.lambda_bar) << "), back-side phase "
      << fmt("%.6f", p0.backside_phase_rad) << " rad\n";
    o << "  Omega = omega_m/omega_n from " << s.from << " to " << s.to << " in " << s.steps
      << " steps; x = dynamic transmission error, b = half the backlash\n";
    for (const auto& d : designs) {
        const auto& sc = d.model.scales();
        const auto& p = d.model.parameters();
        o << "\n"
          << d.name << " (" << d.source << "): STE p-p " << fmt("%.3f", d.ste_peak_to_peak_um)
          << " um, k0 = " << fmt("%.5g", sc.mean_stiffness_N_per_m)
          << " N/m, omega_n = " << fmt("%.1f", sc.natural_frequency_rad_s) << " rad/s ("
          << fmt("%.1f", sc.natural_frequency_rad_s / kTwoPi) << " Hz), F/(b k0) = " << fmt("%.4f", p.force)
          << "\n  k_j/k0 =";
        for (double k : p.kbar) o << " " << fmt("%.4f", k);
        o << "\n";
        for (const auto& sw : d.sweeps) {
            o << "  " << dyn::to_string(sw.direction) << " sweep (" << sw.points.size() << " frequencies, "
              << fmt("%.1f", sw.seconds) << " s):\n";
            o << "    period doubling (period >= 2): " << ranges_text(dyn::period_doubling_ranges(sw)) << "\n";
            const auto p4 = dyn::period_ranges(sw, 4);
            if (!p4.empty()) o << "    period >= 4: " << ranges_text(p4) << "\n";
            o << "    contact loss (x/b < 1):        " << ranges_text(dyn::contact_loss_ranges(sw)) << "\n";
            o << "    back-side impact (x/b < -1):   " << ranges_text(dyn::backside_impact_ranges(sw)) << "\n";
            const auto np = dyn::not_periodic_ranges(sw);
            if (!np.empty()) o << "    not periodic:                  " << ranges_text(np) << "\n";
            const auto ub = dyn::unbounded_ranges(sw);
            if (!ub.empty())
                o << "    unbounded (|x/b| > " << fmt("%.4g", d.model.parameters().runaway_bound)
                  << " or growing): " << ranges_text(ub) << " (no amplitudes)\n";
            const auto jumps = dyn::find_jumps(sw);
            if (!jumps.empty()) {
                o << "    jumps:                         ";
                for (std::size_t i = 0; i < jumps.size(); ++i)
                    o << (i ? ", " : "") << fmt("%.3f", jumps[i].omega_before) << " -> "
                      << fmt("%.3f", jumps[i].omega_after) << " (p-p " << fmt("%.3f", jumps[i].ptp_before) << " -> "
                      << fmt("%.3f", jumps[i].ptp_after) << ")";
                o << "\n";
            }
            o << "    largest amplitudes (p-p of x/b):";
            for (const auto* q : amplitude_peaks(sw, 4))
                o << "  " << fmt("%.3f", q->stats.peak_to_peak()) << " at " << fmt("%.3f", q->omega) << " (x/b "
                  << fmt("%.3f", q->stats.x_min) << " .. " << fmt("%.3f", q->stats.x_max)
                  << (q->status == dyn::SteadyStatus::not_periodic ? ", not periodic" : "") << ")";
            o << "\n";
        }
    }
    if (designs.size() > 1) {
        o << "\ncompare vs baseline:";
        for (const auto& c : summary.comparisons) {
            const double a = c.baseline_ptp, b = c.compare_ptp;
            o << " " << dyn::to_string(c.direction) << ": largest p-p of x/b " << fmt("%.3f", a) << " -> "
              << fmt("%.3f", b);
            if (a > 0) o << " (" << fmt("%+.1f", 100.0 * (b - a) / a) << " %)";
            if (c.left_out > 0)
                o << " at the " << c.compared << " frequencies where both are bounded (" << c.left_out << " left out)";
            o << ";";
        }
        o << " STE p-p " << fmt("%.3f", designs.front().ste_peak_to_peak_um) << " -> "
          << fmt("%.3f", designs[1].ste_peak_to_peak_um) << " um\n";
    }
    return o.str();
}

SecondaryAxis speed_axis(const dyn::DynamicsSummary& summary) {
    // Omega = omega_m / omega_n: the mesh frequency f = Omega omega_n / 2 pi, the pinion speed 60 f / z1.
    const double wn = summary.designs.front().model.scales().natural_frequency_rad_s;
    const double z1 = summary.geometry.pinion.z;
    SecondaryAxis a;
    a.scale = 60.0 * wn / (kTwoPi * z1);
    a.title = "pinion speed [rpm] and mesh frequency [Hz] (ω_n = " + fmt("%.0f", wn) + " rad/s of " +
              summary.designs.front().name + ")";
    a.label = [z1](double rpm) { return fmt("%.0f rpm", rpm) + "\n" + fmt("%.0f Hz", rpm * z1 / 60.0); };
    return a;
}

PlotSpec amplitude_frequency_plot(const dyn::DynamicsSummary& summary, const std::string& context) {
    const auto& designs = summary.designs;
    PlotSpec spec{plot_title("Amplitude-frequency diagram: max and min of x/b (shaded: contact loss; red points: "
                             "period ≥ 2)",
                             context),
                  "Ω = ω_m / ω_n (mesh frequency over the natural frequency of the design)",
                  "x / b",
                  {},
                  false,
                  false,
                  false,
                  "",
                  1000,
                  680};
    spec.x2 = speed_axis(summary);
    std::ostringstream extra;
    extra << "set key below\n"
          << "set arrow from graph 0, first 1 to graph 1, first 1 nohead dt 3 lc rgb '#555555'\n"
          << "set arrow from graph 0, first -1 to graph 1, first -1 nohead dt 3 lc rgb '#555555'\n";
    int object = 1;
    for (std::size_t k = 0; k < designs.size(); ++k) {
        const auto& d = designs[k];
        for (const auto& sw : d.sweeps) {
            const bool fwd = sw.direction == dyn::SweepDirection::forward;
            const std::string line = std::string("lines lw ") + (k == 0 ? "2.5" : "1.8") + (fwd ? " dt 2" : "") +
                                     " lc rgb '" + design_colour(k) + "'";
            io::Series mx{d.name + " " + dyn::to_string(sw.direction) + " (max, min)", {}, {}, line};
            io::Series mn{"", {}, {}, line};  // same key entry as the max
            io::Series pd{d.name + " " + dyn::to_string(sw.direction) + " period ≥ 2",
                          {},
                          {},
                          std::string("points pt ") + (k == 0 ? "7" : "5") + " ps 0.5 lc rgb '#d7191c'"};
            for (const auto& p : sw.points) {
                if (!p.bounded()) continue;  // no amplitude to draw
                mx.x.push_back(p.omega), mx.y.push_back(p.stats.x_max);
                mn.x.push_back(p.omega), mn.y.push_back(p.stats.x_min);
                if (p.period >= 2) pd.x.push_back(p.omega), pd.y.push_back(p.stats.x_max);
            }
            spec.series.push_back(mx);
            spec.series.push_back(mn);
            if (!pd.x.empty()) spec.series.push_back(pd);
            // Contact-loss regions shaded (half a step beyond the first and last point of each run).
            const double half = sw.points.size() > 1 ? 0.5 * std::abs(sw.points[1].omega - sw.points[0].omega) : 0.0;
            for (const auto& r : dyn::contact_loss_ranges(sw))
                extra << "set object " << object++ << " rect from " << num(std::min(r.from, r.to) - half, 8)
                      << ", graph 0 to " << num(std::max(r.from, r.to) + half, 8) << ", graph 1 fc rgb '"
                      << region_colour(k) << "' fs transparent solid 0.25 noborder behind\n";
        }
    }
    spec.extra = extra.str();
    return spec;
}

PlotSpec mesh_stiffness_plot(const dyn::DynamicsSummary& summary, const std::string& context) {
    const auto& designs = summary.designs;
    PlotSpec spec{plot_title("Mesh stiffness over one mesh cycle (k = W/STE)", context),
                  "mesh cycle (t ω_m / 2π)",
                  "k [N/µm]",
                  {},
                  false,
                  false,
                  false,
                  "set xrange [0:1]",
                  900,
                  500};
    for (std::size_t k = 0; k < designs.size(); ++k) {
        const auto& d = designs[k];
        const auto& series = d.model.scales().stiffness;
        io::Series f{d.name + ": " + std::to_string(d.model.harmonics()) + "-harmonic series",
                     {},
                     {},
                     std::string("lines lw 2 lc rgb '") + design_colour(k) + "'"};
        for (int i = 0; i <= 400; ++i) {
            const double u = i / 400.0;
            f.x.push_back(u), f.y.push_back(series(kTwoPi * u) * 1e-6);
        }
        io::Series s{d.name + ": samples", {}, {}, std::string("points pt 7 ps 0.6 lc rgb '") + design_colour(k) + "'"};
        const std::size_t n = d.stiffness_N_per_m.size();
        for (std::size_t i = 0; i < n; ++i)
            s.x.push_back(static_cast<double>(i) / static_cast<double>(n)),
                s.y.push_back(d.stiffness_N_per_m[i] * 1e-6);
        spec.series.push_back(f);
        spec.series.push_back(s);
    }
    return spec;
}

PlotSpec stiffness_spectrum_plot(const dyn::DynamicsSummary& summary, const std::string& context) {
    const auto& designs = summary.designs;
    PlotSpec spec{plot_title("Mesh stiffness spectrum", context),
                  "harmonic of the mesh frequency",
                  "k_j / k_0",
                  {},
                  false,
                  false,
                  false,
                  "",
                  900,
                  500};
    const double width = designs.size() > 1 ? 0.35 : 0.6;
    spec.extra = "set boxwidth " + num(width, 3) + "\nset style fill solid 0.8\nset xtics 1\nset yrange [0:*]";
    for (std::size_t k = 0; k < designs.size(); ++k) {
        const auto& d = designs[k];
        const double shift = designs.size() > 1 ? (k == 0 ? -0.5 : 0.5) * width : 0.0;
        io::Series bars{d.name, {}, {}, std::string("boxes lc rgb '") + design_colour(k) + "'"};
        const auto& kb = d.model.parameters().kbar;
        for (std::size_t j = 0; j < kb.size(); ++j) bars.x.push_back(j + 1.0 + shift), bars.y.push_back(kb[j]);
        spec.series.push_back(bars);
    }
    return spec;
}

std::vector<HtmlSection> dynamics_html_sections(const dyn::DynamicsSummary& summary, const std::filesystem::path& dir) {
    const auto& designs = summary.designs;
    const double z1 = summary.geometry.pinion.z;
    HtmlTable model{"The model of each design (1-DOF, backlash, mesh stiffness k = W/STE)",
                    {"design", "source", "STE p-p", "mean stiffness k0", "ω_n", "ω_n / 2π", "pinion speed at Ω = 1"},
                    {}};
    for (const auto& d : designs) {
        const double wn = d.model.scales().natural_frequency_rad_s;
        model.rows.push_back({d.name, d.source, fmt("%.3f µm", d.ste_peak_to_peak_um),
                              fmt("%.1f N/µm", d.model.scales().mean_stiffness_N_per_m * 1e-6), fmt("%.0f rad/s", wn),
                              fmt("%.1f Hz", wn / kTwoPi), fmt("%.0f rpm", 60.0 * wn / (kTwoPi * z1))});
    }
    HtmlTable found{"What each sweep found (Ω = ω_m/ω_n of that design)",
                    {"design", "sweep", "period doubling", "contact loss (x/b < 1)", "back-side impact (x/b < −1)",
                     "largest p-p of x/b"},
                    {}};
    for (const auto& d : designs)
        for (const auto& sw : d.sweeps) {
            std::string peaks;
            for (const auto* q : amplitude_peaks(sw, 2))
                peaks += (peaks.empty() ? "" : "; ") + fmt("%.3f", q->stats.peak_to_peak()) +
                         " at Ω = " + fmt("%.3f", q->omega);
            found.rows.push_back({d.name, dyn::to_string(sw.direction), ranges_text(dyn::period_doubling_ranges(sw)),
                                  ranges_text(dyn::contact_loss_ranges(sw)),
                                  ranges_text(dyn::backside_impact_ranges(sw)), peaks.empty() ? "–" : peaks});
        }
    const dyn::DynamicsOptions& o = summary.options;
    std::vector<HtmlSection> out;
    out.push_back(
        {"Dynamic check",
         {HtmlBlock::paragraph("Frequency sweep of Ω = ω_m/ω_n from " + fmt("%g", o.from) + " to " + fmt("%g", o.to) +
                               " in " + std::to_string(o.steps) + " steps, " + std::to_string(o.samples) +
                               " stiffness samples per mesh cycle, " + std::to_string(o.kept_harmonics()) +
                               " harmonics; every steady state found by shooting and classified by its Floquet "
                               "multipliers. x is the dynamic transmission error, b half the backlash."),
          HtmlBlock::table_of(model), HtmlBlock::table_of(found),
          HtmlBlock::figure(dir / "amplitude_frequency.svg",
                            "Amplitude–frequency diagram: max and min of x/b against Ω; top axis: the pinion speed "
                            "and the mesh frequency of the first design (each design's Ω uses its own ω_n)."),
          HtmlBlock::figure(dir / "mesh_stiffness.svg",
                            "Mesh stiffness over one mesh cycle: samples and Fourier series."),
          HtmlBlock::figure(dir / "stiffness_spectrum.svg", "Harmonics of the mesh stiffness relative to its mean.")}});
    return out;
}

HtmlReport dynamics_html_report(const dyn::DynamicsSummary& s, const CaseConfig& config,
                                const std::filesystem::path& dir, const std::string& command_line) {
    HtmlReport r;
    r.title = "gearopt dynamics: amplitude–frequency diagram";
    r.subtitle = case_context(config, config.pair.torque_Nmm);
    r.facts = run_facts(command_line, {{"case file", absolute_path(config.path)}});
    r.warnings = s.geometry.warnings;
    r.sections = dynamics_html_sections(s, dir);
    HtmlSection designs{"Designs", {}};
    for (const auto& d : s.designs)
        designs.blocks.push_back(HtmlBlock::table_of(relief_drawing_table(d.relief, s.geometry, d.name)));
    r.sections.push_back(designs);
    r.sections.push_back(files_section(dir, {{"dynamics.json", "every figure of this page, each sweep point"},
                                             {"sweep.csv", "one row per design, direction and frequency"},
                                             {"amplitude_frequency.svg", "amplitude-frequency diagram"},
                                             {"mesh_stiffness.svg", "mesh stiffness"},
                                             {"stiffness_spectrum.svg", "stiffness spectrum"}}));
    return r;
}

}  // namespace gearopt::io
