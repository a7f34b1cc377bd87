// The methods of `gearopt bench`: one registry (name, description, runner) that the method list, the
// --methods check and help text, and the dispatch of run_method all read; adding a method is one entry.
// The GA and pipeline methods run opt::optimize (run.hpp), the very call `gearopt optimize` makes, on the
// case's OptimizeOptions; the peers (NLopt, pagmo2, random search) run on the same recorder.
#include <gearopt/bench/benchmark.hpp>
#include <gearopt/common/units.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <memory>
#include <nlopt.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/common/random.hpp>
#include <gearopt/optimize/run.hpp>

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

namespace gearopt::bench {

namespace {

// NLopt global peers on the box scaled to [0,1]^d. No exception crosses the C callback: it is stored,
// the run force-stopped and the exception rethrown afterwards. A failed evaluation returns a finite
// penalty (worst + max(1, |worst - best|)).
struct NloptContext {
    opt::EvaluationRecorder* recorder = nullptr;
    opt::Bounds bounds;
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
            x[k] =
                std::clamp(c->bounds.lower[k] + std::clamp(u[k], 0.0, 1.0) * (c->bounds.upper[k] - c->bounds.lower[k]),
                           c->bounds.lower[k], c->bounds.upper[k]);
        const opt::Evaluation e = c->recorder->evaluate(x);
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

void run_nlopt(opt::EvaluationRecorder& recorder, nlopt::algorithm algorithm, std::uint64_t seed, std::size_t budget) {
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
    opt::seed_nlopt_generator(seed);  // CRS2, ISRES, ESCH and MLSL draw from NLopt's global generator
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
    opt::EvaluationRecorder* recorder = nullptr;
    opt::Bounds bounds;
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
        const opt::Evaluation e = recorder->evaluate(x);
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

using PagmoFactory = pagmo::algorithm (*)(unsigned generations, unsigned seed);

void run_pagmo(opt::EvaluationRecorder& recorder, const std::string& method, PagmoFactory make, std::uint64_t seed,
               std::size_t budget) {
    constexpr unsigned pop_size = 20;
    require(budget >= 2 * pop_size, "gearopt bench", method + " budget", budget, "budget >= 40");
    PagmoAdapter a;
    a.recorder = &recorder;
    a.bounds = recorder.problem().bounds();
    a.budget = budget;
    a.best_worst = std::make_shared<std::pair<double, double>>(kInf, -kInf);
    const auto gens = static_cast<unsigned>((budget - pop_size + pop_size - 1) / pop_size);
    const auto s = static_cast<unsigned>(seed);
    const pagmo::algorithm algo = make(gens, s);
    pagmo::population pop(pagmo::problem(a), pop_size, s);
    pop = algo.evolve(pop);
}
#endif

std::size_t ga_iterations(std::size_t budget, std::size_t n_pop, const std::string& method) {
    const std::size_t gens = budget / n_pop;
    require(gens >= 2, "gearopt bench", method + " budget", budget,
            "budget >= 2 * population (" + std::to_string(2 * n_pop) + ")");
    return gens - 1;
}

std::size_t surrogate_iterations(std::size_t budget, const opt::SurrogateGaOptions& s, const std::string& method) {
    require(budget >= s.initial_design_size + s.exact_per_generation, "gearopt bench", method + " budget", budget,
            "budget >= initial design + exact evaluations per generation (" +
                std::to_string(s.initial_design_size + s.exact_per_generation) + ")");
    return (budget - s.initial_design_size) / s.exact_per_generation;
}

// The case's pipeline for one run; a variant's modifier changes one setting of it.
using PipelineModifier = void (*)(opt::PipelineOptions&);
opt::PipelineOptions pipeline_for_run(const BenchSettings& settings, std::uint64_t seed, std::size_t budget,
                                      PipelineModifier modify = nullptr) {
    opt::PipelineOptions p = settings.optimize.pipeline;
    p.budget = budget;
    p.max_seconds = 0.0;  // the benchmark's runs end at their budget (or the confirmation), not at a clock
    p.seed = seed;
    p.threads = settings.threads;
    if (modify) modify(p);
    return p;
}

/// What a method's runner gets: the run's recorder (its clock started), seed, budget and the settings.
struct BenchMethodCall {
    opt::EvaluationRecorder& recorder;
    const std::string& name;
    std::uint64_t seed;
    std::size_t budget;
    const BenchSettings& settings;
    BenchRun& run;  ///< the runner sets run.generations (GA methods)
};

struct BenchMethod {
    std::string name;
    std::string description;                    ///< one line for gearopt bench --help
    std::function<void(BenchMethodCall&)> run;  ///< empty if not built here
    std::string unavailable;                    ///< why it is not built here (run empty)
};

// The paper's GA or the surrogate GA, optionally with the NLopt polish on polish_fraction of the budget:
// opt::optimize on the case's options, generations sized to the GA's share of the budget.
void run_ga_method(BenchMethodCall& c, opt::OptimizeStrategy strategy, bool with_polish) {
    const std::size_t polish_budget =
        with_polish ? static_cast<std::size_t>(std::round(c.settings.polish_fraction * double(c.budget))) : 0;
    const std::size_t main_budget = c.budget - polish_budget;
    opt::OptimizeOptions o = c.settings.optimize;
    o.strategy = strategy;
    o.polish = with_polish;
    o.total_budget = c.budget;  // the polish gets what the GA leaves
    o.certify = false;          // the benchmark scores the recorder's trace, not a re-evaluation
    o.seed = c.seed;
    o.threads = c.settings.threads;
    o.ga.on_generation = nullptr;
    o.on_polish_start = nullptr;
    o.ga.n_iter = strategy == opt::OptimizeStrategy::ga ? ga_iterations(main_budget, o.ga.n_pop, c.name)
                                                        : surrogate_iterations(main_budget, o.surrogate, c.name);
    c.run.generations = o.ga.n_iter;
    (void)opt::optimize(c.recorder, o);
}

// The pipeline, as `gearopt optimize` runs it, with one setting changed by `modify` (none for "pipeline").
void run_pipeline_method(BenchMethodCall& c, PipelineModifier modify) {
    opt::OptimizeOptions o = c.settings.optimize;
    o.strategy = opt::OptimizeStrategy::pipeline;
    o.pipeline = pipeline_for_run(c.settings, c.seed, c.budget, modify);
    o.certify = false;
    o.seed = c.seed;
    o.threads = c.settings.threads;
    o.ga.on_generation = nullptr;
    (void)opt::optimize(c.recorder, o);
}

BenchMethod pipeline_method(std::string name, std::string description, PipelineModifier modify) {
    return {std::move(name), std::move(description), [modify](BenchMethodCall& c) { run_pipeline_method(c, modify); },
            ""};
}

BenchMethod ga_method(std::string name, std::string description, opt::OptimizeStrategy strategy, bool with_polish) {
    return {std::move(name), std::move(description),
            [strategy, with_polish](BenchMethodCall& c) { run_ga_method(c, strategy, with_polish); }, ""};
}

BenchMethod nlopt_method(std::string name, std::string description, nlopt::algorithm algorithm) {
    return {std::move(name), std::move(description),
            [algorithm](BenchMethodCall& c) { run_nlopt(c.recorder, algorithm, c.seed, c.budget); }, ""};
}

#ifdef GEAROPT_HAVE_PAGMO
BenchMethod pagmo_method(std::string name, std::string description, PagmoFactory make) {
    return {std::move(name), std::move(description),
            [make](BenchMethodCall& c) { run_pagmo(c.recorder, c.name, make, c.seed, c.budget); }, ""};
}

pagmo::algorithm make_pagmo_cmaes(unsigned gens, unsigned s) {
    return pagmo::algorithm(pagmo::cmaes(gens, -1, -1, -1, -1, 0.3, 0.0, 0.0, false, true, s));
}

// The peer with the pipeline's fine polish of the best design (the same share of the budget).
void run_pagmo_cmaes_polish(BenchMethodCall& c) {
    const opt::PipelineOptions p = pipeline_for_run(c.settings, c.seed, c.budget);
    const std::size_t reserve =
        std::min(p.final_evaluations, static_cast<std::size_t>(std::round(p.final_fraction * double(c.budget))));
    run_pagmo(c.recorder, "pagmo-cmaes", make_pagmo_cmaes, c.seed, c.budget - reserve);
    if (c.recorder.evaluations() < c.budget) (void)opt::polish_best(c.recorder, p, c.budget - c.recorder.evaluations());
}

// The peer as the pipeline's screening phase: pagmo's CMA-ES on 30 % of the budget, then the pipeline's basin
// search and fine polish on the rest.
void run_pagmo_cmaes_basins(BenchMethodCall& c) {
    opt::PipelineOptions p = pipeline_for_run(c.settings, c.seed, c.budget);
    const auto first = static_cast<std::size_t>(std::round(0.3 * double(c.budget)));
    run_pagmo(c.recorder, "pagmo-cmaes", make_pagmo_cmaes, c.seed, first);
    p.budget = c.budget - c.recorder.evaluations();
    p.ga_fraction = 0.0;
    p.cmaes_fraction = 0.0;
    if (p.budget >= 10) (void)opt::run_pipeline(c.recorder, p);
}
#endif

void run_random_search(BenchMethodCall& c) {
    Rng rng(c.seed);
    const opt::Problem& problem = c.recorder.problem();
    const opt::Bounds b = problem.bounds();
    std::vector<double> x(problem.dimension());
    for (std::size_t i = 0; i < c.budget; ++i) {
        for (std::size_t k = 0; k < x.size(); ++k) x[k] = b.lower[k] + rng.uniform() * (b.upper[k] - b.lower[k]);
        (void)c.recorder.evaluate(x);
    }
}

std::vector<BenchMethod> make_bench_registry() {
    std::vector<BenchMethod> m = {
        // The default pipeline and its variants (pipeline.hpp); each differs from "pipeline" in one setting.
        pipeline_method("pipeline", "the default optimizer of gearopt optimize, with the case's [optimizer] settings",
                        nullptr),
        pipeline_method("pipeline-full", "pipeline without the early stop (the whole budget, no confirmation rule)",
                        [](opt::PipelineOptions& p) { p.basins.confirm = 0; }),
        pipeline_method("pipeline-random", "pipeline whose basin search starts from uniform random points only",
                        [](opt::PipelineOptions& p) {
                            p.cmaes_fraction = 0.0, p.basins.initial_designs = false, p.basins.alternatives = false;
                            p.basins.random_share = 1.0, p.basins.recombination_share = 0.0;
                            p.basins.exploration_ramp = 0;
                        }),
        pipeline_method("pipeline-noinitial", "pipeline without the problem's initial designs (classical reliefs)",
                        [](opt::PipelineOptions& p) { p.basins.initial_designs = false; }),
        pipeline_method("pipeline-nocmaes", "pipeline without its short CMA-ES phase before the basin search",
                        [](opt::PipelineOptions& p) { p.cmaes_fraction = 0.0; }),
        pipeline_method("pipeline-cmaes", "pipeline with a CMA-ES phase on 30 % of the budget before the basin search",
                        [](opt::PipelineOptions& p) { p.cmaes_fraction = 0.3; }),
        pipeline_method(
            "pipeline-cmaes-long",
            "pipeline with one CMA-ES run on 30 % of the budget (no stop, no restart) before the basin search",
            [](opt::PipelineOptions& p) { p.cmaes_fraction = 0.3, p.cmaes_restarts = false; }),
        pipeline_method("pipeline-surrogate",
                        "pipeline with the surrogate on whatever the measured rule says (surrogate = \"on\")",
                        [](opt::PipelineOptions& p) { p.surrogate = opt::SurrogateMode::on; }),
        pipeline_method("pipeline-plain",
                        "pipeline with the surrogate off (surrogate = \"off\": no GA phase, no "
                        "pre-selection)",
                        [](opt::PipelineOptions& p) { p.surrogate = opt::SurrogateMode::off; }),
        pipeline_method("pipeline-prescreen",
                        "pipeline with a CMA-ES phase on 30 % whose offspring Kriging pre-selects (factor 6, on)",
                        [](opt::PipelineOptions& p) {
                            p.cmaes_fraction = 0.3, p.cmaes.prescreen_factor = 6;
                            p.surrogate = opt::SurrogateMode::on;
                        }),
        pipeline_method("pipeline-ga", "pipeline with a surrogate-GA screening phase on 25 % of the budget (on)",
                        [](opt::PipelineOptions& p) { p.ga_fraction = 0.25, p.surrogate = opt::SurrogateMode::on; }),
        pipeline_method("pipeline-noga",
                        "pipeline without the surrogate-GA screening phase (automatic for a smooth objective)",
                        [](opt::PipelineOptions& p) { p.ga_fraction = 0.0; }),
        pipeline_method("pipeline-bobyqa", "pipeline polishing with BOBYQA instead of the minimax trust region",
                        [](opt::PipelineOptions& p) { p.polish = opt::PolishKind::bobyqa; }),
        pipeline_method("cmaes-ipop", "CMA-ES with IPOP restarts alone (no basin search, no polish, no surrogate)",
                        [](opt::PipelineOptions& p) {
                            p.ga_fraction = 0.0, p.polish = opt::PolishKind::none;
                            p.surrogate = opt::SurrogateMode::off;
                        }),
        ga_method("paper-ga", "the paper's binary GA, every string evaluated exactly", opt::OptimizeStrategy::ga,
                  false),
        ga_method("paper-ga+polish", "the paper's GA, then the NLopt polish on polish_fraction of the budget",
                  opt::OptimizeStrategy::ga, true),
        ga_method("surrogate-ga", "the Kriging-prescreened GA", opt::OptimizeStrategy::surrogate, false),
        ga_method("surrogate-ga+polish", "the Kriging-prescreened GA, then the NLopt polish",
                  opt::OptimizeStrategy::surrogate, true),
        nlopt_method("nlopt-crs2", "NLopt CRS2 with local mutation, seeded random start", nlopt::GN_CRS2_LM),
        nlopt_method("nlopt-isres", "NLopt ISRES evolution strategy", nlopt::GN_ISRES),
        nlopt_method("nlopt-direct-l", "NLopt DIRECT-L (deterministic)", nlopt::GN_DIRECT_L),
        nlopt_method("nlopt-esch", "NLopt ESCH evolutionary algorithm", nlopt::GN_ESCH),
        nlopt_method("nlopt-mlsl-bobyqa", "NLopt MLSL (low-discrepancy starts) with local BOBYQA", nlopt::G_MLSL_LDS),
    };
    // pagmo2 peers on the unit box, population 20.
#ifdef GEAROPT_HAVE_PAGMO
    m.push_back(pagmo_method("pagmo-sga", "pagmo2 simple genetic algorithm", [](unsigned g, unsigned s) {
        return pagmo::algorithm(pagmo::sga(g, .9, 1., .02, 1., 2u, "exponential", "polynomial", "tournament", s));
    }));
    m.push_back(pagmo_method("pagmo-de", "pagmo2 differential evolution", [](unsigned g, unsigned s) {
        return pagmo::algorithm(pagmo::de(g, 0.8, 0.9, 2u, 0.0, 0.0, s));
    }));
    m.push_back(pagmo_method("pagmo-sade", "pagmo2 self-adaptive differential evolution", [](unsigned g, unsigned s) {
        return pagmo::algorithm(pagmo::sade(g, 2u, 1u, 0.0, 0.0, false, s));
    }));
    m.push_back(pagmo_method("pagmo-cmaes", "pagmo2 CMA-ES", make_pagmo_cmaes));
    m.push_back(pagmo_method("pagmo-pso", "pagmo2 particle swarm", [](unsigned g, unsigned s) {
        return pagmo::algorithm(pagmo::pso(g, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, s));
    }));
    m.push_back({"pagmo-cmaes+polish", "pagmo2 CMA-ES, then the pipeline's fine polish on its share of the budget",
                 run_pagmo_cmaes_polish, ""});
    m.push_back({"pagmo-cmaes+basins",
                 "pagmo2 CMA-ES on 30 % of the budget, then the pipeline's basin search and fine polish",
                 run_pagmo_cmaes_basins, ""});
#else
    const std::string why = "gearopt was built without pagmo2 (find_package(Pagmo) failed)";
    for (const char* name : {"pagmo-sga", "pagmo-de", "pagmo-sade", "pagmo-cmaes", "pagmo-pso", "pagmo-cmaes+polish",
                             "pagmo-cmaes+basins"})
        m.push_back({name, "pagmo2 peer", nullptr, why});
#endif
    m.push_back({"random-search", "uniform random points in the box", run_random_search, ""});
    return m;
}

const std::vector<BenchMethod>& bench_registry() {
    static const std::vector<BenchMethod> r = make_bench_registry();
    return r;
}
}  // namespace

std::vector<BenchMethodInfo> benchmark_method_info() {
    std::vector<BenchMethodInfo> out;
    for (const BenchMethod& m : bench_registry()) out.push_back({m.name, m.description, m.unavailable});
    return out;
}

std::vector<std::string> benchmark_methods() {
    std::vector<std::string> names;
    for (const BenchMethod& m : bench_registry())
        if (m.run) names.push_back(m.name);
    return names;
}

std::vector<std::pair<std::string, std::string>> skipped_methods() {
    std::vector<std::pair<std::string, std::string>> s;
    for (const BenchMethod& m : bench_registry())
        if (!m.run) s.emplace_back(m.name, m.unavailable);
    return s;
}

BenchRun run_method(const opt::Problem& problem, const std::string& method, std::uint64_t seed, std::size_t budget,
                    const BenchSettings& settings) {
    const auto& r = bench_registry();
    const auto it = std::find_if(r.begin(), r.end(), [&](const BenchMethod& m) { return m.name == method && m.run; });
    if (it == r.end()) {
        std::string known;
        for (const auto& m : benchmark_methods()) known += (known.empty() ? "" : ", ") + m;
        throw input_error("gearopt bench", "method", method, "the rule: one of " + known);
    }
    BenchRun run;
    run.method = method;
    run.seed = seed;
    run.budget = budget;
    require(budget >= 1, "gearopt bench", "budget", budget, "budget >= 1");
    opt::EvaluationRecorder recorder(problem);  // the run clock starts here
    BenchMethodCall call{recorder, it->name, seed, budget, settings, run};
    it->run(call);
    run.trace = recorder.trace();
    run.best_x = recorder.best_x();
    run.best_value = recorder.best_value();
    return run;
}

}  // namespace gearopt::bench
