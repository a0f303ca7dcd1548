// Frame-timing model: when each part of a frame will be seen. Pure (no clock). Times in s, in the caller's time base
// (the same one the pose provider uses). The DK1 panel is a 60 Hz rolling-scan LCD, scanned top to bottom over
// both eyes at once (SDK 0.3.x: first-to-last scan line 0.016580 s, pixel settle 0.015 s).
#pragma once

#include <array>

namespace riftlab::render {

enum class ScanDirection {
    kTopToBottom,  // DK1: rows from top to bottom, both eyes at once
    kLeftToRight,  // a rotated panel (DK2-style): the left eye is scanned before the right
};

struct FrameTimingParams {
    double vsync_period_s = 1.0 / 60.0;  // s, frame period (DK1: 60 Hz)
    double scanout_s = 0.016580;         // s, first to last scan line (SDK 0.3.x DK1 value)
    // s, from a row being scanned to its pixels being seen: half of the DK1's 0.015 s pixel settle time, i.e. the
    // middle of the LCD's switching (the photons that count for the eye arrive while the pixel changes).
    double pixel_switch_s = 0.0075;
    ScanDirection scan = ScanDirection::kTopToBottom;
};

// When the parts of one frame are seen (all absolute times, s).
struct FrameTiming {
    double vsync_s = 0.0;                 // scan-out of this frame starts
    double scanout_start_s = 0.0;         // first row seen (vsync + pixel switch)
    double scanout_end_s = 0.0;           // last row seen
    std::array<double, 2> eye_start_s{};  // first row of each eye seen [left, right]
    std::array<double, 2> eye_end_s{};    // last row of each eye seen
    std::array<double, 2> eye_mid_s{};    // middle of each eye: the time its scene pose is predicted for
};

// The timing of the frame whose scan-out starts at vsync_s.
FrameTiming frameTiming(const FrameTimingParams& params, double vsync_s);

// The time the row at screen_fraction (0 = first row scanned, 1 = last) of the frame starting at vsync_s is seen.
double scanTime(const FrameTimingParams& params, double vsync_s, double screen_fraction);

// The first vsync strictly after now_s, for a display whose vsyncs fall at phase_s + k * period.
double nextVsync(const FrameTimingParams& params, double now_s, double phase_s = 0.0);

}  // namespace riftlab::render
