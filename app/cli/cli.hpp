// The riftlab command line: every subcommand and option on one CLI11 app, and the parse that main() runs. Kept out
// of main.cpp so the option-parser fuzz target (tests/fuzz/fuzz_cli.cpp) parses exactly what the binary parses.
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "app/cli/commands.hpp"

namespace riftlab::app {

// Registers every subcommand (demo, render, record, sim, info, calibrate, eval ...) on `app`; their callbacks run
// the command and leave its exit code in ctx.exit_code. --version is main()'s (it needs the build's revision).
void buildCli(CLI::App& app, CommandContext& ctx);

// Parses argv-style words (without the program name) and runs the command they name: demo when none is named or
// the first word is an option other than --help / --version. Returns the exit code: 0, 1 runtime failure, 2 usage
// error (an unknown subcommand is named with the choices). Help and usage messages go to `out` and `err`.
int parseAndRun(CLI::App& app, CommandContext& ctx, std::vector<std::string> args, std::ostream& out,
                std::ostream& err);

}  // namespace riftlab::app
