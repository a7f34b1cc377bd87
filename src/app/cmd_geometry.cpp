#include "commands.hpp"
namespace gearopt::app {
Command register_geometry(CLI::App& app) {
    auto* sub = app.add_subcommand("geometry", "Gear geometry calculation sheet");
    return {sub, [] { return 0; }};
}
}  // namespace gearopt::app
