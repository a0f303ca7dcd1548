#include "app/commands.hpp"

#include <iostream>

namespace riftlab::app {

void addRenderCommand(CLI::App& app, CommandContext& ctx) {
    CLI::App* sub = app.add_subcommand("render", "(render: being built)");
    sub->callback([&ctx] {
        std::cerr << "riftlab render: not built yet\n";
        ctx.exit_code = kExitFailure;
    });
}

}  // namespace riftlab::app
