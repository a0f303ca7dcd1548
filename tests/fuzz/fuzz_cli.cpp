// Fuzz harness of the command-line option parser (app/cli: every subcommand and option of the riftlab binary, the
// default command, the unknown-subcommand message, the validators). The input is the argument words, one a line.
// The commands themselves are not run (CommandContext::parse_only), so what is checked is the parse:
// it ends in success, help, or a usage error with a message; never an exception or a crash. Each `--set` value
// found in the words also goes through the config setter, which must give a valid config that loads back, or say why
// and leave the config as it was.
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "app/cli/cli.hpp"
#include "app/config/config.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace riftlab::fuzz {

int fuzzCli(const std::uint8_t* data, std::size_t size) {
    std::vector<std::string> args;
    std::string_view rest(reinterpret_cast<const char*>(data), size);
    while (!rest.empty() && args.size() < 64) {
        const std::size_t end = rest.find('\n');
        args.emplace_back(rest.substr(0, end));
        rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 1);
    }

    CLI::App cli{"riftlab", "riftlab"};
    app::CommandContext ctx;
    ctx.parse_only = true;
    app::buildCli(cli, ctx);
    std::ostringstream out, err;
    const int code = app::parseAndRun(cli, ctx, args, out, err);
    fuzzCheck(code == app::kExitOk || code == app::kExitUsage, "the option parser threw (exit 1 without a command)");
    if (code == app::kExitUsage) fuzzCheck(!err.str().empty(), "a usage error without a message");

    std::vector<std::string> sets;
    for (std::size_t i = 0; i + 1 < args.size(); ++i) {
        if (args[i] == "--set") sets.push_back(args[i + 1]);
    }
    if (!sets.empty()) {
        app::AppConfig config;
        const std::string before = app::serializeConfig(config);
        const auto set = app::applySettings(config, sets);
        if (set) {
            fuzzCheck(app::validateConfig(config).ok(), "--set accepted values that make the config invalid");
            const auto back = app::parseConfig(app::serializeConfig(config), "fuzz-set");
            fuzzCheck(back.ok(), "a config made by --set does not load back");
        } else {
            fuzzCheck(!set.error().message.empty(), "a --set error without a message");
            fuzzCheck(app::serializeConfig(config) == before, "a refused --set changed the config");
        }
    }
    return 0;
}

}  // namespace riftlab::fuzz
