// STE post-processing: peak-to-peak, mean, harmonics (FFTW r2c), mesh stiffness series, m_e and ω_n
// (paper eqs. 2, 6–8, 10; conventions in ste_analysis.hpp).
#include <gearopt/contact/ste_analysis.hpp>

#include <gearopt/common/error.hpp>

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <unordered_map>

namespace gearopt::contact {

namespace {

constexpr double kUmPerMm = 1e3;
constexpr int kObjectiveHarmonics = 7;  // the paper's "average of the first seven harmonics"

// One r2c plan per length, created under the planner mutex and never modified afterwards: FFTW allows
// concurrent new-array execution of one plan. FFTW_UNALIGNED because the callers' buffers come from
// std::vector, whose alignment need not match the planning arrays'.
class PlanCache {
public:
    ~PlanCache() {
        for (auto& [n, plan] : plans_) fftw_destroy_plan(plan);
    }

    fftw_plan get(int n) {
        const std::lock_guard lock(fftw_planner_mutex());
        if (const auto it = plans_.find(n); it != plans_.end()) return it->second;
        // FFTW_ESTIMATE does not touch the arrays; they are needed only to describe the layout.
        double* in = fftw_alloc_real(std::size_t(n));
        fftw_complex* out = fftw_alloc_complex(std::size_t(n / 2 + 1));
        const fftw_plan plan = fftw_plan_dft_r2c_1d(n, in, out, FFTW_ESTIMATE | FFTW_UNALIGNED);
        fftw_free(in);
        fftw_free(out);
        if (plan == nullptr) throw NumericalError("FFTW could not plan an r2c transform of length " + std::to_string(n));
        plans_.emplace(n, plan);
        return plan;
    }

private:
    std::unordered_map<int, fftw_plan> plans_;
};

PlanCache& plan_cache() {
    static PlanCache cache;
    return cache;
}

int max_resolved_harmonic(Eigen::Index n) { return int((n - 1) / 2); }

}  // namespace

std::mutex& fftw_planner_mutex() {
    static std::mutex m;
    return m;
}

FourierSeries fourier_series(const Eigen::VectorXd& samples, int count) {
    const auto n = samples.size();
    if (n < 2) throw input_error("fourier_series", "samples.size()", n, ">= 2");
    if (count < 0 || count > max_resolved_harmonic(n))
        throw input_error("fourier_series", "count", count,
                          "0 <= count <= (N-1)/2 = " + std::to_string(max_resolved_harmonic(n)) +
                              " (harmonics at or above N/2 are not resolved by N samples)");
    const fftw_plan plan = plan_cache().get(int(n));
    std::vector<double> in(samples.data(), samples.data() + n);
    std::vector<std::complex<double>> out(std::size_t(n / 2 + 1));
    fftw_execute_dft_r2c(plan, in.data(), reinterpret_cast<fftw_complex*>(out.data()));

    FourierSeries s;
    s.mean = out[0].real() / double(n);
    s.harmonics.resize(std::size_t(count));
    for (int j = 1; j <= count; ++j) {
        const std::complex<double> x = out[std::size_t(j)];
        s.harmonics[std::size_t(j - 1)] = {2.0 * std::abs(x) / double(n), std::atan2(-x.imag(), x.real())};
    }
    return s;
}

SteAnalysis analyze_ste(const Eigen::VectorXd& ste_mm, double total_load, const SteRequest& request) {
    const char* where = "analyze_ste";
    const auto n = ste_mm.size();
    if (n < 2) throw input_error(where, "ste_mm.size()", n, ">= 2 samples per mesh period");
    for (Eigen::Index k = 0; k < n; ++k)
        if (!std::isfinite(ste_mm[k]))
            throw input_error(where, "ste_mm[" + std::to_string(k) + "]", ste_mm[k], "finite [mm]");
    const bool series = request.harmonics || request.mesh_stiffness;
    if (series && (request.harmonic_count < 1 || request.harmonic_count > max_resolved_harmonic(n)))
        throw input_error(where, "SteRequest::harmonic_count", request.harmonic_count,
                          "1 <= K <= (N-1)/2 = " + std::to_string(max_resolved_harmonic(n)) +
                              " for N = " + std::to_string(n) + " samples (higher harmonics alias)");
    if (request.harmonic_objective && max_resolved_harmonic(n) < kObjectiveHarmonics)
        throw input_error(where, "ste_mm.size()", n, ">= 15 samples for the seven-harmonic objective");

    SteAnalysis a;
    if (request.peak_to_peak) a.peak_to_peak_um = kUmPerMm * (ste_mm.maxCoeff() - ste_mm.minCoeff());
    if (request.mean) a.mean_um = kUmPerMm * ste_mm.mean();
    if (request.harmonics || request.harmonic_objective) {
        const int count = std::max(request.harmonics ? request.harmonic_count : 0,
                                   request.harmonic_objective ? kObjectiveHarmonics : 0);
        FourierSeries s = fourier_series(ste_mm, count);
        for (Harmonic& h : s.harmonics) h.amplitude *= kUmPerMm;
        if (request.harmonic_objective) {
            double sum = 0;
            for (int j = 0; j < kObjectiveHarmonics; ++j) sum += s.harmonics[std::size_t(j)].amplitude;
            a.harmonic_objective_um = sum / kObjectiveHarmonics;
        }
        if (request.harmonics) {
            s.harmonics.resize(std::size_t(request.harmonic_count));
            a.harmonics_um = std::move(s.harmonics);
        }
    }
    if (request.mesh_stiffness) {
        if (!(std::isfinite(total_load) && total_load > 0))
            throw input_error(where, "total_load", total_load, "0 < W < inf [N] for the mesh stiffness");
        if (!(ste_mm.minCoeff() > 0))
            throw input_error(where, "min(ste_mm)", ste_mm.minCoeff(), "> 0 for the mesh stiffness k = W/STE");
        const Eigen::VectorXd k = total_load * ste_mm.cwiseInverse();
        const FourierSeries s = fourier_series(k, request.harmonic_count);
        a.mesh_stiffness = MeshStiffness{std::vector<double>(k.data(), k.data() + n), s.mean, s.harmonics};
    }
    return a;
}

double equivalent_mass_kg(double base_radius1_mm, double base_radius2_mm, double inertia1_kg_m2,
                          double inertia2_kg_m2) {
    const char* where = "equivalent_mass_kg";
    const auto positive = [&](double v, const char* key, const char* unit) {
        if (!(std::isfinite(v) && v > 0)) throw input_error(where, key, v, std::string("0 < value < inf ") + unit);
    };
    positive(base_radius1_mm, "base_radius1_mm", "[mm]");
    positive(base_radius2_mm, "base_radius2_mm", "[mm]");
    positive(inertia1_kg_m2, "inertia1_kg_m2", "[kg m^2]");
    positive(inertia2_kg_m2, "inertia2_kg_m2", "[kg m^2]");
    const double r1 = 1e-3 * base_radius1_mm, r2 = 1e-3 * base_radius2_mm;  // [m]
    return 1.0 / (r1 * r1 / inertia1_kg_m2 + r2 * r2 / inertia2_kg_m2);
}

double natural_frequency_rad_s(double mean_stiffness_n_per_mm, double equivalent_mass_kg) {
    const char* where = "natural_frequency_rad_s";
    if (!(std::isfinite(mean_stiffness_n_per_mm) && mean_stiffness_n_per_mm > 0))
        throw input_error(where, "mean_stiffness_n_per_mm", mean_stiffness_n_per_mm, "0 < k0 < inf [N/mm]");
    if (!(std::isfinite(equivalent_mass_kg) && equivalent_mass_kg > 0))
        throw input_error(where, "equivalent_mass_kg", equivalent_mass_kg, "0 < m_e < inf [kg]");
    return std::sqrt(1e3 * mean_stiffness_n_per_mm / equivalent_mass_kg);
}

}  // namespace gearopt::contact
