// riftlab-bench render [--frames N] [--width W --height H] [--csv FILE]: the DK1 stereo frame headless on OSMesa
// (llvmpipe, CPU).
// Times, as medians over N frames, with glFinish between stages so each stage's work is counted where it happens:
// the scene per eye, the distortion pass, the whole frame (scene x2 + distortion, one glFinish at the end, as a
// swap would), and the whole frame with per-scan-line timewarp. llvmpipe's thread count follows LP_NUM_THREADS
// (default: the number of CPUs). --csv FILE also writes every measured frame's stage times, one row per frame with
// the seconds since the first, so that a long run's medians can be pooled or followed over time.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/common/atomic_file.hpp"
#include "app/platform/gl_context.hpp"
#include "bench/bench.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"

namespace riftlab::bench {

namespace {

using Clock = std::chrono::steady_clock;

// CPU time of the whole process (all llvmpipe threads), ms: on a shared machine, wall time depends on the load;
// this does not, and CPU / thread count approximates the wall time on idle cores.
double processCpuMs() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(std::min<double>(v.size() - 1, std::floor(q * (v.size() - 1) + 0.5)))];
}

}  // namespace

int benchRender(const std::vector<std::string>& args) {
    int frames = 120, width = 1280, height = 800;
    std::string shader_dir, scene_path;  // empty: from the data dir (render/data_dir.hpp)
    double render_scale = 1.0;
    std::string csv_path;
    for (size_t i = 0; i < args.size(); ++i) {
        const auto next = [&](int& v) {
            if (i + 1 >= args.size()) return false;
            v = std::atoi(args[++i].c_str());
            return v > 0;
        };
        bool ok = true;
        if (args[i] == "--frames")
            ok = next(frames);
        else if (args[i] == "--width")
            ok = next(width);
        else if (args[i] == "--height")
            ok = next(height);
        else if (args[i] == "--shader-dir" && i + 1 < args.size())
            shader_dir = args[++i];
        else if (args[i] == "--scene" && i + 1 < args.size())
            scene_path = args[++i];
        else if (args[i] == "--csv" && i + 1 < args.size())
            csv_path = args[++i];
        else if (args[i] == "--render-scale" && i + 1 < args.size()) {
            render_scale = std::atof(args[++i].c_str());
            ok = render_scale > 0.1 && render_scale <= 4.0;
        } else
            ok = false;
        if (!ok) {
            std::cerr << "usage: riftlab-bench render [--frames N] [--width W] [--height H] [--render-scale S] "
                         "[--shader-dir DIR] [--scene FILE] [--csv FILE]\n";
            return 2;
        }
    }
    // In memory (closed on every early return), written at the end through the output primitive
    // (app/common/atomic_file.hpp).
    char* csv_text = nullptr;
    std::size_t csv_size = 0;
    std::unique_ptr<char, void (*)(char*)> csv_text_owner(nullptr, [](char* p) { std::free(p); });
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> csv_file(nullptr, [](std::FILE* f) { return std::fclose(f); });
    if (!csv_path.empty()) {
        if (auto t = app::resolveOutput(csv_path); !t) {
            std::cerr << "riftlab-bench render: " << t.error().message << "\n";
            return 1;
        }
        csv_file.reset(::open_memstream(&csv_text, &csv_size));
        if (!csv_file) {
            std::cerr << "riftlab-bench render: cannot write " << csv_path << ": " << std::strerror(errno) << "\n";
            return 1;
        }
        std::fprintf(csv_file.get(),
                     "frame,t_s,scene_left_ms,scene_right_ms,distortion_ms,distortion_timewarp_ms,"
                     "frame_ms,frame_timewarp_ms,frame_cpu_ms\n");
    }
    std::FILE* const csv = csv_file.get();
    auto ctx = app::platform::createOsmesaContext(width, height);
    if (!ctx) {
        std::cerr << "riftlab-bench render: " << ctx.error().message << "\n";
        return 1;
    }
    render::RenderConfig config;
    config.output_width_px = width;
    config.output_height_px = height;
    config.shader_dir = shader_dir;
    config.scene_path = scene_path;
    render::StereoParams params;
    params.render_target_scale = render_scale;
    auto created = render::StereoRenderer::create(config, params);
    if (!created) {
        std::cerr << "riftlab-bench render: " << created.error().message << "\n";
        return 1;
    }
    render::StereoRenderer& r = **created;
    auto target = render::makeRenderTarget(width, height, false);
    if (!target) {
        std::cerr << "riftlab-bench render: " << target.error().message << "\n";
        return 1;
    }
    const GLuint fbo = target->framebuffer.id();
    const char* lp = std::getenv("LP_NUM_THREADS");
    std::printf("renderer: %s (%s)\n", (*ctx)->glInfo().renderer.c_str(), (*ctx)->glInfo().version.c_str());
    std::printf("output %dx%d, eye buffer %dx%d (distortion scale %.4f), scene %d triangles, LP_NUM_THREADS=%s\n",
                width, height, r.eyeBufferSize().x, r.eyeBufferSize().y, r.derived().distortion_scale,
                r.scene().triangleCount(), lp ? lp : "(default: CPU count)");
    {
        const render::LensArea& area = r.lensArea(render::Eye::kLeft);
        const auto& cover = r.lensCover(render::Eye::kLeft);
        long covered = 0, curved = 0;
        const render::PixelRect& vp = area.viewport;
        for (int y = vp.y; y < vp.y + vp.height; ++y) {
            for (int x = vp.x; x < vp.x + vp.width; ++x) covered += render::coverContains(cover, x, y) ? 1 : 0;
        }
        for (const render::CoverBand& b : cover) curved += b.follows_curve ? 1 : 0;
        std::printf(
            "distortion: per fragment, %zu triangles per eye, each under a scissor band (%ld with sides on the "
            "lens area's curve), covering %.1f %% of the eye's pixels, render scale %.2f\n",
            cover.size(), curved, 100.0 * static_cast<double>(covered) / (static_cast<double>(vp.width) * vp.height),
            render_scale);
        std::printf("scene: %s\n",
                    r.scene().layout().painter_ok
                        ? "back to front without a depth buffer (painter's order; depth test as fallback)"
                        : ("depth test (" + r.scene().layout().painter_off_reason + ")").c_str());
    }

    // A head turning at 100 deg/s, so every frame is different.
    const float eye_height = r.scene().description().eye_height_m;
    const auto poseAt = [eye_height](double t_s) {
        render::HeadPose p;
        p.world_from_head = render::orientationFromYawPitchRollDeg(100.0 * t_s, 10.0 * std::sin(t_s), 0.0);
        p.head_world.y = eye_height;
        p.display_t_s = t_s;
        return p;
    };
    const render::FrameTimingParams timing_params;

    std::vector<double> eye_l, eye_r, dist, dist_tw, frame, frame_tw, frame_cpu;
    const int warmup = 5;
    Clock::time_point first_frame{};
    for (int k = -warmup; k < frames; ++k) {
        const double vsync = (k + warmup) * timing_params.vsync_period_s;
        const render::FrameTiming timing = render::frameTiming(timing_params, vsync);
        const std::array<render::HeadPose, 2> pose = {poseAt(timing.eye_mid_s[0]), poseAt(timing.eye_mid_s[1])};
        const std::array<render::HeadPose, 2> ws = {poseAt(timing.eye_start_s[0]), poseAt(timing.eye_start_s[1])};
        const std::array<render::HeadPose, 2> we = {poseAt(timing.eye_end_s[0]), poseAt(timing.eye_end_s[1])};

        // Stages, each finished on its own.
        glFinish();
        const Clock::time_point t_frame = Clock::now();
        auto t0 = t_frame;
        r.renderEye(render::Eye::kLeft, pose[0]);
        glFinish();
        const double l = msSince(t0);
        t0 = Clock::now();
        r.renderEye(render::Eye::kRight, pose[1]);
        glFinish();
        const double rr = msSince(t0);
        t0 = Clock::now();
        r.distort(fbo, pose, nullptr, nullptr);
        glFinish();
        const double d = msSince(t0);
        t0 = Clock::now();
        r.distort(fbo, pose, &ws, &we);
        glFinish();
        const double dtw = msSince(t0);

        // Whole frames as an application draws them.
        render::StereoParams p = r.params();
        p.timewarp_enabled = false;
        (void)r.setParams(p);
        t0 = Clock::now();
        const double c0 = processCpuMs();
        r.renderFrame(poseAt, timing, fbo);
        glFinish();
        const double f = msSince(t0);
        const double fc = processCpuMs() - c0;
        p.timewarp_enabled = true;
        p.timewarp_per_scanline = true;
        (void)r.setParams(p);
        t0 = Clock::now();
        r.renderFrame(poseAt, timing, fbo);
        glFinish();
        const double ftw = msSince(t0);
        if (k < 0) continue;
        if (k == 0) first_frame = t_frame;
        if (csv) {
            std::fprintf(csv, "%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", k,
                         std::chrono::duration<double>(t_frame - first_frame).count(), l, rr, d, dtw, f, ftw, fc);
        }
        eye_l.push_back(l);
        eye_r.push_back(rr);
        dist.push_back(d);
        dist_tw.push_back(dtw);
        frame.push_back(f);
        frame_cpu.push_back(fc);
        frame_tw.push_back(ftw);
    }
    // Read-back (headless only; a window swaps instead), for scale.
    auto t0 = Clock::now();
    const render::Image img = render::readPixels(fbo, width, height);
    const double readback = msSince(t0);

    const double m_frame = median(frame), m_frame_tw = median(frame_tw);
    std::printf("%d frames (median, p90), ms:\n", frames);
    std::printf("  scene, left eye          %7.2f  %7.2f\n", median(eye_l), percentile(eye_l, 0.9));
    std::printf("  scene, right eye         %7.2f  %7.2f\n", median(eye_r), percentile(eye_r, 0.9));
    std::printf("  distortion               %7.2f  %7.2f\n", median(dist), percentile(dist, 0.9));
    std::printf("  distortion + timewarp    %7.2f  %7.2f\n", median(dist_tw), percentile(dist_tw, 0.9));
    std::printf("  full frame               %7.2f  %7.2f   (budget 16.67 at 60 Hz: %s)\n", m_frame,
                percentile(frame, 0.9), m_frame < 1000.0 / 60.0 ? "met" : "NOT met");
    std::printf("  full frame + timewarp    %7.2f  %7.2f\n", m_frame_tw, percentile(frame_tw, 0.9));
    std::printf("  full frame, CPU time     %7.2f  %7.2f   (all threads; the load-independent cost)\n",
                median(frame_cpu), percentile(frame_cpu, 0.9));
    std::printf("  read-back %dx%d          %7.2f (once; not part of the frame)\n", img.width, img.height, readback);
    std::printf("render_scene_left_ms_median=%.3f\n", median(eye_l));
    std::printf("render_scene_right_ms_median=%.3f\n", median(eye_r));
    std::printf("render_distortion_ms_median=%.3f\n", median(dist));
    std::printf("render_timewarp_extra_ms=%.3f\n", median(dist_tw) - median(dist));
    std::printf("render_frame_timewarp_ms_median=%.3f\n", m_frame_tw);
    std::printf("render_frame_cpu_ms_median=%.3f\n", median(frame_cpu));
    std::printf("render_frame_ms_median=%.3f\n", m_frame);
    if (csv) {
        const bool write_failed = std::ferror(csv) != 0;
        const bool closed = std::fclose(csv_file.release()) == 0;
        csv_text_owner.reset(csv_text);
        if (!closed || write_failed) {
            std::cerr << "riftlab-bench render: writing " << csv_path << " failed\n";
            return 1;
        }
        if (auto ok = app::writeFileAtomic(csv_path, std::string_view(csv_text, csv_size)); !ok) {
            std::cerr << "riftlab-bench render: " << ok.error().message << "\n";
            return 1;
        }
        std::printf("per-frame times: %s (%zu frames)\n", csv_path.c_str(), frame.size());
    }
    return 0;
}

}  // namespace riftlab::bench
