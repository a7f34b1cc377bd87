// Surrogate-assisted GA: Kriging prescreening of a bred pool, exact evaluation of the best ranked,
// steady-state replacement (see surrogate_ga.hpp).
#include <gearopt/optimize/surrogate_ga.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <set>

#include <gearopt/common/error.hpp>
#include "ga_detail.hpp"

namespace gearopt::opt {

namespace {
std::vector<double> average_ranks(std::span<const double> v) {
    std::vector<std::size_t> idx(v.size());
    std::iota(idx.begin(), idx.end(), std::size_t{0});
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
    std::vector<double> r(v.size());
    for (std::size_t i = 0; i < idx.size();) {
        std::size_t j = i;
        while (j + 1 < idx.size() && v[idx[j + 1]] == v[idx[i]]) ++j;
        for (std::size_t k = i; k <= j; ++k) r[idx[k]] = 0.5 * static_cast<double>(i + j) + 1.0;
        i = j + 1;
    }
    return r;
}
}  // namespace

std::string to_string(Infill infill) { return infill == Infill::mean ? "mean" : "lower_confidence_bound"; }

void SurrogateGaOptions::validate(std::size_t dimension, const GaOptions& ga) const {
    ga.validate(dimension);
    kriging.validate();
    const std::string w = "SurrogateGaOptions";
    require(exact_per_generation >= 1 && exact_per_generation < ga.n_pop, w, "exact_per_generation",
            exact_per_generation, "1 <= exact_per_generation <= n_pop - 1 (" + std::to_string(ga.n_pop - 1) + ")");
    require(pool_size >= exact_per_generation, w, "pool_size", pool_size, "pool_size >= exact_per_generation");
    require(std::isfinite(kappa) && kappa >= 0.0, w, "kappa", kappa, "kappa >= 0");
    require(refit_period >= 1, w, "refit_period", refit_period, "refit_period >= 1");
    require(initial_design_size >= ga.n_pop, w, "initial_design_size", initial_design_size,
            "initial_design_size >= n_pop (" + std::to_string(ga.n_pop) + ")");
}

std::optional<double> spearman_correlation(std::span<const double> a, std::span<const double> b) {
    require(a.size() == b.size(), "spearman_correlation", "b.size()", b.size(), "same size as a");
    const std::size_t n = a.size();
    if (n < 3) return std::nullopt;
    const std::vector<double> ra = average_ranks(a), rb = average_ranks(b);
    const double mean = 0.5 * static_cast<double>(n + 1);
    double sab = 0.0, saa = 0.0, sbb = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        sab += (ra[i] - mean) * (rb[i] - mean);
        saa += (ra[i] - mean) * (ra[i] - mean);
        sbb += (rb[i] - mean) * (rb[i] - mean);
    }
    if (saa <= 0.0 || sbb <= 0.0) return std::nullopt;
    return sab / std::sqrt(saa * sbb);
}

GaResult run_surrogate_ga(const Problem& problem, const GaOptions& ga, const SurrogateGaOptions& options) {
    EvaluationRecorder recorder(problem);
    return run_surrogate_ga(recorder, ga, options);
}

namespace {
// Every successful exact evaluation, chronological: the Kriging training data.
struct SurrogateTrainingData {
    std::vector<std::vector<double>> x;
    std::vector<double> y;
    void add(const BinaryEncoding& encoding, bool log_transform, const std::vector<Genome>& genomes,
             const std::vector<Evaluation>& es) {
        for (std::size_t i = 0; i < genomes.size(); ++i)
            if (es[i].ok && !(log_transform && es[i].value <= 0.0)) {
                x.push_back(encoding.decode(genomes[i]));
                y.push_back(es[i].value);
            }
    }
};

// Step 1: model of all exact data (capped inside fit). False if it cannot be fitted this generation.
bool surrogate_fit_model(KrigingModel& model, const SurrogateTrainingData& train, std::size_t d,
                         SurrogateDiagnostics& diag) {
    if (train.y.size() < 2) return false;
    Eigen::MatrixXd X(static_cast<Eigen::Index>(train.y.size()), static_cast<Eigen::Index>(d));
    for (std::size_t i = 0; i < train.y.size(); ++i)
        for (std::size_t k = 0; k < d; ++k)
            X(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = train.x[i][k];
    const Eigen::VectorXd y =
        Eigen::Map<const Eigen::VectorXd>(train.y.data(), static_cast<Eigen::Index>(train.y.size()));
    try {
        const KrigingFitReport& rep = model.fit(X, y, diag.hyperparameters_refit);
        diag.training_points = rep.points_used;
        diag.fit_seconds = rep.seconds;
        return true;
    } catch (const NumericalError&) {
        return false;  // rank the pool in breeding order this generation
    }
}

// Step 2: novel, distinct candidates bred by the GA operators from the (exact) population.
std::vector<Genome> surrogate_breed_pool(const std::vector<Genome>& pop, const std::vector<Evaluation>& evals,
                                         const GaOptions& ga, const SurrogateGaOptions& options,
                                         const detail::GenomeEvaluator& evaluator, Rng& rng) {
    std::vector<Genome> pool;
    std::set<Genome, detail::GenomeLess> in_pool;
    for (int round = 0; round < 50 && pool.size() < options.pool_size; ++round)
        for (Genome& g : breed(pop, evals, ga, rng)) {
            if (pool.size() == options.pool_size) break;
            if (evaluator.known(g) || in_pool.count(g)) continue;
            in_pool.insert(g);
            pool.push_back(std::move(g));
        }
    return pool;
}

// Step 3: the best k of the pool by the infill criterion (breeding order without a model), with
// their predictions in objective units.
void surrogate_choose(const std::vector<Genome>& pool, const KrigingModel& model, bool model_ok,
                      const BinaryEncoding& encoding, const SurrogateGaOptions& options, std::vector<Genome>& chosen,
                      std::vector<double>& chosen_pred) {
    std::vector<double> score(pool.size(), 0.0), predicted(pool.size(), 0.0);
    if (model_ok)
        for (std::size_t i = 0; i < pool.size(); ++i) {
            const KrigingPrediction p = model.predict(encoding.decode(pool[i]));
            predicted[i] = model.to_objective(p.mean);
            score[i] = options.infill == Infill::mean ? p.mean : p.mean - options.kappa * std::sqrt(p.variance);
        }
    std::vector<std::size_t> rank(pool.size());
    std::iota(rank.begin(), rank.end(), std::size_t{0});
    std::stable_sort(rank.begin(), rank.end(), [&](std::size_t a, std::size_t b) { return score[a] < score[b]; });
    for (std::size_t i = 0; i < std::min(options.exact_per_generation, rank.size()); ++i) {
        chosen.push_back(pool[rank[i]]);
        chosen_pred.push_back(predicted[rank[i]]);
    }
}

// Step 4: surrogate error on the exact re-evaluations.
void surrogate_error(const std::vector<double>& chosen_pred, const std::vector<Evaluation>& chosen_evals,
                     SurrogateDiagnostics& diag) {
    std::vector<double> pr, ex;
    for (std::size_t i = 0; i < chosen_pred.size(); ++i)
        if (chosen_evals[i].ok) {
            pr.push_back(chosen_pred[i]);
            ex.push_back(chosen_evals[i].value);
        }
    diag.compared = pr.size();
    double s2 = 0.0;
    for (std::size_t i = 0; i < pr.size(); ++i) s2 += (pr[i] - ex[i]) * (pr[i] - ex[i]);
    diag.rmse = pr.empty() ? 0.0 : std::sqrt(s2 / static_cast<double>(pr.size()));
    diag.spearman = spearman_correlation(pr, ex);
}

// Step 5: steady-state replacement: the exact children replace the worst members (k < n_pop, so the
// best old member, the elite, always survives).
void surrogate_replace(std::vector<Genome>& pop, std::vector<Evaluation>& evals, const std::vector<Genome>& chosen,
                       const std::vector<Evaluation>& chosen_evals) {
    const std::size_t n_pop = pop.size();
    std::vector<std::size_t> by_quality(n_pop);
    std::iota(by_quality.begin(), by_quality.end(), std::size_t{0});
    std::stable_sort(by_quality.begin(), by_quality.end(),
                     [&](std::size_t a, std::size_t b) { return better(evals[a], evals[b]); });
    for (std::size_t i = 0; i < chosen.size(); ++i) {
        const std::size_t slot = by_quality[n_pop - 1 - i];
        pop[slot] = chosen[i];
        evals[slot] = chosen_evals[i];
    }
}
}  // namespace

GaResult run_surrogate_ga(EvaluationRecorder& recorder, const GaOptions& ga, const SurrogateGaOptions& options) {
    const Problem& problem = recorder.problem();
    validate_problem(problem);
    const std::size_t d = problem.dimension();
    options.validate(d, ga);
    const Bounds bounds = problem.bounds();
    const BinaryEncoding encoding = BinaryEncoding::from_options(bounds, ga);
    const std::size_t eval0 = recorder.evaluations(), fail0 = recorder.failures();
    const std::size_t n_pop = ga.n_pop;
    Rng rng(ga.seed);
    detail::GenomeEvaluator evaluator(encoding, recorder, true, ga.threads);
    detail::PerformanceTracker tracker;
    SurrogateTrainingData train;
    const bool log_transform = options.kriging.log_transform;

    GaResult result;
    // Initial design: random strings, exact; the best n_pop form the population.
    std::vector<Genome> design = detail::random_population(options.initial_design_size, encoding.total_bits(), rng);
    std::vector<Evaluation> design_evals = evaluator.evaluate(design);
    train.add(encoding, log_transform, design, design_evals);
    std::vector<std::size_t> order(design.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return better(design_evals[a], design_evals[b]); });
    std::vector<Genome> pop;
    std::vector<Evaluation> evals;
    for (std::size_t i = 0; i < n_pop; ++i) {
        pop.push_back(design[order[i]]);
        evals.push_back(design_evals[order[i]]);
    }
    tracker.add(evals);
    result.history.push_back(detail::make_record(0, evals, tracker, recorder, eval0, fail0));
    if (ga.on_generation) ga.on_generation(result.history.back());

    KrigingModel model(bounds, options.kriging);
    const std::size_t generations = !options.gate || options.gate() ? ga.n_iter : 0;
    for (std::size_t gen = 1; gen <= generations; ++gen) {
        SurrogateDiagnostics diag;
        // Length scales every refit_period generations.
        diag.hyperparameters_refit = (gen - 1) % options.refit_period == 0;
        const bool model_ok = surrogate_fit_model(model, train, d, diag);
        const std::vector<Genome> pool = surrogate_breed_pool(pop, evals, ga, options, evaluator, rng);
        diag.novel_candidates = pool.size();
        std::vector<Genome> chosen;
        std::vector<double> chosen_pred;
        surrogate_choose(pool, model, model_ok, encoding, options, chosen, chosen_pred);
        const std::vector<Evaluation> chosen_evals = evaluator.evaluate(chosen);
        train.add(encoding, log_transform, chosen, chosen_evals);
        if (model_ok) surrogate_error(chosen_pred, chosen_evals, diag);
        surrogate_replace(pop, evals, chosen, chosen_evals);
        tracker.add(evals);
        GenerationRecord rec = detail::make_record(gen, evals, tracker, recorder, eval0, fail0);
        rec.surrogate = diag;
        result.history.push_back(std::move(rec));
        if (ga.on_generation) ga.on_generation(result.history.back());
    }
    detail::finish_result(result, recorder, eval0, fail0, evaluator.cache_hits());
    const std::size_t b = detail::best_index(evals);
    if (evals[b].ok) {
        result.best_x = encoding.decode(pop[b]);
        result.best_value = evals[b].value;
    }
    return result;
}

}  // namespace gearopt::opt
