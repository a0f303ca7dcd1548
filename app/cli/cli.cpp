// The riftlab command line (app/cli/cli.hpp).
#include "app/cli/cli.hpp"

#include <algorithm>
#include <exception>

namespace riftlab::app {

namespace {

// `riftlab` and `riftlab --headless ...` run the demo: insert the subcommand when none is named.
std::vector<std::string> withDefaultCommand(std::vector<std::string> args) {
    const bool first_is_flag = !args.empty() && !args[0].empty() && args[0][0] == '-';
    const bool asks_top_level = !args.empty() && (args[0] == "-h" || args[0] == "--help" || args[0] == "--version");
    if (args.empty() || (first_is_flag && !asks_top_level)) args.insert(args.begin(), "demo");
    return args;
}

// The first words of args name a command and its subcommands; a word that names none where one is expected is an
// error naming that word (CLI11 itself says only "A subcommand is required"). Returns the message, or "".
std::string unknownSubcommand(const std::vector<std::string>& args, const CLI::App& app) {
    const CLI::App* level = &app;
    std::string path = "riftlab";
    for (const std::string& word : args) {
        if (word.empty() || word[0] == '-') break;
        const auto subs = level->get_subcommands([](const CLI::App*) { return true; });
        if (subs.empty()) break;  // a leaf command: the rest are its arguments
        const CLI::App* next = nullptr;
        std::string names;
        for (const CLI::App* sub : subs) {
            if (sub->check_name(word)) next = sub;
            names += (names.empty() ? "" : ", ") + sub->get_name();
        }
        if (!next) return path + ": unknown subcommand '" + word + "' (use one of: " + names + "; see --help)";
        level = next;
        path += " " + next->get_name();
    }
    return "";
}

}  // namespace

void buildCli(CLI::App& app, CommandContext& ctx) {
    app.require_subcommand(1, 1);
    addDemoCommand(app, ctx);
    addRenderCommand(app, ctx);
    addRecordCommand(app, ctx);
    addSimCommand(app, ctx);
    addInfoCommand(app, ctx);
    addCalibrateCommand(app, ctx);
    addRecoverCommand(app, ctx);
    CLI::App* eval = app.add_subcommand("eval", "Evaluate the tracker on recorded or simulated logs");
    eval->require_subcommand(1, 1);
    addEvalOrientationCommand(*eval, ctx);
    addEvalPredictionCommand(*eval, ctx);
    addEvalPositionCommand(*eval, ctx);
    addEvalStabilityCommand(*eval, ctx);
}

int parseAndRun(CLI::App& app, CommandContext& ctx, std::vector<std::string> args, std::ostream& out,
                std::ostream& err) {
    args = withDefaultCommand(std::move(args));
    if (const std::string unknown = unknownSubcommand(args, app); !unknown.empty()) {
        err << unknown << "\n";
        return kExitUsage;
    }
    std::reverse(args.begin(), args.end());  // CLI11 takes the vector form in reverse order
    try {
        app.parse(args);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e, out, err);
        return code == 0 ? kExitOk : kExitUsage;
    } catch (const std::exception& e) {
        err << "riftlab: error: " << e.what() << "\n";
        return kExitFailure;
    }
    return ctx.exit_code;
}

}  // namespace riftlab::app
