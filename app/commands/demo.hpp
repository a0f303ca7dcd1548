// `riftlab demo`: --print-config / --save-config, else the demo (app/demo/demo_session.hpp: open, step until done,
// finish); app/cli/cmd_demo.cpp declares the options.
#pragma once

#include "app/demo/demo_session.hpp"

namespace riftlab::app {

// The exit code: kExitOk, kExitUsage (a bad option, config file or --set value), kExitFailure, or interruptExitCode()
// after SIGINT / SIGTERM (what was done kept).
int runDemo(const demo::DemoOptions& options);

}  // namespace riftlab::app
