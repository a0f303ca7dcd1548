#include "app/commands.hpp"

#include <iostream>

namespace riftlab::app {

void addRecordCommand(CLI::App& app, CommandContext& ctx) {
    CLI::App* sub = app.add_subcommand("record", "(record: being built)");
    sub->callback([&ctx] {
        std::cerr << "riftlab record: not built yet\n";
        ctx.exit_code = kExitFailure;
    });
}

}  // namespace riftlab::app
