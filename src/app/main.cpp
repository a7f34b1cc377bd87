// gearopt command-line entry point: builds the CLI11 app from one registration function per
// subcommand (src/app/cmd_*.cpp) and maps exceptions to exit codes:
//   0 success, 1 usage error, 2 invalid input (InputError), 3 numerical failure (NumericalError), 4 other.
#include "commands.hpp"

#include <gearopt/common/error.hpp>

#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv) {
    CLI::App app{"gearopt " GEAROPT_VERSION
                 " - tip and root relief of spur gears for minimum static transmission error"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("gearopt ") + GEAROPT_VERSION);
    gearopt::app::CommandList commands;
    gearopt::app::register_all(app, commands);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        for (auto& c : commands)
            if (c.sub->parsed()) return c.run();
    } catch (const gearopt::InputError& e) {
        std::cerr << "gearopt: error: " << e.what() << "\n";
        return gearopt::kExitInputError;
    } catch (const gearopt::NumericalError& e) {
        std::cerr << "gearopt: numerical failure: " << e.what() << "\n";
        return gearopt::kExitNumericalError;
    } catch (const std::exception& e) {
        std::cerr << "gearopt: failure: " << e.what() << "\n";
        return 4;
    }
    return 1;
}
