// NLopt local derivative-free polish in the unit-scaled box (see polish.hpp).
#include <gearopt/optimize/polish.hpp>

#include <gearopt/common/units.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <nlopt.hpp>

#include <gearopt/common/error.hpp>

namespace gearopt::opt {

namespace {

std::string stop_text(nlopt::result r) {
    switch (r) {
        case nlopt::SUCCESS:
            return "success";
        case nlopt::STOPVAL_REACHED:
            return "stopval reached";
        case nlopt::FTOL_REACHED:
            return "ftol_rel reached";
        case nlopt::XTOL_REACHED:
            return "xtol_abs reached";
        case nlopt::MAXEVAL_REACHED:
            return "maximum evaluations reached";
        case nlopt::MAXTIME_REACHED:
            return "maximum time reached";
        default:
            return "nlopt code " + std::to_string(static_cast<int>(r));
    }
}

nlopt::algorithm nlopt_algorithm(LocalAlgorithm a) {
    switch (a) {
        case LocalAlgorithm::sbplx:
            return nlopt::LN_SBPLX;
        case LocalAlgorithm::nelder_mead:
            return nlopt::LN_NELDERMEAD;
        case LocalAlgorithm::bobyqa:
            break;
    }
    return nlopt::LN_BOBYQA;
}

struct Context {
    EvaluationRecorder* recorder = nullptr;
    const Bounds* bounds = nullptr;
    double best = kInf, worst = -kInf;
    std::vector<double> best_x;
    std::size_t evaluations = 0, failures = 0, budget = 0;
    std::exception_ptr error;
    nlopt::opt* opt = nullptr;
    std::vector<double> start_u;  // NLopt asks for the start again: answered without a new evaluation
    double start_f = 0.0;
};

std::vector<double> unscale(const Bounds& b, const double* u, std::size_t d) {
    std::vector<double> x(d);
    for (std::size_t k = 0; k < d; ++k)
        x[k] = std::clamp(b.lower[k] + std::clamp(u[k], 0.0, 1.0) * (b.upper[k] - b.lower[k]), b.lower[k], b.upper[k]);
    return x;
}

double callback(unsigned d, const double* u, double* /*grad: derivative-free*/, void* data) {
    auto* c = static_cast<Context*>(data);
    try {
        if (c->evaluations >= c->budget) {  // SBPLX/NM may overshoot maxeval by a little
            c->opt->force_stop();
            return c->best;
        }
        if (!c->start_u.empty() && std::equal(u, u + d, c->start_u.begin())) return c->start_f;
        const std::vector<double> x = unscale(*c->bounds, u, d);
        const Evaluation e = c->recorder->evaluate(x);
        ++c->evaluations;
        if (!e.ok) {
            ++c->failures;
            if (c->best == kInf) return 1e300;  // nothing to compare with yet
            return c->worst + std::max(1.0, std::abs(c->worst - c->best));
        }
        c->worst = std::max(c->worst, e.value);
        if (e.value < c->best) {
            c->best = e.value;
            c->best_x = x;
        }
        return e.value;
    } catch (...) {
        c->error = std::current_exception();
        c->opt->force_stop();
        return 0.0;
    }
}
}  // namespace

void seed_nlopt_generator(std::uint64_t seed) { nlopt::srand(static_cast<unsigned long>(seed)); }

std::string to_string(LocalAlgorithm a) {
    switch (a) {
        case LocalAlgorithm::sbplx:
            return "sbplx";
        case LocalAlgorithm::nelder_mead:
            return "nelder_mead";
        case LocalAlgorithm::bobyqa:
            break;
    }
    return "bobyqa";
}

void PolishOptions::validate() const {
    const std::string w = "PolishOptions";
    require(max_evaluations >= 1, w, "max_evaluations", max_evaluations, "max_evaluations >= 1");
    require(initial_step > 0.0 && initial_step <= 0.5, w, "initial_step", initial_step,
            "0 < initial_step <= 0.5 (half the scaled range)");
    require(xtol_abs >= 0.0, w, "xtol_abs", xtol_abs, "xtol_abs >= 0");
    require(ftol_rel >= 0.0, w, "ftol_rel", ftol_rel, "ftol_rel >= 0");
}

PolishResult polish(const Problem& problem, std::span<const double> start, const PolishOptions& options) {
    EvaluationRecorder recorder(problem);
    return polish(recorder, start, options);
}

PolishResult polish(EvaluationRecorder& recorder, std::span<const double> start, const PolishOptions& options) {
    const Problem& problem = recorder.problem();
    validate_problem(problem);
    options.validate();
    const std::size_t d = problem.dimension();
    require(start.size() == d, "polish", "start.size()", start.size(), "size == dimension");
    const Bounds b = problem.bounds();

    std::vector<double> u(d);
    for (std::size_t k = 0; k < d; ++k) {
        require(std::isfinite(start[k]), "polish", "start[" + std::to_string(k) + "]", start[k], "finite");
        u[k] = std::clamp((start[k] - b.lower[k]) / (b.upper[k] - b.lower[k]), 0.0, 1.0);
    }
    PolishResult res;
    res.start_x = unscale(b, u.data(), d);

    nlopt::opt opt(nlopt_algorithm(options.algorithm), static_cast<unsigned>(d));
    Context ctx;
    ctx.recorder = &recorder;
    ctx.bounds = &b;
    ctx.budget = options.max_evaluations;
    ctx.opt = &opt;
    opt.set_lower_bounds(std::vector<double>(d, 0.0));
    opt.set_upper_bounds(std::vector<double>(d, 1.0));
    opt.set_min_objective(callback, &ctx);
    opt.set_initial_step(std::vector<double>(d, options.initial_step));
    if (options.xtol_abs > 0.0) opt.set_xtol_abs(options.xtol_abs);
    if (options.ftol_rel > 0.0) opt.set_ftol_rel(options.ftol_rel);

    // The start is evaluated here, not left to NLopt: BOBYQA may shift a start lying within one step
    // of a bound, and the polish must never return worse than its start.
    double f = callback(static_cast<unsigned>(d), u.data(), nullptr, &ctx);
    if (ctx.error) std::rethrow_exception(ctx.error);
    res.start_value = ctx.best;
    ctx.start_u = u;
    ctx.start_f = f;
    if (options.max_evaluations == 1) {
        res.stop_reason = "maximum evaluations reached";
    } else
        try {
            opt.set_maxeval(static_cast<int>(options.max_evaluations));  // its re-request of the start is free; the
                                                                         // callback enforces the exact budget
            res.stop_reason = stop_text(opt.optimize(u, f));
        } catch (const nlopt::forced_stop&) {
            res.stop_reason = ctx.error ? "forced stop: exception in the objective" : "maximum evaluations reached";
        } catch (const nlopt::roundoff_limited&) {
            res.stop_reason = "roundoff limited";
        } catch (const std::invalid_argument& e) {
            res.stop_reason = std::string("invalid argument: ") + e.what();
        } catch (const std::runtime_error& e) {
            res.stop_reason = std::string("failure: ") + e.what();
        }
    if (ctx.error) std::rethrow_exception(ctx.error);

    res.evaluations = ctx.evaluations;
    res.failures = ctx.failures;
    set_run_best(res, ctx.best_x, ctx.best);
    return res;
}

}  // namespace gearopt::opt
