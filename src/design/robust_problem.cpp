// Robust-design objective with common random numbers (see the header).
#include <gearopt/design/robust_problem.hpp>

#include <gearopt/common/error.hpp>

#include <cmath>

namespace gearopt::design {

void RobustSettings::validate(const std::string& where) const {
    tolerance.validate(where);
    require(samples >= 2 && samples <= 10000, where, "robust.samples", samples, "the rule: 2 <= samples <= 10000");
    require(std::isfinite(k) && k >= 0, where, "robust.k", k, "the rule: k >= 0");
}

RobustReliefProblem::RobustReliefProblem(std::shared_ptr<const design::GearReliefProblem> nominal,
                                         const RobustSettings& settings)
    : nominal_(std::move(nominal)), settings_(settings) {
    settings_.validate("RobustReliefProblem");
    (void)settings_.tolerance.check_against(nominal_->model().geometry(), nominal_->torque(), "RobustReliefProblem",
                                            "tol_mag_um", "tol_roll_deg", "within");
    require(nominal_->objective() == design::GearObjective::peak_to_peak, "RobustReliefProblem", "objective",
            to_string(nominal_->objective()), "the rule: the robust objective is on the STE peak to peak");
    const ReliefParameters sigma = settings_.tolerance.sigmas();
    errors_ = draw_standard_errors(settings_.samples, settings_.seed);
    for (ReliefParameters& e : errors_) e = scaled(e, sigma);
}

std::optional<RobustValue> RobustReliefProblem::statistics(std::span<const double> x) const {
    const ReliefParameters nominal = from_design_vector(nominal_->full(x));
    const PairGeometry& g = nominal_->model().geometry();
    std::vector<double> pp;
    pp.reserve(errors_.size());
    for (const auto& e : errors_) {
        const PerturbedParameters p = perturb(nominal, e, g);
        const std::optional<double> v = nominal_->evaluate_full(to_design_vector(p.relief));
        if (!v) return std::nullopt;
        pp.push_back(*v);
    }
    const double n = static_cast<double>(pp.size());
    RobustValue r;
    for (double v : pp) r.mean_um += v / n;
    double ss = 0;
    for (double v : pp) ss += (v - r.mean_um) * (v - r.mean_um);
    r.std_um = std::sqrt(ss / (n - 1));
    return r;
}

std::optional<double> RobustReliefProblem::evaluate(std::span<const double> x) const {
    const auto s = statistics(x);
    if (!s) return std::nullopt;
    return objective_of(*s);
}

}  // namespace gearopt::design
