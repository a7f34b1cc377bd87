// STE post-processing: peak-to-peak, mean, harmonics (common/fourier.hpp), mesh stiffness series, m_e and ω_n
// (paper eqs. 2, 6–8, 10; conventions in ste_analysis.hpp).
#include <gearopt/contact/ste_analysis.hpp>

#include <gearopt/common/error.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gearopt::contact {

namespace {

constexpr double kUmPerMm = 1e3;
constexpr int kObjectiveHarmonics = 7;  // the paper's "average of the first seven harmonics"

}  // namespace

FourierSeries fourier_series(const Eigen::VectorXd& samples, int count) {
    const auto n = samples.size();
    if (n < 2) throw input_error("fourier_series", "samples.size()", n, ">= 2");
    if (count < 0 || count > max_resolved_harmonic(n))
        throw input_error("fourier_series", "count", count,
                          "0 <= count <= (N-1)/2 = " + std::to_string(max_resolved_harmonic(n)) +
                              " (harmonics at or above N/2 are not resolved by N samples)");
    return RealDft(int(n)).series(samples.data(), count);
}

namespace {
/// analyze_ste with the transform `dft` (of ste_mm's length), null when no series is requested.
SteAnalysis analyze_ste_with_dft(const Eigen::VectorXd& ste_mm, double total_load, const SteRequest& request,
                                 const RealDft* dft);
}  // namespace

SteAnalysis analyze_ste(const Eigen::VectorXd& ste_mm, double total_load, const SteRequest& request) {
    const bool series = request.harmonics || request.harmonic_objective || request.mesh_stiffness;
    if (!series || ste_mm.size() < 2) return analyze_ste_with_dft(ste_mm, total_load, request, nullptr);
    const RealDft dft(int(ste_mm.size()));
    return analyze_ste_with_dft(ste_mm, total_load, request, &dft);
}

SteAnalysis analyze_ste(const Eigen::VectorXd& ste_mm, double total_load, const SteRequest& request,
                        const RealDft& dft) {
    if (dft.size() != ste_mm.size())
        throw std::logic_error("analyze_ste: a transform of length " + std::to_string(dft.size()) + " for " +
                               std::to_string(ste_mm.size()) + " samples");
    return analyze_ste_with_dft(ste_mm, total_load, request, &dft);
}

namespace {
SteAnalysis analyze_ste_with_dft(const Eigen::VectorXd& ste_mm, double total_load, const SteRequest& request,
                                 const RealDft* dft) {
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
        FourierSeries s = dft->series(ste_mm.data(), count);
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
        const FourierSeries s = dft->series(k.data(), request.harmonic_count);
        a.mesh_stiffness = MeshStiffness{std::vector<double>(k.data(), k.data() + n), s.mean, s.harmonics};
    }
    return a;
}
}  // namespace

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
