// `riftlab eval prediction`: the paper's prediction protocol (sec. 7) for every predictor, pooled over the files
// (tracker/eval/prediction_eval.hpp); app/cli/cmd_eval_prediction.cpp declares the options.
#pragma once

#include <string>
#include <vector>

#include "app/common/run_identity.hpp"

namespace riftlab::app {

struct EvalPredictionOptions {
    std::vector<std::string> files;
    std::vector<double> horizons_ms{20, 40, 60, 100};
    std::vector<std::string> predictors{"none", "velocity", "acceleration", "adaptive"};
    bool json = false;
    bool movement_only = false;
    bool no_files = false;
    std::string out = "eval-prediction";
    double plot_window_s = 3.0;
    double skip_start_s = 0.5;
    double rest_speed_rad_s = 0.05;
    std::vector<std::string> sets;
    std::string config_path;  // --config FILE (the file the UI saves); empty: the defaults
    bool force = false;       // --force: replace the files of an existing, non-empty --out folder
    RunIdentity identity;     // for the provenance
};

// Prints the parameters and the table (or one JSON object: provenance, pooled results, per-file results) on stdout
// and writes results.csv, results.json (the same provenance and figures) and the Fig. 9 series and plot, errors on
// stderr; returns the exit code.
int runEvalPrediction(const EvalPredictionOptions& o);

}  // namespace riftlab::app
