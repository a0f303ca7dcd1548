#include "app/commands.hpp"

#include <iostream>

namespace riftlab::app {

void addEvalPredictionCommand(CLI::App& eval, CommandContext& ctx) {
    CLI::App* sub = eval.add_subcommand("prediction", "(prediction evaluation: being built)");
    sub->callback([&ctx] {
        std::cerr << "riftlab eval prediction: not built yet\n";
        ctx.exit_code = kExitFailure;
    });
}

}  // namespace riftlab::app
