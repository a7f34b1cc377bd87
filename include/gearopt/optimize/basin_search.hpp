// A global search over the basins of a multimodal objective (docs/theory.md §11, the basin search): many
// starts, each polished coarsely to the bottom of its basin, the polished designs grouped into basins.
//
// Where the starts come from:
//   - the problem's initial designs (Problem::initial_designs: for a gear pair, the classical long and short
//     reliefs sized from the pair's deflection), the first initial_first of them first, the others drawn
//     among the later starts with initial_share;
//   - then, drawn at random with the given shares (the exploring ones, initial designs, random points and
//     recombinations, growing from 0 over the first exploration_ramp starts): an untried alternative design of
//     one of the best basins
//     (Problem::alternative_designs: for a gear pair the mate transfers, long and short relief); a
//     uniform random point of the box (exploration); a
//     perturbation of one of the best basins (basin hopping: a few coordinates moved by up to perturb_step);
//     a recombination of two of the best basins (each group of Problem::parameter_groups taken from either
//     parent: for a gear pair, the relief at one end of the path of contact from one design and at the
//     other end from the other), when the problem has groups.
// Each start is polished by the minimax trust region (a problem with a curve) or BOBYQA, stopping at a
// coarse radius; the end point joins the basin whose best design is within basin_radius (max norm, scaled
// units) or whose value it equals to the relative `improvement` (a flat valley), or opens a new one. A basin's
// independent hits count the starts that reached it without being derived from it (initial and random starts;
// recombinations and perturbations of other basins).
//
// Stops at the evaluation or time limit, or when converged: the best basin was reached from `confirm`
// independent starts, none of the last `stall_starts` starts improved the best value, and the independent
// starts are so many that a better basin which a share miss_share of the starts would drain into would have
// been found with 95 % probability (detectable_share). Every
// evaluation is exact and counts; the result lists the basins found, best first.
#pragma once

#include <functional>

#include <gearopt/optimize/minimax.hpp>
#include <gearopt/optimize/polish.hpp>
#include <gearopt/optimize/problem.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace gearopt::opt {

enum class StartKind { initial, alternative, random, perturbation, recombination };
[[nodiscard]] std::string to_string(StartKind kind);

struct BasinSearchOptions {
    std::size_t max_evaluations = 1000;   ///< exact evaluations of this call, >= 1
    std::function<void()> on_start_done;  ///< if set: after each start's polish (the pipeline's history)
    double max_seconds = kInfSeconds;     ///< wall-time limit of this call [s], > 0
    std::size_t start_evaluations = 100;  ///< at most this many exact evaluations per start, >= 2 d + 4
    double coarse_radius = 1e-3;          ///< the polish of a start stops below this trust radius (scaled)
    MinimaxPolishOptions minimax;         ///< polish of a problem with a curve (max_evaluations set per start)
    PolishOptions bobyqa;                 ///< polish of a problem without one (max_evaluations set per start)
    bool initial_designs = true;          ///< start from Problem::initial_designs
    std::size_t initial_first = 4;        ///< ... the first this many before anything else
    double initial_share = 0.15;          ///< ... the others drawn among the later starts with this share
    bool alternatives = true;             ///< start from the alternative designs of the best basins
    double alternative_share = 0.2;       ///< of the drawn starts: an untried alternative of an elite basin
    double random_share = 0.4;            ///< of the drawn starts: uniform random points
    double recombination_share = 0.2;     ///< of the drawn starts: recombinations (the rest: perturbations)
    std::size_t exploration_ramp = 30;    ///< starts over which the exploring shares grow from 0 (0: at once)
    double perturb_step = 0.15;           ///< perturbation: uniform in +-s (scaled) per coordinate, where s is
    double perturb_step_min = 0.02;       ///< ... log-uniform in [perturb_step_min, perturb_step] per start
    std::size_t perturb_coordinates = 8;  ///< coordinates perturbed (a random subset), >= 1
    std::size_t elite = 4;                ///< perturbations and recombinations start from the best `elite` basins
    double elite_separation = 0.1;        ///< ... each this far (max norm, scaled) from the better ones
    double basin_radius = 0.02;           ///< polished designs this close (max norm, scaled) are one basin
    double improvement = 1e-4;            ///< relative: a better value by less is the same basin, not progress
    bool abort_known = true;              ///< end a polish that enters a known basin without beating it
    std::size_t confirm = 3;              ///< independent hits of the best basin needed to stop early (0: never)
    std::size_t stall_starts = 50;        ///< ... and at least this many starts without a better value
    /// ... and enough independent starts that a better basin drawing this share of them would have been hit
    /// with 95 % probability (0.02: 149 independent starts).
    double miss_share = 0.02;
    /// When a search converges with evaluations and time left, this many fresh searches follow, each blind to
    /// the basins of the earlier ones (its own elite, random starts first); the run ends when the last converges
    /// or at a limit, and reports the basins of all. A strong attracting basin that holds one search's elite
    /// holds the next only by chance. 0: stop at the first convergence.
    std::size_t restarts = 1;
    std::uint64_t seed = 1;
    unsigned threads = 1;  ///< threads of the polish's forward differences (results independent of it)

    static constexpr double kInfSeconds = 1e300;
    void validate(std::size_t dimension) const;  ///< InputError "BasinSearchOptions: KEY = VALUE violates RULE"
};

/// One basin: the best design polished into it and how often the starts reached it.
struct Basin {
    std::vector<double> x;  ///< problem units
    double value = 0.0;
    std::size_t hits = 0;              ///< starts whose polish ended here
    std::size_t independent_hits = 0;  ///< of them, starts not derived from this basin
    std::size_t found_at = 0;          ///< the recorder's evaluation count when it was found
    StartKind found_by = StartKind::random;
};

struct BasinSearchResult {
    std::vector<Basin> basins;  ///< best first (at most 200 kept)
    std::size_t starts = 0, evaluations = 0;
    std::size_t searches = 1;                         ///< independent searches run (1 + the restarts begun)
    std::size_t starts_by_kind[5] = {0, 0, 0, 0, 0};  ///< indexed by StartKind
    std::string stop_reason;
    bool converged = false;  ///< stopped by the confirmation rule, not by a limit
    /// The starts derived from no basin (the initial designs and the random points): those the confidence
    /// figure (detectable_share) counts.
    [[nodiscard]] std::size_t independent_starts() const {
        return starts_by_kind[static_cast<int>(StartKind::initial)] +
               starts_by_kind[static_cast<int>(StartKind::random)];
    }
};

/// The smallest share of the starts a basin can draw and still be missed by n independent starts with at
/// most 5 % probability: 1 - 0.05^(1/n) (1 for n = 0). The confidence figure of a search.
[[nodiscard]] double detectable_share(std::size_t independent_starts);

/// Runs the search on `recorder` (which may already hold evaluations; its best point is also a start).
[[nodiscard]] BasinSearchResult basin_search(EvaluationRecorder& recorder, const BasinSearchOptions& options);

}  // namespace gearopt::opt
