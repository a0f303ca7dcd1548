#include "image_compare.hpp"

#include <algorithm>
#include <cstdlib>

namespace riftlab::test {

ImageDelta compareImages(const render::Image& actual, const render::Image& expected) {
    ImageDelta d;
    d.same_size =
        actual.width == expected.width && actual.height == expected.height && actual.rgb.size() == expected.rgb.size();
    if (!d.same_size) return d;
    d.diff.width = actual.width;
    d.diff.height = actual.height;
    d.diff.rgb.resize(actual.rgb.size());
    long long sum = 0;
    for (size_t i = 0; i < actual.rgb.size(); ++i) {
        const int delta = std::abs(static_cast<int>(actual.rgb[i]) - static_cast<int>(expected.rgb[i]));
        d.max_delta = std::max(d.max_delta, delta);
        sum += delta;
        d.diff.rgb[i] = static_cast<std::uint8_t>(std::min(255, delta * 4));
    }
    d.mean_delta = static_cast<double>(sum) / static_cast<double>(actual.rgb.size());
    return d;
}

double meanDeltaIn(const render::Image& a, const render::Image& b, int x0, int y0, int x1, int y1) {
    long long sum = 0, n = 0;
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            for (int c = 0; c < 3; ++c) {
                sum += std::abs(static_cast<int>(a.pixel(x, y)[c]) - static_cast<int>(b.pixel(x, y)[c]));
                ++n;
            }
        }
    }
    return n > 0 ? static_cast<double>(sum) / static_cast<double>(n) : 0.0;
}

}  // namespace riftlab::test
