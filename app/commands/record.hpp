// `riftlab record`: DK1 samples to a riftlab log (streaming ImuLogWriter), with --raw the raw input reports too;
// app/cli/cmd_record.cpp declares the options.
#pragma once

#include <string>

namespace riftlab::app {

struct RecordOptions {
    double seconds = 10.0;
    // A take longer than this is written as parts of at most this long (OUT.001.csv, ...), each a log the reader
    // takes; at most 3600 s (a log of the longest lines stays under the reader's 2 GiB).
    double part_seconds = 3600.0;
    std::string out;
    bool raw = false;
    std::string raw_out;
    std::string source = "device";
};

// Records (or replays raw:FILE through the decoder), messages on stderr, the summary on stdout; returns the exit code
// (interruptExitCode() after SIGINT/SIGTERM, with what was recorded kept).
int runRecord(const RecordOptions& o);

}  // namespace riftlab::app
