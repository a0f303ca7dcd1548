// `riftlab calibrate`: the magnetometer calibration (paper sec. 6): collects magnetometer samples from a source (turn
// the headset through every direction) or a whole log, fits the ellipsoid (hard and soft iron, tracker/calibration),
// prints the fit and its residual, and stores it in the config file (mag_calibration.*), which the demo applies.
// Units: the magnetometer's own (gauss on the DK1); times in s.
#include <memory>

#include "app/cli/commands.hpp"
#include "app/commands/calibrate.hpp"

namespace riftlab::app {

void addCalibrateCommand(CLI::App& app, CommandContext& ctx) {
    auto opts = std::make_shared<CalibrateOptions>();
    CLI::App* sub = app.add_subcommand(
        "calibrate", "Magnetometer calibration (ellipsoid fit) from a source or a log, saved in the config file");
    sub->add_option("--source", opts->source, "auto | device | emulator | sim[:SCENARIO] | replay:FILE | raw:FILE")
        ->capture_default_str();
    sub->add_option("--log", opts->log, "Fit over this whole log instead (riftlab CSV or BROAD; --seconds limits it)");
    sub->add_option("--seconds", opts->seconds, "Longest collection time, s (at most 86400)")
        ->check(finiteNumber(0.0, 86400.0, true, "in (0, 86400] s"))
        ->capture_default_str();
    sub->add_option("--config", opts->config_path,
                    "Config file to update (default: $XDG_CONFIG_HOME/riftlab/config.json or "
                    "~/.config/riftlab/config.json)");
    sub->add_flag("--dry-run", opts->dry_run, "Fit and print, but leave the config file alone");
    sub->add_option("--seed", opts->seed, "Seed of the simulated head")->capture_default_str()->check(seedNumber());
    sub->add_flag("--quiet", opts->quiet, "No progress bar");
    sub->callback([opts, sub, &ctx] {
        if (ctx.parse_only) return;
        opts->seconds_given = sub->get_option("--seconds")->count() > 0;
        ctx.exit_code = runCalibrate(*opts);
    });
}

}  // namespace riftlab::app
