#include "app/commands.hpp"

#include <iostream>

namespace riftlab::app {

void addCalibrateCommand(CLI::App& app, CommandContext& ctx) {
    CLI::App* sub = app.add_subcommand("calibrate", "(calibrate: being built)");
    sub->callback([&ctx] {
        std::cerr << "riftlab calibrate: not built yet\n";
        ctx.exit_code = kExitFailure;
    });
}

}  // namespace riftlab::app
