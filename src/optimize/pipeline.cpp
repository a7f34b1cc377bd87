// The default optimizer: surrogate GA screening, CMA-ES multi-start, structure-aware polish (see pipeline.hpp).
#include <gearopt/optimize/pipeline.hpp>

#include <gearopt/common/units.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <gearopt/common/error.hpp>
#include <gearopt/common/random.hpp>

namespace gearopt::opt {

namespace {
// hop_fraction resolved: automatic = kAutoHopFraction for a problem with a curve, else 0; 0 without a polish.
double hop_fraction_of(const PipelineOptions& o, const Problem& problem) {
    if (o.polish == PolishKind::none) return 0.0;
    if (o.hop_fraction >= 0.0) return o.hop_fraction;
    return problem.has_curve() ? kAutoHopFraction : 0.0;
}

constexpr std::size_t kMinRestartBudget = 50;  // below this, leftover budget is not worth a CMA-ES run

// The GA phase fits the budget only if it can evaluate an initial population and one generation.
// `g` and `s` receive the caller's GA and prescreening settings, sized to the budget.
bool ga_phase(const PipelineOptions& o, std::size_t ga_budget, GaOptions& g, SurrogateGaOptions& s) {
    const std::size_t k = s.exact_per_generation;
    if (ga_budget < g.n_pop + k) return false;
    s.initial_design_size = std::max(g.n_pop, std::min(s.initial_design_size, ga_budget - k));
    g.n_iter = (ga_budget - s.initial_design_size) / k;
    g.seed = o.seed;
    g.threads = o.threads;
    return g.n_iter >= 1;
}

bool near_any(const std::vector<double>& x, const std::vector<std::vector<double>>& set, const Bounds& b,
              double separation) {
    for (const auto& c : set) {
        double s2 = 0.0;
        for (std::size_t k = 0; k < c.size(); ++k) {
            const double t = (x[k] - c[k]) / (b.upper[k] - b.lower[k]);
            s2 += t * t;
        }
        if (std::sqrt(s2) < separation) return true;
    }
    return false;
}

std::size_t polish_from(EvaluationRecorder& rec, const PipelineOptions& o, const std::vector<double>& start,
                        std::size_t budget, PipelineResult* res);
}  // namespace

namespace {
// Active-bound probe: optima of relief problems often sit on a face of the box (a magnitude of exactly 0,
// which also makes its start angle irrelevant), where a polish from a design slightly inside it stalls on
// a plateau. Each coordinate within bound_snap (scaled) of a bound is moved onto it, one at a time,
// greedily kept if the exact value drops. At most d exact evaluations; returns them.
std::size_t snap_to_bounds(EvaluationRecorder& rec, const PipelineOptions& o, std::vector<double>& x,
                           std::size_t budget) {
    if (o.bound_snap <= 0.0) return 0;
    const Bounds b = rec.problem().bounds();
    const std::size_t e0 = rec.evaluations();
    double fx = kInf;
    for (std::size_t k = 0; k < x.size() && rec.evaluations() - e0 + 2 <= budget; ++k) {
        const double w = b.upper[k] - b.lower[k], u = (x[k] - b.lower[k]) / w;
        double target;
        if (u > 0.0 && u < o.bound_snap)
            target = b.lower[k];
        else if (u < 1.0 && u > 1.0 - o.bound_snap)
            target = b.upper[k];
        else
            continue;
        if (!std::isfinite(fx)) {  // the start's value (re-evaluated: exact and counted)
            const Evaluation e = rec.evaluate(x);
            fx = e.ok ? e.value : kInf;
        }
        std::vector<double> y = x;
        y[k] = target;
        const Evaluation e = rec.evaluate(y);
        if (e.ok && e.value < fx) x = std::move(y), fx = e.value;
    }
    return rec.evaluations() - e0;
}

std::size_t polish_from(EvaluationRecorder& rec, const PipelineOptions& o, const std::vector<double>& start_in,
                        std::size_t budget, PipelineResult* res) {
    if (budget < 2) return 0;
    std::vector<double> start = start_in;
    const std::size_t snapped = snap_to_bounds(rec, o, start, budget / 4);
    budget -= snapped;
    if (budget < 2) return snapped;
    PolishKind kind = o.polish;
    if (kind == PolishKind::automatic) kind = rec.problem().has_curve() ? PolishKind::minimax : PolishKind::bobyqa;
    if (kind == PolishKind::minimax && !rec.problem().has_curve())
        throw input_error("pipeline", "polish", "minimax",
                          "the rule: the minimax polish needs a peak-to-peak objective (a curve)");
    PolishResult p;
    if (kind == PolishKind::minimax) {
        MinimaxPolishOptions m = o.minimax;
        m.max_evaluations = budget;
        p = minimax_polish(rec, start, m);
    } else if (kind == PolishKind::bobyqa) {
        PolishOptions b = o.bobyqa;
        b.max_evaluations = budget;
        p = polish(rec, start, b);
    } else {
        return snapped;
    }
    if (res) {
        res->polish_used = to_string(kind);
        res->polish_stop_reason = p.stop_reason;
    }
    return snapped + p.evaluations;
}
}  // namespace

namespace {
// Monotonic basin hopping (docs/theory.md §11). The peak-to-peak has many local minima (designs
// where a relief start sits on a contact change, with the extremes balanced there), each reached exactly by
// the minimax polish in about 100 evaluations, so restarting the polish from perturbed copies of the best
// design reaches better basins more often than CMA-ES generations or random starts do (README, Optimizer).
// Whenever the best design changes, the hops first start from its alternative designs (the problem's
// structure, Problem::alternative_designs: for gear relief the mate transfers, which reach the basins
// where a relief sits on the other gear of its end of the path). Otherwise a hop perturbs hop_coordinates
// random coordinates of the best design by up to +-hop_step (scaled). Each start is polished coarsely and
// the recorder keeps the better point. Stops when `end` is reached; returns the hops.
struct HopCount {
    std::size_t hops = 0, improved = 0, alternatives = 0;
};

HopCount basin_hopping(EvaluationRecorder& rec, const PipelineOptions& o, std::size_t end, PipelineResult* res) {
    HopCount h;
    if (!rec.has_best()) return h;
    const Bounds b = rec.problem().bounds();
    const std::size_t d = b.lower.size();
    Rng rng(o.seed ^ 0x6a09e667f3bcc909ULL);    // its own stream: CMA-ES's draws stay as they were
    constexpr std::size_t kMinHop = 2 * 8 + 4;  // two linearisations and a step or two: less is not a hop
    PipelineOptions coarse = o;
    coarse.minimax.min_radius = o.hop_min_radius;
    coarse.bound_snap = 0.0;
    auto polish_to = [&](const std::vector<double>& x) {
        const std::size_t left = end - rec.evaluations();
        polish_from(rec, coarse, x, std::min(o.hop_evaluations, left), res);
    };
    polish_to(rec.best_x());
    std::vector<std::size_t> order(d);
    std::vector<std::vector<double>> alternatives;  // of the best design, tried first (last entry first)
    double alternatives_of = kInf;
    while (rec.evaluations() + std::max(kMinHop, 2 * d + 4) <= end) {
        const double before = rec.best_value();
        if (o.hop_alternatives && before < alternatives_of) {  // a new best: its alternative designs first
            alternatives_of = before;
            alternatives = rec.problem().alternative_designs(rec.best_x());
            std::reverse(alternatives.begin(), alternatives.end());
        }
        std::vector<double> start;
        if (!alternatives.empty()) {
            start = std::move(alternatives.back());
            alternatives.pop_back();
            ++h.alternatives;
        } else {  // a random perturbation of hop_coordinates coordinates of the best design
            start = rec.best_x();
            std::iota(order.begin(), order.end(), std::size_t{0});
            for (std::size_t k = d - 1; k > 0; --k) std::swap(order[k], order[rng.below(k + 1)]);  // Fisher-Yates
            for (std::size_t j = 0; j < std::min(o.hop_coordinates, d); ++j) {
                const std::size_t k = order[j];
                const double w = b.upper[k] - b.lower[k];
                start[k] = std::clamp(start[k] + (2.0 * rng.uniform() - 1.0) * o.hop_step * w, b.lower[k], b.upper[k]);
            }
        }
        polish_to(start);
        ++h.hops;
        if (rec.best_value() < before) ++h.improved;
    }
    return h;
}
}  // namespace

std::size_t polish_designs(EvaluationRecorder& rec, const PipelineOptions& o, std::size_t budget,
                           std::size_t first_point, PipelineResult* res) {
    if (!rec.has_best()) return 0;
    const std::size_t end = rec.evaluations() + budget;
    const std::vector<double> best = rec.best_x();
    std::size_t n = polish_from(rec, o, best, budget, res);
    if (o.polish_starts < 2 || first_point > rec.points().size()) return n;
    // Other basins: the next best distinct designs evaluated before the polish, each polished in turn.
    const auto from = rec.points().begin() + static_cast<std::ptrdiff_t>(first_point);
    const std::vector<std::vector<double>> pts(from, rec.points().end());
    const std::vector<double> vals(rec.point_values().begin() + static_cast<std::ptrdiff_t>(first_point),
                                   rec.point_values().end());
    std::vector<std::vector<double>> starts{best};
    for (const auto& x : distinct_best(pts, vals, rec.problem().bounds(), 4 * o.polish_starts, o.start_separation))
        if (starts.size() < o.polish_starts && !near_any(x, starts, rec.problem().bounds(), o.start_separation))
            starts.push_back(x);
    for (std::size_t i = 1; i < starts.size() && rec.evaluations() + 2 <= end; ++i)
        n += polish_from(rec, o, starts[i], end - rec.evaluations(), res);
    return n;
}

std::string to_string(PolishKind k) {
    switch (k) {
        case PolishKind::minimax:
            return "minimax";
        case PolishKind::bobyqa:
            return "bobyqa";
        case PolishKind::none:
            return "none";
        case PolishKind::automatic:
            break;
    }
    return "automatic";
}

void PipelineOptions::validate(std::size_t dimension) const {
    const std::string w = "PipelineOptions";
    require(budget >= 10, w, "budget", budget, "budget >= 10");
    require(ga_fraction == -1.0 || (ga_fraction >= 0.0 && ga_fraction <= 0.9), w, "ga_fraction", ga_fraction,
            "ga_fraction = -1 (automatic) or 0 <= ga_fraction <= 0.9");
    require(polish_fraction >= 0.0 && polish_fraction <= 0.9, w, "polish_fraction", polish_fraction,
            "0 <= polish_fraction <= 0.9");
    require(std::max(ga_fraction, 0.25) + polish_fraction < 1.0, w, "ga_fraction + polish_fraction",
            ga_fraction + polish_fraction, "< 1");
    require(start_separation >= 0.0, w, "start_separation", start_separation, "start_separation >= 0");
    require(polish_starts >= 1, w, "polish_starts", polish_starts, "polish_starts >= 1");
    require(bound_snap >= 0.0 && bound_snap < 0.5, w, "bound_snap", bound_snap, "0 <= bound_snap < 0.5");
    require(hop_fraction == -1.0 || (hop_fraction >= 0.0 && hop_fraction <= 0.9), w, "hop_fraction", hop_fraction,
            "hop_fraction = -1 (automatic) or 0 <= hop_fraction <= 0.9");
    require(final_fraction >= 0.0 && final_fraction <= 0.5, w, "final_fraction", final_fraction,
            "0 <= final_fraction <= 0.5");
    const double hops = hop_fraction == -1.0 ? kAutoHopFraction : hop_fraction;
    require(std::max(ga_fraction, 0.0) + hops + final_fraction < 1.0, w, "ga_fraction + hop_fraction + final_fraction",
            std::max(ga_fraction, 0.0) + hops + final_fraction, "< 1 (CMA-ES needs a share)");
    require(hop_step > 0.0 && hop_step <= 1.0, w, "hop_step", hop_step, "0 < hop_step <= 1 (scaled units)");
    require(hop_coordinates >= 1, w, "hop_coordinates", hop_coordinates, "hop_coordinates >= 1");
    require(hop_min_radius > 0.0 && hop_min_radius < minimax.initial_radius, w, "hop_min_radius", hop_min_radius,
            "0 < hop_min_radius < the polish's initial trust radius");
    require(hop_evaluations >= 20, w, "hop_evaluations", hop_evaluations, "hop_evaluations >= 20");
    cmaes.validate(dimension);
    minimax.validate();
    bobyqa.validate();
}

std::vector<std::vector<double>> distinct_best(const std::vector<std::vector<double>>& points,
                                               const std::vector<double>& values, const Bounds& b, std::size_t count,
                                               double separation) {
    std::vector<std::size_t> idx(points.size());
    std::iota(idx.begin(), idx.end(), std::size_t{0});
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t c) { return values[a] < values[c]; });
    std::vector<std::vector<double>> chosen;
    for (std::size_t i : idx) {
        if (chosen.size() == count || !std::isfinite(values[i])) break;
        if (!near_any(points[i], chosen, b, separation)) chosen.push_back(points[i]);
    }
    return chosen;
}

PipelineResult run_pipeline(const Problem& problem, const PipelineOptions& options, const GaOptions& ga,
                            const SurrogateGaOptions& surrogate) {
    EvaluationRecorder recorder(problem);
    return run_pipeline(recorder, options, ga, surrogate);
}

namespace {
void finish_with_restarts(EvaluationRecorder& rec, const PipelineOptions& o, std::size_t end, std::size_t first_point,
                          PipelineResult& res);
}  // namespace

PipelineResult run_pipeline(EvaluationRecorder& rec, const PipelineOptions& o, const GaOptions& ga,
                            const SurrogateGaOptions& surrogate) {
    const Problem& problem = rec.problem();
    validate_problem(problem);
    o.validate(problem.dimension());
    const std::size_t eval0 = rec.evaluations(), fail0 = rec.failures(), end = eval0 + o.budget;
    auto used = [&] { return rec.evaluations() - eval0; };
    PipelineResult res;
    res.polish_used = "none";
    rec.keep_points();
    const std::size_t first_point = rec.points().size();

    // 1. Surrogate GA screening.
    GaOptions g = ga;
    SurrogateGaOptions s = surrogate;
    const double ga_fraction = o.ga_fraction >= 0.0 ? o.ga_fraction : problem.has_curve() ? 0.0 : 0.25;
    if (ga_fraction > 0.0 && ga_phase(o, static_cast<std::size_t>(std::round(ga_fraction * double(o.budget))), g, s))
        res.ga = run_surrogate_ga(rec, g, s);
    res.ga_evaluations = used();
    res.ga_best = rec.best_value();

    // 2. CMA-ES from the GA's best distinct designs, then IPOP restarts.
    const std::vector<std::vector<double>> pts(rec.points().begin() + static_cast<std::ptrdiff_t>(first_point),
                                               rec.points().end());
    const std::vector<double> vals(rec.point_values().begin() + static_cast<std::ptrdiff_t>(first_point),
                                   rec.point_values().end());
    CmaesOptions c = o.cmaes;
    c.starts = distinct_best(pts, vals, problem.bounds(), o.starts, o.start_separation);
    c.seed = o.seed;
    c.threads = o.threads;
    const bool hops = hop_fraction_of(o, problem) > 0.0;
    const auto polish_budget = static_cast<std::size_t>(std::round(tail_fraction(o, problem) * double(o.budget)));
    const std::size_t global_end = end - std::min(polish_budget, end - rec.evaluations());
    if (global_end > rec.evaluations()) {
        c.max_evaluations = global_end - rec.evaluations();
        res.cmaes_runs += run_cmaes(rec, c).runs;
    }
    res.global_evaluations = used() - res.ga_evaluations;
    res.global_best = rec.best_value();

    if (hops) {
        hop_and_polish(rec, o, end - rec.evaluations(), &res);
    } else {
        finish_with_restarts(rec, o, end, first_point, res);
    }
    res.evaluations = used();
    res.failures = rec.failures() - fail0;
    set_run_best(res, rec.best_x(), rec.best_value());
    return res;
}

std::size_t hop_and_polish(EvaluationRecorder& rec, const PipelineOptions& o, std::size_t budget, PipelineResult* res) {
    const std::size_t e0 = rec.evaluations(), end = e0 + budget;
    const auto final_budget = static_cast<std::size_t>(std::round(o.final_fraction * double(o.budget)));
    const HopCount h = basin_hopping(rec, o, end - std::min(final_budget, budget), res);
    const std::size_t hop_end = rec.evaluations();
    if (rec.has_best()) polish_from(rec, o, rec.best_x(), end - rec.evaluations(), res);
    const std::size_t fine = rec.evaluations() - hop_end;
    const std::string fine_stop = res ? res->polish_stop_reason : std::string();
    const HopCount more = basin_hopping(rec, o, end, res);  // what the fine polish did not need
    if (res) {
        res->polish_stop_reason = fine_stop;  // the result's polish is the fine one, not the last hop's
        res->hops += h.hops + more.hops;
        res->hops_alternative += h.alternatives + more.alternatives;
        res->hops_improved += h.improved + more.improved;
        res->polish_evaluations += fine;
        res->hop_evaluations += rec.evaluations() - e0 - fine;
    }
    return rec.evaluations() - e0;
}

double tail_fraction(const PipelineOptions& o, const Problem& problem) {
    if (o.polish == PolishKind::none) return 0.0;
    const double hops = hop_fraction_of(o, problem);
    return hops > 0.0 ? hops + o.final_fraction : o.polish_fraction;
}

namespace {

// Phase 3 without it: polish; unused budget goes back to CMA-ES restarts (random means, a new seed each round),
//    followed by a polish of the new best if it moved.
void finish_with_restarts(EvaluationRecorder& rec, const PipelineOptions& o, std::size_t end, std::size_t first_point,
                          PipelineResult& res) {
    std::uint64_t round = 0;
    double polished_at = kInf;
    while (rec.evaluations() < end) {
        if (rec.best_value() < polished_at) {
            polished_at = rec.best_value();
            const std::size_t n = round == 0 ? polish_designs(rec, o, end - rec.evaluations(), first_point, &res)
                                             : polish_from(rec, o, rec.best_x(), end - rec.evaluations(), &res);
            res.polish_evaluations += n;
            if (n == 0) break;
            polished_at = rec.best_value();
        }
        const std::size_t left = end - rec.evaluations();
        if (left < kMinRestartBudget) break;
        CmaesOptions r = o.cmaes;
        r.seed = o.seed + 1000003 * ++round;
        r.threads = o.threads;
        r.max_evaluations = left - static_cast<std::size_t>(std::round(o.polish_fraction * double(left)));
        if (r.max_evaluations < kMinRestartBudget) break;
        res.cmaes_runs += run_cmaes(rec, r).runs;
        res.global_evaluations += r.max_evaluations;
    }
}
}  // namespace

}  // namespace gearopt::opt
