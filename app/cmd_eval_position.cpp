#include "app/commands.hpp"

#include <iostream>

namespace riftlab::app {

void addEvalPositionCommand(CLI::App& eval, CommandContext& ctx) {
    CLI::App* sub = eval.add_subcommand("position", "(position evaluation: being built)");
    sub->callback([&ctx] {
        std::cerr << "riftlab eval position: not built yet\n";
        ctx.exit_code = kExitFailure;
    });
}

}  // namespace riftlab::app
