// `riftlab demo` (the default command): its options; the demo itself is app/demo/demo_session.hpp (DemoSession).
#include <memory>
#include <string>

#include "app/cli/commands.hpp"
#include "app/commands/demo.hpp"
#include "app/common/keys.hpp"
#include "app/demo/demo_output.hpp"
#include "app/demo/demo_session.hpp"

namespace riftlab::app {

void addDemoCommand(CLI::App& app, CommandContext& ctx) {
    auto opts = std::make_shared<demo::DemoOptions>();
    CLI::App* sub = app.add_subcommand(
        "demo", "The tracked stereo view with the tuning UI (window; headless PNG frames + CSV without a display)");
    CLI::Option* source_opt =
        sub->add_option("--source", opts->source, "auto | device | emulator | sim[:SCENARIO] | replay:FILE | raw:FILE")
            ->capture_default_str();
    sub->add_flag("--headless", opts->headless, "Render offscreen with OSMesa even when a display is available");
    sub->add_option("--frames", opts->frames,
                    "Frames to render (headless default: app.headless_frames; window: until closed, 0 = until closed)")
        ->check(CLI::NonNegativeNumber);
    sub->add_option("--out", opts->out,
                    "Output folder for headless PNG frames and frames.csv (default: a new riftlab-demo/<date>-<time>/ "
                    "in the current folder; an earlier run's frames in --out are removed first)");
    sub->add_option("--png-every", opts->png_every, "Write every Nth frame as PNG (0: none, CSV only)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    sub->add_option("--config", opts->config_path,
                    "Config file (default: $XDG_CONFIG_HOME/riftlab/config.json or ~/.config/riftlab/config.json)");
    sub->add_option("--set", opts->sets, "Override one parameter, KEY=VALUE (repeatable; see --print-config)");
    CLI::Option* print_opt =
        sub->add_flag("--print-config", opts->print_config, "Print every parameter (value, unit, range) and exit");
    sub->add_option("--print-format", opts->print_format, "text | markdown")
        ->check(CLI::IsMember({"text", "markdown"}));
    sub->add_flag("--save-config", opts->save_config, "Write the configuration (with --set applied) and exit")
        ->excludes(print_opt);
    sub->add_flag("--no-ui", opts->no_ui, "Hide the tuning overlay");
    sub->add_option("--replay", opts->replay,
                    "Replay mode: play this log and show the whole-log prediction evaluation in the UI")
        ->excludes(source_opt);
    sub->add_option("--replay-bench", opts->replay_bench,
                    "With --replay: move the horizon over N values, re-evaluating the whole log each time, and "
                    "print the times")
        ->check(CLI::NonNegativeNumber);
    sub->add_option("--seed", opts->seed, "Seed of the simulated head")->capture_default_str()->check(seedNumber());
    sub->add_option("--seconds", opts->seconds, "Length of the simulated head's run, s (at most 86400)")
        ->check(finiteNumber(0.0, 86400.0, true, "in (0, 86400] s"))
        ->capture_default_str();
    sub->add_flag("--quiet", opts->quiet, "No progress bar");
    sub->add_option("--hmd-monitor", opts->hmd_monitor,
                    "The Rift's monitor, by name or index (riftlab info lists them; default: the one running the "
                    "panel's resolution, never the primary while another is there)");
    sub->add_flag("--one-window", opts->one_window,
                  "One window even when the Rift's monitor is there (the UI over the distorted view)");
    sub->add_option("--desktop-fps", opts->desktop_fps,
                    "Two windows: redraw the desktop window (UI, mirror, plots) at most this often, Hz")
        ->check(finiteNumber(1.0, 1000.0, false, "1 to 1000 Hz"))
        ->capture_default_str();
    sub->add_option("--screenshot-dir", opts->screenshot_dir,
                    "After the last frame (--frames N) write hmd.png (the HMD view, read back from its window) and, "
                    "with two windows, desktop.png into this folder");
    // The keys (app/common/keys.hpp, the table the windows' key handling uses); help2man puts them in the man page.
    sub->footer(keysHelp());
    // Diagnostic (tests of the key queue): every frame takes at least this long.
    sub->add_option("--min-frame-ms", opts->min_frame_ms)->check(finiteNumber(0.0, 10000.0))->group("");
    // Test hook (docs/app.md): "T:ACTION,..." at T s after the first frame (pause, play, seek=S, step, report, quit).
    sub->add_option("--script", opts->script)->group("");
    sub->callback([opts, &ctx] {
        if (ctx.parse_only) return;
        if (opts->out.empty()) opts->out = defaultDemoOutDir();
        ctx.exit_code = runDemo(*opts);
    });
}

}  // namespace riftlab::app
