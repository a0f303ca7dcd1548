// `riftlab eval stability INPUT... [--json] [--out DIR]`: what the wearer sees of the drift corrections. Runs the
// tracker as the demo does (defaults, or --config / --set) over logs or simulated heads and reports, per input and
// pooled, the rotation applied to the display orientation beyond the gyro integration in deg/s over sliding 100 ms
// windows after the first 0.5 s (tracker/eval/stability_eval.hpp), and plots it with the bound.
#include <memory>

#include "app/commands.hpp"
#include "app/eval/eval_stability.hpp"

namespace riftlab::app {

void addEvalStabilityCommand(CLI::App& evalcmd, CommandContext& ctx) {
    auto o = std::make_shared<EvalStabilityOptions>();
    CLI::App* sub = evalcmd.add_subcommand(
        "stability",
        "What the wearer sees of the drift corrections: the rotation applied to the display orientation beyond the "
        "gyro integration (deg/s over sliding windows), per input and pooled, against the bound");
    sub->add_option(
           "inputs", o->inputs,
           "Logs (riftlab CSV, BROAD .csv.gz) or simulated heads sim:SCENARIO[:SEED] (see `riftlab sim --list`)")
        ->required();
    sub->add_option("--config", o->config_path, "Config file to run the tracker with (default: built-in defaults)");
    sub->add_option("--set", o->sets, "KEY=VALUE on top of the config (repeatable)");
    sub->add_option("--seconds", o->seconds, "Length of simulated inputs, s")
        ->capture_default_str()
        ->check(finiteNumber(0.0, 3600.0, true, "in (0, 3600] s (the samples are held in memory)"));
    sub->add_option("--start-heading-deg", o->start_heading_deg,
                    "Simulated inputs: the heading faced at the start, deg east of north (default: from the seed)")
        ->check(finiteNumber(-360.0, 360.0, false, "-360 to 360 deg"));
    sub->add_option("--window-ms", o->window_ms, "Sliding window, ms")
        ->capture_default_str()
        ->check(finiteNumber(0.0, 60000.0, true, "in (0, 60000] ms"));
    sub->add_option("--skip-start-s", o->skip_start_s, "Windows ending before this are not scored, s")
        ->capture_default_str()
        ->check(finiteNonNegative());
    sub->add_flag("--json", o->json, "Print one JSON object {files:[...], pooled:{...}}");
    sub->add_option("--out", o->out, "Folder for one PNG per input: correction speed over time with the bound");
    sub->add_flag("--quiet", o->quiet, "No progress lines on stderr");
    sub->callback([o, &ctx] {
        if (ctx.parse_only) return;
        ctx.exit_code = runEvalStability(*o);
    });
}

}  // namespace riftlab::app
