// SIGINT / SIGTERM / SIGHUP for the long-running commands (demo, render, record): the handler only records the signal;
// the command's loop polls interruptSignal(), finishes the current frame or sample, writes what it has (CSV, summary,
// raw file flushed to the same sample), says what was kept and exits 128 + signal (130 for SIGINT, 143 for SIGTERM, 129
// for SIGHUP).
#pragma once

namespace riftlab::app {

void installInterruptHandlers();
int interruptSignal();              // 0 until SIGINT, SIGTERM or SIGHUP arrives
int interruptExitCode();            // 128 + the signal, 0 when none arrived
const char* interruptSignalName();  // "SIGINT", "SIGTERM", "SIGHUP" or ""

}  // namespace riftlab::app
