// Fourier series of one period from N equally spaced samples (FFTW r2c): the one transform gearopt uses
// for STE harmonics and the mesh stiffness series.
//
// Convention: x_k = mean + Σ_j A_j cos(2π jk/N − φ_j), from the DFT X_j = Σ_k x_k e^{−2πi jk/N} as
// A_j = 2|X_j|/N, φ_j = −arg X_j. Only j ≤ (N−1)/2 is resolved by N samples.
//
// Threads: a RealDft owns its FFTW plan; executing it (series) is thread-safe (FFTW's new-array
// interface), creating and destroying one is serialized inside common/fourier.cpp, the one file that
// calls the FFTW planner (FFTW's planner is not thread-safe). Code outside gearopt that plans FFTW
// transforms in the same process must not run its planner concurrently with a RealDft's construction.
#pragma once

#include <vector>

namespace gearopt {

/// One term A cos(j ω t − φ).
struct Harmonic {
    double amplitude = 0;  ///< A_j ≥ 0 (unit of the series)
    double phase = 0;      ///< φ_j [rad] in (−π, π]; meaningless where A_j is at rounding level
};

/// Mean and harmonics j = 1..count (harmonics[j − 1]) of one period: the one Fourier series type of
/// gearopt (STE harmonics, mesh stiffness k(θ) of the dynamics, paper eq. 8).
struct FourierSeries {
    double mean = 0;
    std::vector<Harmonic> harmonics;
    /// The series at phase θ [rad] (one period = 2π): mean + Σ_j A_j cos(jθ − φ_j).
    double operator()(double theta) const;
};

/// Real-to-complex DFT of one length N ≥ 2, owning its FFTW plan. Movable, not copyable.
class RealDft {
public:
    explicit RealDft(int n);  ///< plans; throws NumericalError if FFTW cannot
    ~RealDft();
    RealDft(RealDft&& other) noexcept;
    RealDft& operator=(RealDft&& other) noexcept;
    RealDft(const RealDft&) = delete;
    RealDft& operator=(const RealDft&) = delete;

    int size() const { return n_; }
    /// Series of the n samples at `samples`, harmonics 1..count (0 ≤ count ≤ (n−1)/2). Thread-safe.
    FourierSeries series(const double* samples, int count) const;

private:
    int n_ = 0;
    void* plan_ = nullptr;  ///< fftw_plan (kept opaque: fftw3.h only in fourier.cpp)
};

/// Largest harmonic N samples resolve: (N − 1)/2.
inline int max_resolved_harmonic(long n) { return int((n - 1) / 2); }

}  // namespace gearopt
