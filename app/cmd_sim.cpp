#include "app/commands.hpp"

#include <iostream>

namespace riftlab::app {

void addSimCommand(CLI::App& app, CommandContext& ctx) {
    CLI::App* sub = app.add_subcommand("sim", "(sim: being built)");
    sub->callback([&ctx] {
        std::cerr << "riftlab sim: not built yet\n";
        ctx.exit_code = kExitFailure;
    });
}

}  // namespace riftlab::app
