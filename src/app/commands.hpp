// Registration of the subcommands. Each src/app/cmd_NAME.cpp defines register_NAME, which adds its
// options to the app and returns the function that runs it. The CLI is the only code that sees argv.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace gearopt::app {

struct Command {
    CLI::App* sub;
    std::function<int()> run;
};
using CommandList = std::vector<Command>;

/// The --out option every subcommand has (one text, one check: an empty value is a usage error).
inline void add_out_option(CLI::App* sub, std::optional<std::string>& out) {
    sub->add_option("--out", out,
                    "output folder, new or empty (a trailing slash is fine); default: a new folder "
                    "./gearopt-out/COMMAND-YYYYMMDD-HHMMSS-PID. The run writes into DIR.partial-PID beside it and "
                    "renames that to DIR when it succeeded: a failed or interrupted run leaves nothing behind")
        ->type_name("DIR")
        ->check(CLI::Validator(
            [](std::string& v) { return v.empty() ? std::string("an empty value names no folder") : std::string(); },
            "non-empty"));
}

Command register_geometry(CLI::App& app);
Command register_ste(CLI::App& app);
Command register_optimize(CLI::App& app);
Command register_dynamics(CLI::App& app);
Command register_reliability(CLI::App& app);
Command register_bench(CLI::App& app);
Command register_harris(CLI::App& app);
Command register_merge(CLI::App& app);

inline void register_all(CLI::App& app, CommandList& list) {
    list.push_back(register_geometry(app));
    list.push_back(register_ste(app));
    list.push_back(register_optimize(app));
    list.push_back(register_dynamics(app));
    list.push_back(register_reliability(app));
    list.push_back(register_bench(app));
    list.push_back(register_harris(app));
    list.push_back(register_merge(app));
}

}  // namespace gearopt::app
