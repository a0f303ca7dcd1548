// `riftlab render`'s body (app/commands/render.hpp): headless (OSMesa) one PNG for a fixed pose or a PNG sequence
// from a sample source, printing per frame the age of the newest sample behind each pose and the prediction horizon;
// with a display a window. Times in s on the source's timeline.
#include "app/commands/render.hpp"

#include <imgui.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/common/exit_codes.hpp"
#include "app/common/interrupt.hpp"
#include "app/common/pose_bridge.hpp"
#include "app/demo/demo_output.hpp"
#include "app/platform/gl_context.hpp"
#include "app/platform/imgui_gl_backend.hpp"
#include "app/platform/overlay_demo.hpp"
#include "app/platform/window.hpp"
#include "app/plot/png_plot.hpp"
#include "app/sources/device_source.hpp"
#include "app/sources/source_factory.hpp"
#include "render/frame_timing.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "tracker/tracker.hpp"

namespace riftlab::app::demo {

namespace {

// "yaw=30,pitch=-10,roll=5" (degrees; missing keys are 0).
Expected<glm::quat> parsePose(const std::string& text) {
    double ypr[3] = {0.0, 0.0, 0.0};
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        if (item.empty()) continue;
        const auto eq = item.find('=');
        if (eq == std::string::npos) {
            return makeError(ErrorCode::kInvalidArgument, "pose item '" + item + "' is not key=value (yaw|pitch|roll)");
        }
        const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (end == value.c_str() || *end != '\0' || !std::isfinite(v)) {
            return makeError(ErrorCode::kInvalidArgument, "pose value '" + value + "' is not a number of degrees");
        }
        if (key == "yaw")
            ypr[0] = v;
        else if (key == "pitch")
            ypr[1] = v;
        else if (key == "roll")
            ypr[2] = v;
        else
            return makeError(ErrorCode::kInvalidArgument, "pose key '" + key + "' is not yaw, pitch or roll");
    }
    return render::orientationFromYawPitchRollDeg(ypr[0], ypr[1], ypr[2]);
}

render::StereoParams stereoParams(const RenderOptions& o) {
    render::StereoParams p;
    p.distortion_enabled = !o.no_distortion;
    p.chroma_enabled = !o.no_chroma;
    p.ipd_enabled = !o.no_ipd;
    p.ipd_m = o.ipd_m;
    p.timewarp_enabled = o.timewarp;
    p.timewarp_per_scanline = o.timewarp_mode == "scanline";
    p.render_target_scale = o.render_scale;
    return p;
}

// The ImGui context and backend for --ui, created after the GL context. platform: the window whose input and size
// ImGui follows (nullptr headless: a fixed display of the frame's size).
struct Overlay {
    platform::ImGuiGlBackend backend;
    platform::GlContext* platform = nullptr;
    bool active = false;
    Expected<void> init() {
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
        ImGui::StyleColorsDark();
        auto ok = backend.init();
        active = ok.ok();
        return ok;
    }
    void draw(int w, int h, const std::string& l1, const std::string& l2) {
        backend.newFrame();
        if (platform != nullptr) {
            platform->uiNewFrame(1.0f / 60.0f);
        } else {
            platform::headlessNewFrame(static_cast<float>(w), static_cast<float>(h), 1.0f / 60.0f);
        }
        ImGui::NewFrame();
        platform::drawOverlayDemo(l1, l2);
        ImGui::Render();
        backend.render(ImGui::GetDrawData());
    }
    ~Overlay() {
        if (platform != nullptr) platform->shutdownUi();
        if (active) {
            backend.shutdown();
            ImGui::DestroyContext();
        }
    }
};

std::string framePath(const std::string& dir, int k) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%04d.png", k);
    return (std::filesystem::path(dir) / name).string();
}

// One fixed-pose frame, headless.
int renderFixed(const RenderOptions& o, render::StereoRenderer& renderer, GLuint target, Overlay* overlay) {
    auto pose_q = parsePose(o.pose);
    if (!pose_q) {
        std::cerr << "riftlab render: --pose: " << pose_q.error().message << "\n";
        return kExitUsage;
    }
    std::optional<glm::quat> warp;
    if (!o.warp.empty() && !o.timewarp) {  // it would be ignored (issue 27, low items)
        std::cerr << "riftlab render: --warp is the turn that timewarp corrects: it needs --timewarp\n";
        return kExitUsage;
    }
    if (!o.warp.empty()) {
        auto w = parsePose(o.warp);
        if (!w) {
            std::cerr << "riftlab render: --warp: " << w.error().message << "\n";
            return kExitUsage;
        }
        warp = *w;
    }
    render::HeadPose base;
    base.world_from_head = *pose_q;
    base.head_world.y = renderer.scene().description().eye_height_m;
    bool warped = false;
    // With --warp the re-read before distortion sees the head turned further: what timewarp must correct.
    const render::PoseProvider poses = [&](double t_s) {
        render::HeadPose p = base;
        p.display_t_s = t_s;
        if (warped && warp) p.world_from_head = base.world_from_head * *warp;
        return p;
    };
    const render::FrameTiming timing = render::frameTiming(render::FrameTimingParams{}, 0.0);
    renderer.renderFrame(poses, timing, target, [&] { warped = true; });
    if (overlay != nullptr) overlay->draw(o.width, o.height, "pose " + o.pose, "headless (OSMesa)");
    const render::Image img = render::readPixels(target, o.width, o.height);
    if (auto ok = plot::writePngFile(o.out, img.width, img.height, img.rgb.data()); !ok) {
        std::cerr << "riftlab render: " << ok.error().message << "\n";
        return kExitFailure;
    }
    if (!o.quiet) std::cout << "wrote " << o.out << " (" << o.width << "x" << o.height << ")\n";
    return kExitOk;
}

// A sequence from a sample source, headless: time is stepped (the source is read up to the clock), and the clock
// advances by the real time spent rendering, so sample ages reflect this machine's render time.
int renderSequence(const RenderOptions& o, render::StereoRenderer& renderer, GLuint target, Overlay* overlay) {
    auto spec = parseSourceSpec(o.source);
    if (!spec) {
        std::cerr << "riftlab render: --source: " << spec.error().message << "\n";
        return kExitUsage;
    }
    SourceOptions source_options;
    source_options.realtime = false;
    auto opened = openSource(*spec, source_options);
    if (!opened) {
        std::cerr << "riftlab render: " << opened.error().message << "\n";
        return kExitFailure;
    }
    SampleSource& source = *opened->source;
    if (!o.quiet && !opened->first_line.empty()) std::cout << opened->first_line << "\n";
    // The display optics: from the display report when the source is a DK1 (or the emulator), else the defaults.
    const DisplayOpticsChoice display = displayOpticsFor(source);
    if (!o.quiet) std::cout << display.line << "\n";
    if (display.from_report) {
        render::StereoParams p = renderer.params();
        p.optics = display.optics;
        if (auto ok = renderer.setParams(p); !ok) {
            std::cerr << "riftlab render: display optics from the device: " << ok.error().message << "\n";
            return kExitFailure;
        }
    }
    if (!o.out.empty()) {
        // As the demo's folder: frame_NNNN.png that riftlab did not write there are refused, not overwritten.
        auto prepared = prepareDemoOutDir(o.out);
        if (!prepared) {
            std::cerr << "riftlab render: " << prepared.error().message << "\n";
            return kExitFailure;
        }
    }

    tracker::Tracker tracker;
    const glm::vec3 rest(0.0f, renderer.scene().description().eye_height_m, 0.0f);
    std::vector<tracker::ImuSample> buffer;
    double sim_now = 0.0;
    const auto drain = [&](double now_s) {
        buffer.clear();
        source.read(now_s, buffer);
        for (const auto& s : buffer) tracker.addSample(s);
    };
    drain(0.1);  // let the filter see a first bit of data
    sim_now = 0.1;

    const render::FrameTimingParams timing_params;
    using Clock = std::chrono::steady_clock;
    double worst_distortion_age_ms = 0.0;
    int printed = 0;             // frames rendered
    installInterruptHandlers();  // SIGINT / SIGTERM: the current frame finished and written, then 130 / 143
    for (int k = 0; k < o.frames && !interruptSignal(); ++k) {
        const double frame_start = std::max(sim_now, 0.1 + k * timing_params.vsync_period_s);
        const auto wall0 = Clock::now();
        const auto clock = [&] { return frame_start + std::chrono::duration<double>(Clock::now() - wall0).count(); };
        const render::PoseProvider poses = [&](double t_s) {
            const double now = clock();
            drain(now);
            render::HeadPose p = toRenderPose(tracker.headPose(t_s), rest);
            p.query_t_s = now;
            p.newest_sample_t_s = tracker.diagnostics().newest_t_s;
            return p;
        };
        // The frame being drawn now is scanned out at the next vsync.
        const render::FrameTiming timing =
            render::frameTiming(timing_params, render::nextVsync(timing_params, frame_start));
        double distortion_start = 0.0;
        const render::FrameReport report =
            renderer.renderFrame(poses, timing, target, [&] { distortion_start = clock(); });
        sim_now = clock();
        // The pose the distortion pass uses: the re-read one with timewarp, else the scene's.
        const render::HeadPose& used = report.timewarp_applied ? report.warp_start[0] : report.scene_pose[0];
        const double scene_age_ms = (report.scene_pose[0].query_t_s - report.scene_pose[0].newest_sample_t_s) * 1e3;
        const double scene_horizon_ms = (timing.eye_mid_s[0] - report.scene_pose[0].newest_sample_t_s) * 1e3;
        const double distortion_age_ms = (distortion_start - used.newest_sample_t_s) * 1e3;
        const double distortion_horizon_ms =
            ((report.timewarp_applied ? report.warp_end[0].display_t_s : timing.eye_mid_s[0]) -
             used.newest_sample_t_s) *
            1e3;
        worst_distortion_age_ms = std::max(worst_distortion_age_ms, distortion_age_ms);
        if (overlay != nullptr) {
            char l1[96];
            std::snprintf(l1, sizeof(l1), "frame %d  t %.3f s", k, frame_start);
            overlay->draw(o.width, o.height, l1, source.description());
        }
        if (!o.out.empty()) {
            const render::Image img = render::readPixels(target, o.width, o.height);
            if (auto ok = plot::writeFramePng(framePath(o.out, k), img.width, img.height, img.rgb.data()); !ok) {
                std::cerr << "riftlab render: " << ok.error().message << "\n";
                return kExitFailure;
            }
        }
        if (!o.quiet) {
            // Late: the distortion pass started after the frame's scan-out began (it missed its vsync).
            const bool late = distortion_start > timing.vsync_s;
            std::printf(
                "frame %d vsync_s=%.4f scene: sample_age_ms=%.2f horizon_ms=%.2f | distortion%s: "
                "sample_age_ms=%.2f horizon_ms=%.2f%s\n",
                k, timing.vsync_s, scene_age_ms, scene_horizon_ms, report.timewarp_applied ? " (timewarp)" : "",
                distortion_age_ms, distortion_horizon_ms, late ? " LATE (missed its vsync)" : "");
        }
        ++printed;
        if (source.finished()) break;
    }
    std::printf("frames=%d timewarp=%d distortion_sample_age_ms_max=%.2f\n", printed, o.timewarp ? 1 : 0,
                worst_distortion_age_ms);
    if (!o.out.empty() && !o.quiet) std::cout << "wrote " << o.out << "/frame_*.png\n";
    if (interruptSignal()) {
        std::cerr << "riftlab render: interrupted by " << interruptSignalName() << " after " << printed << " frames"
                  << (o.out.empty() ? "" : ", each written to " + o.out + "/") << "\n";
        return interruptExitCode();
    }
    return kExitOk;
}

int fail(const Error& error) {
    std::cerr << "riftlab render: " << error.message << "\n";
    return kExitFailure;
}

Expected<std::unique_ptr<render::StereoRenderer>> makeRenderer(const RenderOptions& o, int width, int height) {
    render::RenderConfig config;
    config.shader_dir = o.shader_dir;
    config.scene_path = o.scene;
    config.output_width_px = width;
    config.output_height_px = height;
    return render::StereoRenderer::create(config, stereoParams(o));
}

int runHeadless(const RenderOptions& o) {
    auto ctx = platform::createOsmesaContext(o.width, o.height);
    if (!ctx) return fail(ctx.error());
    auto renderer = makeRenderer(o, o.width, o.height);
    if (!renderer) return fail(renderer.error());
    auto target = render::makeRenderTarget(o.width, o.height, false);
    if (!target) return fail(target.error());
    std::unique_ptr<Overlay> overlay;
    if (o.ui) {
        overlay = std::make_unique<Overlay>();
        if (auto ok = overlay->init(); !ok) return fail(ok.error());
    }
    const GLuint fbo = target->framebuffer.id();
    if (o.source.empty()) return renderFixed(o, **renderer, fbo, overlay.get());
    return renderSequence(o, **renderer, fbo, overlay.get());
}

int runWindow(const RenderOptions& o) {
    platform::WindowOptions w;
    w.width_px = o.width;
    w.height_px = o.height;
    w.title = "riftlab render";
    auto ctx = platform::createWindow(w);
    if (!ctx) return fail(ctx.error());
    auto renderer = makeRenderer(o, (*ctx)->width(), (*ctx)->height());
    if (!renderer) return fail(renderer.error());
    auto pose_q = parsePose(o.pose);
    if (!pose_q) {
        std::cerr << "riftlab render: --pose: " << pose_q.error().message << "\n";
        return kExitUsage;
    }
    std::unique_ptr<Overlay> overlay;
    if (o.ui) {
        overlay = std::make_unique<Overlay>();
        if (auto ok = overlay->init(); !ok) return fail(ok.error());
        overlay->platform = ctx->get();
        overlay->platform->initUi();
    }
    render::HeadPose base;
    base.world_from_head = *pose_q;
    base.head_world.y = (*renderer)->scene().description().eye_height_m;
    const auto start = std::chrono::steady_clock::now();
    const render::FrameTimingParams timing_params;
    for (int k = 0; (o.frames <= 0 || k < o.frames) && (*ctx)->poll(); ++k) {
        const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (auto ok = (*renderer)->setOutputSize((*ctx)->width(), (*ctx)->height()); !ok) break;
        (*renderer)->renderFrame(render::fixedPose(base),
                                 render::frameTiming(timing_params, render::nextVsync(timing_params, now)), 0);
        if (overlay) overlay->draw((*ctx)->width(), (*ctx)->height(), "pose " + o.pose, "window (GLFW)");
        (*ctx)->present();
    }
    return kExitOk;
}

}  // namespace

int runRender(const RenderOptions& o) {
    if (o.headless && o.out.empty() && o.source.empty()) {
        std::cerr << "riftlab render: --headless needs --out FILE.png (or a folder with --source)\n";
        return kExitUsage;
    }
    if (o.headless && !o.source.empty() && o.frames == 0) {
        std::cerr << "riftlab render: --frames 0 means until the window is closed; --headless needs 1 or more\n";
        return kExitUsage;
    }
    if (o.width % 2 != 0) {
        std::cerr << "riftlab render: --width must be even (two eyes side by side)\n";
        return kExitUsage;
    }
    return o.headless ? runHeadless(o) : runWindow(o);
}

}  // namespace riftlab::app::demo
