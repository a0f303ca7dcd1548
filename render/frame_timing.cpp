#include "render/frame_timing.hpp"

#include <cmath>

namespace riftlab::render {

double scanTime(const FrameTimingParams& params, double vsync_s, double screen_fraction) {
    return vsync_s + params.pixel_switch_s + screen_fraction * params.scanout_s;
}

FrameTiming frameTiming(const FrameTimingParams& params, double vsync_s) {
    FrameTiming t;
    t.vsync_s = vsync_s;
    t.scanout_start_s = scanTime(params, vsync_s, 0.0);
    t.scanout_end_s = scanTime(params, vsync_s, 1.0);
    for (int eye = 0; eye < 2; ++eye) {
        if (params.scan == ScanDirection::kTopToBottom) {
            t.eye_start_s[eye] = t.scanout_start_s;
            t.eye_end_s[eye] = t.scanout_end_s;
        } else {
            t.eye_start_s[eye] = scanTime(params, vsync_s, 0.5 * eye);
            t.eye_end_s[eye] = scanTime(params, vsync_s, 0.5 * (eye + 1));
        }
        t.eye_mid_s[eye] = 0.5 * (t.eye_start_s[eye] + t.eye_end_s[eye]);
    }
    return t;
}

double nextVsync(const FrameTimingParams& params, double now_s, double phase_s) {
    const double k = std::floor((now_s - phase_s) / params.vsync_period_s) + 1.0;
    double v = phase_s + k * params.vsync_period_s;
    if (v <= now_s) v += params.vsync_period_s;  // rounding at an exact boundary
    return v;
}

}  // namespace riftlab::render
