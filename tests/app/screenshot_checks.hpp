// Pixel statistics that tell a frame of the demo apart from a blank, a scene without the overlay, or an overlay
// without the scene. Regions in px of a 1280x800 frame (top-first rows); the overlay layout is TuningUi::draw()'s.
#pragma once

#include <string>

#include "render/image.hpp"

namespace riftlab::test {

struct RegionStats {
    double mean_luma = 0.0;    // 0..255
    double stddev_luma = 0.0;  // 0..255
    double saturated = 0.0;    // fraction of pixels with max - min channel > 80 (the coloured cubes and walls)
    double imgui_blue = 0.0;   // fraction of pixels in ImGui's dark-style blue (headers, sliders, checkmarks)
};

RegionStats regionStats(const render::Image& img, int x0, int y0, int x1, int y1);

// Checks a 1280x800 demo frame: the stereo scene in both eyes (between the panels) and the two overlay windows.
// Returns "" when it passes, else what is wrong.
std::string checkDemoFrame(const render::Image& img, bool expect_panels);

}  // namespace riftlab::test
