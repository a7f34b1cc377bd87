// Monte Carlo reliability of a relief design under manufacturing errors (paper §6, Table 6), as one
// library call in the Ceres style: ReliabilityOptions (validated) -> run_reliability(problem, design,
// options) -> ReliabilitySummary, which holds every figure `gearopt reliability` prints and writes
// (reliability.json, samples.csv and the plots: io/reliability_report.hpp).
//
// Every sample is the nominal design plus independent normal errors (tolerance.hpp), evaluated exactly
// (LTCA) on a pool of threads, results by index, so a seed gives the same study for any thread count.
// Reported: the nominal p-p, the sample mean, standard deviation (n − 1), extremes, the fraction better
// than nominal and the standard error of the mean s/√n; the Table-6 bands of the p-p increase over the
// nominal, empirical and from a Gaussian fit of the increase (the paper's assumption), each with the
// largest p-p of the band and its reduction against the unmodified pair.
//
// Sensitivity, two measures: one-at-a-time ±σ_i perturbations of each parameter alone (d± = p-p(x ± σ_i e_i)
// − nominal; index = sqrt((d+² + d−²)/2), which near a non-smooth minimum catches the kink a central
// difference would average away), and the correlation of each parameter's error with the sampled p-p.
// Designs, errors and σ are ReliefParameters (deg, µm, by name); tables list the quantities in the order
// of relief_parameter_list() (that of design::GearReliefProblem).
#pragma once

#include <gearopt/design/gear_problem.hpp>
#include <gearopt/design/tolerance.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gearopt::reliability {

struct ReliabilityOptions {
    design::ToleranceModel tolerance;
    std::size_t samples = 100;
    std::uint64_t seed = 1;
    unsigned threads = 0;  ///< 0 = all cores; results do not depend on it
    /// Throws InputError naming `where` (tolerances, within, 2 <= samples <= 1e6, threads <= 256).
    void validate(const std::string& where) const;
};

struct Sample {
    ReliefParameters error;                  ///< drawn error (deg, µm)
    design::PerturbedParameters parameters;  ///< the evaluated design
    std::optional<double> peak_to_peak_um;   ///< empty: the load sharing failed
};

/// One band of the p-p increase over the nominal, lower <= increase < upper [%].
struct Band {
    std::string label;                            ///< "<0", "0-20", ..., ">100"
    double lower_percent = 0, upper_percent = 0;  ///< ±inf at the open ends
    double probability_empirical = 0, probability_gaussian = 0;
    std::optional<double> max_peak_to_peak_um;  ///< nominal (1 + upper/100); empty for the open top band
    std::optional<double> reduction_percent;    ///< of max_peak_to_peak_um against the unmodified pair
};

struct Sensitivity {
    std::string parameter;
    double sigma = 0;                  ///< σ of this parameter (deg or µm)
    double minus_um = 0, plus_um = 0;  ///< p-p change at −σ and +σ (NaN if that evaluation failed)
    double index_um = 0;               ///< sqrt((d−² + d+²)/2)
    double correlation = 0;            ///< Pearson correlation of the sampled error with the p-p
};

struct ReliabilitySummary {
    ReliabilityOptions options;
    ReliefDesign nominal;                    ///< the design studied
    ReliefParameters nominal_parameters;     ///< the same (deg, µm)
    double torque_Nmm = 0;                   ///< pinion torque of the evaluations
    std::vector<std::string> warnings;       ///< validity warnings of the pair's geometry
    double nominal_um = 0, baseline_um = 0;  ///< p-p of the design and of the unmodified pair
    std::vector<Sample> samples;
    std::size_t evaluated = 0, failed = 0;  ///< successful / failed sample evaluations
    std::size_t exact_evaluations = 0;      ///< nominal, unmodified pair, 16 one-at-a-time, the samples
    double mean_um = 0, std_um = 0, min_um = 0, max_um = 0, sem_um = 0;
    double fraction_below_nominal = 0;  ///< p-p < nominal
    double fraction_at_nominal = 0;     ///< |p-p − nominal| <= 1e-9 nominal (extremes the errors do not reach)
    double mean_increase_percent = 0, std_increase_percent = 0;          ///< Gaussian fit of the increase
    int ends_clamped = 0, overlaps_merged = 0, negative_magnitudes = 0;  ///< out-of-range model, summed
    std::vector<Band> bands;
    std::vector<Sensitivity> sensitivity;
    std::size_t most_sensitive = 0;  ///< index into sensitivity
    double seconds = 0;              ///< wall time of all evaluations

    /// The most sensitive quantity's entry of `sensitivity`.
    const Sensitivity& most_sensitive_parameter() const { return sensitivity.at(most_sensitive); }
    /// False if a p-p recorded elsewhere for the nominal design (a result file's) differs from nominal_um
    /// by more than 1e-6 max(1, nominal_um) µm: other evaluator settings than the run that recorded it.
    bool reproduces(double recorded_peak_to_peak_um) const;
};

/// The Table-6 increase bands [%]: <0, 0-20, 20-40, 40-60, 60-80, 80-100, >100.
std::vector<Band> table6_bands();

/// The exact evaluations of a study, or of the block of its samples a shard owns (io/reliability_shard.hpp):
/// the designs every part evaluates (the nominal design, the unmodified pair, then each quantity alone at
/// −σ and at +σ, in list order) and the p-p of samples first_sample .. first_sample + samples_um.size() − 1.
/// Sample k's errors depend on the seed and k alone (design::draw_standard_errors), so the parts of a study
/// joined in sample order are the evaluations of the whole study.
struct ReliabilityEvaluations {
    std::vector<std::optional<double>> fixed_um;  ///< empty: the load sharing failed
    std::size_t first_sample = 0;
    std::vector<std::optional<double>> samples_um;  ///< empty: the load sharing failed
    double seconds = 0;                             ///< wall time of the evaluations
};

/// Evaluates the fixed designs and samples first .. end − 1 of the study around `nominal` that `options`
/// describes. Throws InputError if the options are invalid or not 0 <= first <= end <= options.samples.
ReliabilityEvaluations evaluate_reliability(const design::GearReliefProblem& problem, const ReliefDesign& nominal,
                                            const ReliabilityOptions& options, std::size_t first, std::size_t end);

/// The study from the evaluations of all its samples (first_sample 0, options.samples of them): the
/// summary run_reliability returns, figure for figure. Throws as run_reliability.
ReliabilitySummary summarize_reliability(const design::GearReliefProblem& problem, const ReliefDesign& nominal,
                                         const ReliabilityOptions& options, const ReliabilityEvaluations& all);

/// Runs the study around `nominal` (a design of `problem`, whose objective must be the peak to peak) at
/// the problem's torque. Throws InputError if the options are invalid, NumericalError if the nominal or
/// the unmodified pair fails or fewer than 2 samples succeed.
ReliabilitySummary run_reliability(const design::GearReliefProblem& problem, const ReliefDesign& nominal,
                                   const ReliabilityOptions& options);

}  // namespace gearopt::reliability
