// `riftlab info`: its options; the command is app/commands/info.hpp (runInfo).
#include <memory>

#include "app/cli/commands.hpp"
#include "app/commands/info.hpp"

namespace riftlab::app {

void addInfoCommand(CLI::App& app, CommandContext& ctx) {
    CLI::App* sub = app.add_subcommand("info",
                                       "Print what the DK1 reports (serial, ranges, config, display info, "
                                       "derived optics); --source emulator shows the emulator's answers");
    auto o = std::make_shared<InfoOptions>();
    sub->add_option("--source", o->source, "device (a DK1 over hidapi) or emulator")
        ->check(CLI::IsMember({"device", "emulator"}));
    sub->add_option("--rate", o->rate_hz, "report rate asked for in the open sequence, Hz (1000 or 500)")
        ->check(CLI::IsMember({1000, 500}));
    sub->add_option("--hmd-monitor", o->hmd_monitor, "Say which monitor this name or index is (as riftlab demo does)");
    sub->callback([&ctx, o] {
        if (ctx.parse_only) return;
        ctx.exit_code = runInfo(*o);
    });
}

}  // namespace riftlab::app
