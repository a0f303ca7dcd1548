// The riftlab subcommands. Each lives in its own cmd_*.cpp and registers itself on the CLI11 app; main.cpp runs the
// one the user named (demo by default). Exit codes: 0 success, 1 runtime failure, 2 usage error.
#pragma once

#include <CLI/CLI.hpp>

namespace riftlab::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

struct CommandContext {
    int exit_code = kExitOk;
};

void addDemoCommand(CLI::App& app, CommandContext& ctx);
void addRenderCommand(CLI::App& app, CommandContext& ctx);
void addRecordCommand(CLI::App& app, CommandContext& ctx);
void addSimCommand(CLI::App& app, CommandContext& ctx);
void addInfoCommand(CLI::App& app, CommandContext& ctx);
void addCalibrateCommand(CLI::App& app, CommandContext& ctx);
// `riftlab eval orientation|prediction|position`
void addEvalOrientationCommand(CLI::App& eval, CommandContext& ctx);
void addEvalPredictionCommand(CLI::App& eval, CommandContext& ctx);
void addEvalPositionCommand(CLI::App& eval, CommandContext& ctx);

}  // namespace riftlab::app
