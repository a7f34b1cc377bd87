// Benchmark statistics and method runners (see benchmark.hpp for the conventions).
#include "gearopt/optimize/benchmark.hpp"
#include "gearopt/common/units.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <nlopt.hpp>
#include <thread>

#include "gearopt/common/error.hpp"
#include "gearopt/optimize/random.hpp"
#include "gearopt/optimize/run.hpp"

#ifdef GEAROPT_HAVE_PAGMO
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#endif

namespace gearopt::opt {

namespace {

double percentile(const std::vector<double>& sorted, double p) {
    const double h = p * static_cast<double>(sorted.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
    return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

std::optional<double> median_of(std::vector<double> v) {
    if (v.empty()) return std::nullopt;
    std::sort(v.begin(), v.end());
    return percentile(v, 0.5);
}
}  // namespace

std::optional<double> DelayedProblem::evaluate(std::span<const double> x) const {
    if (extra_ms_ > 0.0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(extra_ms_));
    return inner_.evaluate(x);
}

double relative_error(double value, double best_known) {
    if (!std::isfinite(value)) return kInf;
    return (value - best_known) / std::abs(best_known);
}

std::optional<double> best_at_evaluations(const BenchRun& run, std::size_t n) {
    if (n == 0 || n > run.budget) return std::nullopt;
    if (run.trace.empty()) return kInf;
    return run.trace[std::min(n, run.trace.size()) - 1].best_so_far;
}

std::optional<double> best_at_seconds(const BenchRun& run, double t, bool carry_final) {
    if (run.trace.empty()) return std::nullopt;
    if (run.trace.back().seconds < t) return carry_final ? std::optional<double>(run.trace.back().best_so_far) : std::nullopt;
    double best = kInf;
    for (const TraceEntry& e : run.trace) {
        if (e.seconds > t) break;
        best = e.best_so_far;
    }
    return best;
}

std::optional<Quartiles> quartiles(std::span<const std::optional<double>> values) {
    if (values.empty()) return std::nullopt;
    std::vector<double> v;
    for (const auto& x : values) {
        if (!x || !std::isfinite(*x)) return std::nullopt;
        v.push_back(*x);
    }
    std::sort(v.begin(), v.end());
    return Quartiles{percentile(v, 0.25), percentile(v, 0.5), percentile(v, 0.75)};
}

std::optional<Quartiles> error_at_evaluations(std::span<const BenchRun> runs, std::size_t n, double best_known) {
    std::vector<std::optional<double>> e;
    for (const BenchRun& r : runs) {
        const auto b = best_at_evaluations(r, n);
        e.push_back(b ? std::optional<double>(relative_error(*b, best_known)) : std::nullopt);
    }
    return quartiles(e);
}

std::optional<Quartiles> error_at_seconds(std::span<const BenchRun> runs, double t, double best_known, bool carry_final) {
    std::vector<std::optional<double>> e;
    for (const BenchRun& r : runs) {
        const auto b = best_at_seconds(r, t, carry_final);
        e.push_back(b ? std::optional<double>(relative_error(*b, best_known)) : std::nullopt);
    }
    return quartiles(e);
}

std::optional<TargetHit> first_hit(const BenchRun& run, double target, double best_known) {
    for (const TraceEntry& e : run.trace)
        if (relative_error(e.best_so_far, best_known) <= target) return TargetHit{e.evaluation, e.seconds};
    return std::nullopt;
}

TargetStats target_stats(std::span<const BenchRun> runs, double target, double best_known) {
    std::vector<double> ev, sec;
    for (const BenchRun& r : runs)
        if (const auto h = first_hit(r, target, best_known)) ev.push_back(double(h->evaluations)), sec.push_back(h->seconds);
    TargetStats s;
    s.median_evaluations = median_of(ev);
    s.median_seconds = median_of(sec);
    s.success_rate = runs.empty() ? 0.0 : double(ev.size()) / double(runs.size());
    return s;
}

double overhead_seconds(const BenchRun& run, double eval_seconds) {
    if (run.trace.empty()) return 0.0;
    return std::max(0.0, run.trace.back().seconds - double(run.trace.size()) * eval_seconds);
}

BreakEven break_even(std::span<const BenchRun> surrogate, std::span<const BenchRun> ga, double best_known,
                     double eval_seconds) {
    BreakEven b;
    if (surrogate.empty() || ga.empty()) {
        b.note = "needs both surrogate-ga and paper-ga runs";
        return b;
    }
    {
        std::vector<double> per_gen;
        for (const BenchRun& r : surrogate)
            if (r.generations > 0) per_gen.push_back(1e3 * overhead_seconds(r, eval_seconds) / double(r.generations));
        b.surrogate_overhead_per_generation_ms = median_of(per_gen);
    }
    const TargetStats s1 = target_stats(surrogate, 0.01, best_known), g1 = target_stats(ga, 0.01, best_known);
    if (s1.success_rate >= 0.5 && g1.success_rate >= 0.5) {
        b.target = 0.01;
        b.target_rule = "1 %";
    } else {
        auto final_median = [&](std::span<const BenchRun> runs) {
            std::vector<double> e;
            for (const BenchRun& r : runs) e.push_back(r.trace.empty() ? kInf : relative_error(r.trace.back().best_so_far, best_known));
            return *median_of(e);
        };
        b.target = std::max(final_median(surrogate), final_median(ga));
        b.target_rule = "1 % not reached by half the seeds of both; the larger final median error of the two";
        if (!std::isfinite(b.target)) {
            b.note = "a method has no successful evaluation in half its seeds";
            return b;
        }
    }
    // Medians over the seeds that reach the target: evaluations and overhead up to the hit.
    auto stats = [&](std::span<const BenchRun> runs, std::optional<double>& evals, std::optional<double>& overhead) {
        std::vector<double> e, o;
        for (const BenchRun& r : runs)
            if (const auto h = first_hit(r, b.target, best_known)) {
                e.push_back(double(h->evaluations));
                o.push_back(std::max(0.0, h->seconds - double(h->evaluations) * eval_seconds));
            }
        evals = median_of(e);
        overhead = median_of(o);
    };
    stats(surrogate, b.surrogate_evaluations, b.surrogate_overhead_s);
    stats(ga, b.ga_evaluations, b.ga_overhead_s);
    if (!b.surrogate_evaluations || !b.ga_evaluations) {
        b.note = "a method never reaches the target";
        return b;
    }
    const double es = *b.surrogate_evaluations, eg = *b.ga_evaluations;
    const double os = *b.surrogate_overhead_s, og = *b.ga_overhead_s;
    if (es >= eg) {
        if (os <= og) {
            b.eval_ms = 0.0;
            b.note = "the surrogate GA needs no more evaluations and no more overhead: it wins at any cost";
        } else {
            b.note = "the surrogate GA needs at least as many exact evaluations as the paper's GA to reach the "
                     "target: it never wins in wall time";
        }
        return b;
    }
    b.eval_ms = std::max(0.0, 1e3 * (os - og) / (eg - es));
    b.note = "c* = (O_s - O_g) / (E_g - E_s), medians to the target over the successful seeds";
    return b;
}

// ---------------------------------------------------------------------------------------------------
// Methods

namespace {
const std::vector<std::string> kPagmoMethods = {"pagmo-sga", "pagmo-de", "pagmo-sade", "pagmo-cmaes", "pagmo-pso"};
// The default pipeline and its variants (pipeline.hpp); each differs from "pipeline" in one setting.
const std::vector<std::string> kPipelineMethods = {"pipeline",      "pipeline-bobyqa", "pipeline-nopolish",
                                                   "pipeline-ga",   "pipeline-noga",    "pipeline-1polish", "cmaes-ipop",
                                                   "pipeline-lambda10", "pipeline-snap", "pipeline-prescreen"};
}

std::vector<std::string> benchmark_methods() {
    std::vector<std::string> m = kPipelineMethods;
    m.insert(m.end(), {"paper-ga", "paper-ga+polish", "surrogate-ga", "surrogate-ga+polish", "nlopt-crs2", "nlopt-isres",
                       "nlopt-direct-l", "nlopt-esch", "nlopt-mlsl-bobyqa"});
#ifdef GEAROPT_HAVE_PAGMO
    m.insert(m.end(), kPagmoMethods.begin(), kPagmoMethods.end());
    m.push_back("pagmo-cmaes+polish");
#endif
    m.push_back("random-search");
    return m;
}

std::vector<std::pair<std::string, std::string>> skipped_methods() {
    std::vector<std::pair<std::string, std::string>> s;
#ifndef GEAROPT_HAVE_PAGMO
    for (const auto& m : kPagmoMethods) s.emplace_back(m, "gearopt was built without pagmo2 (find_package(Pagmo) failed)");
#endif
    return s;
}

namespace {

// NLopt global peers on the box scaled to [0,1]^d. No exception crosses the C callback: it is stored,
// the run force-stopped and the exception rethrown afterwards. A failed evaluation returns a finite
// penalty (worst + max(1, |worst - best|)).
struct NloptContext {
    EvaluationRecorder* recorder = nullptr;
    Bounds bounds;
    std::size_t budget = 0;
    double best = kInf, worst = -kInf;
    std::exception_ptr error;
    nlopt::opt* opt = nullptr;
};

double nlopt_callback(unsigned d, const double* u, double* /*grad: derivative-free*/, void* data) {
    auto* c = static_cast<NloptContext*>(data);
    try {
        if (c->recorder->evaluations() >= c->budget) {
            c->opt->force_stop();
            return std::isfinite(c->best) ? c->best : 1e300;
        }
        std::vector<double> x(d);
        for (unsigned k = 0; k < d; ++k)
            x[k] = std::clamp(c->bounds.lower[k] + std::clamp(u[k], 0.0, 1.0) * (c->bounds.upper[k] - c->bounds.lower[k]),
                              c->bounds.lower[k], c->bounds.upper[k]);
        const Evaluation e = c->recorder->evaluate(x);
        if (!e.ok) return std::isfinite(c->best) ? c->worst + std::max(1.0, std::abs(c->worst - c->best)) : 1e300;
        c->worst = std::max(c->worst, e.value);
        c->best = std::min(c->best, e.value);
        return e.value;
    } catch (...) {
        c->error = std::current_exception();
        c->opt->force_stop();
        return 0.0;
    }
}

void run_nlopt(EvaluationRecorder& recorder, nlopt::algorithm algorithm, std::uint64_t seed, std::size_t budget) {
    const std::size_t d = recorder.problem().dimension();
    nlopt::opt opt(algorithm, static_cast<unsigned>(d));
    NloptContext ctx;
    ctx.recorder = &recorder;
    ctx.bounds = recorder.problem().bounds();
    ctx.budget = budget;
    ctx.opt = &opt;
    opt.set_lower_bounds(std::vector<double>(d, 0.0));
    opt.set_upper_bounds(std::vector<double>(d, 1.0));
    opt.set_min_objective(nlopt_callback, &ctx);
    opt.set_maxeval(static_cast<int>(budget));
    nlopt::opt local(nlopt::LN_BOBYQA, static_cast<unsigned>(d));
    if (algorithm == nlopt::G_MLSL_LDS) {
        local.set_xtol_abs(1e-6);
        local.set_maxeval(static_cast<int>(std::max<std::size_t>(50, budget / 10)));
        opt.set_local_optimizer(local);
    }
    seed_nlopt_generator(seed);  // CRS2, ISRES, ESCH and MLSL draw from NLopt's global generator
    std::vector<double> u(d, 0.5);
    if (algorithm != nlopt::GN_DIRECT_L) {  // a seeded random start (DIRECT ignores the start)
        Rng rng(seed);
        for (double& v : u) v = rng.uniform();
    }
    double f = 0.0;
    try {
        opt.optimize(u, f);
    } catch (const nlopt::forced_stop&) {
    } catch (const nlopt::roundoff_limited&) {
    } catch (const std::exception&) {
        if (!ctx.error) throw;
    }
    if (ctx.error) std::rethrow_exception(ctx.error);
}

#ifdef GEAROPT_HAVE_PAGMO
// pagmo2 peers through a user-defined problem on the unit box. pagmo cannot be stopped from inside, so
// evaluations beyond the budget are answered with the worst value seen, without an exact evaluation
// (they are not recorded). Failures get the same finite penalty as the NLopt peers.
struct PagmoAdapter {
    EvaluationRecorder* recorder = nullptr;
    Bounds bounds;
    std::size_t budget = 0;
    std::shared_ptr<std::pair<double, double>> best_worst;  // shared by pagmo's copies of the problem

    pagmo::vector_double fitness(const pagmo::vector_double& u) const {
        auto& [best, worst] = *best_worst;
        const double penalty = std::isfinite(best) ? worst + std::max(1.0, std::abs(worst - best)) : 1e300;
        if (recorder->evaluations() >= budget) return {penalty};
        std::vector<double> x(u.size());
        for (std::size_t k = 0; k < u.size(); ++k)
            x[k] = std::clamp(bounds.lower[k] + std::clamp(u[k], 0.0, 1.0) * (bounds.upper[k] - bounds.lower[k]),
                              bounds.lower[k], bounds.upper[k]);
        const Evaluation e = recorder->evaluate(x);
        if (!e.ok) return {penalty};
        best = std::min(best, e.value);
        worst = std::max(worst, e.value);
        return {e.value};
    }
    [[nodiscard]] std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
        const std::size_t d = bounds.lower.size();
        return {pagmo::vector_double(d, 0.0), pagmo::vector_double(d, 1.0)};
    }
};

void run_pagmo(EvaluationRecorder& recorder, const std::string& method, std::uint64_t seed, std::size_t budget) {
    constexpr unsigned pop_size = 20;
    require(budget >= 2 * pop_size, "gearopt bench", method + " budget", budget, "budget >= 40");
    PagmoAdapter a;
    a.recorder = &recorder;
    a.bounds = recorder.problem().bounds();
    a.budget = budget;
    a.best_worst = std::make_shared<std::pair<double, double>>(kInf, -kInf);
    const auto gens = static_cast<unsigned>((budget - pop_size + pop_size - 1) / pop_size);
    const auto s = static_cast<unsigned>(seed);
    pagmo::algorithm algo;
    if (method == "pagmo-sga") algo = pagmo::algorithm(pagmo::sga(gens, .9, 1., .02, 1., 2u, "exponential", "polynomial", "tournament", s));
    else if (method == "pagmo-de") algo = pagmo::algorithm(pagmo::de(gens, 0.8, 0.9, 2u, 0.0, 0.0, s));
    else if (method == "pagmo-sade") algo = pagmo::algorithm(pagmo::sade(gens, 2u, 1u, 0.0, 0.0, false, s));
    else if (method == "pagmo-cmaes") algo = pagmo::algorithm(pagmo::cmaes(gens, -1, -1, -1, -1, 0.3, 0.0, 0.0, false, true, s));
    else algo = pagmo::algorithm(pagmo::pso(gens, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, s));
    pagmo::population pop(pagmo::problem(a), pop_size, s);
    pop = algo.evolve(pop);
}
#endif

std::size_t ga_iterations(std::size_t budget, std::size_t n_pop, const std::string& method) {
    const std::size_t gens = budget / n_pop;
    require(gens >= 2, "gearopt bench", method + " budget", budget, "budget >= 2 * population (" + std::to_string(2 * n_pop) + ")");
    return gens - 1;
}

std::size_t surrogate_iterations(std::size_t budget, const SurrogateGaOptions& s, const std::string& method) {
    require(budget >= s.initial_design_size + s.exact_per_generation, "gearopt bench", method + " budget", budget,
            "budget >= initial design + exact evaluations per generation (" +
                std::to_string(s.initial_design_size + s.exact_per_generation) + ")");
    return (budget - s.initial_design_size) / s.exact_per_generation;
}

PipelineOptions pipeline_variant(const std::string& method, const BenchSettings& settings, std::uint64_t seed,
                                 std::size_t budget) {
    PipelineOptions p = settings.pipeline;
    p.budget = budget;
    p.seed = seed;
    p.threads = settings.threads;
    if (method == "pipeline-bobyqa") p.polish = PolishKind::bobyqa;
    if (method == "pipeline-nopolish") p.polish = PolishKind::none, p.polish_fraction = 0.0;
    if (method == "pipeline-ga") p.ga_fraction = 0.25;  // a surrogate-GA screening phase first
    if (method == "pipeline-noga") p.ga_fraction = 0.0;
    if (method == "pipeline-1polish") p.polish_starts = 1;
    if (method == "pipeline-lambda10") p.cmaes.lambda = 0;  // CMA-ES's own 4 + 3 ln d (the earlier default)
    if (method == "pipeline-snap") p.bound_snap = 0.1;      // active-bound probe before each polish
    if (method == "pipeline-prescreen") p.cmaes.prescreen_factor = 6;  // Kriging pre-selection of CMA-ES offspring
    if (method == "cmaes-ipop") p.ga_fraction = 0.0, p.polish = PolishKind::none, p.polish_fraction = 0.0;
    return p;
}

void finish(BenchRun& run, const EvaluationRecorder& recorder) {
    run.trace = recorder.trace();
    run.best_x = recorder.best_x();
    run.best_value = recorder.best_value();
}
}  // namespace

BenchRun run_method(const Problem& problem, const std::string& method, std::uint64_t seed, std::size_t budget,
                    const BenchSettings& settings) {
    BenchRun run;
    run.method = method;
    run.seed = seed;
    run.budget = budget;
    require(budget >= 1, "gearopt bench", "budget", budget, "budget >= 1");
    const bool with_polish = method.ends_with("+polish");
    const std::size_t polish_budget =
        with_polish ? static_cast<std::size_t>(std::round(settings.polish_fraction * double(budget))) : 0;
    const std::size_t main_budget = budget - polish_budget;

    EvaluationRecorder recorder(problem);  // the run clock starts here
    if (method == "paper-ga" || method == "paper-ga+polish" || method == "surrogate-ga" ||
        method == "surrogate-ga+polish") {
        // The very call `gearopt optimize` makes (run.hpp), on this method's share of the budget.
        OptimizeOptions o;
        o.ga = settings.ga;
        o.surrogate = settings.surrogate;
        o.polish = with_polish;
        o.polish_options = settings.polish;
        o.total_budget = budget;  // the polish gets what the GA leaves
        o.certify = false;        // the benchmark scores the recorder's trace, not a re-evaluation
        o.seed = seed;
        o.threads = settings.threads;
        if (method.starts_with("paper-ga")) {
            o.strategy = OptimizeStrategy::ga;
            o.ga.n_iter = ga_iterations(main_budget, o.ga.n_pop, method);
            run.generations = o.ga.n_iter;
        } else {
            o.strategy = OptimizeStrategy::surrogate;
            o.surrogate.ga.n_iter = surrogate_iterations(main_budget, o.surrogate, method);
            run.generations = o.surrogate.ga.n_iter;
        }
        o.ga.on_generation = o.surrogate.ga.on_generation = nullptr;
        (void)optimize(recorder, o);
    } else if (std::find(kPipelineMethods.begin(), kPipelineMethods.end(), method) != kPipelineMethods.end()) {
        OptimizeOptions o;
        o.strategy = OptimizeStrategy::pipeline;
        o.pipeline = pipeline_variant(method, settings, seed, budget);
        o.certify = false;
        (void)optimize(recorder, o);
#ifdef GEAROPT_HAVE_PAGMO
    } else if (std::find(kPagmoMethods.begin(), kPagmoMethods.end(), method) != kPagmoMethods.end()) {
        run_pagmo(recorder, method, seed, budget);
    } else if (method == "pagmo-cmaes+polish") {
        // The peer with the pipeline's polish (same kind, same share of the budget as the pipeline's).
        const PipelineOptions p = pipeline_variant("pipeline", settings, seed, budget);
        const std::size_t reserve = static_cast<std::size_t>(std::round(p.polish_fraction * double(budget)));
        recorder.keep_points();  // the polish of several distinct designs picks them from the run
        run_pagmo(recorder, "pagmo-cmaes", seed, budget - reserve);
        if (recorder.evaluations() < budget) (void)polish_designs(recorder, p, budget - recorder.evaluations());
#endif
    } else if (method == "random-search") {
        Rng rng(seed);
        const Bounds b = problem.bounds();
        std::vector<double> x(problem.dimension());
        for (std::size_t i = 0; i < budget; ++i) {
            for (std::size_t k = 0; k < x.size(); ++k) x[k] = b.lower[k] + rng.uniform() * (b.upper[k] - b.lower[k]);
            (void)recorder.evaluate(x);
        }
    } else if (method == "nlopt-crs2") {
        run_nlopt(recorder, nlopt::GN_CRS2_LM, seed, budget);
    } else if (method == "nlopt-isres") {
        run_nlopt(recorder, nlopt::GN_ISRES, seed, budget);
    } else if (method == "nlopt-direct-l") {
        run_nlopt(recorder, nlopt::GN_DIRECT_L, seed, budget);
    } else if (method == "nlopt-esch") {
        run_nlopt(recorder, nlopt::GN_ESCH, seed, budget);
    } else if (method == "nlopt-mlsl-bobyqa") {
        run_nlopt(recorder, nlopt::G_MLSL_LDS, seed, budget);
    } else {
        std::string known;
        for (const auto& m : benchmark_methods()) known += (known.empty() ? "" : ", ") + m;
        throw input_error("gearopt bench", "method", method, "the rule: one of " + known);
    }
    finish(run, recorder);
    return run;
}

std::vector<double> data_profile(const std::vector<BenchRun>& runs, double tau, double best_known,
                                 std::size_t dimension, const std::vector<double>& kappas) {
    std::vector<double> out;
    for (double kappa : kappas) {
        const auto budget = static_cast<std::size_t>(std::floor(kappa * double(dimension + 1)));
        std::size_t solved = 0;
        for (const BenchRun& r : runs) {
            if (r.trace.empty()) continue;
            double f0 = std::numeric_limits<double>::infinity();
            for (const TraceEntry& e : r.trace)
                if (e.ok) {
                    f0 = e.value;
                    break;
                }
            if (!std::isfinite(f0)) continue;
            const double threshold = best_known + tau * (f0 - best_known);
            for (const TraceEntry& e : r.trace) {
                if (e.evaluation > budget) break;
                if (e.best_so_far <= threshold) {
                    ++solved;
                    break;
                }
            }
        }
        out.push_back(runs.empty() ? 0.0 : double(solved) / double(runs.size()));
    }
    return out;
}

}  // namespace gearopt::opt
