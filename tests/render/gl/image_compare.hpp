// Image comparison for the golden tests (Magnum's max and mean per-channel delta), and the diff image written on
// failure. Values are 8-bit channel deltas (0..255).
#pragma once

#include <string>

#include "render/image.hpp"

namespace riftlab::test {

// The golden-image thresholds (8-bit channel deltas; why these values: test_golden_scene.cpp), shared with
// riftlab_golden_compare (the installed-package check in scripts/ci/package_check.sh).
inline constexpr int kGoldenMaxDelta = 128;
inline constexpr double kGoldenMeanDelta = 0.6;

struct ImageDelta {
    bool same_size = false;
    int max_delta = 0;        // largest |a - b| over all pixels and channels
    double mean_delta = 0.0;  // mean |a - b| over all pixels and channels
    render::Image diff;       // |a - b| per channel, amplified x4 for viewing
};

ImageDelta compareImages(const render::Image& actual, const render::Image& expected);

// Mean |a - b| over the rectangle [x0, x1) x [y0, y1) (top-first rows).
double meanDeltaIn(const render::Image& a, const render::Image& b, int x0, int y0, int x1, int y1);

}  // namespace riftlab::test
