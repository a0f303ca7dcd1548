// riftlab-bench windows [--frames N] [--rounds R] [--desktop-fps F]: the demo's two-window loop (app/demo/
// demo_display.hpp) needs a display with the Rift's monitor besides another: run it under scripts/x-two-monitors.sh.
// The HMD window's frame time (from one HMD swap's return to the next; the frame: the stereo scene, distortion and
// swap with interval 1) in three setups, side by side, in alternating rounds of N frames each:
//   hmd_only         one window, full screen on the Rift's monitor, nothing else drawn;
//   desktop_capped   the HMD window plus the desktop window (tuning UI over the mirror, swap interval 0) drawn on
//                    its own thread as the demo does: at most F times a second (default 30), at most a quarter of
//                    the time, and only when the desktop thread is free;
//   desktop_inline   the same, but the desktop window drawn and swapped on the loop's thread (the demo before the
//                    desktop thread);
//   desktop_every    the desktop thread given a new UI frame whenever it is free (no cap).
// Also per setup: the desktop drawings (count, median time where they run: wait for the mirror, draw, swap) and the
// time the loop itself is held per desktop redraw (the UI built, the eyes copied, the drawing handed over; inline:
// drawn and swapped too). On a CPU renderer the two windows' contexts share Mesa's one rasterizer (llvmpipe keeps
// one set of threads per process), so the desktop's pixels take rasterizer time from the HMD window's frames even
// when the loop is never held; a GPU runs them side by side.
// Prints median, p90, p99 and max (ms) per setup and name=value lines (frame_ms_median_<setup>, ...).
// Then (--demo-frames N, default 600; 0: not run) the demo itself in two windows on the DK1 emulator
// (`riftlab demo --source emulator --frames N`, its summary lines printed): the newest-sample age at the pose query,
// sample_age_ms_p50_demo / _p99_demo / _max_demo (frames.csv in a temporary folder, removed after).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/config/config.hpp"
#include "app/demo/demo_display.hpp"
#include "app/demo/demo_session.hpp"
#include "app/ui/tuning_ui.hpp"
#include "bench/bench.hpp"
#include "render/frame_timing.hpp"
#include "render/renderer.hpp"

namespace riftlab::bench {

namespace {

using Clock = std::chrono::steady_clock;

struct Setup {
    const char* name;
    bool two_windows;
    double desktop_fps;  // 0: every frame
    bool desktop_thread;
};

struct Samples {
    std::vector<double> frame_ms;   // the HMD window's frame times, the first frame of each round left out
    std::vector<double> redraw_ms;  // the desktop drawings' times where they run (thread or loop)
    std::vector<double> held_ms;    // the loop's time per desktop redraw (UI built, eyes copied, handed over or drawn)
};

// One round of `frames` HMD frames in a fresh display.
bool runRound(const Setup& setup, int frames, Samples& out) {
    app::demo::DisplayOptions d;
    d.two_windows = setup.two_windows;
    d.desktop_fps = setup.desktop_fps > 0.0 ? setup.desktop_fps : 1e9;
    d.desktop_thread = setup.desktop_thread;
    if (setup.desktop_fps <= 0.0) d.desktop_share = 1.0;
    auto display = app::demo::DemoDisplay::open(d);
    if (!display) {
        std::cerr << "riftlab-bench windows: " << display.error().message << "\n";
        return false;
    }
    if ((*display)->headless() || (setup.two_windows && !(*display)->twoWindows())) {
        std::cerr << "riftlab-bench windows: no Rift monitor besides another (run under scripts/x-two-monitors.sh)\n";
        return false;
    }
    app::demo::DemoDisplay& w = **display;
    render::RenderConfig rc;
    rc.output_width_px = w.hmdWidth();
    rc.output_height_px = w.hmdHeight();
    auto renderer = render::StereoRenderer::create(rc, render::StereoParams{});
    if (!renderer) {
        std::cerr << "riftlab-bench windows: " << renderer.error().message << "\n";
        return false;
    }
    app::AppConfig config;
    app::ui::TuningUi ui(config, "");
    render::HeadPose pose;
    pose.head_world.y = (*renderer)->scene().description().eye_height_m;
    const render::FrameTimingParams timing;
    const auto t0 = Clock::now();
    auto last = t0;
    for (int k = 0; k <= frames; ++k) {
        const double now = std::chrono::duration<double>(Clock::now() - t0).count();
        w.poll();
        w.beginHmd();
        pose.world_from_head = render::orientationFromYawPitchRollDeg(20.0 * now, 0.0, 0.0);
        (*renderer)->renderFrame(render::fixedPose(pose), render::frameTiming(timing, render::nextVsync(timing, now)),
                                 w.hmdFramebuffer());
        w.presentHmd();
        const auto t = Clock::now();
        if (k > 0) out.frame_ms.push_back(std::chrono::duration<double, std::milli>(t - last).count());
        last = t;
        if (setup.two_windows && w.uiDue(now, false)) {
            const auto u0 = Clock::now();
            w.beginUi(1.0f / 60.0f);
            w.mirror((*renderer)->eyeTexture(render::Eye::kLeft), (*renderer)->eyeTexture(render::Eye::kRight),
                     (*renderer)->eyeBufferSize().x / 2, (*renderer)->eyeBufferSize().y);
            ui.draw(w.uiWidth(), w.uiHeight());
            w.endUi();
            out.held_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - u0).count());
        }
    }
    for (const double c : w.takeDesktopCostsS()) out.redraw_ms.push_back(1e3 * c);
    w.beginHmd();
    renderer->reset();
    return true;
}

double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// The demo in two windows on the emulator for `frames` frames; prints the age's figures. False when it fails.
bool runDemo(int frames) {
    std::error_code ec;
    const std::filesystem::path out = std::filesystem::temp_directory_path(ec) / "riftlab-bench-windows-demo";
    std::filesystem::remove_all(out, ec);
    std::filesystem::create_directories(out, ec);
    if (std::FILE* f = std::fopen((out / "defaults.json").string().c_str(), "w")) {
        std::fputs("{ \"version\": 1 }\n", f);  // the defaults, whatever the user's config says
        std::fclose(f);
    }
    app::demo::DemoOptions o;
    o.source = "emulator";
    o.frames = frames;
    o.out = out.string();
    o.config_path = (out / "defaults.json").string();
    auto session = app::demo::DemoSession::open(o);
    if (!session) {
        std::cerr << "riftlab-bench windows: demo: " << session.error().message << "\n";
        return false;
    }
    app::demo::StepResult r = app::demo::StepResult::kContinue;
    while (r == app::demo::StepResult::kContinue) r = (*session)->step();
    if (r == app::demo::StepResult::kFailed) {
        std::cerr << "riftlab-bench windows: demo: " << (*session)->error() << "\n";
        return false;
    }
    std::cout.flush();
    const int rc = (*session)->finish();
    std::fflush(stdout);
    std::vector<double> ages;
    if (std::FILE* f = std::fopen((out / "frames.csv").string().c_str(), "r")) {
        char line[512];
        long frame = 0;
        double t = 0, newest = 0, age = 0;
        while (std::fgets(line, sizeof line, f)) {
            if (std::sscanf(line, "%ld,%lf,%lf,%lf", &frame, &t, &newest, &age) == 4) ages.push_back(age);
        }
        std::fclose(f);
    }
    std::filesystem::remove_all(out, ec);
    if (rc != 0 || ages.empty()) return false;
    std::sort(ages.begin(), ages.end());
    const auto rank = [&](double q) {  // nearest rank, as the demo's summary
        const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(ages.size())));
        return ages[std::clamp<std::size_t>(k, 1, ages.size()) - 1];
    };
    std::printf("sample_age_ms_p50_demo=%.3f\nsample_age_ms_p99_demo=%.3f\nsample_age_ms_max_demo=%.3f\n", rank(0.5),
                rank(0.99), ages.back());
    return true;
}

}  // namespace

int benchWindows(const std::vector<std::string>& args) {
    int frames = 120, rounds = 3, demo_frames = 600;
    double desktop_fps = 30.0;
    for (std::size_t i = 0; i + 1 < args.size(); i += 2) {
        if (args[i] == "--frames")
            frames = std::max(2, std::atoi(args[i + 1].c_str()));
        else if (args[i] == "--rounds")
            rounds = std::max(1, std::atoi(args[i + 1].c_str()));
        else if (args[i] == "--demo-frames")
            demo_frames = std::max(0, std::atoi(args[i + 1].c_str()));
        else if (args[i] == "--desktop-fps")
            desktop_fps = std::max(1.0, std::atof(args[i + 1].c_str()));
        else {
            std::cerr << "riftlab-bench windows: unknown option " << args[i] << "\n";
            return 2;
        }
    }
    const Setup setups[] = {{"hmd_only", false, 0.0, true},
                            {"desktop_capped", true, desktop_fps, true},
                            {"desktop_inline", true, desktop_fps, false},
                            {"desktop_every", true, 0.0, true}};
    std::map<std::string, Samples> samples;
    for (int r = 0; r < rounds; ++r) {
        for (const Setup& s : setups) {
            if (!runRound(s, frames, samples[s.name])) return 1;
        }
    }
    std::printf("HMD window frame time, ms (%d rounds of %d frames per setup, alternating; desktop cap %.0f Hz)\n",
                rounds, frames, desktop_fps);
    std::printf("%-16s %8s %8s %8s %8s   %-24s %s\n", "setup", "median", "p90", "p99", "max", "desktop redraws (n, ms)",
                "loop held per redraw (median, max ms)");
    for (const Setup& s : setups) {
        const Samples& v = samples[s.name];
        std::printf("%-16s %8.2f %8.2f %8.2f %8.2f   %5zu, %-16.2f %.2f, %.2f\n", s.name, quantile(v.frame_ms, 0.5),
                    quantile(v.frame_ms, 0.9), quantile(v.frame_ms, 0.99), quantile(v.frame_ms, 1.0),
                    v.redraw_ms.size(), quantile(v.redraw_ms, 0.5), quantile(v.held_ms, 0.5), quantile(v.held_ms, 1.0));
    }
    for (const Setup& s : setups) {
        const Samples& v = samples[s.name];
        std::printf("frame_ms_median_%s=%.3f\nframe_ms_p99_%s=%.3f\nheld_ms_median_%s=%.3f\n", s.name,
                    quantile(v.frame_ms, 0.5), s.name, quantile(v.frame_ms, 0.99), s.name, quantile(v.held_ms, 0.5));
    }
    std::fflush(stdout);
    if (demo_frames > 0 && !runDemo(demo_frames)) return 1;
    return 0;
}

}  // namespace riftlab::bench
