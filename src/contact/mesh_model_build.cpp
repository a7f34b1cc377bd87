// The mesh model from the FE compliance of both gears, one thread per gear (see contact/ltca.hpp).
#include <gearopt/contact/ltca.hpp>

#include <chrono>
#include <exception>
#include <optional>
#include <string>
#include <thread>

namespace gearopt::contact {

MeshModelBuild build_mesh_model(const PairGeometry& g, const EvaluatorSettings& s) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::optional<std::string> cache = s.use_cache ? std::optional<std::string>(s.cache_dir) : std::nullopt;
    fem::FlankCompliance c1, c2;
    std::exception_ptr error;
    std::thread gear_thread([&] {
        try {
            c2 = fem::compute_flank_compliance(g.gear, s.mesh, s.compliance, cache);
        } catch (...) {
            error = std::current_exception();
        }
    });
    try {
        c1 = fem::compute_flank_compliance(g.pinion, s.mesh, s.compliance, cache);
    } catch (...) {
        gear_thread.join();
        throw;
    }
    gear_thread.join();
    if (error) std::rethrow_exception(error);
    MeshModelBuild out;
    out.compliance_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.compliance_cached = c1.from_cache && c2.from_cache;
    out.model = std::make_shared<const MeshModel>(g, std::move(c1), std::move(c2), s.contact);
    return out;
}

}  // namespace gearopt::contact
