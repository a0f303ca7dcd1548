// `riftlab sim`: writes a simulated DK1 log (1 kHz, sensor errors on) with ground-truth columns.
#include <memory>

#include "app/cli/commands.hpp"
#include "app/commands/sim.hpp"

namespace riftlab::app {

void addSimCommand(CLI::App& app, CommandContext& ctx) {
    auto o = std::make_shared<SimOptions>();
    CLI::App* sub = app.add_subcommand("sim", "Simulate a head wearing a DK1 and write a log with ground truth");
    CLI::Option* scenario =
        sub->add_option("--scenario", o->scenario, "Head motion (see --list)")->capture_default_str();
    sub->add_option("--trajectory", o->trajectory,
                    "A recorded head orientation instead of a scenario: CSV t_s,qw,qx,qy,qz (world_from_head, +Y up, "
                    "DK1 head frame; >= 30 Hz), interpolated C2 on SO(3) to 1 kHz")
        ->excludes(scenario)
        ->type_name("FILE");
    CLI::Option* seconds = sub->add_option("--seconds", o->seconds,
                                           "Length, s (at most 3600, what one log the reader takes holds; "
                                           "with --trajectory: at most the trace's, which is the default)")
                               ->capture_default_str()
                               ->check(finiteNumber(0.0, 3600.0, true, "in (0, 3600] s"));
    sub->add_option("--seed", o->seed, "Random seed (motion and sensor errors)")
        ->capture_default_str()
        ->check(seedNumber());
    sub->add_option("--out", o->out, "Output CSV (riftlab log format with gt_* columns)");
    sub->add_flag("--list", o->list, "List the scenarios and exit");
    sub->add_flag("--ideal", o->ideal, "Ideal sensors (no scale/cross-axis/bias/noise; still quantised)");
    sub->add_flag("--magnet", o->magnet, "A magnet passes the head at 10 s (magnetometer disturbance)");
    sub->add_option("--start-heading-deg", o->start_heading_deg,
                    "Direction the user faces at the start, deg east of magnetic north (default: drawn from the seed)")
        ->check(finiteNumber(-360.0, 360.0, false, "-360 to 360 deg"));
    sub->add_option("--gap", o->gaps,
                    "No samples from T s for D s (an unplug and replug: the head and the truth go on); repeatable, "
                    "inside the run, not overlapping")
        ->check(CLI::Validator(
            [](std::string& text) -> std::string {
                const auto gap = parseSimGap(text);
                return gap ? std::string() : gap.error().message;
            },
            ""))
        ->type_name("T:D");
    sub->callback([o, &ctx, seconds] {
        if (ctx.parse_only) return;
        o->seconds_given = seconds->count() > 0;
        ctx.exit_code = runSim(*o);
    });
}

}  // namespace riftlab::app
