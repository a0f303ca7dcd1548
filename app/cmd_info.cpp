#include "app/commands.hpp"

#include <iostream>

namespace riftlab::app {

void addInfoCommand(CLI::App& app, CommandContext& ctx) {
    CLI::App* sub = app.add_subcommand("info", "(info: being built)");
    sub->callback([&ctx] {
        std::cerr << "riftlab info: not built yet\n";
        ctx.exit_code = kExitFailure;
    });
}

}  // namespace riftlab::app
