// `riftlab eval stability`: what the wearer sees, judged against the ground truth (the display error and the
// apparent world motion against the bound of the true head speed), and the limiter's self-check, per input and
// pooled (tracker/eval/stability_eval.hpp); app/cli/cmd_eval_stability.cpp declares the options.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/common/run_identity.hpp"

namespace riftlab::app {

struct EvalStabilityOptions {
    std::vector<std::string> inputs;
    std::string config_path;
    std::vector<std::string> sets;
    double seconds = 60.0;
    std::optional<double> start_heading_deg;
    bool ideal = false;                     // simulated inputs: ideal sensors
    double window_ms = 100.0;               // the limiter self-check's window
    std::optional<double> world_window_ms;  // apparent world motion; unset: 1000 for ENU (optical) truth, else 100
    double skip_start_s = 0.5;
    bool json = false;
    bool quiet = false;
    std::string out;
    bool csv = false;      // with out: also the display per sample (stability_NAME.csv)
    bool force = false;    // --force: replace the files of an existing, non-empty --out folder
    RunIdentity identity;  // for the provenance
};

// Prints the parameters and the table (or one JSON object: per input, pooled, provenance) on stdout and, with out,
// writes results.json (the same object), results.csv (the provenance, then a row per input and the pooled one) and
// the plots; errors on stderr; returns the exit code. The --set keys must be fusion.*, display.* or
// mag_calibration.* (the parameters the tracker's display uses); an existing, non-empty out is an error unless force.
int runEvalStability(const EvalStabilityOptions& o);

}  // namespace riftlab::app
