// `riftlab eval prediction FILE...`: the paper's prediction protocol (sec. 7) for every predictor, pooled over the
// files; writes a results CSV, the Fig. 9 error series (3 s) and its PNG plot.
#include <memory>

#include "app/cli/commands.hpp"
#include "app/commands/eval_prediction.hpp"

namespace riftlab::app {

void addEvalPredictionCommand(CLI::App& evalcmd, CommandContext& ctx) {
    auto o = std::make_shared<EvalPredictionOptions>();
    CLI::App* sub = evalcmd.add_subcommand(
        "prediction", "Prediction error (paper sec. 7: predict, then compare with the filter's own later estimate)");
    sub->add_option("files", o->files, "IMU logs (riftlab CSV, BROAD .csv.gz, simulated)")->required();
    sub->add_option("--horizon-ms", o->horizons_ms, "Prediction intervals, ms")->delimiter(',')->capture_default_str();
    sub->add_option("--predictors", o->predictors, "Predictors: none, velocity, acceleration, adaptive")
        ->delimiter(',')
        ->capture_default_str();
    sub->add_flag("--json", o->json, "Print one JSON object instead of the table");
    sub->add_flag("--movement-only", o->movement_only, "Score only samples flagged as movement (BROAD)");
    sub->add_option("--out", o->out, "Folder for results.csv, the Fig. 9 series (CSV) and plot (PNG)")
        ->capture_default_str();
    sub->add_flag("--no-files", o->no_files, "Write no CSV/PNG files");
    sub->add_option("--plot-window-s", o->plot_window_s, "Length of the Fig. 9 window, s")
        ->capture_default_str()
        ->check(finiteNumber(0.0, 3600.0, true, "in (0, 3600] s"));
    sub->add_option("--skip-start-s", o->skip_start_s, "Leave the first seconds (filter start-up) unscored")
        ->capture_default_str()
        ->check(finiteNonNegative());
    sub->add_option("--rest-speed", o->rest_speed_rad_s, "Still below this |omega| (rest jitter), rad/s")
        ->capture_default_str()
        ->check(finitePositive());
    sub->add_option("--set", o->sets,
                    "Parameter, KEY=VALUE (the prediction.* and fusion.* keys of `riftlab demo --print-config`; "
                    "repeatable; other keys are errors)");
    sub->add_option("--config", o->config_path,
                    "Config file (the one the UI saves): its prediction.* and fusion.* parameters, before --set")
        ->type_name("FILE");
    sub->add_flag("--force", o->force, "Replace the files of an existing, non-empty --out folder");
    sub->callback([o, &ctx] {
        if (ctx.parse_only) return;
        o->identity = ctx.identity;
        ctx.exit_code = runEvalPrediction(*o);
    });
}

}  // namespace riftlab::app
