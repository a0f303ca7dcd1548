// `riftlab eval position`: position from the IMU alone (paper sec. 8, Fig. 11) on simulated logs, double integration
// against the seated kinematic (torso) model (tracker/eval/position_eval.hpp); app/cmd_eval_position.cpp declares
// the options.
#pragma once

#include <string>
#include <vector>

namespace riftlab::app {

struct EvalPositionOptions {
    std::vector<std::string> files;
    bool json = false;
    bool no_files = false;
    std::string out = "eval-position";
};

// Prints the table (or JSON) on stdout and writes the CSV/PNG files, errors on stderr; returns the exit code.
int runEvalPosition(const EvalPositionOptions& o);

}  // namespace riftlab::app
