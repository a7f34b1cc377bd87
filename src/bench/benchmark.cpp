// Benchmark statistics and the whole benchmark run (see benchmark.hpp for the conventions); the methods
// are in methods.cpp.
#include <gearopt/bench/benchmark.hpp>

#include <gearopt/common/units.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include <gearopt/common/error.hpp>
#include <gearopt/common/random.hpp>

namespace gearopt::bench {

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
    if (run.trace.back().seconds < t)
        return carry_final ? std::optional<double>(run.trace.back().best_so_far) : std::nullopt;
    double best = kInf;
    for (const opt::TraceEntry& e : run.trace) {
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

std::optional<Quartiles> error_at_seconds(std::span<const BenchRun> runs, double t, double best_known,
                                          bool carry_final) {
    std::vector<std::optional<double>> e;
    for (const BenchRun& r : runs) {
        const auto b = best_at_seconds(r, t, carry_final);
        e.push_back(b ? std::optional<double>(relative_error(*b, best_known)) : std::nullopt);
    }
    return quartiles(e);
}

std::optional<TargetHit> first_hit(const BenchRun& run, double target, double best_known) {
    for (const opt::TraceEntry& e : run.trace)
        if (relative_error(e.best_so_far, best_known) <= target) return TargetHit{e.evaluation, e.seconds};
    return std::nullopt;
}

TargetStats target_stats(std::span<const BenchRun> runs, double target, double best_known) {
    std::vector<double> ev, sec;
    for (const BenchRun& r : runs)
        if (const auto h = first_hit(r, target, best_known))
            ev.push_back(double(h->evaluations)), sec.push_back(h->seconds);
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
            for (const BenchRun& r : runs)
                e.push_back(r.trace.empty() ? kInf : relative_error(r.trace.back().best_so_far, best_known));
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
            b.note =
                "the surrogate GA needs at least as many exact evaluations as the paper's GA to reach the "
                "target: it never wins in wall time";
        }
        return b;
    }
    b.eval_ms = std::max(0.0, 1e3 * (os - og) / (eg - es));
    b.note = "c* = (O_s - O_g) / (E_g - E_s), medians to the target over the successful seeds";
    return b;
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
            for (const opt::TraceEntry& e : r.trace)
                if (e.ok) {
                    f0 = e.value;
                    break;
                }
            if (!std::isfinite(f0)) continue;
            const double threshold = best_known + tau * (f0 - best_known);
            for (const opt::TraceEntry& e : r.trace) {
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

// ---------------------------------------------------------------------------------------------------
// The whole benchmark

double measure_eval_seconds(const opt::Problem& problem) {
    Rng rng(987654321);
    const opt::Bounds b = problem.bounds();
    std::vector<double> x(problem.dimension());
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t n = 0;
    double elapsed = 0.0;
    while (n < 200 && (n < 5 || elapsed < 2.0)) {
        for (std::size_t k = 0; k < x.size(); ++k) x[k] = b.lower[k] + rng.uniform() * (b.upper[k] - b.lower[k]);
        (void)problem.evaluate(x);
        ++n;
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return elapsed / double(n);
}

void BenchOptions::validate() const {
    const std::string w = "BenchOptions";
    require(seeds >= 1, w, "seeds", seeds, "seeds >= 1");
    require(budget >= 1, w, "budget", budget, "budget >= 1");
    if (best_known)
        require(std::isfinite(*best_known) && *best_known > 0.0, w, "best_known", *best_known, "best_known > 0");
    const std::vector<std::string> all = benchmark_methods();
    for (std::size_t i = 0; i < methods.size(); ++i) {
        require(std::find(all.begin(), all.end(), methods[i]) != all.end(), w, "methods", methods[i],
                "a method of benchmark_methods()");
        require(std::find(methods.begin(), methods.begin() + static_cast<std::ptrdiff_t>(i), methods[i]) ==
                    methods.begin() + static_cast<std::ptrdiff_t>(i),
                w, "methods", methods[i], "each method once");
    }
    require(settings.polish_fraction >= 0.0 && settings.polish_fraction < 1.0, w, "settings.polish_fraction",
            settings.polish_fraction, "0 <= polish_fraction < 1");
}

namespace {
// The best exact value over all runs, refined by a long BOBYQA polish from its point.
BenchBestKnown bench_best_known(const std::vector<BenchMethodSummary>& methods, const opt::Problem& reference,
                                const BenchOptions& o) {
    // Methods in name order, the first of equal values wins: the choice does not depend on --methods order.
    std::vector<const BenchMethodSummary*> by_name;
    for (const auto& m : methods) by_name.push_back(&m);
    std::stable_sort(by_name.begin(), by_name.end(), [](auto* a, auto* b) { return a->name < b->name; });
    const BenchRun* best = nullptr;
    for (const auto* m : by_name)
        for (const auto& r : m->runs)
            if (!r.best_x.empty() && (!best || r.best_value < best->best_value)) best = &r;
    if (!best) throw NumericalError("no run of any method found a design whose evaluation succeeded");
    BenchBestKnown bk;
    bk.over_runs = best->best_value;
    bk.method = best->method;
    bk.seed = best->seed;
    bk.given = o.best_known;
    opt::PolishOptions refine;
    refine.algorithm = opt::LocalAlgorithm::bobyqa;
    refine.max_evaluations = 3000;
    refine.initial_step = 0.02;
    refine.xtol_abs = 1e-9;
    if (o.on_refine) o.on_refine(*best);
    bk.refined = opt::polish(reference, best->best_x, refine);
    bk.found = std::min(bk.over_runs, bk.refined.best_value);
    bk.x = bk.refined.best_value < bk.over_runs ? bk.refined.best_x : best->best_x;
    bk.value = o.best_known ? std::min(*o.best_known, bk.found) : bk.found;
    require(bk.value > 0.0, "gearopt bench", "best_known", bk.value,
            "the rule: a positive objective (relative errors)");
    return bk;
}

// Errors at the budgets and wall times, evaluations / seconds to the targets, data profiles, medians.
void bench_method_statistics(BenchMethodSummary& m, double best_known, std::size_t dimension, const BenchOptions& o) {
    for (std::size_t n : o.report_evaluations)
        m.at_evaluations.push_back({n, error_at_evaluations(m.runs, n, best_known)});
    for (double t : o.report_seconds)
        m.at_seconds.push_back(
            {t, error_at_seconds(m.runs, t, best_known), error_at_seconds(m.runs, t, best_known, true)});
    for (double t : o.report_targets) m.targets.push_back({t, target_stats(m.runs, t, best_known)});
    const std::vector<double> kappas{1, 2, 5, 10, 20, 50, 100, 200, 500, 1000};
    for (double tau : {1e-1, 1e-2, 1e-3})
        m.data_profiles.push_back({tau, kappas, data_profile(m.runs, tau, best_known, dimension, kappas)});
    std::vector<double> finals, secs;
    for (const auto& r : m.runs) {
        finals.push_back(r.best_value);
        secs.push_back(r.trace.empty() ? 0.0 : r.trace.back().seconds);
    }
    std::sort(finals.begin(), finals.end());
    std::sort(secs.begin(), secs.end());
    m.median_final_value = finals[finals.size() / 2];
    m.median_run_seconds = secs[secs.size() / 2];
}

const BenchMethodSummary* find_summary(const std::vector<BenchMethodSummary>& methods, const std::string& name) {
    for (const auto& m : methods)
        if (m.name == name) return &m;
    return nullptr;
}

// Break-even of surrogate-ga against paper-ga, and its prediction checked against the measured times.
void bench_break_even(BenchSummary& s) {
    const BenchMethodSummary* sg = find_summary(s.methods, "surrogate-ga");
    const BenchMethodSummary* ga = find_summary(s.methods, "paper-ga");
    if (!sg || !ga) return;
    const double best_known = s.best_known.value;
    s.break_even = break_even(sg->runs, ga->runs, best_known, s.eval_seconds);
    const BreakEven& be = *s.break_even;
    BreakEvenCheck c;
    const TargetStats ts = target_stats(sg->runs, be.target, best_known),
                      tg = target_stats(ga->runs, be.target, best_known);
    c.surrogate_seconds = ts.median_seconds;
    c.ga_seconds = tg.median_seconds;
    if (be.eval_ms)
        c.predicted_faster = 1e3 * s.eval_seconds > *be.eval_ms ? "surrogate-ga" : "paper-ga";
    else if (be.surrogate_evaluations && be.ga_evaluations)
        c.predicted_faster = "paper-ga";
    if (ts.median_seconds && tg.median_seconds)
        c.observed_faster = *ts.median_seconds < *tg.median_seconds ? "surrogate-ga" : "paper-ga";
    s.break_even_check = c;
}
}  // namespace

std::vector<BenchRun> run_benchmark_runs(const opt::Problem& problem, const BenchOptions& options,
                                         const std::function<bool(std::size_t run)>& keep) {
    options.validate();
    std::vector<BenchRun> runs;
    std::size_t run = 0;
    for (const std::string& m : options.methods.empty() ? benchmark_methods() : options.methods)
        for (std::uint64_t seed = options.first_seed; seed < options.first_seed + options.seeds; ++seed) {
            if (keep && !keep(run++)) continue;
            runs.push_back(run_method(problem, m, seed, options.budget, options.settings));
            if (options.on_run) options.on_run(runs.back());
        }
    return runs;
}

BenchSummary summarize_benchmark(std::vector<BenchRun> runs, const opt::Problem& reference, const BenchOptions& options,
                                 double eval_seconds) {
    options.validate();
    BenchSummary s;
    s.first_seed = options.first_seed;
    s.seeds = options.seeds;
    s.budget = options.budget;
    s.skipped = skipped_methods();
    s.eval_seconds = eval_seconds;
    for (const std::string& m : options.methods.empty() ? benchmark_methods() : options.methods) {
        BenchMethodSummary ms;
        ms.name = m;
        for (std::uint64_t seed = options.first_seed; seed < options.first_seed + options.seeds; ++seed) {
            const auto it = std::find_if(runs.begin(), runs.end(),
                                         [&](const BenchRun& r) { return r.method == m && r.seed == seed; });
            if (it == runs.end())
                throw InputError("gearopt bench: the run of method " + m + " with seed " + std::to_string(seed) +
                                 " is missing");
            ms.runs.push_back(std::move(*it));
            runs.erase(it);
        }
        s.methods.push_back(std::move(ms));
    }
    s.best_known = bench_best_known(s.methods, reference, options);
    for (auto& m : s.methods) bench_method_statistics(m, s.best_known.value, reference.dimension(), options);
    bench_break_even(s);
    return s;
}

BenchSummary run_benchmark(const opt::Problem& problem, const opt::Problem& reference, const BenchOptions& options) {
    options.validate();
    const double eval_seconds = measure_eval_seconds(problem);
    if (options.on_start) options.on_start(eval_seconds);
    return summarize_benchmark(run_benchmark_runs(problem, options), reference, options, eval_seconds);
}

std::vector<PanelProfile> panel_profiles(const std::vector<const BenchSummary*>& pairs, double target,
                                         const std::vector<std::size_t>& evaluations,
                                         const std::vector<double>& seconds) {
    std::vector<PanelProfile> out;
    if (pairs.empty()) return out;
    for (std::size_t k = 0; k < pairs.front()->methods.size(); ++k) {
        PanelProfile p;
        p.method = pairs.front()->methods[k].name;
        p.evaluations = evaluations;
        p.seconds = seconds;
        p.at_evaluations.assign(evaluations.size(), 0.0);
        p.at_seconds.assign(seconds.size(), 0.0);
        for (const BenchSummary* s : pairs) {
            const BenchMethodSummary& m = s->methods.at(k);
            if (m.name != p.method) throw std::logic_error("panel_profiles: the pairs ran different methods");
            for (const BenchRun& r : m.runs) {
                ++p.runs;
                for (std::size_t i = 0; i < evaluations.size(); ++i)
                    if (const auto v = best_at_evaluations(r, evaluations[i]);
                        v && relative_error(*v, s->best_known.value) <= target)
                        p.at_evaluations[i] += 1.0;
                for (std::size_t i = 0; i < seconds.size(); ++i)
                    if (const auto v = best_at_seconds(r, seconds[i], true);
                        v && relative_error(*v, s->best_known.value) <= target)
                        p.at_seconds[i] += 1.0;
            }
        }
        for (double& f : p.at_evaluations) f /= double(p.runs);
        for (double& f : p.at_seconds) f /= double(p.runs);
        out.push_back(std::move(p));
    }
    return out;
}

}  // namespace gearopt::bench
