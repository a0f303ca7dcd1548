// The riftlab subcommands. Each lives in its own cmd_*.cpp and registers itself on the CLI11 app; main.cpp runs the
// one the user named (demo by default). Exit codes: 0 success, 1 runtime failure, 2 usage error.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

#include "app/run_identity.hpp"

namespace riftlab::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// Numeric option checks that refuse NaN and infinity too (CLI11's PositiveNumber lets "nan" through): exit 2.
// Ranges are inclusive; `what` names the allowed set in the message.
inline CLI::Validator finiteNumber(double lo = -1e300, double hi = 1e300, bool lo_open = false,
                                   const std::string& what = "a finite number") {
    return CLI::Validator(
        [lo, hi, lo_open, what](std::string& text) -> std::string {
            double x = 0.0;
            if (!CLI::detail::lexical_cast(text, x) || !std::isfinite(x))
                return "'" + text + "' is not a finite number";
            if (x < lo || x > hi || (lo_open && x == lo)) return "'" + text + "' is not " + what;
            return std::string();
        },
        "FINITE");
}
inline CLI::Validator finitePositive() { return finiteNumber(0.0, 1e300, true, "a positive number"); }
inline CLI::Validator finiteNonNegative() { return finiteNumber(0.0, 1e300, false, "zero or a positive number"); }

struct CommandContext {
    int exit_code = kExitOk;
    // Parse the command line only: every check of the options runs, no command (the option-parser fuzz target).
    bool parse_only = false;
    RunIdentity identity;  // version and command line, for the eval commands' provenance (main() fills it)
};

void addDemoCommand(CLI::App& app, CommandContext& ctx);
void addRenderCommand(CLI::App& app, CommandContext& ctx);
void addRecordCommand(CLI::App& app, CommandContext& ctx);
void addSimCommand(CLI::App& app, CommandContext& ctx);
void addInfoCommand(CLI::App& app, CommandContext& ctx);
void addCalibrateCommand(CLI::App& app, CommandContext& ctx);
void addRecoverCommand(CLI::App& app, CommandContext& ctx);  // riftlab recover NAME.partial (issue 27)
// `riftlab eval orientation|prediction|position|stability`
void addEvalOrientationCommand(CLI::App& eval, CommandContext& ctx);
void addEvalPredictionCommand(CLI::App& eval, CommandContext& ctx);
void addEvalPositionCommand(CLI::App& eval, CommandContext& ctx);
void addEvalStabilityCommand(CLI::App& eval, CommandContext& ctx);

}  // namespace riftlab::app
