// Registration of the subcommands. Each src/app/cmd_NAME.cpp defines register_NAME, which adds its
// options to the app and returns the function that runs it. The CLI is the only code that sees argv.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <vector>

namespace gearopt::app {

struct Command {
    CLI::App* sub;
    std::function<int()> run;
};
using CommandList = std::vector<Command>;

Command register_geometry(CLI::App& app);
Command register_ste(CLI::App& app);
Command register_optimize(CLI::App& app);
Command register_dynamics(CLI::App& app);
Command register_reliability(CLI::App& app);
Command register_bench(CLI::App& app);
Command register_harris(CLI::App& app);

inline void register_all(CLI::App& app, CommandList& list) {
    list.push_back(register_geometry(app));
    list.push_back(register_ste(app));
    list.push_back(register_optimize(app));
    list.push_back(register_dynamics(app));
    list.push_back(register_reliability(app));
    list.push_back(register_bench(app));
    list.push_back(register_harris(app));
}

}  // namespace gearopt::app
