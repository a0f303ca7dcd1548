#include "app/commands.hpp"

#include <iostream>

namespace riftlab::app {

void addDemoCommand(CLI::App& app, CommandContext& ctx) {
    CLI::App* sub = app.add_subcommand("demo", "(demo: being built)");
    sub->callback([&ctx] {
        std::cerr << "riftlab demo: not built yet\n";
        ctx.exit_code = kExitFailure;
    });
}

}  // namespace riftlab::app
