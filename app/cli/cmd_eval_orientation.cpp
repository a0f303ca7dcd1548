// `riftlab eval orientation FILE... [--mag on|off] [--correction none|tilt|tilt+yaw] [--json]`: runs the Fusion
// filter (default parameters, or --config / --set) over recorded logs with ground truth (BROAD or riftlab CSV) and
// prints the BROAD error metric per file and as the mean (tracker/eval/orientation_eval.hpp).
#include <memory>

#include "app/cli/commands.hpp"
#include "app/commands/eval_orientation.hpp"

namespace riftlab::app {

void addEvalOrientationCommand(CLI::App& eval, CommandContext& ctx) {
    auto opts = std::make_shared<EvalOrientationOptions>();
    CLI::App* sub = eval.add_subcommand(
        "orientation",
        "Run the orientation filter (default parameters, or --config / --set) over logs with ground truth and print "
        "the BROAD metric: "
        "total, heading and inclination RMSE (deg) over movement samples, and the total after removing a constant "
        "heading offset");
    sub->add_option("files", opts->files, "Logs: BROAD .csv.gz or riftlab CSV with gt_q* columns")
        ->required();  // read through readCheckedLog: a missing or non-regular file is exit 1 naming it
    sub->add_option("--mag", opts->mag, "Use the magnetometer for yaw correction")
        ->check(CLI::IsMember({"on", "off"}))
        ->capture_default_str();
    sub->add_option("--correction", opts->correction,
                    "Drift corrections (the paper's Fig. 7): none (gyro only), tilt, tilt+yaw; default from --mag")
        ->check(CLI::IsMember({"none", "tilt", "tilt+yaw"}));
    sub->add_flag("--json", opts->json, "Print one JSON object {files:[...], mean:{...}}");
    sub->add_flag("--quiet", opts->quiet, "No progress lines on stderr");
    sub->add_option("--config", opts->config_path, "Filter parameters from this config file (default: built-in)");
    sub->add_option("--set", opts->sets, "KEY=VALUE filter parameter on top (repeatable), e.g. fusion.mag_tau_s=20");
    sub->add_option("--start-before-movement", opts->start_before_movement_s,
                    "Cut each log to start this many s before its first movement sample (the movement column), "
                    "time re-zeroed: accuracy without the initial rest")
        ->check(finiteNonNegative());
    sub->add_option("--skip-start-s", opts->skip_start_s,
                    "Leave the first S s of each log unscored (the filter's start-up, e.g. its search for north; it "
                    "still runs over them)")
        ->capture_default_str()
        ->check(finiteNonNegative());
    sub->add_option("--out", opts->out,
                    "Folder for one PNG per file, orientation_error_NAME.png: the absolute error (the filter's "
                    "estimate) and the displayed error (what the wearer sees, heading aligned) over time, and "
                    "results.json (figures and provenance); an existing, non-empty folder is an error without --force "
                    "(default: no files)")
        ->type_name("DIR");
    sub->add_flag("--force", opts->force, "Replace the files of an existing, non-empty --out folder");
    sub->callback([opts, &ctx] {
        if (ctx.parse_only) return;
        opts->identity = ctx.identity;
        ctx.exit_code = runEvalOrientation(*opts);
    });
}

}  // namespace riftlab::app
