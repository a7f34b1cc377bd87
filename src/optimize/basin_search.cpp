// The basin search (see the header).
#include <gearopt/optimize/basin_search.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/common/random.hpp>
#include <gearopt/common/units.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace gearopt::opt {

double detectable_share(std::size_t independent_starts) {
    if (independent_starts == 0) return 1.0;
    return 1.0 - std::pow(0.05, 1.0 / double(independent_starts));
}

std::string to_string(StartKind kind) {
    switch (kind) {
        case StartKind::initial:
            return "initial";
        case StartKind::alternative:
            return "alternative";
        case StartKind::perturbation:
            return "perturbation";
        case StartKind::recombination:
            return "recombination";
        case StartKind::random:
            break;
    }
    return "random";
}

void BasinSearchOptions::validate(std::size_t dimension) const {
    const std::string w = "BasinSearchOptions";
    require(max_evaluations >= 1, w, "max_evaluations", max_evaluations, "max_evaluations >= 1");
    require(max_seconds > 0.0, w, "max_seconds", max_seconds, "max_seconds > 0");
    require(start_evaluations >= 2 * dimension + 4, w, "start_evaluations", start_evaluations,
            "start_evaluations >= 2 d + 4 (two linearisations and a step)");
    require(coarse_radius > 0.0 && coarse_radius < minimax.initial_radius, w, "coarse_radius", coarse_radius,
            "0 < coarse_radius < the polish's initial trust radius");
    require(initial_share >= 0.0 && initial_share <= 1.0, w, "initial_share", initial_share, "0 <= initial_share <= 1");
    require(random_share >= 0.0 && recombination_share >= 0.0 && random_share + recombination_share <= 1.0, w,
            "random_share + recombination_share", random_share + recombination_share,
            "0 <= each share, sum <= 1 (the rest are perturbations)");
    require(perturb_step > 0.0 && perturb_step <= 1.0, w, "perturb_step", perturb_step, "0 < perturb_step <= 1");
    require(perturb_step_min > 0.0 && perturb_step_min <= perturb_step, w, "perturb_step_min", perturb_step_min,
            "0 < perturb_step_min <= perturb_step");
    require(perturb_coordinates >= 1, w, "perturb_coordinates", perturb_coordinates, "perturb_coordinates >= 1");
    require(elite >= 1, w, "elite", elite, "elite >= 1");
    require(restarts <= 100, w, "restarts", restarts, "restarts <= 100");
    require(miss_share > 0.0 && miss_share < 1.0, w, "miss_share", miss_share, "0 < miss_share < 1");
    require(elite_separation >= 0.0, w, "elite_separation", elite_separation, "elite_separation >= 0");
    require(basin_radius > 0.0 && basin_radius < 0.5, w, "basin_radius", basin_radius, "0 < basin_radius < 0.5");
    minimax.validate();
    bobyqa.validate();
}

namespace {

constexpr std::size_t kMaxBasins = 200;

struct Start {
    std::vector<double> x;
    StartKind kind = StartKind::random;
    std::vector<std::size_t> parents;  ///< indices of the basins it was derived from (by their ids)
};

class Search {
public:
    Search(EvaluationRecorder& rec, const BasinSearchOptions& o)
        : rec_(rec), o_(o), b_(rec.problem().bounds()), rng_(o.seed ^ 0x3c6ef372fe94f82bULL) {
        d_ = b_.lower.size();
        groups_ = rec.problem().parameter_groups();
        if (groups_.size() != d_) groups_.clear();
        end_ = rec.evaluations() + o.max_evaluations;
        t0_ = rec.seconds();
    }

    BasinSearchResult run() {
        if (rec_.has_best()) queue_.push_back({rec_.best_x(), StartKind::initial, {}});
        if (o_.initial_designs) {
            // The first initial designs (the problem's best guesses) start the search; the others are drawn
            // among the later starts with initial_share.
            std::vector<std::vector<double>> initial = rec_.problem().initial_designs();
            for (std::size_t i = 0; i < initial.size(); ++i)
                (i < o_.initial_first ? queue_ : later_)
                    .push_back({clip(std::move(initial[i])), StartKind::initial, {}});
        }
        std::reverse(queue_.begin(), queue_.end());  // taken from the back
        std::reverse(later_.begin(), later_.end());
        const std::size_t e0 = rec_.evaluations();
        while (true) {
            if (rec_.evaluations() + 2 * d_ + 4 > end_) {
                res_.stop_reason = "evaluation limit";
                break;
            }
            if (rec_.seconds() - t0_ >= o_.max_seconds) {
                res_.stop_reason = "time limit";
                break;
            }
            if (converged()) {
                if (searches_ <= o_.restarts) {  // a fresh search, blind to this one's basins
                    restart();
                    continue;
                }
                res_.converged = true;
                char share[40];
                std::snprintf(share, sizeof share, "%.3g %%", 100 * detectable_share(independent_starts()));
                res_.stop_reason = "converged";
                if (searches_ > 1) res_.stop_reason += " (" + std::to_string(searches_) + " independent searches)";
                res_.stop_reason += ": the best basin reached from " + std::to_string(basins_[best_].independent_hits) +
                                    " of " + std::to_string(independent_starts()) +
                                    " independent starts, no better value in the last " +
                                    std::to_string(since_improvement_) + " starts (a better basin drawing " + share +
                                    " of the starts would have been found with 95 % probability)";
                break;
            }
            run_start(next_start());
            if (o_.on_start_done) o_.on_start_done();
        }
        res_.evaluations = rec_.evaluations() - e0;
        res_.searches = searches_;
        // The basins of the earlier searches join this one's list (the same basin found by two searches is one,
        // with both searches' hits).
        for (std::size_t a = 0; a < archive_.size(); ++a) {
            // One pass, near or of the same value (basin_of tries nearness over all basins first; the two orders
            // give different reports on case D, so this one is kept as measured).
            std::size_t hit = basins_.size();
            for (std::size_t i = 0; i < basins_.size() && hit == basins_.size(); ++i)
                if (scaled_distance(archive_canonical_[a], canonical_[i]) <= o_.basin_radius ||
                    std::abs(archive_[a].value - basins_[i].value) <= o_.improvement * basins_[i].value)
                    hit = i;
            if (hit == basins_.size()) {
                basins_.push_back(archive_[a]);
                canonical_.push_back(archive_canonical_[a]);
                continue;
            }
            Basin& b = basins_[hit];
            b.hits += archive_[a].hits;
            b.independent_hits += archive_[a].independent_hits;
            b.found_at = std::min(b.found_at, archive_[a].found_at);
            if (archive_[a].value < b.value) b.value = archive_[a].value, b.x = archive_[a].x;
        }
        std::vector<std::size_t> order(basins_.size());
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::stable_sort(order.begin(), order.end(),
                         [&](std::size_t a, std::size_t c) { return basins_[a].value < basins_[c].value; });
        for (std::size_t i : order)
            if (res_.basins.size() < kMaxBasins) res_.basins.push_back(basins_[i]);
        return res_;
    }

private:
    std::vector<double> clip(std::vector<double> x) const {
        for (std::size_t k = 0; k < d_; ++k) x[k] = std::clamp(x[k], b_.lower[k], b_.upper[k]);
        return x;
    }
    double scaled_distance(const std::vector<double>& x, const std::vector<double>& y) const {
        double m = 0.0;
        for (std::size_t k = 0; k < d_; ++k) m = std::max(m, std::abs(x[k] - y[k]) / (b_.upper[k] - b_.lower[k]));
        return m;
    }
    // Confirmed: the best basin reached from `confirm` independent starts, no better value in the last
    // stall_starts starts, and so many independent starts that a better basin drawing at least miss_share
    // of them would have been hit with 95 % probability (1 - (1 - q)^N >= 0.95).
    bool converged() const {
        return o_.confirm > 0 && !basins_.empty() && basins_[best_].independent_hits >= o_.confirm &&
               since_improvement_ >= o_.stall_starts && detectable_share(independent_starts()) <= o_.miss_share;
    }
    /// Of this search (since the last restart).
    std::size_t independent_starts() const { return res_.independent_starts() - independent0_; }

    /// Starts a fresh search: its basins, elite and convergence counts from nothing (the earlier searches'
    /// basins are kept aside for the result), its starts random at first, so it can find a basin the earlier
    /// searches' elites never led to. The initial designs are not repeated (their polishes would end where
    /// they did).
    void restart() {
        for (std::size_t i = 0; i < basins_.size(); ++i) {
            archive_.push_back(std::move(basins_[i]));
            archive_canonical_.push_back(std::move(canonical_[i]));
        }
        basins_.clear(), canonical_.clear(), alternatives_made_.clear(), alternatives_.clear();
        queue_.clear(), later_.clear();
        best_ = 0, since_improvement_ = 0;
        independent0_ = res_.independent_starts();
        ++searches_;
    }

    /// The elite basins (indices), best first, each at least elite_separation (max norm, scaled, canonical)
    /// from the better ones: the best basins of different regions, not one basin's coarse end points.
    std::vector<std::size_t> elite() const {
        std::vector<std::size_t> idx(basins_.size());
        std::iota(idx.begin(), idx.end(), std::size_t{0});
        std::stable_sort(idx.begin(), idx.end(),
                         [&](std::size_t a, std::size_t c) { return basins_[a].value < basins_[c].value; });
        std::vector<std::size_t> el;
        for (std::size_t i : idx) {
            if (el.size() == o_.elite) break;
            const bool far = std::all_of(el.begin(), el.end(), [&](std::size_t j) {
                return scaled_distance(canonical_[i], canonical_[j]) > o_.elite_separation;
            });
            if (far) el.push_back(i);
        }
        return el;
    }
    /// A rank drawn with probability halving from one rank to the next.
    std::size_t draw_rank(std::size_t n) {
        std::size_t r = 0;
        while (r + 1 < n && rng_.bernoulli(0.5)) ++r;
        return r;
    }

    Start next_start() {
        // Once the search is no longer young, the alternatives still queued go back to their basins' lists, drawn
        // from with alternative_share like any other: a chain of improving alternatives must not starve the
        // exploration (and the initial designs queued below them), or no start would be independent.
        while (!queue_.empty() && res_.starts >= o_.exploration_ramp && queue_.back().kind == StartKind::alternative &&
               !queue_.back().parents.empty()) {
            alternatives_[queue_.back().parents.front()].push_back(std::move(queue_.back().x));
            queue_.pop_back();
        }
        if (!queue_.empty()) {
            Start s = std::move(queue_.back());
            queue_.pop_back();
            return s;
        }
        // Exploration (initial designs, random points, recombinations) grows from nothing to its shares over the
        // first exploration_ramp starts: a short run spends its few starts around its best basins, a long one
        // explores.
        const double ramp =
            o_.exploration_ramp == 0 ? 1.0 : std::min(1.0, double(res_.starts) / double(o_.exploration_ramp));
        if (!later_.empty() && rng_.bernoulli(o_.initial_share * ramp)) {
            Start s = std::move(later_.back());
            later_.pop_back();
            return s;
        }
        const std::vector<std::size_t> el = elite();
        const double u = rng_.uniform();
        if (!el.empty() && o_.alternatives && u >= 1.0 - o_.alternative_share) {
            // One untried alternative design of an elite basin (its list made when first asked for).
            const std::size_t i = el[draw_rank(el.size())];
            if (!alternatives_made_[i]) {
                alternatives_made_[i] = true;
                alternatives_[i] = rec_.problem().alternative_designs(basins_[i].x);
                std::reverse(alternatives_[i].begin(), alternatives_[i].end());
            }
            if (!alternatives_[i].empty()) {
                Start s{clip(std::move(alternatives_[i].back())), StartKind::alternative, {i}};
                alternatives_[i].pop_back();
                return s;
            }
        }
        if (el.empty() || u < o_.random_share * ramp) {
            Start s{std::vector<double>(d_), StartKind::random, {}};
            for (std::size_t k = 0; k < d_; ++k) s.x[k] = b_.lower[k] + rng_.uniform() * (b_.upper[k] - b_.lower[k]);
            return s;
        }
        if (u < (o_.random_share + o_.recombination_share) * ramp && !groups_.empty() && el.size() >= 2) {
            const std::size_t i = el[draw_rank(el.size())];
            std::size_t j = i;
            while (j == i) j = el[rng_.below(el.size())];
            // Each group from either parent; at least one from each, so the child is neither.
            std::vector<int> ids = groups_;
            std::sort(ids.begin(), ids.end());
            ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
            if (ids.size() >= 2) {
                std::vector<bool> from_j(ids.size());
                bool any_i = false, any_j = false;
                while (!(any_i && any_j)) {
                    any_i = any_j = false;
                    for (std::size_t g = 0; g < ids.size(); ++g) {
                        from_j[g] = rng_.bernoulli(0.5);
                        (from_j[g] ? any_j : any_i) = true;
                    }
                }
                Start s{basins_[i].x, StartKind::recombination, {i, j}};
                for (std::size_t k = 0; k < d_; ++k) {
                    const std::size_t g =
                        static_cast<std::size_t>(std::lower_bound(ids.begin(), ids.end(), groups_[k]) - ids.begin());
                    if (from_j[g]) s.x[k] = basins_[j].x[k];
                }
                return s;
            }
        }
        const std::size_t i = el[draw_rank(el.size())];
        Start s{basins_[i].x, StartKind::perturbation, {i}};
        std::vector<std::size_t> order(d_);
        std::iota(order.begin(), order.end(), std::size_t{0});
        for (std::size_t k = d_ - 1; k > 0; --k) std::swap(order[k], order[rng_.below(k + 1)]);  // Fisher-Yates
        // The step of this start, log-uniform between the two (a hop near the basin or a jump beyond it).
        const double step = o_.perturb_step_min < o_.perturb_step
                                ? o_.perturb_step_min * std::pow(o_.perturb_step / o_.perturb_step_min, rng_.uniform())
                                : o_.perturb_step;
        for (std::size_t j = 0; j < std::min(o_.perturb_coordinates, d_); ++j) {
            const std::size_t k = order[j];
            const double w = b_.upper[k] - b_.lower[k];
            s.x[k] = std::clamp(s.x[k] + (2.0 * rng_.uniform() - 1.0) * step * w, b_.lower[k], b_.upper[k]);
        }
        return s;
    }

    /// Polishes one start coarsely; the best point of the polish joins its basin.
    void run_start(const Start& s) {
        const std::size_t left = end_ - rec_.evaluations();
        const std::size_t budget = std::min(o_.start_evaluations, left);
        PolishResult p;
        std::size_t entered = basins_.size();  // the known basin the polish entered, if it stopped for it
        if (rec_.problem().has_curve()) {
            MinimaxPolishOptions m = o_.minimax;
            m.min_radius = o_.coarse_radius;
            m.max_evaluations = budget;
            m.threads = o_.threads;
            // A polish that comes within the basin radius of a known basin's best design without having beaten
            // it ends there: it would only find that basin again (the multi-level single-linkage idea).
            if (o_.abort_known)
                m.stop_when = [&](std::span<const double> x, double value) {
                    const std::vector<double> cx = rec_.problem().canonical(x);
                    for (std::size_t i = 0; i < basins_.size(); ++i)
                        if (value >= basins_[i].value && scaled_distance(cx, canonical_[i]) <= o_.basin_radius) {
                            entered = i;
                            return true;
                        }
                    return false;
                };
            p = minimax_polish(rec_, s.x, m);
        } else {
            PolishOptions b = o_.bobyqa;
            b.max_evaluations = budget;
            b.xtol_abs = o_.coarse_radius;
            p = polish(rec_, s.x, b);
        }
        ++res_.starts;
        ++res_.starts_by_kind[static_cast<int>(s.kind)];
        const double before = basins_.empty() ? kInf : basins_[best_].value;
        if (!std::isfinite(p.best_value) || p.best_x.empty()) {
            ++since_improvement_;
            return;
        }
        join(p.best_x, p.best_value, s, entered);
        if (basins_[best_].value < before * (1.0 - o_.improvement)) {
            since_improvement_ = 0;
            // While the search is still young (its exploration ramping up), a new best design's alternatives
            // come next, all of them: a short run works around its best.
            if (o_.alternatives && res_.starts < o_.exploration_ramp) {
                alternatives_made_[best_] = true;
                alternatives_[best_].clear();
                for (auto& x : rec_.problem().alternative_designs(basins_[best_].x))
                    queue_.push_back({clip(std::move(x)), StartKind::alternative, {best_}});
            }
        } else {
            ++since_improvement_;
        }
    }

    /// The basin of a design (its canonical form `cx`, its value): the first one whose best design is close to
    /// it (both as the problem's canonical designs: coordinates that do nothing, such as the start of a relief of
    /// zero magnitude, do not count), else the first of the same value to the relative `improvement` (a flat
    /// valley, whose designs differ where the objective does not); basins_.size() if none.
    std::size_t basin_of(const std::vector<double>& cx, double value) const {
        for (std::size_t i = 0; i < basins_.size(); ++i)
            if (scaled_distance(cx, canonical_[i]) <= o_.basin_radius) return i;
        for (std::size_t i = 0; i < basins_.size(); ++i)
            if (std::abs(value - basins_[i].value) <= o_.improvement * basins_[i].value) return i;
        return basins_.size();
    }

    void join(const std::vector<double>& x, double value, const Start& s, std::size_t entered) {
        // The same basin: the one the polish stopped for, or basin_of.
        const std::vector<double> cx = rec_.problem().canonical(x);
        std::size_t hit = entered == basins_.size() ? basin_of(cx, value) : entered;
        if (hit == basins_.size()) {
            if (basins_.size() == kMaxBasins) {  // drop the worst basin
                const auto worst = std::max_element(basins_.begin(), basins_.end(),
                                                    [](const Basin& a, const Basin& c) { return a.value < c.value; });
                if (worst->value <= value) return;
                hit = static_cast<std::size_t>(worst - basins_.begin());
                basins_[hit] = Basin{};
                alternatives_made_[hit] = false;
                alternatives_[hit].clear();
            } else {
                basins_.emplace_back();
                alternatives_made_.push_back(false);
                alternatives_.emplace_back();
                canonical_.emplace_back();
            }
            basins_[hit].found_at = rec_.evaluations();
            basins_[hit].found_by = s.kind;
            basins_[hit].value = kInf;
        }
        Basin& b = basins_[hit];
        ++b.hits;
        if (std::find(s.parents.begin(), s.parents.end(), hit) == s.parents.end()) ++b.independent_hits;
        if (value < b.value) {
            if (b.value < kInf) alternatives_made_[hit] = false, alternatives_[hit].clear();  // moved: list anew
            b.value = value, b.x = x;
            canonical_[hit] = cx;
        }
        if (basins_[hit].value < basins_[best_].value || basins_.size() == 1) best_ = hit;
    }

    EvaluationRecorder& rec_;
    const BasinSearchOptions& o_;
    const Bounds b_;
    Rng rng_;
    std::size_t d_ = 0, end_ = 0;
    double t0_ = 0.0;
    std::vector<int> groups_;
    std::vector<Start> queue_;  ///< starts taken first
    std::vector<Start> later_;  ///< initial designs drawn among the later starts
    std::vector<Basin> basins_;
    std::vector<std::vector<double>> canonical_;                  ///< per basin: its best design, canonical
    std::vector<bool> alternatives_made_;                         ///< per basin: its alternative designs were listed
    std::vector<std::vector<std::vector<double>>> alternatives_;  ///< per basin: those not tried yet
    std::size_t best_ = 0, since_improvement_ = 0;
    std::size_t searches_ = 1, independent0_ = 0;  ///< searches begun; independent starts before this one
    std::vector<Basin> archive_;                   ///< the basins of the earlier searches
    std::vector<std::vector<double>> archive_canonical_;
    BasinSearchResult res_;
};

}  // namespace

BasinSearchResult basin_search(EvaluationRecorder& recorder, const BasinSearchOptions& options) {
    validate_problem(recorder.problem());
    options.validate(recorder.problem().dimension());
    return Search(recorder, options).run();
}

}  // namespace gearopt::opt
