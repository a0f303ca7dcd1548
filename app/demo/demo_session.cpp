#include "app/demo/demo_session.hpp"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <thread>

#include "app/common/exit_codes.hpp"
#include "app/common/interrupt.hpp"
#include "app/common/pose_bridge.hpp"
#include "app/common/progress.hpp"
#include "app/config/config.hpp"
#include "app/demo/demo_display.hpp"
#include "app/demo/demo_output.hpp"
#include "app/demo/frame_log.hpp"
#include "app/demo/replay_setup.hpp"
#include "app/plot/png_plot.hpp"
#include "app/sources/device_source.hpp"
#include "app/sources/source_factory.hpp"
#include "app/ui/hud.hpp"
#include "app/ui/live_comparison.hpp"
#include "app/ui/replay_panel.hpp"
#include "app/ui/tuning_ui.hpp"
#include "render/frame_timing.hpp"
#include "render/gl.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "tracker/tracker.hpp"
#include "tracker/units.hpp"

namespace riftlab::app::demo {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kWarmupS = 0.1;  // the filter sees this much data before the first frame

// optics: the display the source reports (displayOpticsFor: a DK1's report 9, else the DK1 defaults).
render::StereoParams stereoParams(const AppConfig& c, const render::DisplayOptics& optics) {
    render::StereoParams p = c.stereo;
    p.ipd_m = c.neck.ipd_m;  // one IPD for the eye positions and the renderer
    p.optics = optics;
    return p;
}

// An error that exits 1 whatever its code (kInvalidArgument from open() means exit 2).
Error failure(const Error& e, const std::string& prefix = "") {
    return Error{e.code == ErrorCode::kInvalidArgument ? ErrorCode::kIo : e.code, prefix + e.message};
}

}  // namespace

Expected<LoadedConfig> loadDemoConfig(const DemoOptions& o) {
    const bool explicit_config = !o.config_path.empty();
    LoadedConfig c;
    c.path = explicit_config ? o.config_path : defaultConfigPath();
    Expected<AppConfig> loaded = loadConfig(c.path, !explicit_config || o.save_config);
    if (!loaded) return makeError(ErrorCode::kInvalidArgument, loaded.error().message);
    c.config = *loaded;
    if (auto ok = applySettings(c.config, o.sets); !ok) {  // per key, then the checks across keys
        return makeError(ErrorCode::kInvalidArgument, "--set: " + ok.error().message);
    }
    return c;
}

Expected<std::vector<ScriptStep>> parseDemoScript(const std::string& script) {
    std::vector<ScriptStep> steps;
    std::size_t pos = 0;
    while (pos <= script.size() && !script.empty()) {
        const std::size_t comma = std::min(script.find(',', pos), script.size());
        const std::string item = script.substr(pos, comma - pos);
        pos = comma + 1;
        const auto bad = [&](const std::string& why) {
            return makeError(ErrorCode::kInvalidArgument, "--script: '" + item + "': " + why +
                                                              " (steps are T:ACTION, T s after the first frame, "
                                                              "ACTION pause, play, seek=S, step, report or quit)");
        };
        const std::size_t colon = item.find(':');
        if (colon == std::string::npos) return bad("no ':'");
        ScriptStep st;
        st.text = item;
        const std::string t = item.substr(0, colon), a = item.substr(colon + 1);
        char* end = nullptr;
        st.t_s = std::strtod(t.c_str(), &end);
        if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(st.t_s) || st.t_s < 0.0 || st.t_s > 86400.0)
            return bad("the time must be a number of s from 0 to 86400");
        if (!steps.empty() && st.t_s < steps.back().t_s) return bad("the steps must be in the order of their times");
        if (a == "pause") {
            st.action = ScriptStep::Action::kPause;
        } else if (a == "play") {
            st.action = ScriptStep::Action::kPlay;
        } else if (a == "step") {
            st.action = ScriptStep::Action::kStep;
        } else if (a == "report") {
            st.action = ScriptStep::Action::kReport;
        } else if (a == "quit") {
            st.action = ScriptStep::Action::kQuit;
        } else if (a.rfind("seek=", 0) == 0) {
            st.action = ScriptStep::Action::kSeek;
            const std::string v = a.substr(5);
            st.seek_s = std::strtod(v.c_str(), &end);
            if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(st.seek_s) || st.seek_s < 0.0)
                return bad("seek= needs a number of s, 0 or more");
        } else {
            return bad("no such action");
        }
        steps.push_back(st);
        if (comma == script.size()) break;
    }
    return steps;
}

namespace {

// The parts of a session, one per concern, each changed by one part of the loop.

// The loop's clock and frame count: set by open(), advanced by step().
struct Timing {
    double period_s = 1.0 / 60.0;                  // s, one frame of a headless run
    Clock::time_point wall0;                       // the loop's time 0 (after the warm-up)
    long frames = 0;                               // frames to run (0: until the window is closed)
    long k = 0;                                    // frames done
    std::optional<Clock::time_point> first_frame;  // when the first frame was shown (the script's time 0)
};

// The samples in: the source, the tracker and the predictors on its samples, frames.csv's log, and what the plots
// measure on them. Changed by drain() (each frame's samples) and telemetry() (the plots' figures).
struct Sources {
    OpenedSource opened;
    DisplayOpticsChoice optics;
    std::optional<tracker::Tracker> tracker;
    std::optional<ui::LiveComparison> comparison;  // every predictor on the tracker's samples, for the error plot
    std::vector<tracker::ImuSample> buffer;
    FrameLog log;
    // Applied since the last frame: the filter's tilt + yaw corrections, the display's corrections (deg) and the
    // integral of the display's bound (deg), over frame_dt_s of samples.
    double filter_correction_deg = 0.0, display_correction_deg = 0.0, display_bound_deg = 0.0, frame_dt_s = 0.0;
    std::int64_t last_packets = 0;
    double last_packet_t = kWarmupS;
    double packet_rate_hz = std::numeric_limits<double>::quiet_NaN();

    SampleSource& source() const { return *opened.source; }
    // Reads the samples up to now_s into the tracker (and the magnetometer's into the UI's calibration wizard).
    void drain(double now_s, ui::TuningUi& tuning);
    // The plot figures since the last call: the packet rate (over >= 0.25 s) and the corrections per s.
    void takeFigures(double now_s, ui::LiveSample& live);
};

// The windows and what is drawn in them: set by open(), counted by the drawing.
struct Views {
    std::unique_ptr<DemoDisplay> display;  // before everything drawn with it: destroyed last
    bool headless = false;
    std::unique_ptr<render::StereoRenderer> renderer;
    std::unique_ptr<ui::Hud> hud;  // in each eye's view before distortion, while the UI's hudVisible()
    glm::vec3 rest{0.0f};
    long ui_redraws = 0;        // UI frames built (and drawn: over the view, or by the desktop thread)
    long end_banner_draws = 0;  // of those, with a replay at its end (the "END OF LOG" banner in the Replay window)
    long monitor_changes = 0;   // monitors connected or disconnected that the windows followed
};

// The user's side: the tuning UI and the replay panel, the keys' toggles and the --script. Changed by
// handleKeys(), runScript() and the UI's actions.
struct UiState {
    std::unique_ptr<ui::TuningUi> tuning;
    ui::ReplayPanel replay;
    bool ui_visible = true;
    long ui_toggles = 0, hud_toggles = 0, recentres = 0, pause_keys = 0;
    std::vector<ScriptStep> script;
    std::size_t script_next = 0;
};

}  // namespace

struct DemoSession::State {
    DemoOptions o;
    AppConfig config;
    std::string config_path;
    // In this order: the source outlives the windows (as before the split), the windows everything drawn in them,
    // and the UI (which points at the comparison and the replay's transport) goes first.
    Sources sources;
    Views views;
    UiState ui_state;
    Timing timing;
    std::unique_ptr<Progress> progress;
    std::string error;

    SampleSource& source() { return sources.source(); }
    // A live DK1 (or the real-time emulator) stamps samples with its own clock: then it is the loop's clock.
    double wallS() const {
        const double own = sources.source().ownClockS();
        if (own >= 0.0) return own - kWarmupS;
        return std::chrono::duration<double>(Clock::now() - timing.wall0).count();
    }
    void drain(double now_s) { sources.drain(now_s, *ui_state.tuning); }
    // The clock of the shown samples: a replay's transport's (it stops while paused and at the end of the log),
    // else the loop's wall (or device) clock.
    double liveNowS() const {
        if (const ReplayTransport* t = sources.source().transport()) return t->clockS();
        return kWarmupS + wallS();
    }
    Expected<void> openSource();
    Expected<void> openOutput();
    Expected<void> openRenderer();
    FrameRow renderHmd(double now_s);
    void telemetry(const FrameRow& row, double now_s);
    void startHud();
    void setHudFigures();
    ui::UiActions drawUi(bool read_back);
    void handleKeys(ui::UiActions& actions);
    void applyActions(const ui::UiActions& actions);
    Expected<void> writeScreenshots(bool desktop);
    bool runScript();
    void followMonitors();
};

// --script: the steps that are due; false when one says quit.
bool DemoSession::State::runScript() {
    if (!timing.first_frame) return true;
    const double t = std::chrono::duration<double>(Clock::now() - *timing.first_frame).count();
    bool go_on = true;
    for (; ui_state.script_next < ui_state.script.size() && ui_state.script[ui_state.script_next].t_s <= t;
         ++ui_state.script_next) {
        const ScriptStep& st = ui_state.script[ui_state.script_next];
        ReplayTransport* tr = source().transport();
        std::printf("script: t=%.2f s %s: ui_redraws=%ld end_banner_draws=%ld frames=%ld", t, st.text.c_str(),
                    views.ui_redraws, views.end_banner_draws, timing.k);
        if (tr != nullptr) {
            std::printf(" position_s=%.3f playing=%d at_end=%d", tr->positionS(), tr->playing() ? 1 : 0,
                        tr->atEnd() ? 1 : 0);
        }
        std::printf("\n");
        std::fflush(stdout);
        switch (st.action) {
            case ScriptStep::Action::kPause:
                tr->setPlaying(false);
                break;
            case ScriptStep::Action::kPlay:
                tr->setPlaying(true);
                break;
            case ScriptStep::Action::kSeek:
                tr->seek(st.seek_s);
                break;
            case ScriptStep::Action::kStep:
                tr->stepFrame();
                break;
            case ScriptStep::Action::kReport:
                break;
            case ScriptStep::Action::kQuit:
                go_on = false;
                break;
        }
    }
    return go_on;
}

// A monitor connected or disconnected: the windows follow the Rift's monitor (DemoDisplay::checkMonitors).
void DemoSession::State::followMonitors() {
    const std::string line = views.display->checkMonitors();
    if (line.empty()) return;
    ++views.monitor_changes;
    std::cout << line << std::endl;
    ui_state.tuning->notify(line);
}

void Sources::drain(double now_s, ui::TuningUi& tuning) {
    buffer.clear();
    source().read(now_s, buffer);
    if (ReplayTransport* t = source().transport(); t && t->takeRestart()) {  // a seek back: the log from its start
        tracker->reset();
        log.dropPending();
    }
    for (const auto& s : buffer) {
        tracker->addSample(s);
        if (s.mag_valid) tuning.addMagSample(s.mag_imu);
        const auto& fd = tracker->fusion().diagnostics();
        filter_correction_deg += (std::abs(fd.tilt_correction_rad) + std::abs(fd.yaw_correction_rad)) * kRadToDeg;
        display_correction_deg += tracker->display().lastCorrectionRad() * kRadToDeg;
        display_bound_deg += tracker->display().lastBoundRadS() * fd.dt_s * kRadToDeg;
        frame_dt_s += fd.dt_s;
    }
    log.resolve(*tracker);
}

Expected<void> DemoSession::State::openSource() {
    Expected<SourceSpec> spec = parseSourceSpec(o.replay.empty() ? o.source : "replay:" + o.replay);
    if (!spec) return makeError(ErrorCode::kInvalidArgument, spec.error().message);
    SourceOptions source_options;
    source_options.default_scenario = config.app.sim_scenario;
    source_options.seed = o.seed;
    source_options.sim_seconds = o.seconds;
    source_options.realtime = !(o.headless || !platform::displayAvailable());
    Expected<OpenedSource> s = app::openSource(*spec, source_options);
    if (!s) return s.error();  // kInvalidArgument: e.g. no such scenario (exit 2)
    sources.opened = std::move(*s);
    std::cout << sources.opened.first_line << "\n";
    sources.optics = displayOpticsFor(source());
    std::cout << sources.optics.line << "\n";
    return {};
}

Expected<void> DemoSession::State::openOutput() {
    DisplayOptions d;
    d.headless = o.headless;
    d.window_width_px = config.app.window_width_px;
    d.window_height_px = config.app.window_height_px;
    d.fullscreen_on_rift = config.app.fullscreen_on_rift;
    d.hmd_monitor = o.hmd_monitor;
    d.panel_width_px = sources.optics.optics.h_resolution_px;
    d.panel_height_px = sources.optics.optics.v_resolution_px;
    d.panel_width_mm = sources.optics.optics.h_screen_size_m * 1e3;
    d.panel_height_mm = sources.optics.optics.v_screen_size_m * 1e3;
    d.desktop_fps = o.desktop_fps;
    d.two_windows = !o.one_window;
    auto opened_display = DemoDisplay::open(d);
    if (!opened_display) return opened_display.error();
    views.display = std::move(*opened_display);
    views.headless = views.display->headless();
    timing.frames = o.frames >= 0 ? o.frames : (views.headless ? config.app.headless_frames : 0);
    if (views.headless && timing.frames == 0) {
        std::string why;  // a window that could not open says why
        for (const std::string& l : views.display->lines()) {
            if (l.rfind("output: no window", 0) == 0) why = " (" + l + ")";
        }
        return makeError(ErrorCode::kInvalidArgument,
                         "--frames 0 means until the window is closed; a headless run needs a count of frames (1 or "
                         "more)" +
                             why);
    }
    if (!o.screenshot_dir.empty() && timing.frames == 0) {
        return makeError(ErrorCode::kInvalidArgument,
                         "--screenshot-dir writes after the last frame: give the number of frames (--frames N)");
    }
    std::vector<std::string> lines = views.display->lines();
    if (views.headless) {
        auto prepared = prepareDemoOutDir(o.out);  // a reused folder: the earlier run's frames go first
        if (!prepared) return failure(prepared.error());
        if (*prepared > 0) std::cout << "removed " << *prepared << " frames of an earlier run from " << o.out << "/\n";
        lines.back() += ", " + std::to_string(timing.frames) + " frames to " + o.out + "/";
    }
    for (const std::string& line : lines) std::cout << line << "\n";
    return {};
}

Expected<void> DemoSession::State::openRenderer() {
    views.display->beginHmd();
    render::RenderConfig render_config;
    render_config.output_width_px = views.display->hmdWidth();
    render_config.output_height_px = views.display->hmdHeight();
    auto r = render::StereoRenderer::create(render_config, stereoParams(config, sources.optics.optics));
    if (!r) return failure(r.error());
    views.renderer = std::move(*r);
    views.rest = glm::vec3(0.0f, views.renderer->scene().description().eye_height_m, 0.0f);
    return {};
}

Expected<std::unique_ptr<DemoSession>> DemoSession::open(const DemoOptions& options) {
    auto s = std::make_unique<State>();
    s->o = options;
    auto c = loadDemoConfig(options);
    if (!c) return c.error();
    s->config = c->config;
    s->config_path = c->path;
    if (auto steps = parseDemoScript(options.script); steps) {
        s->ui_state.script = std::move(*steps);
    } else {
        return steps.error();
    }
    for (const ScriptStep& st : s->ui_state.script) {
        const bool transport = st.action != ScriptStep::Action::kReport && st.action != ScriptStep::Action::kQuit;
        if (transport && options.replay.empty()) {
            return makeError(ErrorCode::kInvalidArgument, "--script: '" + st.text + "' needs --replay FILE");
        }
    }
    if (auto ok = s->openSource(); !ok) return ok.error();
    if (auto ok = s->openOutput(); !ok) return ok.error();
    if (auto ok = s->openRenderer(); !ok) return ok.error();
    s->ui_state.tuning = std::make_unique<ui::TuningUi>(s->config, s->config_path);
    s->startHud();
    s->ui_state.tuning->status().source = s->sources.opened.first_line;
    s->ui_state.ui_visible = s->config.app.ui_visible && !options.no_ui;
    s->ui_state.tuning->setHudVisible(s->config.app.hud_visible);
    if (!options.replay.empty()) {
        if (auto ok = loadReplay(s->ui_state.replay, options.replay, s->config, options.replay_bench); !ok) {
            return failure(ok.error(), "--replay: ");
        }
        s->ui_state.tuning->setReplayPanel(&s->ui_state.replay);
    }
    s->sources.tracker.emplace(trackerParams(s->config));
    s->sources.comparison.emplace(s->config.prediction, s->config.app.plot_window_s);
    s->ui_state.tuning->setComparison(&*s->sources.comparison);
    if (ReplayTransport* t = s->source().transport()) s->ui_state.replay.setTransport(t);
    s->timing.period_s = 1.0 / s->config.app.frame_rate_hz;
    s->drain(kWarmupS);
    s->timing.wall0 = Clock::now();
    ProgressOptions progress_options;
    progress_options.quiet = options.quiet || !s->views.headless;
    progress_options.unit = "frames";
    s->progress = std::make_unique<Progress>("demo", s->timing.frames, progress_options);
    installInterruptHandlers();  // SIGINT / SIGTERM: finish this frame, write the CSV and the summary, 130 / 143
    return std::unique_ptr<DemoSession>(new DemoSession(std::move(s)));
}

DemoSession::DemoSession(std::unique_ptr<State> state) : s_(std::move(state)) {}

DemoSession::~DemoSession() {
    if (s_ && s_->views.display) s_->views.display->beginHmd();  // the renderer's objects are the HMD context's
}

const std::string& DemoSession::error() const { return s_->error; }

// The HUD: drawn into each eye's picture by the renderer's per-eye hook, in the HMD window's context.
void DemoSession::State::startHud() {
    views.hud = std::make_unique<ui::Hud>();
    views.renderer->setEyeOverlay([this](const render::EyeOverlayTarget& t) {
        if (!ui_state.tuning->hudVisible()) return;
        const ImDrawData* d = views.hud->build(ui::HudEyeView{static_cast<int>(t.eye), t.viewport_px.z, t.viewport_px.w,
                                                              t.clip_from_view, t.head_from_eye});
        if (d != nullptr) views.display->drawHmdOverlay(d, t.viewport_px.x, t.viewport_px.y);
    });
}

// The last frame's figures (this frame's are known once it is drawn).
void DemoSession::State::setHudFigures() {
    ui::HudFigures f;
    f.predictor = tracker::predictorName(config.prediction.kind);
    if (!sources.log.rows().empty()) {
        f.horizon_ms = sources.log.rows().back().horizon_ms;
        f.sample_age_ms = sources.log.rows().back().sample_age_ms;
    }
    f.error_deg = sources.log.lastErrorDeg();
    f.fps = ui_state.tuning->status().fps;
    f.show_keys = ui_state.tuning->hudKeysVisible();
    if (const ReplayTransport* t = sources.source().transport()) {
        f.note = t->atEnd() ? "end of log" : (t->playing() ? "" : "paused");
    }
    views.hud->setFigures(f);
    views.display->prepareHmdOverlay();
}

// The scene for the newest samples, distorted into the HMD view; the row of the CSV it gives.
FrameRow DemoSession::State::renderHmd(double now_s) {
    setHudFigures();
    FrameRow row;
    if (auto ok = views.renderer->setOutputSize(views.display->hmdWidth(), views.display->hmdHeight()); !ok) {
        error = ok.error().message;
        return row;
    }
    // In a window, the samples that came while the overlay was prepared (GL work, which can wait for a CPU
    // rasterizer shared with the desktop window): the poses are taken right after, from the newest samples.
    if (!views.headless) drain(kWarmupS + wallS());
    const double newest = sources.tracker->diagnostics().newest_t_s;
    const render::FrameTimingParams& timing_params = config.timing;
    const render::FrameTiming frame_timing =
        render::frameTiming(timing_params, render::nextVsync(timing_params, now_s));
    row.frame = timing.k;
    row.t_s = now_s;
    row.newest_sample_t_s = newest;
    row.shown = sources.tracker->predict(newest).world_from_head;  // the display orientation of the newest sample
    // Every predictor for the left eye's target (the selected one is the tracker's own: the frame's prediction).
    sources.comparison->update(*sources.tracker, config.horizon.mode == HorizonMode::kFixed
                                                     ? newest + config.horizon.fixed_ms * 1e-3
                                                     : frame_timing.eye_mid_s[0]);
    bool first_query = true;
    const render::PoseProvider poses = [&](double display_t_s) {
        const double target =
            config.horizon.mode == HorizonMode::kFixed ? newest + config.horizon.fixed_ms * 1e-3 : display_t_s;
        tracker::HeadPose head = sources.tracker->headPose(target);
        if (ui_state.replay.loaded() && ui_state.tuning->config().app.ui_visible && ui_state.replay.scrubS() > 0.0) {
            head.orientation.world_from_head = ui_state.replay.scrubOrientation();  // scrubbing: show the log's pose
        }
        render::HeadPose p = toRenderPose(head, views.rest);
        p.query_t_s = views.headless ? now_s : liveNowS();
        p.newest_sample_t_s = sources.tracker->diagnostics().newest_t_s;
        if (first_query) {  // the left eye's scene pose: the one the CSV follows
            first_query = false;
            row.target_t_s = target;
            row.sample_age_ms = (p.query_t_s - p.newest_sample_t_s) * 1e3;
            row.horizon_ms = (target - p.newest_sample_t_s) * 1e3;
            row.horizon_used_ms = head.orientation.horizon_used_s * 1e3;
            row.speed_deg_s = head.orientation.omega_head.norm() * kRadToDeg;
            row.predicted = head.orientation.world_from_head;
        }
        return p;
    };
    const render::FrameReport report =
        views.renderer->renderFrame(poses, frame_timing, views.display->hmdFramebuffer(), [&] {
            if (!views.headless) drain(kWarmupS + wallS());  // timewarp sees the newest samples
        });
    row.timewarp = report.timewarp_applied;
    return row;
}

void Sources::takeFigures(double now_s, ui::LiveSample& live) {
    const SourceStats st = source().stats();
    if (now_s - last_packet_t >= 0.25) {
        packet_rate_hz = static_cast<double>(st.packets - last_packets) / (now_s - last_packet_t);
        last_packets = st.packets;
        last_packet_t = now_s;
    }
    live.packet_rate_hz = packet_rate_hz;
    live.lost_samples = static_cast<double>(st.lost_samples);
    if (frame_dt_s > 0.0) {
        live.display_correction_deg_s = display_correction_deg / frame_dt_s;
        live.display_bound_deg_s = display_bound_deg / frame_dt_s;
        live.filter_correction_deg_s = filter_correction_deg / frame_dt_s;
    }
    filter_correction_deg = display_correction_deg = display_bound_deg = frame_dt_s = 0.0;
}

// The plots' samples and the status line.
void DemoSession::State::telemetry(const FrameRow& row, double now_s) {
    ui::LiveSample live;
    live.t_s = now_s;
    live.angular_speed_deg_s = row.speed_deg_s;
    live.prediction_error_deg = sources.log.lastErrorDeg();
    live.sample_age_ms = row.sample_age_ms;
    live.horizon_ms = row.horizon_ms;
    sources.takeFigures(now_s, live);
    ui_state.tuning->addLive(live);
    ui_state.tuning->status().frame = timing.k;
    const FrameLog::AgeQuantiles age = sources.log.ageSoFar();
    ui_state.tuning->status().age_p50_ms = age.p50_ms;
    ui_state.tuning->status().age_p99_ms = age.p99_ms;
    ui_state.tuning->status().age_max_ms = age.max_ms;
    ui_state.tuning->status().fps =
        views.headless ? config.app.frame_rate_hz : (timing.k > 0 ? static_cast<double>(timing.k) / wallS() : 0.0);
}

// The tuning UI: over the HMD view with one window, over the eyes' mirror in the desktop window with two.
ui::UiActions DemoSession::State::drawUi(bool read_back) {
    ui::UiActions actions;
    views.display->beginUi(static_cast<float>(timing.period_s));
    views.display->mirror(views.renderer->eyeTexture(render::Eye::kLeft),
                          views.renderer->eyeTexture(render::Eye::kRight), views.renderer->eyeBufferSize().x / 2,
                          views.renderer->eyeBufferSize().y);
    if (ui_state.ui_visible) actions = ui_state.tuning->draw(views.display->uiWidth(), views.display->uiHeight());
    views.display->endUi(read_back);
    ++views.ui_redraws;
    if (const ReplayTransport* t = sources.source().transport(); t && t->atEnd() && ui_state.ui_visible)
        ++views.end_banner_draws;
    return actions;
}

// Every key pressed since the last frame acts (the windows queue them): F1 the UI, H the HUD, R recentres, space
// pauses a replay, Esc quits. R is left to a text field that has the keyboard.
void DemoSession::State::handleKeys(ui::UiActions& actions) {
    std::vector<platform::KeyEvent> keys;
    views.display->takeKeys(keys);
    for (const platform::KeyEvent& e : keys) {
        switch (e.key) {
            case platform::Key::kF1:
                ui_state.ui_visible = !ui_state.ui_visible;
                ++ui_state.ui_toggles;
                break;
            case platform::Key::kH:
                ui_state.tuning->setHudVisible(!ui_state.tuning->hudVisible());
                ui_state.tuning->notify(ui_state.tuning->hudVisible() ? "HUD shown" : "HUD hidden");
                ++ui_state.hud_toggles;
                break;
            case platform::Key::kR:
                if (!ImGui::GetIO().WantCaptureKeyboard) actions.recenter = true, ++ui_state.recentres;
                break;
            case platform::Key::kSpace:
                if (ReplayTransport* t = source().transport()) t->setPlaying(!t->playing());
                ++ui_state.pause_keys;
                break;
            case platform::Key::kEscape:
                actions.quit = true;
                break;
        }
    }
}

void DemoSession::State::applyActions(const ui::UiActions& actions) {
    if (actions.recenter) {
        sources.tracker->recenter();
        sources.log.dropPending();
        ui_state.tuning->notify("recentred");
    }
    if (actions.config_changed) {
        config = ui_state.tuning->config();
        if (auto ok = sources.tracker->setParams(trackerParams(config)); !ok)
            ui_state.tuning->notifyError(ok.error().message);
        sources.comparison->setParams(config.prediction);
        views.display->beginHmd();
        if (auto ok = views.renderer->setParams(stereoParams(config, sources.optics.optics)); !ok) {
            ui_state.tuning->notifyError(ok.error().message);
        }
    }
    if (actions.save_config) {
        if (auto ok = saveConfig(ui_state.tuning->configPath(), ui_state.tuning->config()); ok) {
            ui_state.tuning->notify("saved " + ui_state.tuning->configPath());
        } else {
            ui_state.tuning->notifyError(ok.error().message);
        }
    }
}

Expected<void> DemoSession::State::writeScreenshots(bool desktop) {
    std::error_code ec;
    std::filesystem::create_directories(o.screenshot_dir, ec);
    if (ec)
        return makeError(ErrorCode::kIo, "--screenshot-dir: cannot create " + o.screenshot_dir + ": " + ec.message());
    const std::string dir = o.screenshot_dir;
    const render::Image img = desktop ? views.display->readDesktop() : views.display->readHmd();
    const std::string path = (std::filesystem::path(dir) / (desktop ? "desktop.png" : "hmd.png")).string();
    if (auto ok = plot::writePngFile(path, img.width, img.height, img.rgb.data()); !ok) return ok;
    std::cout << "wrote " << path << " (" << img.width << "x" << img.height << ")\n";
    return {};
}

StepResult DemoSession::step() {
    State& s = *s_;
    if (s.timing.frames > 0 && s.timing.k >= s.timing.frames) return StepResult::kDone;
    if (interruptSignal()) return StepResult::kDone;
    const auto frame_start = Clock::now();
    // Headless: a simulated clock, one frame period per frame (deterministic: the same run gives the same CSV).
    // Window: the wall clock since start.
    const double loop_s =
        s.views.headless ? kWarmupS + static_cast<double>(s.timing.k) * s.timing.period_s : kWarmupS + s.wallS();
    if (!s.views.headless && !s.views.display->poll()) return StepResult::kDone;
    if (!s.views.headless) s.followMonitors();
    if (!s.runScript()) return StepResult::kDone;
    s.drain(loop_s);
    const ReplayTransport* transport = s.source().transport();
    const double now_s = transport ? transport->clockS() : loop_s;  // a replay: the log's clock, for age and targets
    const FrameRow row = s.renderHmd(now_s);
    if (!s.error.empty()) return StepResult::kFailed;
    s.sources.log.add(row);
    s.telemetry(row, now_s);
    const bool last = s.timing.frames > 0 && s.timing.k + 1 == s.timing.frames;
    const bool shots = last && !s.o.screenshot_dir.empty();
    const bool two = s.views.display->twoWindows();
    const auto screenshot = [&](bool desktop) {
        if (auto ok = s.writeScreenshots(desktop); !ok) s.error = ok.error().message;
    };
    if (two) {  // the HMD view first; the desktop window is drawn and swapped on its own thread
        if (shots) screenshot(false);
        s.views.display->presentHmd();
    }
    ui::UiActions actions;
    // On the loop's clock (wall time), never a replay's, which stops while paused and at the end and goes back on a
    // seek back: the UI stays live whatever the log does.
    if (s.views.display->uiDue(loop_s, shots)) {
        actions = s.drawUi(shots && two);
        if (shots) screenshot(two);
    }
    if (!s.error.empty()) return StepResult::kFailed;
    s.handleKeys(actions);
    s.applyActions(actions);
    if (!two) s.views.display->presentHmd();
    if (!s.views.headless && s.timing.k == 0) std::cout << "window: first frame shown" << std::endl;
    if (!s.timing.first_frame) s.timing.first_frame = Clock::now();
    if (s.views.headless && s.o.png_every > 0 && s.timing.k % s.o.png_every == 0) {
        const render::Image img = s.views.display->readHmd();
        if (auto ok = plot::writeFramePng(framePngPath(s.o.out, s.timing.k), img.width, img.height, img.rgb.data());
            !ok) {
            s.error = ok.error().message;
            return StepResult::kFailed;
        }
    }
    s.progress->set(s.timing.k + 1);
    ++s.timing.k;
    if (s.o.min_frame_ms > 0.0)
        std::this_thread::sleep_until(frame_start + std::chrono::duration<double, std::milli>(s.o.min_frame_ms));
    if (actions.quit) return StepResult::kDone;
    if (s.source().finished() && s.views.headless) return StepResult::kDone;
    return StepResult::kContinue;
}

int DemoSession::finish() {
    State& s = *s_;
    s.progress->finish();
    const FrameLog::Summary sum = s.sources.log.summary();
    // The CSV goes to the output folder in a window too (frames are only written headless).
    const std::string csv_path = (std::filesystem::path(s.o.out) / "frames.csv").string();
    std::error_code ec;
    std::filesystem::create_directories(s.o.out, ec);
    if (auto ok = writeFrameCsv(csv_path, s.sources.log.rows()); !ok) {
        std::cerr << "riftlab demo: " << ok.error().message << "\n";
        return kExitFailure;
    }
    std::printf(
        "frames=%ld predictor=%s horizon=%s error_mean_deg=%.4f error_worst_deg=%.4f (%ld frames compared) "
        "sample_age_ms_p50=%.2f sample_age_ms_p99=%.2f sample_age_ms_max=%.2f\n",
        s.timing.k, tracker::predictorName(s.config.prediction.kind),
        s.config.horizon.mode == HorizonMode::kFixed ? "fixed" : "photons", sum.mean_deg, sum.worst_deg, sum.compared,
        sum.sample_age_ms_p50, sum.sample_age_ms_p99, sum.sample_age_ms_max);
    if (!s.views.headless) {
        std::printf("keys: ui_toggles=%ld hud_toggles=%ld recentres=%ld pause_keys=%ld\n", s.ui_state.ui_toggles,
                    s.ui_state.hud_toggles, s.ui_state.recentres, s.ui_state.pause_keys);
        std::printf("windows: ui_redraws=%ld end_banner_draws=%ld hmd_restores=%ld monitor_changes=%ld\n",
                    s.views.ui_redraws, s.views.end_banner_draws, s.views.display->hmdRestores(),
                    s.views.monitor_changes);
    }
    if (s.views.headless && s.o.png_every > 0) {
        std::cout << "wrote " << s.o.out << "/frame_*.png (every " << s.o.png_every << " frame(s)) and " << csv_path
                  << "\n";
    } else {
        std::cout << "wrote " << csv_path << "\n";
    }
    if (interruptSignal()) {
        std::cerr << "riftlab demo: interrupted by " << interruptSignalName() << " after " << s.timing.k
                  << " frames: kept frames.csv and the summary of those frames"
                  << (s.views.headless ? " and their PNGs" : "") << " in " << s.o.out << "/\n";
        return interruptExitCode();
    }
    return kExitOk;
}

}  // namespace riftlab::app::demo
