// `riftlab record`: DK1 samples to a riftlab log (streaming ImuLogWriter), with --raw the raw input reports too;
// app/cli/cmd_record.cpp declares the options.
#pragma once

#include <string>

namespace riftlab::app {

struct RecordOptions {
    double seconds = 10.0;
    std::string out;
    bool raw = false;
    std::string raw_out;
    std::string source = "device";
};

// Records (or replays raw:FILE through the decoder), messages on stderr, the summary on stdout; returns the exit code
// (interruptExitCode() after SIGINT/SIGTERM, with what was recorded kept).
int runRecord(const RecordOptions& o);

}  // namespace riftlab::app
