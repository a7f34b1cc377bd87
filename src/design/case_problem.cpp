// The case's objective as one problem (see the header).
#include <gearopt/design/case_problem.hpp>

#include <stdexcept>

namespace gearopt::design {

const opt::Problem& CaseProblem::target() const {
    if (robust) return *robust;
    if (load_range) return *load_range;
    return *nominal;
}

std::string CaseProblem::objective_name() const {
    if (robust) return "robust_mean_plus_k_std";
    if (load_range) return "load_range_" + to_string(load_range->settings().statistic);
    return to_string(nominal->objective());
}

std::size_t CaseProblem::ste_per_design() const {
    if (robust) return robust->settings().samples;
    if (load_range) return load_range->torques_Nmm().size();
    return 1;
}

CaseProblem make_case_problem(std::shared_ptr<const contact::MeshModel> model, const CaseObjective& o) {
    if (!model) throw std::logic_error("make_case_problem: null mesh model (a bug in the caller)");
    CaseProblem p;
    if (o.design_space) {
        DesignSpace space = DesignSpace::resolve(model->geometry(), *o.design_space, o.max_magnitude_um);
        p.nominal = std::make_shared<const GearReliefProblem>(std::move(model), o.shape, o.objective, o.torque_Nmm,
                                                              std::move(space));
    } else {
        p.nominal = std::make_shared<const GearReliefProblem>(std::move(model), o.shape, o.objective, o.torque_Nmm,
                                                              o.max_magnitude_um);
    }
    if (o.robust) p.robust = std::make_shared<const RobustReliefProblem>(p.nominal, *o.robust);
    if (o.load_range) p.load_range = std::make_shared<const LoadRangeProblem>(p.nominal, *o.load_range);
    return p;
}

}  // namespace gearopt::design
