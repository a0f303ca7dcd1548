// `riftlab demo` as an object: open(options) builds the configuration, the sample source, the display (headless,
// one window or two: app/demo/demo_display.hpp), the renderer, the tracker and the tuning UI; step() runs one frame
// (samples in, pose, render, UI, keys and actions, PNG); finish() writes frames.csv and prints the summary. The whole
// command (--print-config / --save-config, then open, step until done, finish) is app/commands/demo.hpp's runDemo.
// Times in s on the source's timeline (the source starts at 0).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/config/config.hpp"
#include "base/expected.hpp"

namespace riftlab::app::demo {

struct DemoOptions {
    std::string source = "auto";
    bool headless = false;
    int frames = -1;          // -1: app.headless_frames headless, until closed in a window
    std::string out;          // empty: a new riftlab-demo/<date>-<time>/ here (defaultDemoOutDir)
    std::string config_path;  // empty: the default path
    std::vector<std::string> sets;
    bool print_config = false;
    std::string print_format = "text";
    bool save_config = false;
    bool no_ui = false;
    std::string replay;
    int replay_bench = 0;
    int png_every = 1;
    std::uint64_t seed = 1;
    double seconds = 600.0;
    bool quiet = false;
    std::string hmd_monitor;     // --hmd-monitor NAME|INDEX
    bool one_window = false;     // --one-window: no desktop window even with the Rift's monitor there
    double desktop_fps = 30.0;   // the desktop window's redraw cap, Hz
    std::string screenshot_dir;  // after the last frame: hmd.png (and desktop.png with two windows)
    double min_frame_ms = 0.0;   // diagnostic: each frame takes at least this long (the loop sleeps)
    // Test hook (--script): "T:ACTION,..." acted on at T s of wall-clock time after the first frame; ACTION one of
    // pause, play, seek=S (s into the log), step, report, quit (the replay ones need --replay). Each prints a
    // "script:" line with the UI's redraw count and the transport's state (parseDemoScript).
    std::string script;
};

// One step of --script.
struct ScriptStep {
    enum class Action { kPause, kPlay, kSeek, kStep, kReport, kQuit };
    double t_s = 0.0;  // s of wall-clock time after the first frame
    Action action = Action::kReport;
    double seek_s = 0.0;  // kSeek: s into the log
    std::string text;     // as written
};
// Parses --script; steps in the order written, which must be by time. Errors: kInvalidArgument naming the step.
Expected<std::vector<ScriptStep>> parseDemoScript(const std::string& script);

// What step() did.
enum class StepResult { kContinue, kDone, kFailed };

class DemoSession {
public:
    // Errors: kInvalidArgument for what the user can fix on the command line (exit 2), others exit 1.
    static Expected<std::unique_ptr<DemoSession>> open(const DemoOptions& options);
    ~DemoSession();
    DemoSession(const DemoSession&) = delete;
    DemoSession& operator=(const DemoSession&) = delete;

    StepResult step();
    // Writes frames.csv, prints the summary; returns the exit code (interrupted: 130 / 143).
    int finish();
    const std::string& error() const;

    // The session's state (demo_session.cpp): the options and the config, then one part per concern, each changed by
    // one part of the loop: Timing (the clock, the frame count), Sources (the source, the tracker, the predictors'
    // comparison, frames.csv's log, the plots' figures), Views (the windows, the renderer, the HUD) and UiState (the
    // tuning UI, the replay panel, the keys' toggles, the --script).
    struct State;

private:
    explicit DemoSession(std::unique_ptr<State> state);
    std::unique_ptr<State> s_;
};

// The config a demo runs with: the file (--config, else the default path) and then --set; kInvalidArgument on a bad
// file or value.
struct LoadedConfig {
    AppConfig config;
    std::string path;  // the file read (and where --save-config writes)
};
Expected<LoadedConfig> loadDemoConfig(const DemoOptions& o);

}  // namespace riftlab::app::demo
