#include "app/commands.hpp"

#include <iostream>

namespace riftlab::app {

void addEvalOrientationCommand(CLI::App& eval, CommandContext& ctx) {
    CLI::App* sub = eval.add_subcommand("orientation", "(orientation evaluation: being built)");
    sub->callback([&ctx] {
        std::cerr << "riftlab eval orientation: not built yet\n";
        ctx.exit_code = kExitFailure;
    });
}

}  // namespace riftlab::app
