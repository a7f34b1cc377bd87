// [optimizer], [surrogate], [polish] sections (see the header).
#include <gearopt/io/optimize_config.hpp>

#include <gearopt/common/error.hpp>

#include "toml_reader.hpp"

namespace gearopt::io {

namespace {
auto probability = [](double v) { return v >= 0 && v <= 1; };

/// Runs an options struct's own validate() and re-labels its message with the file (thrown, or recorded in
/// `problems`).
template <class F>
void backstop(const std::string& file, Problems* problems, F&& validate) {
    try {
        validate();
    } catch (const InputError& e) {
        report(problems, file + ": " + e.what());
    }
}
}  // namespace

namespace {
// The pipeline's keys of [optimizer]: budget, phase shares and the CMA-ES / minimax-polish settings
// (defaults: opt::PipelineOptions). Read after `polish` and `objective`.
void read_pipeline(TableReader& r, OptimizeSettings& s) {
    opt::PipelineOptions& p = s.optimize.pipeline;
    p.budget = static_cast<std::size_t>(r.integer_or(
        "budget", static_cast<long long>(p.budget), [](long long v) { return v >= 10 && v <= 10000000; },
        "10 <= budget <= 1e7"));
    p.max_seconds = r.number_or(
        "max_seconds", p.max_seconds, [](double v) { return v >= 0 && v <= 1e6; },
        "0 (no time limit) <= max_seconds <= 1e6");
    p.ga_fraction = r.number_or(
        "ga_fraction", p.ga_fraction, [](double v) { return v == -1 || (v >= 0 && v <= 0.9); },
        "ga_fraction = -1 (automatic) or 0 <= ga_fraction <= 0.9");
    const std::string sm = r.string_or("surrogate", opt::to_string(p.surrogate), {"auto", "on", "off"});
    p.surrogate = sm == "on"    ? opt::SurrogateMode::on
                  : sm == "off" ? opt::SurrogateMode::off
                                : opt::SurrogateMode::automatic;
    p.surrogate_break_even = r.number_or(
        "surrogate_break_even", p.surrogate_break_even, [](double v) { return v > 0 && v <= 1000; },
        "0 < surrogate_break_even <= 1000");
    p.cmaes_fraction = r.number_or(
        "cmaes_fraction", p.cmaes_fraction, [](double v) { return v == -1 || (v >= 0 && v <= 0.9); },
        "cmaes_fraction = -1 (automatic) or 0 <= cmaes_fraction <= 0.9");
    p.cmaes_evaluations = static_cast<std::size_t>(r.integer_or(
        "cmaes_evaluations", static_cast<long long>(p.cmaes_evaluations),
        [](long long v) { return v >= 0 && v <= 10000000; }, "0 <= cmaes_evaluations <= 1e7"));
    p.cmaes_restarts = r.boolean_or("cmaes_restarts", p.cmaes_restarts);
    p.basins.exploration_ramp = static_cast<std::size_t>(r.integer_or(
        "exploration_ramp", static_cast<long long>(p.basins.exploration_ramp),
        [](long long v) { return v >= 0 && v <= 100000; }, "0 <= exploration_ramp <= 1e5"));
    p.final_fraction = r.number_or(
        "final_fraction", p.final_fraction, [](double v) { return v >= 0 && v <= 0.5; }, "0 <= final_fraction <= 0.5");
    const std::string k =
        r.string_or("polish_method", opt::to_string(p.polish), {"automatic", "minimax", "bobyqa", "none"});
    p.polish = k == "automatic" ? opt::PolishKind::automatic
               : k == "minimax" ? opt::PolishKind::minimax
               : k == "bobyqa"  ? opt::PolishKind::bobyqa
                                : opt::PolishKind::none;
    r.check(p.polish != opt::PolishKind::minimax || s.objective == design::GearObjective::peak_to_peak,
            "optimizer.polish_method", "\"minimax\"",
            "the rule: the minimax polish needs objective = \"peak_to_peak\"");
    if (!s.optimize.polish) p.polish = opt::PolishKind::none;
    // The basin search.
    opt::BasinSearchOptions& b = p.basins;
    b.start_evaluations = static_cast<std::size_t>(r.integer_or(
        "start_evaluations", static_cast<long long>(b.start_evaluations),
        [](long long v) { return v >= 20 && v <= 100000; }, "20 <= start_evaluations <= 1e5"));
    b.coarse_radius = r.number_or(
        "coarse_radius", b.coarse_radius, [](double v) { return v > 0 && v < 0.05; },
        "0 < coarse_radius < 0.05 (scaled units)");
    b.random_share = r.number_or(
        "random_share", b.random_share, [](double v) { return v >= 0 && v <= 1; }, "0 <= random_share <= 1");
    b.recombination_share = r.number_or(
        "recombination_share", b.recombination_share, [](double v) { return v >= 0 && v <= 1; },
        "0 <= recombination_share <= 1");
    b.alternative_share = r.number_or(
        "alternative_share", b.alternative_share, [](double v) { return v >= 0 && v <= 1; },
        "0 <= alternative_share <= 1");
    b.perturb_step = r.number_or(
        "perturb_step", b.perturb_step, [](double v) { return v > 0 && v <= 1; },
        "0 < perturb_step <= 1 (scaled units)");
    b.perturb_step_min = std::min(b.perturb_step, b.perturb_step_min);
    b.perturb_step_min = r.number_or(
        "perturb_step_min", b.perturb_step_min, [&b](double v) { return v > 0 && v <= b.perturb_step; },
        "0 < perturb_step_min <= perturb_step (scaled units)");
    b.perturb_coordinates = static_cast<std::size_t>(r.integer_or(
        "perturb_coordinates", static_cast<long long>(b.perturb_coordinates),
        [](long long v) { return v >= 1 && v <= 8; }, "1 <= perturb_coordinates <= 8"));
    b.elite = static_cast<std::size_t>(r.integer_or(
        "elite", static_cast<long long>(b.elite), [](long long v) { return v >= 1 && v <= 100; }, "1 <= elite <= 100"));
    b.basin_radius = r.number_or(
        "basin_radius", b.basin_radius, [](double v) { return v > 0 && v < 0.5; }, "0 < basin_radius < 0.5 (scaled)");
    b.confirm = static_cast<std::size_t>(r.integer_or(
        "confirm", static_cast<long long>(b.confirm), [](long long v) { return v >= 0 && v <= 1000; },
        "0 (never stop early) <= confirm <= 1000"));
    b.stall_starts = static_cast<std::size_t>(r.integer_or(
        "stall_starts", static_cast<long long>(b.stall_starts), [](long long v) { return v >= 1 && v <= 100000; },
        "1 <= stall_starts <= 1e5"));
    b.miss_share = r.number_or(
        "miss_share", b.miss_share, [](double v) { return v > 0 && v <= 0.5; },
        "0 < miss_share <= 0.5 (a share of the independent starts)");
    b.elite_separation = r.number_or(
        "elite_separation", b.elite_separation, [](double v) { return v >= 0 && v < 1; },
        "0 <= elite_separation < 1 (scaled)");
    b.restarts = static_cast<std::size_t>(r.integer_or(
        "restarts", static_cast<long long>(b.restarts), [](long long v) { return v >= 0 && v <= 100; },
        "0 <= restarts <= 100"));
    b.initial_designs = r.boolean_or("initial_designs", b.initial_designs);
    b.alternatives = r.boolean_or("alternatives", b.alternatives);
    // The optional CMA-ES phase.
    p.cmaes.sigma0 = r.number_or(
        "sigma0", p.cmaes.sigma0, [](double v) { return v > 0 && v <= 1; }, "0 < sigma0 <= 1 (scaled units)");
    p.cmaes.sigma_start = r.number_or(
        "sigma_start", p.cmaes.sigma_start, [](double v) { return v > 0 && v <= 1; },
        "0 < sigma_start <= 1 (scaled units)");
    p.cmaes.lambda = static_cast<std::size_t>(r.integer_or(
        "lambda", static_cast<long long>(p.cmaes.lambda), [](long long v) { return v == 0 || (v >= 4 && v <= 10000); },
        "lambda = 0 (4 + 3 ln d) or 4 <= lambda <= 10000"));
    p.cmaes.ipop_factor = r.number_or(
        "ipop_factor", p.cmaes.ipop_factor, [](double v) { return v >= 1 && v <= 10; }, "1 <= ipop_factor <= 10");
    p.cmaes.stall_generations = static_cast<std::size_t>(r.integer_or(
        "stall_generations", static_cast<long long>(p.cmaes.stall_generations),
        [](long long v) { return v >= 0 && v <= 100000; }, "0 (automatic) <= stall_generations <= 100000"));
    p.cmaes.prescreen_factor = static_cast<std::size_t>(r.integer_or(
        "prescreen_factor", static_cast<long long>(p.cmaes.prescreen_factor),
        [](long long v) { return v >= 1 && v <= 100; }, "1 (never) <= prescreen_factor <= 100"));
    p.cmaes.prescreen_points = static_cast<std::size_t>(r.integer_or(
        "prescreen_points", static_cast<long long>(p.cmaes.prescreen_points),
        [](long long v) { return v >= 10 && v <= 1000; }, "10 <= prescreen_points <= 1000"));
    // The polish.
    p.minimax.initial_radius = r.number_or(
        "trust_radius", p.minimax.initial_radius, [](double v) { return v > 1e-6 && v <= 0.5; },
        "1e-6 < trust_radius <= 0.5 (scaled units)");
    p.minimax.fd_step = r.number_or(
        "fd_step", p.minimax.fd_step, [](double v) { return v > 0 && v <= 0.01; },
        "0 < fd_step <= 0.01 (scaled units)");
}
}  // namespace

OptimizeSettings read_optimize_settings(const CaseConfig& config, Problems* problems) {
    OptimizeSettings s;
    const std::string& f = config.path;
    s.optimize.ga.bits_per_variable = design::GearReliefProblem::paper_bits();
    s.optimize.ga.string_order = design::GearReliefProblem::paper_string_order();
    if (config.relief.given) s.shape = config.relief.shape;

    if (const toml::table* t = document_of(config)["optimizer"].as_table()) {
        TableReader r(f, *t, "optimizer", problems);
        const std::string st =
            r.string_or("strategy", opt::to_string(s.optimize.strategy), {"ga", "surrogate", "pipeline"});
        s.optimize.strategy = st == "ga"          ? opt::OptimizeStrategy::ga
                              : st == "surrogate" ? opt::OptimizeStrategy::surrogate
                                                  : opt::OptimizeStrategy::pipeline;
        s.optimize.polish = r.boolean_or("polish", s.optimize.polish);
        const std::string objective =
            r.string_or("objective", design::to_string(s.objective), {"peak_to_peak", "harmonics", "load_range"});
        s.objective = objective == "harmonics" ? design::GearObjective::harmonics : design::GearObjective::peak_to_peak;
        if (objective == "load_range") {
            s.load_range = read_load_range_settings(config, problems);
            if (!s.load_range) r.problem(f + ": optimizer.objective = \"load_range\" needs a [load_range] section");
        }
        s.shape = r.string_or("relief_type", to_string(s.shape), {"linear", "parabolic"}) == "linear"
                      ? ReliefShape::linear
                      : ReliefShape::parabolic;
        s.max_magnitude_um = r.number_or(
            "max_magnitude_um", s.max_magnitude_um, [](double v) { return v > 0 && v <= 500; },
            "0 < max_magnitude_um <= 500");
        s.optimize.ga.n_pop = static_cast<std::size_t>(r.integer_or(
            "population", static_cast<long long>(s.optimize.ga.n_pop),
            [](long long v) { return v >= 4 && v % 2 == 0 && v <= 100000; },
            "an even population of at least 4 strings"));
        s.optimize.ga.n_iter = static_cast<std::size_t>(r.integer_or(
            "iterations", static_cast<long long>(s.optimize.ga.n_iter),
            [](long long v) { return v >= 1 && v <= 100000; }, "1 <= iterations <= 100000"));
        s.optimize.ga.p_c = r.number_or("crossover_probability", s.optimize.ga.p_c, probability, "0 <= p_c <= 1");
        s.optimize.ga.p_m = r.number_or("mutation_probability", s.optimize.ga.p_m, probability, "0 <= p_m <= 1");
        s.optimize.ga.c_mult = r.number_or(
            "c_mult", s.optimize.ga.c_mult, [](double v) { return v > 1 && v <= 100; }, "1 < c_mult <= 100");
        s.optimize.ga.code = r.string_or("code", s.optimize.ga.code == opt::BinaryCode::gray ? "gray" : "standard",
                                         {"standard", "gray"}) == "gray"
                                 ? opt::BinaryCode::gray
                                 : opt::BinaryCode::standard;
        const long long angle_bits = r.integer_or(
            "roll_angle_bits", s.optimize.ga.bits_per_variable[0], [](long long v) { return v >= 1 && v <= 30; },
            "1 <= bits <= 30");
        const long long mag_bits = r.integer_or(
            "magnitude_bits", s.optimize.ga.bits_per_variable[1], [](long long v) { return v >= 1 && v <= 30; },
            "1 <= bits <= 30");
        const auto a = static_cast<unsigned>(angle_bits), m = static_cast<unsigned>(mag_bits);
        s.optimize.ga.bits_per_variable = {a, m, a, m, a, m, a, m};
        s.optimize.ga.seed = static_cast<std::uint64_t>(r.integer_or(
            "seed", static_cast<long long>(s.optimize.ga.seed), [](long long v) { return v >= 0; }, "seed >= 0"));
        s.optimize.ga.threads = static_cast<unsigned>(r.integer_or(
            "threads", s.optimize.ga.threads, [](long long v) { return v >= 0 && v <= 256; },
            "0 <= threads <= 256 (0 = all cores)"));
        read_pipeline(r, s);
        r.finish();
    }
    if (const toml::table* t = document_of(config)["surrogate"].as_table()) {
        TableReader r(f, *t, "surrogate", problems);
        s.optimize.surrogate.pool_size = static_cast<std::size_t>(r.integer_or(
            "pool_size", static_cast<long long>(s.optimize.surrogate.pool_size),
            [](long long v) { return v >= 1 && v <= 100000; }, "1 <= pool_size <= 100000"));
        s.optimize.surrogate.exact_per_generation = static_cast<std::size_t>(r.integer_or(
            "exact_per_generation", static_cast<long long>(s.optimize.surrogate.exact_per_generation),
            [](long long v) { return v >= 1; }, "exact_per_generation >= 1"));
        s.optimize.surrogate.infill =
            r.string_or("infill", s.optimize.surrogate.infill == opt::Infill::mean ? "mean" : "lower_confidence_bound",
                        {"mean", "lower_confidence_bound"}) == "mean"
                ? opt::Infill::mean
                : opt::Infill::lower_confidence_bound;
        s.optimize.surrogate.kappa = r.number_or(
            "kappa", s.optimize.surrogate.kappa, [](double v) { return v >= 0 && v <= 10; }, "0 <= kappa <= 10");
        s.optimize.surrogate.refit_period = static_cast<std::size_t>(r.integer_or(
            "refit_period", static_cast<long long>(s.optimize.surrogate.refit_period),
            [](long long v) { return v >= 1; }, "refit_period >= 1"));
        s.optimize.surrogate.initial_design_size = static_cast<std::size_t>(r.integer_or(
            "initial_design", static_cast<long long>(s.optimize.surrogate.initial_design_size),
            [](long long v) { return v >= 4; }, "initial_design >= 4"));
        s.optimize.surrogate.kriging.max_points = static_cast<std::size_t>(r.integer_or(
            "training_cap", static_cast<long long>(s.optimize.surrogate.kriging.max_points),
            [](long long v) { return v >= 10 && v <= 5000; }, "10 <= training_cap <= 5000"));
        s.optimize.surrogate.kriging.correlation =
            r.string_or(
                "correlation",
                s.optimize.surrogate.kriging.correlation == opt::Correlation::gaussian ? "gaussian" : "matern52",
                {"matern52", "gaussian"}) == "gaussian"
                ? opt::Correlation::gaussian
                : opt::Correlation::matern52;
        s.optimize.surrogate.kriging.log_transform =
            r.boolean_or("log_transform", s.optimize.surrogate.kriging.log_transform);
        r.finish();
    }
    if (const toml::table* t = document_of(config)["polish"].as_table()) {
        TableReader r(f, *t, "polish", problems);
        const std::string a = r.string_or("algorithm", opt::to_string(s.optimize.polish_options.algorithm),
                                          {"bobyqa", "sbplx", "nelder_mead"});
        s.optimize.polish_options.algorithm = a == "bobyqa"  ? opt::LocalAlgorithm::bobyqa
                                              : a == "sbplx" ? opt::LocalAlgorithm::sbplx
                                                             : opt::LocalAlgorithm::nelder_mead;
        s.optimize.polish_options.max_evaluations = static_cast<std::size_t>(r.integer_or(
            "max_evaluations", static_cast<long long>(s.optimize.polish_options.max_evaluations),
            [](long long v) { return v >= 2 && v <= 1000000; }, "2 <= max_evaluations <= 1e6"));
        s.optimize.polish_options.initial_step = r.number_or(
            "initial_step", s.optimize.polish_options.initial_step, [](double v) { return v > 0 && v <= 0.5; },
            "0 < initial_step <= 0.5 (scaled units)");
        r.finish();
    }
    if (const toml::table* t = document_of(config)["robust"].as_table()) {
        TableReader r(f, *t, "robust", problems);
        design::RobustSettings rs;
        rs.samples = static_cast<std::size_t>(r.integer_or(
            "samples", static_cast<long long>(rs.samples), [](long long v) { return v >= 2 && v <= 10000; },
            "2 <= samples <= 10000"));
        rs.k = r.number_or(
            "k", rs.k, [](double v) { return v >= 0 && v <= 10; }, "0 <= k <= 10");
        rs.seed = static_cast<std::uint64_t>(r.integer_or(
            "seed", static_cast<long long>(rs.seed), [](long long v) { return v >= 0; }, "seed >= 0"));
        rs.tolerance.mag_tol_um = r.number_or(
            "tol_mag_um", rs.tolerance.mag_tol_um, [](double v) { return v > 0; }, "tolerance > 0 um");
        rs.tolerance.roll_tol_deg = r.number_or(
            "tol_roll_deg", rs.tolerance.roll_tol_deg, [](double v) { return v > 0; }, "tolerance > 0 deg");
        rs.tolerance.within = r.number_or(
            "within", rs.tolerance.within, [](double v) { return v > 0 && v < 1; }, "0 < within < 1");
        r.finish();
        backstop(f, problems, [&] { rs.validate("[robust]"); });
        r.check(s.objective == design::GearObjective::peak_to_peak, "optimizer.objective", "\"harmonics\"",
                "the rule: the robust objective is built on the peak-to-peak");
        s.robust = rs;
    }
    // Cross-checks of several sections: thrown, or recorded with the other problems of the file.
    auto check = [&](bool ok, const std::string& key, auto value, const std::string& rule) {
        if (!ok) report(problems, violation(f, key, value, rule));
    };
    if (document_of(config)["load_range"].as_table() && !s.load_range)
        report(problems, f + ": [load_range] is read only with [optimizer] objective = \"load_range\"");
    check(!(s.load_range && s.robust), "optimizer.objective", "\"load_range\"",
          "the rule: the load-range and the robust objectives cannot be combined (remove [robust])");
    s.optimize.pipeline.bobyqa = s.optimize.polish_options;
    s.optimize.pipeline.seed = s.optimize.ga.seed;
    s.optimize.pipeline.threads = s.optimize.ga.threads;
    check(s.optimize.surrogate.exact_per_generation <= s.optimize.ga.n_pop - 1, "surrogate.exact_per_generation",
          s.optimize.surrogate.exact_per_generation,
          "the rule: at most population − 1 = " + std::to_string(s.optimize.ga.n_pop - 1));
    check(s.optimize.surrogate.pool_size >= s.optimize.surrogate.exact_per_generation, "surrogate.pool_size",
          s.optimize.surrogate.pool_size, "the rule: pool_size >= exact_per_generation");
    check(s.optimize.surrogate.initial_design_size >= s.optimize.ga.n_pop, "surrogate.initial_design",
          s.optimize.surrogate.initial_design_size, "the rule: initial_design >= population");
    backstop(f, problems, [&] { s.optimize.ga.validate(8); });
    backstop(f, problems, [&] { s.optimize.surrogate.validate(8, s.optimize.ga); });
    backstop(f, problems, [&] { s.optimize.polish_options.validate(); });
    backstop(f, problems, [&] { s.optimize.pipeline.validate(8); });
    return s;
}

namespace {
/// One relief's KEY_magnitude_um / KEY_length_mm: a number (fixed) or [lo, hi] (a range).
void read_relief_range(TableReader& r, const std::string& relief, design::ReliefRangeSettings& s) {
    s.allowed = r.boolean_or(relief, s.allowed);
    for (const bool magnitude : {true, false}) {
        const std::string key = relief + (magnitude ? "_magnitude_um" : "_length_mm");
        auto& range = magnitude ? s.magnitude_um : s.length_mm;
        auto& fixed = magnitude ? s.fixed_magnitude_um : s.fixed_length_mm;
        if (r.holds_array(key)) {
            const auto a = r.optional_number_array(
                key, [](double v) { return v >= 0; }, "every value >= 0");
            if (!a) continue;
            if (a->size() != 2 || !((*a)[0] < (*a)[1]))
                r.problem(violation(r.file(), r.key_path(key), a->size() == 2 ? (*a)[1] : double(a->size()),
                                    "the rule: [lo, hi] with lo < hi (or one number: a fixed value)"));
            else
                range = std::array<double, 2>{(*a)[0], (*a)[1]};
        } else {
            fixed = r.optional_number(
                key, [](double v) { return v >= 0; }, "a value >= 0 (or [lo, hi])");
        }
    }
}
}  // namespace

design::DesignSpaceSettings read_design_space(const CaseConfig& config, Problems* problems) {
    design::DesignSpaceSettings s;
    const toml::table* t = document_of(config)["design_space"].as_table();
    if (!t) return s;
    TableReader r(config.path, *t, "design_space", problems);
    s.manufacturing_limits = r.boolean_or("manufacturing_limits", s.manufacturing_limits);
    s.min_length_mm = r.optional_number(
        "min_length_mm", [](double v) { return v >= 0; }, "min_length_mm >= 0");
    s.max_slope_um_per_mm = r.number_or(
        "max_slope_um_per_mm", s.max_slope_um_per_mm, [](double v) { return v > 0; }, "max_slope_um_per_mm > 0");
    s.magnitude_resolution_um = r.number_or(
        "magnitude_resolution_um", s.magnitude_resolution_um, [](double v) { return v >= 0 && v <= 10; },
        "0 <= magnitude_resolution_um <= 10");
    const char* gears[2] = {"pinion", "gear"};
    for (std::size_t g = 0; g < 2; ++g)
        if (auto sub = r.optional_table(gears[g])) {
            read_relief_range(*sub, "tip", s.reliefs[2 * g]);
            read_relief_range(*sub, "root", s.reliefs[2 * g + 1]);
            sub->finish();
        }
    r.finish();
    collect(problems, [&] { s.validate(config.path); });
    return s;
}

design::GearOptimizeOptions read_gear_optimize_options(const CaseConfig& config) {
    const OptimizeSettings s = read_optimize_settings(config);
    design::GearOptimizeOptions g;
    g.optimize = s.optimize;
    g.objective = s.objective, g.shape = s.shape, g.max_magnitude_um = s.max_magnitude_um;
    g.robust = s.robust, g.load_range = s.load_range;
    g.torque_Nmm = config.pair.torque_Nmm;
    g.design_space = read_design_space(config, nullptr);
    g.roll_angle_bits = s.optimize.ga.bits_per_variable[0];
    g.magnitude_bits = s.optimize.ga.bits_per_variable[1];
    return g;
}

}  // namespace gearopt::io
