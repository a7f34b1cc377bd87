// gearopt command-line entry point: builds the CLI11 app from one registration function per
// subcommand (src/app/cmd_*.cpp) and maps every outcome to one of the documented exit codes:
//   0 success (also --help and --version), 1 usage error (any CLI11 parse error: missing or unknown
//   argument, a value of the wrong type), 2 invalid input (InputError: the config, a result file, an option
//   value or the output folder), 3 numerical failure (NumericalError), 4 internal error (a broken contract,
//   std::logic_error / InternalError, or any other unexpected exception: a bug, reported as such).
// SIGINT, SIGTERM and SIGHUP remove the run's staging folder and end the process by the signal itself
// (interrupt.hpp), which a shell reports as 128 + the signal number.
#include "commands.hpp"
#include "common.hpp"
#include "interrupt.hpp"

#include <gearopt/common/error.hpp>
#include <gearopt/fem/cholmod_factor.hpp>  // use_single_threaded_blas

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <sstream>
#include <string>

namespace {

int report_internal_error(const char* what) {
    std::cerr << "gearopt: internal error: " << what
              << "\ngearopt: this is a bug in gearopt, not a problem of your input; please report it with the "
                 "command line, the case file and this message\n";
    return gearopt::kExitInternalError;
}

/// Runs the parsed subcommand; the exception handlers are the one place that turns errors into exit codes.
int run_parsed(const gearopt::app::CommandList& commands) {
    try {
        for (const auto& c : commands)
            if (c.sub->parsed()) return c.run();
        return gearopt::kExitUsageError;  // unreachable: require_subcommand(1)
    } catch (const gearopt::InputError& e) {
        // Every problem of a file comes in one error, one per line: each line gets the prefix.
        std::istringstream lines(e.what());
        for (std::string line; std::getline(lines, line);) std::cerr << "gearopt: error: " << line << "\n";
        return gearopt::kExitInputError;
    } catch (const gearopt::NumericalError& e) {
        std::cerr << "gearopt: numerical failure: " << e.what() << "\n";
        return gearopt::kExitNumericalError;
    } catch (const std::exception& e) {
        return report_internal_error(e.what());
    } catch (...) {
        return report_internal_error("an exception of unknown type");
    }
}

}  // namespace

int main(int argc, char** argv) {
    gearopt::app::install_interrupt_cleanup();
    gearopt::fem::use_single_threaded_blas();
    CLI::App app{"gearopt " GEAROPT_VERSION
                 " - tip and root relief of spur gears for minimum static transmission error"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("gearopt ") + GEAROPT_VERSION);
    app.footer(
        "Exit codes: 0 success (also --help, --version); 1 usage error (unknown or missing argument, a\n"
        "value of the wrong type); 2 invalid input: the config, a result file, an option value or the\n"
        "output folder (the message names the file, the key, the value and the rule; nothing is written);\n"
        "3 numerical failure; 4 internal error (a bug in gearopt: please report it). SIGINT, SIGTERM and\n"
        "SIGHUP remove the unfinished output and end gearopt by that signal (a shell shows 128 + N: 130,\n"
        "143, 129).\n");
    gearopt::app::CommandList commands;
    gearopt::app::register_all(app, commands);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // CLI11's own codes (106, 109, ...) are not part of gearopt's contract: --help and --version print
        // and succeed, every other parse error is a usage error.
        const int cli_code = app.exit(e);
        return cli_code == 0 ? 0 : gearopt::kExitUsageError;
    }
    std::string& line = gearopt::app::command_line();
    for (int i = 0; i < argc; ++i) {
        const std::string a = i == 0 ? std::string("gearopt") : std::string(argv[i]);
        const bool plain = !a.empty() && a.find_first_not_of(
                                             "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                             "_-./=:,+@%") == std::string::npos;
        std::string quoted = "'";
        for (char ch : a) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
        line += (i ? " " : "") + (plain ? a : quoted + "'");
    }
    const int code = run_parsed(commands);
    gearopt::app::finish_interrupt_cleanup();
    return code;
}
