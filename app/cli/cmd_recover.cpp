// `riftlab recover NAME.partial`: its options; the command is app/commands/recover.hpp (runRecover).
#include <memory>

#include "app/cli/commands.hpp"
#include "app/commands/recover.hpp"

namespace riftlab::app {

void addRecoverCommand(CLI::App& app, CommandContext& ctx) {
    auto o = std::make_shared<RecoverOptions>();
    CLI::App* sub = app.add_subcommand(
        "recover", "Make a log of a NAME.partial that a killed record or sim left (written to NAME, or --out)");
    sub->add_option("partial", o->partial, "The NAME.partial (or NAME.partial.N) file")->required();
    sub->add_option("--out", o->out, "Where the log goes (default: NAME; an existing file is not replaced)");
    sub->callback([o, &ctx] {
        if (ctx.parse_only) return;
        ctx.exit_code = runRecover(*o);
    });
}

}  // namespace riftlab::app
