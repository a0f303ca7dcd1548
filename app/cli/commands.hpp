// The riftlab subcommands. Each lives in its own cmd_*.cpp and registers itself on the CLI11 app; main.cpp runs the
// one the user named (demo by default). Exit codes: 0 success, 1 runtime failure, 2 usage error.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <string>

#include "app/common/exit_codes.hpp"
#include "app/common/run_identity.hpp"

namespace riftlab::app {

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
// A seed: a whole number 0 to 2^64 - 1, written in decimal digits (CLI11 would wrap "-1" to 2^64 - 1 and take
// "1e3" or "0x10" as other numbers than meant): exit 2 naming the range.
inline CLI::Validator seedNumber() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            static const std::string kMax = "18446744073709551615";
            const std::size_t first = text.find_first_not_of('0');
            const std::string digits = first == std::string::npos ? "0" : text.substr(first);
            const bool ok = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos &&
                            (digits.size() < kMax.size() || (digits.size() == kMax.size() && digits <= kMax));
            if (!ok) return "'" + text.substr(0, 40) + "' is not a seed (a whole number 0 to " + kMax + ")";
            return std::string();
        },
        "SEED");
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
