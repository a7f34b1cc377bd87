// Monte Carlo reliability study (see the header).
#include <gearopt/reliability/monte_carlo.hpp>
#include <gearopt/common/units.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/optimize/problem.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace gearopt::reliability {

namespace {

std::array<double, 8> to_array(const std::vector<double>& v) {
    std::array<double, 8> a{};
    std::copy_n(v.begin(), 8, a.begin());
    return a;
}

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
    const double n = static_cast<double>(x.size());
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < x.size(); ++i) mx += x[i] / n, my += y[i] / n;
    double sxy = 0, sxx = 0, syy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
        syy += (y[i] - my) * (y[i] - my);
    }
    return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}
}  // namespace

void ReliabilitySettings::validate(const std::string& where) const {
    tolerance.validate(where);
    require(samples >= 2 && samples <= 1000000, where, "--samples", samples,
            "the rule: 2 <= samples <= 1000000 (a standard deviation needs two samples)");
    require(threads <= 256, where, "--threads", threads, "the rule: 0 <= threads <= 256");
}

std::vector<Band> table6_bands() {
    const double edges[] = {-kInf, 0, 20, 40, 60, 80, 100, kInf};
    const char* labels[] = {"<0", "0-20", "20-40", "40-60", "60-80", "80-100", ">100"};
    std::vector<Band> bands;
    for (int i = 0; i < 7; ++i) bands.push_back({labels[i], edges[i], edges[i + 1], 0, 0, {}, {}});
    return bands;
}

ReliabilityStudy run_reliability(const opt::GearReliefProblem& problem, const ReliefDesign& nominal,
                                 const ReliabilitySettings& settings) {
    settings.validate("reliability");
    require(problem.objective() == opt::GearObjective::peak_to_peak, "reliability", "objective",
            opt::to_string(problem.objective()), "the rule: the study is on the STE peak to peak");
    const PairGeometry& g = problem.model().geometry();
    ReliabilityStudy st;
    st.settings = settings;
    st.nominal_parameters = to_array(problem.parameters(nominal));
    const std::array<double, 8> sigma = settings.tolerance.sigmas();

    // All randomness first, in this thread: the samples do not depend on the thread count.
    const auto errors = draw_standard_errors(settings.samples, settings.seed);
    st.samples.resize(settings.samples);
    for (std::size_t k = 0; k < settings.samples; ++k) {
        for (std::size_t i = 0; i < 8; ++i) st.samples[k].error[i] = errors[k][i] * sigma[i];
        st.samples[k].parameters = perturb(st.nominal_parameters, st.samples[k].error, g);
        st.ends_clamped += st.samples[k].parameters.ends_clamped;
        st.overlaps_merged += st.samples[k].parameters.overlaps_merged;
        st.negative_magnitudes += st.samples[k].parameters.negative_magnitudes;
    }

    // One batch: nominal, unmodified pair, 16 one-at-a-time perturbations, the samples.
    std::vector<std::vector<double>> points;
    points.emplace_back(st.nominal_parameters.begin(), st.nominal_parameters.end());
    points.push_back(problem.parameters(no_relief(g)));
    for (std::size_t i = 0; i < 8; ++i)
        for (double sgn : {-1.0, 1.0}) {
            std::array<double, 8> e{};
            e[i] = sgn * sigma[i];
            const PerturbedParameters p = perturb(st.nominal_parameters, e, g);
            points.emplace_back(p.x.begin(), p.x.end());
        }
    for (const Sample& s : st.samples) points.emplace_back(s.parameters.x.begin(), s.parameters.x.end());

    const auto t0 = std::chrono::steady_clock::now();
    opt::EvaluationRecorder recorder(problem);
    const std::vector<opt::Evaluation> ev = recorder.evaluate_batch(points, settings.threads);
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!ev[0].ok) throw NumericalError("reliability: the nominal design's load sharing did not converge");
    if (!ev[1].ok) throw NumericalError("reliability: the unmodified pair's load sharing did not converge");
    st.nominal_um = ev[0].value;
    st.baseline_um = ev[1].value;

    // Sample statistics over the successful evaluations.
    std::vector<double> pp;
    for (std::size_t k = 0; k < settings.samples; ++k) {
        const opt::Evaluation& e = ev[18 + k];
        if (e.ok) st.samples[k].peak_to_peak_um = e.value, pp.push_back(e.value);
    }
    st.evaluated = pp.size();
    st.failed = settings.samples - pp.size();
    if (pp.size() < 2)
        throw NumericalError("reliability: only " + std::to_string(pp.size()) + " of " +
                             std::to_string(settings.samples) + " samples converged in the load sharing");
    const double n = static_cast<double>(pp.size());
    for (double v : pp) st.mean_um += v / n;
    double ss = 0;
    for (double v : pp) ss += (v - st.mean_um) * (v - st.mean_um);
    st.std_um = std::sqrt(ss / (n - 1));
    st.sem_um = st.std_um / std::sqrt(n);
    st.min_um = *std::min_element(pp.begin(), pp.end());
    st.max_um = *std::max_element(pp.begin(), pp.end());
    st.fraction_below_nominal =
        static_cast<double>(std::count_if(pp.begin(), pp.end(), [&](double v) { return v < st.nominal_um; })) / n;

    st.fraction_at_nominal = static_cast<double>(std::count_if(pp.begin(), pp.end(), [&](double v) {
                                 return std::abs(v - st.nominal_um) <= 1e-9 * st.nominal_um;
                             })) / n;

    // Bands of the increase over the nominal [%]; the Gaussian fit is that of the increase itself.
    st.mean_increase_percent = 100.0 * (st.mean_um / st.nominal_um - 1.0);
    st.std_increase_percent = 100.0 * st.std_um / st.nominal_um;
    st.bands = table6_bands();
    for (Band& b : st.bands) {
        std::size_t in = 0;
        for (double v : pp) {
            const double inc = 100.0 * (v / st.nominal_um - 1.0);
            if (inc >= b.lower_percent && inc < b.upper_percent) ++in;
        }
        b.probability_empirical = static_cast<double>(in) / n;
        auto cdf = [&](double x) {
            return std::isinf(x) ? (x > 0 ? 1.0 : 0.0)
                                 : normal_cdf((x - st.mean_increase_percent) / st.std_increase_percent);
        };
        b.probability_gaussian = st.std_increase_percent > 0 ? cdf(b.upper_percent) - cdf(b.lower_percent) : 0.0;
        if (std::isfinite(b.upper_percent)) {
            b.max_peak_to_peak_um = st.nominal_um * (1.0 + b.upper_percent / 100.0);
            b.reduction_percent = 100.0 * (1.0 - *b.max_peak_to_peak_um / st.baseline_um);
        }
    }

    // Sensitivity.
    const auto& names = opt::GearReliefProblem::parameter_names();
    for (std::size_t i = 0; i < 8; ++i) {
        Sensitivity s;
        s.parameter = names[i];
        s.sigma = sigma[i];
        const opt::Evaluation& em = ev[2 + 2 * i];
        const opt::Evaluation& ep = ev[3 + 2 * i];
        s.minus_um = em.ok ? em.value - st.nominal_um : std::numeric_limits<double>::quiet_NaN();
        s.plus_um = ep.ok ? ep.value - st.nominal_um : std::numeric_limits<double>::quiet_NaN();
        const double dm = em.ok ? s.minus_um : 0.0, dp = ep.ok ? s.plus_um : 0.0;
        s.index_um = std::sqrt(0.5 * (dm * dm + dp * dp));
        std::vector<double> x, y;
        for (const Sample& smp : st.samples)
            if (smp.peak_to_peak_um) x.push_back(smp.error[i]), y.push_back(*smp.peak_to_peak_um);
        s.correlation = pearson(x, y);
        st.sensitivity.push_back(s);
    }
    // Rank by the one-at-a-time index; where no single ±σ change moves the p-p (all indices equal, e.g.
    // at a flat optimum), the correlation over the joint samples decides.
    const auto corr = [](const Sensitivity& s) { return std::isfinite(s.correlation) ? std::abs(s.correlation) : 0.0; };
    st.most_sensitive = static_cast<std::size_t>(
        std::max_element(st.sensitivity.begin(), st.sensitivity.end(),
                         [&](const Sensitivity& a, const Sensitivity& b) {
                             return a.index_um < b.index_um || (a.index_um == b.index_um && corr(a) < corr(b));
                         }) -
        st.sensitivity.begin());
    return st;
}

}  // namespace gearopt::reliability
