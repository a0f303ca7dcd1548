// `riftlab eval orientation`: the Fusion filter over logs with ground truth, scored with the BROAD metric
// (tracker/eval/orientation_eval.hpp); app/cli/cmd_eval_orientation.cpp declares the options.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/common/run_identity.hpp"

namespace riftlab::app {

struct EvalOrientationOptions {
    std::vector<std::string> files;
    std::string mag = "on";
    std::string correction;  // empty: from --mag
    bool json = false;
    bool quiet = false;
    std::string config_path;        // filter parameters from a config file (default: built-in defaults)
    std::vector<std::string> sets;  // KEY=VALUE on top
    // s: each log cut to start this long before its first movement sample, time re-zeroed
    // (tracker/log/log_cut.hpp); none: whole logs
    std::optional<double> start_before_movement_s;
    double skip_start_s = 0.0;  // s, movement samples this long after each log's first are not scored (start-up)
    std::string out;            // folder for the per-file error plots and results.json; empty: no files
    bool force = false;         // --force: replace the files of an existing, non-empty --out folder
    RunIdentity identity;       // for the provenance in the JSON
};

// Prints the table (or JSON) on stdout, errors on stderr; returns the exit code. With out: per file
// orientation_error_NAME.png, the absolute and the displayed error over time (tracker/eval/orientation_eval.hpp,
// OrientationSeries), and results.json (what --json prints: figures and provenance); an existing, non-empty out is an
// error unless force. The display runs with the config's display.* parameters, which --set may then name too.
int runEvalOrientation(const EvalOrientationOptions& o);

}  // namespace riftlab::app
