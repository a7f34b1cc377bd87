// A local polish that knows the minimax structure of a peak-to-peak objective (docs/theory.md
// §11): F(x) = max_k r_k(x) - min_k r_k(x) over the curve r of Problem::evaluate_curve.
//
// Epigraph form: minimise u - l over (x, u, l) subject to l <= r_k(x) <= u for every curve entry k. Each
// iteration linearises the entries at the current point by forward differences (d extra exact
// evaluations: one perturbed evaluation gives every entry's derivative along one parameter), solves the
// linear program
//     min u - l  s.t.  l <= r_k + g_k . p <= u,  |p_i| <= radius,  0 <= x + p <= 1  (scaled box)
// (NLopt SLSQP on the model: no exact evaluation) and evaluates the step once. A trust region (Madsen's
// minimax method, a sequential linear programme) takes the step if F decreases, grows the radius on good
// agreement of predicted and actual decrease and shrinks it otherwise; a rejected step costs one
// evaluation (the linearisation is kept). The active set is re-located at every evaluation: the curve
// includes the located extremes of the continuous curve, so the exchange of extreme positions happens in
// the evaluator.
//
// Every evaluation is exact and counts (probes included); the result is the best exactly evaluated
// point, inside the box. A problem without a curve (has_curve() false) is an input error: use polish().
#pragma once

#include <functional>
#include <span>

#include <gearopt/optimize/polish.hpp>
#include <gearopt/optimize/problem.hpp>

namespace gearopt::opt {

struct MinimaxPolishOptions {
    std::size_t max_evaluations = 300;  ///< exact evaluations, the start and every probe included
    double initial_radius = 0.05;       ///< trust-region radius (max norm, scaled units), (0, 0.5]
    double min_radius = 1e-6;           ///< stop below this radius, > 0
    double fd_step = 1e-4;              ///< forward-difference step (scaled units), (0, 0.01]
    /// Threads for the d forward-difference probes of a linearisation (0 = all cores); the result is the
    /// same for every count (the probes are recorded in coordinate order).
    unsigned threads = 1;
    /// Asked after every accepted step with the new point (problem units) and its value: true stops the
    /// polish there (e.g. a multi-start that sees the polish entering a basin it knows). Empty: never.
    std::function<bool(std::span<const double> x, double value)> stop_when;

    void validate() const;  ///< InputError "MinimaxPolishOptions: KEY = VALUE violates RULE"
};

/// Polishes from `start` (problem units); requires recorder.problem().has_curve().
[[nodiscard]] PolishResult minimax_polish(EvaluationRecorder& recorder, std::span<const double> start,
                                          const MinimaxPolishOptions& options);
[[nodiscard]] PolishResult minimax_polish(const Problem& problem, std::span<const double> start,
                                          const MinimaxPolishOptions& options);

}  // namespace gearopt::opt
