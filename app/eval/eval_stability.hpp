// `riftlab eval stability`: what the wearer sees of the drift corrections, per input and pooled
// (tracker/eval/stability_eval.hpp); app/cmd_eval_stability.cpp declares the options.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace riftlab::app {

struct EvalStabilityOptions {
    std::vector<std::string> inputs;
    std::string config_path;
    std::vector<std::string> sets;
    double seconds = 60.0;
    std::optional<double> start_heading_deg;
    double window_ms = 100.0;
    double skip_start_s = 0.5;
    bool json = false;
    bool quiet = false;
    std::string out;
};

// Prints the table (or JSON) on stdout and writes the plots, errors on stderr; returns the exit code.
int runEvalStability(const EvalStabilityOptions& o);

}  // namespace riftlab::app
