// Fourier series by FFTW r2c (see the header).
#include <gearopt/common/fourier.hpp>

#include <gearopt/common/error.hpp>

#include <fftw3.h>

#include <cmath>
#include <complex>
#include <mutex>
#include <string>
#include <utility>

namespace gearopt {

namespace {
// FFTW's planner (plan creation and destruction) is not thread-safe, plan execution with the new-array
// interface is. Every planner call in gearopt is in this file, under this mutex; it stays private so no
// caller has to remember it.
std::mutex& fourier_planner_mutex() {
    static std::mutex m;
    return m;
}
}  // namespace

RealDft::RealDft(int n) : n_(n) {
    if (n < 2) throw input_error("RealDft", "n", n, ">= 2");
    const std::lock_guard lock(fourier_planner_mutex());
    // FFTW_ESTIMATE does not touch the arrays; they are needed only to describe the layout. FFTW_UNALIGNED
    // because the callers' buffers come from std::vector, whose alignment need not match these arrays'.
    double* in = fftw_alloc_real(std::size_t(n));
    fftw_complex* out = fftw_alloc_complex(std::size_t(n / 2 + 1));
    const fftw_plan plan = fftw_plan_dft_r2c_1d(n, in, out, FFTW_ESTIMATE | FFTW_UNALIGNED);
    fftw_free(in);
    fftw_free(out);
    if (plan == nullptr) throw NumericalError("FFTW could not plan an r2c transform of length " + std::to_string(n));
    plan_ = plan;
}

RealDft::~RealDft() {
    if (!plan_) return;
    const std::lock_guard lock(fourier_planner_mutex());
    fftw_destroy_plan(static_cast<fftw_plan>(plan_));
}

RealDft::RealDft(RealDft&& other) noexcept : n_(other.n_), plan_(std::exchange(other.plan_, nullptr)) {}

RealDft& RealDft::operator=(RealDft&& other) noexcept {
    if (this != &other) {
        RealDft old(std::move(*this));  // destroys this plan, if any, under the mutex
        n_ = other.n_;
        plan_ = std::exchange(other.plan_, nullptr);
    }
    return *this;
}

double FourierSeries::operator()(double theta) const {
    double k = mean;
    for (int j = 1; j <= int(harmonics.size()); ++j) {
        const Harmonic& h = harmonics[std::size_t(j - 1)];
        k += h.amplitude * std::cos(j * theta - h.phase);
    }
    return k;
}

FourierSeries RealDft::series(const double* samples, int count) const {
    if (count < 0 || count > max_resolved_harmonic(n_))
        throw input_error("fourier_series", "count", count,
                          "0 <= count <= (N-1)/2 = " + std::to_string(max_resolved_harmonic(n_)) +
                              " (harmonics at or above N/2 are not resolved by N samples)");
    std::vector<double> in(samples, samples + n_);
    std::vector<std::complex<double>> out(std::size_t(n_ / 2 + 1));
    fftw_execute_dft_r2c(static_cast<fftw_plan>(plan_), in.data(), reinterpret_cast<fftw_complex*>(out.data()));

    FourierSeries s;
    s.mean = out[0].real() / double(n_);
    s.harmonics.resize(std::size_t(count));
    for (int j = 1; j <= count; ++j) {
        const std::complex<double> x = out[std::size_t(j)];
        s.harmonics[std::size_t(j - 1)] = {2.0 * std::abs(x) / double(n_), std::atan2(-x.imag(), x.real())};
    }
    return s;
}

}  // namespace gearopt
