#include "render/lens_area.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace riftlab::render {

namespace {

// An extra band must save this share of the viewport's area to be worth its draw call.
constexpr double kBandWorthShare = 0.005;

// The picture grown by this share each way (eye-buffer units) holds every direction within kMaxMarginAngleRad of
// a visible one: at the picture's outer edge (53 deg off axis on the DK1) 0.1 of the buffer spans 5.6 deg.
constexpr float kWarpReach = 0.1f;

int roundDownTo4(int v) { return v >= 0 ? v / 4 * 4 : -((-v + 3) / 4 * 4); }
int roundUpTo4(int v) { return -roundDownTo4(-v); }

}  // namespace

LensArea measureLensArea(const DistortionUniforms& u, const EyeSetup& eye, const glm::ivec2& output_px,
                         const glm::ivec2& picture_px, int row_step_px) {
    LensArea area;
    area.row_step_px = std::max(1, row_step_px);
    const glm::vec4 vp = eye.viewport;
    const float out_w = static_cast<float>(output_px.x), out_h = static_cast<float>(output_px.y);
    const int x0 = static_cast<int>(std::lround(vp.x * out_w)), y0 = static_cast<int>(std::lround(vp.y * out_h));
    const int w = static_cast<int>(std::lround((vp.x + vp.z) * out_w)) - x0;
    const int h = static_cast<int>(std::lround((vp.y + vp.w) * out_h)) - y0;
    area.viewport = {x0, y0, std::max(0, w), std::max(0, h)};
    const int groups = (area.viewport.height + area.row_step_px - 1) / area.row_step_px;
    area.left.assign(static_cast<size_t>(groups), area.viewport.width);
    area.right.assign(static_cast<size_t>(groups), 0);

    // Bilinear filtering reaches one texel past a sample point, and the ring around the picture is black.
    const glm::vec2 reach(1.0f / static_cast<float>(std::max(1, picture_px.x)),
                          1.0f / static_cast<float>(std::max(1, picture_px.y)));
    const auto visible = [&](int px, int py) {
        const glm::vec2 tc((static_cast<float>(px) + 0.5f) / out_w, (static_cast<float>(py) + 0.5f) / out_h);
        for (int c = 0; c < 3; ++c) {
            const auto q = distortionPassSample(u, vp, nullptr, nullptr, tc, c);
            if (q && q->x >= -reach.x && q->x <= 1.0f + reach.x && q->y >= -reach.y && q->y <= 1.0f + reach.y) {
                return true;
            }
        }
        return false;
    };
    for (int row = 0; row < area.viewport.height; ++row) {
        const int py = y0 + row;
        int lo = 0;
        while (lo < area.viewport.width && !visible(x0 + lo, py)) ++lo;
        if (lo == area.viewport.width) continue;
        int hi = area.viewport.width - 1;
        while (hi > lo && !visible(x0 + hi, py)) --hi;
        const size_t g = static_cast<size_t>(row / area.row_step_px);
        area.left[g] = std::min(area.left[g], lo);
        area.right[g] = std::max(area.right[g], hi + 1);
    }

    // Output px per radian: the inverse of the smallest singular value of d(view direction) / d(output px), over a
    // grid on the viewport where the green sample is on the picture grown by kWarpReach (a rotation of up to
    // kMaxMarginAngleRad moves a visible direction no further; the black corners beyond, where the projection's
    // tangent stretch gives up to 2.5 times the centre's px per radian, never show). Green channel: the chroma
    // factors are within 2 % of 1, covered by the 5 % below.
    const float p00 = eye.clip_from_view[0][0], p11 = eye.clip_from_view[1][1];
    const float off = eye.projection_center_offset;
    const auto direction = [&](float px, float py) -> std::optional<glm::vec3> {
        const auto b = distortionPassSample(u, vp, nullptr, nullptr, {px / out_w, py / out_h}, 1);
        if (!b || b->x < -kWarpReach || b->x > 1.0f + kWarpReach || b->y < -kWarpReach || b->y > 1.0f + kWarpReach) {
            return std::nullopt;
        }
        return glm::normalize(glm::vec3((2.0f * b->x - 1.0f - off) / p00, (2.0f * b->y - 1.0f) / p11, -1.0f));
    };
    double smallest = std::numeric_limits<double>::infinity();
    const int step = 8;
    for (int row = 0; row <= area.viewport.height; row += step) {
        for (int col = 0; col <= area.viewport.width; col += step) {
            const float px = static_cast<float>(x0 + col), py = static_cast<float>(y0 + row);
            const auto d = direction(px, py), dx = direction(px + 1.0f, py), dy = direction(px, py + 1.0f);
            if (!d || !dx || !dy) continue;
            const glm::vec3 jx = *dx - *d, jy = *dy - *d;  // radians per px, as tangent vectors
            const double a = glm::dot(jx, jx), b = glm::dot(jx, jy), c = glm::dot(jy, jy);
            const double lambda_min = 0.5 * (a + c) - std::sqrt(0.25 * (a - c) * (a - c) + b * b);
            if (lambda_min > 0.0) smallest = std::min(smallest, std::sqrt(lambda_min));
        }
    }
    area.px_per_rad = std::isfinite(smallest) ? 1.05 / smallest : 0.0;
    return area;
}

int timewarpMarginPx(const LensArea& area, double angle_rad) {
    const int whole_eye = std::max(area.viewport.width, area.viewport.height);
    // NaN (a broken pose) or a large angle: the whole eye.
    if (!(angle_rad >= 0.0 && angle_rad <= kMaxMarginAngleRad) || !(area.px_per_rad > 0.0)) return whole_eye;
    const double m = std::ceil(angle_rad * area.px_per_rad) + 1.0;
    return static_cast<int>(std::min<double>(m, whole_eye));
}

std::vector<PixelRect> lensAreaBands(const LensArea& area, int margin_px, int max_bands) {
    const int n = static_cast<int>(area.left.size()), step = area.row_step_px, w = area.viewport.width;
    const int h = area.viewport.height;
    margin_px = std::max(0, margin_px);
    max_bands = std::max(1, max_bands);
    // Grow each row group by the margin: columns, and the groups within margin_px above and below.
    const int reach = (margin_px + step - 1) / step;
    std::vector<int> left(static_cast<size_t>(n), 0), right(static_cast<size_t>(n), 0);
    int first = -1, last = -1;
    for (int i = 0; i < n; ++i) {
        int l = w, r = 0;
        for (int j = std::max(0, i - reach); j <= std::min(n - 1, i + reach); ++j) {
            if (area.left[j] >= area.right[j]) continue;
            l = std::min(l, area.left[j]);
            r = std::max(r, area.right[j]);
        }
        if (l >= r) continue;
        const int ax = area.viewport.x;
        left[i] = std::max(ax, roundDownTo4(ax + l - margin_px)) - ax;
        right[i] = std::min(ax + w, roundUpTo4(ax + r + margin_px)) - ax;
        if (first < 0) first = i;
        last = i;
    }
    if (first < 0) return {};
    const int m = last - first + 1;
    const auto rows = [&](int i, int j) {  // rows of groups [first + i, first + j)
        return std::min(h, (first + j) * step) - (first + i) * step;
    };
    // cost[k][j]: least area covering groups [0, j) with k bands; from[k][j]: where the last band starts.
    const double inf = std::numeric_limits<double>::infinity();
    const int kmax = std::min(max_bands, m);
    std::vector<std::vector<double>> cost(kmax + 1, std::vector<double>(m + 1, inf));
    std::vector<std::vector<int>> from(kmax + 1, std::vector<int>(m + 1, 0));
    cost[0][0] = 0.0;
    for (int k = 1; k <= kmax; ++k) {
        for (int j = 1; j <= m; ++j) {
            int l = w, r = 0;
            for (int i = j - 1; i >= 0; --i) {
                const int g = first + i;
                if (left[g] < right[g]) {
                    l = std::min(l, left[g]);
                    r = std::max(r, right[g]);
                }
                if (cost[k - 1][i] == inf) continue;
                const double c = cost[k - 1][i] + static_cast<double>(rows(i, j)) * std::max(0, r - l);
                if (c < cost[k][j]) {
                    cost[k][j] = c;
                    from[k][j] = i;
                }
            }
        }
    }
    // Fewest bands whose area is within kBandWorthShare per band of the best.
    const double worth = kBandWorthShare * static_cast<double>(w) * static_cast<double>(h);
    int best_k = 1;
    for (int k = 2; k <= kmax; ++k) {
        if (cost[k][m] + worth < cost[best_k][m]) best_k = k;
    }
    std::vector<PixelRect> bands;
    for (int k = best_k, j = m; k >= 1 && j > 0; --k) {
        const int i = from[k][j];
        int l = w, r = 0;
        for (int g = first + i; g < first + j; ++g) {
            if (left[g] < right[g]) {
                l = std::min(l, left[g]);
                r = std::max(r, right[g]);
            }
        }
        if (l < r) {
            bands.push_back({area.viewport.x + l, area.viewport.y + (first + i) * step, r - l, rows(i, j)});
        }
        j = i;
    }
    std::reverse(bands.begin(), bands.end());
    return bands;
}

}  // namespace riftlab::render
