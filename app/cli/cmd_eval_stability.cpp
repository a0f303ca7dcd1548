// `riftlab eval stability INPUT... [--json] [--out DIR]`: what the wearer sees, judged against the ground truth. Runs
// the tracker as `riftlab demo --replay` does (defaults, or --config / --set) over logs with ground truth or
// simulated heads and reports, per input and pooled, the display orientation's error against the truth (heading
// aligned once at 0.5 s) and the apparent world motion over sliding windows against the display bound of the true
// head speed, plus the limiter's self-check (limiter_ keys); tracker/eval/stability_eval.hpp. PNGs with --out.
#include <memory>

#include "app/cli/commands.hpp"
#include "app/commands/eval_stability.hpp"

namespace riftlab::app {

void addEvalStabilityCommand(CLI::App& evalcmd, CommandContext& ctx) {
    auto o = std::make_shared<EvalStabilityOptions>();
    CLI::App* sub = evalcmd.add_subcommand(
        "stability",
        "What the wearer sees, against the ground truth: the display orientation's error (heading aligned once at "
        "0.5 s) and the apparent world motion (deg/s over sliding windows) against the display bound of the true head "
        "speed, per input and pooled; and the limiter's self-check");
    sub->add_option("inputs", o->inputs,
                    "Logs with ground truth (riftlab sim CSV, BROAD .csv.gz; without it only the limiter_ figures) or "
                    "simulated heads sim:SCENARIO[:SEED] (see `riftlab sim --list`)")
        ->required();
    sub->add_option("--config", o->config_path,
                    "Config file (the one the UI saves): its fusion.*, display.* and mag_calibration.* parameters, "
                    "before --set (default: built-in defaults)")
        ->type_name("FILE");
    sub->add_option("--set", o->sets,
                    "Parameter, KEY=VALUE on top of the config (the fusion.*, display.* and mag_calibration.* keys "
                    "of `riftlab demo --print-config`; repeatable; other keys are errors)");
    sub->add_option("--seconds", o->seconds, "Length of simulated inputs, s")
        ->capture_default_str()
        ->check(finiteNumber(0.0, 3600.0, true, "in (0, 3600] s (the samples are held in memory)"));
    sub->add_option("--start-heading-deg", o->start_heading_deg,
                    "Simulated inputs: the heading faced at the start, deg east of north (default: from the seed)")
        ->check(finiteNumber(-360.0, 360.0, false, "-360 to 360 deg"));
    sub->add_flag("--ideal", o->ideal, "Simulated inputs: ideal sensors (no scale/cross-axis/bias/noise; quantised)");
    sub->add_option("--window-ms", o->window_ms, "Sliding window of the limiter self-check, ms")
        ->capture_default_str()
        ->check(finiteNumber(0.0, 60000.0, true, "in (0, 60000] ms"));
    sub->add_option("--world-window-ms", o->world_window_ms,
                    "Sliding window of the apparent world motion, ms (default: 1000 for ENU optical ground truth, "
                    "i.e. BROAD files, whose truth is noisy; 100 otherwise)")
        ->check(finiteNumber(0.0, 60000.0, true, "in (0, 60000] ms"));
    sub->add_option("--skip-start-s", o->skip_start_s, "Windows ending before this are not scored, s")
        ->capture_default_str()
        ->check(finiteNonNegative());
    sub->add_flag("--json", o->json, "Print one JSON object {files:[...], pooled:{...}}");
    sub->add_option("--out", o->out,
                    "Folder for results.csv and results.json (the figures and their provenance) and one PNG per input: "
                    "the display error and the world motion with the bound over time (without ground truth: the "
                    "limiter's correction with its bound); an existing, non-empty folder is an error without --force");
    sub->add_flag("--force", o->force, "Replace the files of an existing, non-empty --out folder");
    sub->add_flag("--csv", o->csv,
                  "With --out: also stability_NAME.csv, per accepted sample the time, the display orientation "
                  "(world_from_head as frames.csv writes it) and its error");
    sub->add_flag("--quiet", o->quiet, "No progress lines on stderr");
    sub->callback([o, &ctx] {
        if (ctx.parse_only) return;
        o->identity = ctx.identity;
        ctx.exit_code = runEvalStability(*o);
    });
}

}  // namespace riftlab::app
