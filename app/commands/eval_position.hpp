// `riftlab eval position`: position from the IMU alone (paper sec. 8, Fig. 11) on simulated logs, double integration
// against the seated kinematic (torso) model (tracker/eval/position_eval.hpp); app/cli/cmd_eval_position.cpp declares
// the options.
#pragma once

#include <string>
#include <vector>

#include "app/common/run_identity.hpp"

namespace riftlab::app {

struct EvalPositionOptions {
    std::vector<std::string> files;
    bool json = false;
    bool no_files = false;
    std::string out = "eval-position";
    std::string config_path;        // --config FILE: fusion.*, mag_calibration.*, torso.*, neck.* (empty: defaults)
    std::vector<std::string> sets;  // --set KEY=VALUE on top; other keys are errors
    bool force = false;             // replace the files of an existing, non-empty --out folder
    RunIdentity identity;           // for the provenance in the JSON
};

// Prints the table (or JSON) on stdout and writes the CSV/PNG files, errors on stderr; returns the exit code.
int runEvalPosition(const EvalPositionOptions& o);

}  // namespace riftlab::app
