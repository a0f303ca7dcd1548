// FrameTimingTest: when each part of a DK1 frame is seen.
#include <catch2/catch.hpp>

#include "render/frame_timing.hpp"

using namespace riftlab::render;
using Catch::Matchers::WithinAbs;

TEST_CASE("DK1 top-to-bottom scan-out: both eyes over the whole scan", "[render][timing]") {
    const FrameTimingParams p;  // 60 Hz, 16.58 ms scan, 7.5 ms pixel switch
    const FrameTiming t = frameTiming(p, 2.0);
    CHECK_THAT(t.scanout_start_s, WithinAbs(2.0075, 1e-12));
    CHECK_THAT(t.scanout_end_s, WithinAbs(2.0075 + 0.016580, 1e-12));
    for (int e = 0; e < 2; ++e) {
        CHECK_THAT(t.eye_start_s[e], WithinAbs(t.scanout_start_s, 1e-12));
        CHECK_THAT(t.eye_end_s[e], WithinAbs(t.scanout_end_s, 1e-12));
        CHECK_THAT(t.eye_mid_s[e], WithinAbs(2.0075 + 0.00829, 1e-12));
    }
    CHECK_THAT(scanTime(p, 2.0, 0.25), WithinAbs(2.0075 + 0.25 * 0.016580, 1e-12));
}

TEST_CASE("A left-to-right panel scans the left eye first", "[render][timing]") {
    FrameTimingParams p;
    p.scan = ScanDirection::kLeftToRight;
    p.pixel_switch_s = 0.0;
    const FrameTiming t = frameTiming(p, 0.0);
    CHECK_THAT(t.eye_start_s[0], WithinAbs(0.0, 1e-12));
    CHECK_THAT(t.eye_end_s[0], WithinAbs(0.5 * p.scanout_s, 1e-12));
    CHECK_THAT(t.eye_start_s[1], WithinAbs(0.5 * p.scanout_s, 1e-12));
    CHECK_THAT(t.eye_mid_s[1] - t.eye_mid_s[0], WithinAbs(0.5 * p.scanout_s, 1e-12));
}

TEST_CASE("nextVsync is the first vsync strictly after now", "[render][timing]") {
    const FrameTimingParams p;
    CHECK_THAT(nextVsync(p, 0.001), WithinAbs(1.0 / 60.0, 1e-12));
    CHECK_THAT(nextVsync(p, 0.0), WithinAbs(1.0 / 60.0, 1e-12));
    CHECK(nextVsync(p, 10.0 / 60.0) > 10.0 / 60.0);
    CHECK_THAT(nextVsync(p, 10.0 / 60.0 + 1e-6), WithinAbs(11.0 / 60.0, 1e-9));
    CHECK_THAT(nextVsync(p, 0.02, 0.005), WithinAbs(0.005 + 1.0 / 60.0, 1e-12));  // vsyncs at 0.005, 0.0217
    CHECK_THAT(nextVsync(p, 0.022, 0.005), WithinAbs(0.005 + 2.0 / 60.0, 1e-12));
}
