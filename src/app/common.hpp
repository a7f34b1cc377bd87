// Steps the subcommands take the same way: open the output folder, print the geometry's warnings, build the mesh model
// (FE compliance of both gears, or its cached copy) with a progress line on stderr, plot a K-chart.
#pragma once

#include <gearopt/contact/ltca.hpp>
#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/relief.hpp>
#include <gearopt/io/geometry_report.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/plot.hpp>

#include "interrupt.hpp"

#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gearopt::app {

/// The command line as typed (set by main), shell-quoted where needed: the first fact of every report.html.
inline std::string& command_line() {
    static std::string line;
    return line;
}

inline void print_warnings(const PairGeometry& g) {
    for (const auto& w : g.warnings) std::cerr << "gearopt: warning: " << w << "\n";
}

/// The run's output folder (--out, or a new default one), checked before any computation; its staging
/// folder is removed if SIGINT, SIGTERM or SIGHUP arrives before the run commits it.
inline io::OutputDir open_output(const std::optional<std::string>& out, const std::string& command) {
    // Registered before the staging folder exists: a signal between its creation and a later registration
    // would leave it behind.
    return io::OutputDir::create(out, command, "gearopt-out",
                                 [](const std::filesystem::path& staging) { remove_on_interrupt(staging); });
}

/// `command`: the subcommand's name in the progress line; `note`: what follows "(FE)" in it; `config`: the case
/// file, named when the FE build is refused for want of memory (before it starts). A build of more than 1 GB or
/// 10 s is announced with its estimate.
inline contact::MeshModelBuild build_model(std::string_view command, const PairGeometry& g,
                                           const contact::EvaluatorSettings& settings, const std::string& config,
                                           std::string_view note = "...") {
    const contact::FeBuildPlan plan = contact::plan_fe_build(g, settings);
    contact::check_fe_build(plan, g, settings, config);
    std::cerr << "gearopt " << command << ": flank compliance of both gears (FE)" << note << "\n";
    if (plan.worth_telling()) {
        char b[300];
        std::snprintf(b, sizeof b,
                      "gearopt %.*s: FE build of %d + %d DOF (pinion, gear)%s: about %.2g GB of the %.3g GB available "
                      "and %.0f s of CPU\n",
                      static_cast<int>(command.size()), command.data(), plan.pinion.cached ? 0 : plan.pinion.dofs,
                      plan.gear.cached ? 0 : plan.gear.dofs, plan.together() ? "" : " one after the other",
                      plan.bytes() / 1e9, plan.available_bytes / 1e9, plan.cpu_seconds);
        std::cerr << b;
    }
    return contact::build_mesh_model(g, settings);
}

/// The K-chart plot of io/ (shared with `gearopt optimize`).
using io::kchart_plot;

}  // namespace gearopt::app
