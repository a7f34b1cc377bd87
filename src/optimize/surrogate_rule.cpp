// The measured rule of the surrogate pre-selection (see the header).
#include <gearopt/optimize/surrogate_rule.hpp>

#include <gearopt/common/random.hpp>
#include <gearopt/common/units.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

namespace gearopt::opt {

std::string to_string(SurrogateMode mode) {
    switch (mode) {
        case SurrogateMode::on:
            return "on";
        case SurrogateMode::off:
            return "off";
        case SurrogateMode::automatic:
            break;
    }
    return "auto";
}

double measure_model_seconds(std::size_t dimension, const SurrogateModelSize& size) {
    const std::size_t d = std::max<std::size_t>(1, dimension);
    const std::size_t n = std::max<std::size_t>(2, std::min(size.training_points, size.kriging.max_points));
    Bounds b{std::vector<double>(d, 0.0), std::vector<double>(d, 1.0)};
    Rng rng(20240601);  // fixed: the same data on every run, only the time is measured
    Eigen::MatrixXd X(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(d));
    Eigen::VectorXd y(static_cast<Eigen::Index>(n));
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
        double v = 0.0;
        for (Eigen::Index k = 0; k < X.cols(); ++k) {
            X(i, k) = rng.uniform();
            v += std::sin(3.0 * X(i, k)) + X(i, k) * X(i, k);
        }
        y[i] = 1.0 + v * v;  // positive, so a log-transformed model fits too
    }
    KrigingOptions k = size.kriging;
    k.multistart = 0;  // the first fit only warms the model up: its random starts would cost time, not inform
    KrigingModel model(b, k);
    const std::size_t period = std::max<std::size_t>(1, size.refit_period);
    double with_hyper = 0.0, plain = 0.0;
    auto t0 = std::chrono::steady_clock::now();
    try {
        (void)model.fit(X, y, true);  // the first fit's multistart, once per run: not a generation's cost
        t0 = std::chrono::steady_clock::now();
        (void)model.fit(X, y, true);  // a warm-started refit of the hyperparameters
        const auto t1 = std::chrono::steady_clock::now();
        (void)model.fit(X, y, false);
        const auto t2 = std::chrono::steady_clock::now();
        with_hyper = std::chrono::duration<double>(t1 - t0).count();
        plain = std::chrono::duration<double>(t2 - t1).count();
    } catch (const std::exception&) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    const auto t3 = std::chrono::steady_clock::now();
    std::vector<double> x(d);
    double sink = 0.0;
    for (std::size_t i = 0; i < size.predictions; ++i) {
        for (double& v : x) v = rng.uniform();
        sink += model.predict(x).mean;
    }
    const double predict = std::chrono::duration<double>(std::chrono::steady_clock::now() - t3).count();
    (void)sink;
    return (with_hyper + double(period - 1) * plain) / double(period) + predict;
}

SurrogateDecision decide_surrogate(const std::string& phase, SurrogateMode mode, double exact_seconds,
                                   std::size_t exact_per_generation, double model_seconds, double threshold) {
    SurrogateDecision d;
    d.phase = phase;
    d.mode = mode;
    d.threshold = threshold;
    d.exact_per_generation = exact_per_generation;
    if (mode != SurrogateMode::automatic) {
        d.on = mode == SurrogateMode::on;
        d.why = std::string("surrogate = \"") + to_string(mode) + "\" in the options";
        return d;
    }
    d.measured = true;
    d.exact_seconds = exact_seconds;
    d.model_seconds = model_seconds;
    const double exact_generation = double(exact_per_generation) * exact_seconds;
    d.ratio = exact_generation > 0.0 ? model_seconds / exact_generation : kInf;
    d.on = d.ratio <= threshold;
    char b[320];
    std::snprintf(b, sizeof b,
                  "model %.3g ms per generation against %zu exact evaluations of %.3g ms: ratio %.3g %s the "
                  "break-even %.3g",
                  1e3 * model_seconds, exact_per_generation, 1e3 * exact_seconds, d.ratio, d.on ? "<=" : ">",
                  threshold);
    d.why = b;
    return d;
}

}  // namespace gearopt::opt
