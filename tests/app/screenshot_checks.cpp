#include "tests/app/screenshot_checks.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace riftlab::test {

RegionStats regionStats(const render::Image& img, int x0, int y0, int x1, int y1) {
    RegionStats s;
    x0 = std::clamp(x0, 0, img.width);
    x1 = std::clamp(x1, 0, img.width);
    y0 = std::clamp(y0, 0, img.height);
    y1 = std::clamp(y1, 0, img.height);
    double sum = 0.0, sum2 = 0.0;
    long n = 0, sat = 0, blue = 0;
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            const std::uint8_t* p = img.pixel(x, y);
            const int r = p[0], g = p[1], b = p[2];
            const double l = 0.299 * r + 0.587 * g + 0.114 * b;
            sum += l;
            sum2 += l * l;
            ++n;
            if (std::max({r, g, b}) - std::min({r, g, b}) > 80) ++sat;
            // ImGui dark style: headers (0.26, 0.59, 0.98) at 31-80 % alpha over a dark window, sliders grab
            // (0.24, 0.52, 0.88), checkmarks (0.26, 0.59, 0.98): blue well above red, and bright enough.
            if (b > 90 && b > r + 50 && b > g + 10) ++blue;
        }
    }
    if (n == 0) return s;
    s.mean_luma = sum / double(n);
    s.stddev_luma = std::sqrt(std::max(0.0, sum2 / double(n) - s.mean_luma * s.mean_luma));
    s.saturated = double(sat) / double(n);
    s.imgui_blue = double(blue) / double(n);
    return s;
}

std::string checkDemoFrame(const render::Image& img, bool expect_panels) {
    std::ostringstream why;
    if (img.width != 1280 || img.height != 800) {
        why << "size " << img.width << "x" << img.height << ", expected 1280x800";
        return why.str();
    }
    // The scene between the two overlay windows, lower half (floor grid and cubes), in each eye.
    const RegionStats left = regionStats(img, 400, 420, 636, 760);
    const RegionStats right = regionStats(img, 644, 420, 800, 760);
    // The tuning panel (left) and the plots (right, top): ImGui windows.
    const RegionStats panel = regionStats(img, 10, 10, 380, 780);
    const RegionStats plots = regionStats(img, 830, 10, 1260, 630);
    auto fmt = [](const char* name, const RegionStats& s) {
        std::ostringstream o;
        o << name << " (mean " << s.mean_luma << ", stddev " << s.stddev_luma << ", saturated " << s.saturated
          << ", imgui blue " << s.imgui_blue << ") ";
        return o.str();
    };
    // A rendered eye: grid lines and cubes give contrast (stddev > 20) and coloured pixels (> 2 %); a blank or
    // clear-colour frame has stddev ~0 and no saturated pixels.
    if (left.stddev_luma < 20 || left.saturated < 0.02) why << "no scene in the left eye: " << fmt("left", left);
    if (right.stddev_luma < 20 || right.saturated < 0.02) why << "no scene in the right eye: " << fmt("right", right);
    if (expect_panels) {
        // The panel's headers, sliders and checkboxes are ImGui blue: several % of the panel (measured ~10 %);
        // the scene behind it alone has none (< 0.5 %).
        if (panel.imgui_blue < 0.02) why << "no tuning panel: " << fmt("panel", panel);
        if (plots.imgui_blue < 0.005) why << "no plots window: " << fmt("plots", plots);
    } else {
        if (panel.imgui_blue > 0.01) why << "a panel where none was expected: " << fmt("panel", panel);
    }
    return why.str();
}

}  // namespace riftlab::test
