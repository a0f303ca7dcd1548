#include "render/lens_area.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <limits>
#include <optional>

namespace riftlab::render {

namespace {

// An extra band must save this share of the viewport's area to be worth its draw call.
constexpr double kBandWorthShare = 0.005;

// The picture grown by this share each way (eye-buffer units) holds every direction within kMaxMarginAngleRad of
// a visible one: at the picture's outer edge (53 deg off axis on the DK1) 0.1 of the buffer spans 5.6 deg.
constexpr float kWarpReach = 0.1f;

int roundDownTo4(int v) { return v >= 0 ? v / 4 * 4 : -((-v + 3) / 4 * 4); }
int roundUpTo4(int v) { return -roundDownTo4(-v); }

// Each row group's visible columns [left, right) grown by margin_px (and by the groups within margin_px above and
// below), relative to viewport.x, clipped to the viewport; left >= right where nothing is. round4: columns rounded
// out to multiples of 4 output px.
struct GrownSpans {
    std::vector<int> left, right;
    int first = -1, last = -1;  // first and last group with anything
};
GrownSpans grownSpans(const LensArea& area, int margin_px, bool round4) {
    const int n = static_cast<int>(area.left.size()), step = area.row_step_px, w = area.viewport.width;
    margin_px = std::max(0, margin_px);
    const int reach = (margin_px + step - 1) / step;
    GrownSpans g;
    g.left.assign(static_cast<size_t>(n), 0);
    g.right.assign(static_cast<size_t>(n), 0);
    for (int i = 0; i < n; ++i) {
        int l = w, r = 0;
        for (int j = std::max(0, i - reach); j <= std::min(n - 1, i + reach); ++j) {
            if (area.left[j] >= area.right[j]) continue;
            l = std::min(l, area.left[j]);
            r = std::max(r, area.right[j]);
        }
        if (l >= r) continue;
        const int ax = area.viewport.x;
        const int gl = ax + l - margin_px, gr = ax + r + margin_px;
        g.left[i] = std::max(ax, round4 ? roundDownTo4(gl) : gl) - ax;
        g.right[i] = std::min(ax + w, round4 ? roundUpTo4(gr) : gr) - ax;
        if (g.first < 0) g.first = i;
        g.last = i;
    }
    return g;
}

// x = a + b y, output px.
struct Line {
    double a = 0.0, b = 0.0;
    double at(double y) const { return a + b * y; }
};

// Of the lines on or left of every point (y, x) (right_end: on or right of), the one farthest right at y_mid
// (right_end: farthest left): through an edge of the points' convex hull, the one whose ends span y_mid. That line
// leaves the least area between itself and the points' polyline over a range centred on y_mid.
std::optional<Line> supportLine(std::vector<glm::dvec2> pts, double y_mid, bool right_end) {
    if (right_end) {
        for (glm::dvec2& p : pts) p.y = -p.y;  // mirror x: the right end's upper hull is the mirrored lower hull
    }
    std::sort(pts.begin(), pts.end(),
              [](const glm::dvec2& p, const glm::dvec2& q) { return p.x < q.x || (p.x == q.x && p.y < q.y); });
    // Lower hull in x over y (monotone chain); of equal y only the smallest x matters.
    std::vector<glm::dvec2> hull;
    for (const glm::dvec2& p : pts) {
        if (!hull.empty() && hull.back().x == p.x) continue;
        while (hull.size() >= 2) {
            const glm::dvec2 o = hull[hull.size() - 2], q = hull.back();
            if ((q.x - o.x) * (p.y - o.y) - (q.y - o.y) * (p.x - o.x) <= 0.0)
                hull.pop_back();
            else
                break;
        }
        hull.push_back(p);
    }
    if (hull.size() < 2) return std::nullopt;
    size_t e = 0;
    while (e + 2 < hull.size() && hull[e + 1].x < y_mid) ++e;
    const glm::dvec2 p = hull[e], q = hull[e + 1];
    Line l;
    l.b = (q.y - p.y) / (q.x - p.x);
    l.a = p.y - l.b * p.x;
    if (right_end) {
        l.a = -l.a;
        l.b = -l.b;
    }
    return l;
}

double edge(const glm::vec2& a, const glm::vec2& b, const glm::vec2& p) {
    return (static_cast<double>(b.x) - a.x) * (static_cast<double>(p.y) - a.y) -
           (static_cast<double>(b.y) - a.y) * (static_cast<double>(p.x) - a.x);
}

bool triangleContains(const std::array<glm::vec2, 3>& t, const glm::vec2& p) {
    const double e0 = edge(t[0], t[1], p), e1 = edge(t[1], t[2], p), e2 = edge(t[2], t[0], p);
    return (e0 >= 0.0 && e1 >= 0.0 && e2 >= 0.0) || (e0 <= 0.0 && e1 <= 0.0 && e2 <= 0.0);
}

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
    const int step = area.row_step_px, w = area.viewport.width;
    const int h = area.viewport.height;
    max_bands = std::max(1, max_bands);
    const GrownSpans spans = grownSpans(area, margin_px, true);
    const std::vector<int>& left = spans.left;
    const std::vector<int>& right = spans.right;
    const int first = spans.first, last = spans.last;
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

std::vector<CoverBand> lensAreaCover(const LensArea& area, int margin_px, int max_bands) {
    const std::vector<PixelRect> bands = lensAreaBands(area, margin_px, max_bands);
    const GrownSpans spans = grownSpans(area, margin_px, false);
    const PixelRect& vp = area.viewport;
    const double vx = vp.x, vy = vp.y, vw = vp.width, vh = vp.height;
    // The GL viewport the pass draws with, less 1 px: vertices inside it are never clipped.
    const double g = kCoverViewportGrowth;
    const double box_x0 = vx - g * vw + 1.0, box_x1 = vx + (1.0 + g) * vw - 1.0;
    const double box_y0 = vy - g * vh + 1.0, box_y1 = vy + (1.0 + g) * vh - 1.0;
    const auto inBox = [&](const glm::dvec2& p) {
        return p.x >= box_x0 && p.x <= box_x1 && p.y >= box_y0 && p.y <= box_y1;
    };
    // A triangle over the whole viewport, inside the box: in viewport units (-1, -0.8), (2, -0.8), (0.5, 2.2).
    const auto at = [&](double u, double v) {
        return glm::vec2(static_cast<float>(vx + u * vw), static_cast<float>(vy + v * vh));
    };
    const std::array<glm::vec2, 3> whole = {at(-1.0, -0.8), at(2.0, -0.8), at(0.5, 2.2)};
    // A line moved outwards by this, px: the snapped vertices (1/256 px) and float rounding stay far inside it.
    constexpr double kSlackPx = 0.05;

    std::vector<CoverBand> cover;
    for (const PixelRect& band : bands) {
        CoverBand c;
        c.scissor = band;
        c.triangle_px = whole;
        // Each row group in the band constrains the sides at its first and last row's outer boundary: pixels
        // [left, right) of rows [gy0, gy1) lie inside x >= left, x <= right there (their centres 0.5 px inside).
        std::vector<glm::dvec2> lefts, rights;
        const int g0 = (band.y - vp.y) / area.row_step_px;
        const int g1 = (band.y + band.height - vp.y + area.row_step_px - 1) / area.row_step_px;
        for (int gi = std::max(0, g0); gi < std::min<int>(g1, static_cast<int>(spans.left.size())); ++gi) {
            if (spans.left[gi] >= spans.right[gi]) continue;
            const double y0 = std::max<double>(band.y, vy + gi * area.row_step_px);
            const double y1 = std::min<double>(band.y + band.height, vy + (gi + 1) * area.row_step_px);
            for (double y : {y0, y1}) {
                lefts.push_back({y, vx + spans.left[gi]});
                rights.push_back({y, vx + spans.right[gi]});
            }
        }
        const double y_lo = band.y, y_hi = band.y + band.height, y_mid = 0.5 * (y_lo + y_hi);
        const auto l = supportLine(lefts, y_mid, false), r = supportLine(rights, y_mid, true);
        if (l && r) {
            Line lo = *l, hi = *r;
            lo.a -= kSlackPx;
            hi.a += kSlackPx;
            const double w_lo = hi.at(y_lo) - lo.at(y_lo), w_hi = hi.at(y_hi) - lo.at(y_hi);
            const double db = hi.b - lo.b;  // d(width)/dy
            if (w_lo > 0.0 && w_hi > 0.0 && db != 0.0) {
                // The sides meet beyond the band on its narrow side; the third side runs just past the other.
                const double ya = (lo.a - hi.a) / db;  // where lo and hi meet
                const double yb = db < 0.0 ? y_lo - 1.0 : y_hi + 1.0;
                const glm::dvec2 apex(lo.at(ya), ya), b0(lo.at(yb), yb), b1(hi.at(yb), yb);
                const bool beyond = db < 0.0 ? ya > y_hi : ya < y_lo;
                // Worth it only where the sides leave out more than the rectangle's rounding.
                const double saved = (band.width * 1.0 - 0.5 * (w_lo + w_hi)) * band.height;
                if (beyond && inBox(apex) && inBox(b0) && inBox(b1) && saved > 4.0 * band.height) {
                    c.triangle_px = {glm::vec2(b0), glm::vec2(b1), glm::vec2(apex)};
                    c.follows_curve = true;
                }
            }
        }
        cover.push_back(c);
    }
    return cover;
}

bool coverContains(const std::vector<CoverBand>& cover, int x, int y) {
    const glm::vec2 p(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
    for (const CoverBand& c : cover) {
        const PixelRect& s = c.scissor;
        if (x < s.x || x >= s.x + s.width || y < s.y || y >= s.y + s.height) continue;
        if (triangleContains(c.triangle_px, p)) return true;
    }
    return false;
}

}  // namespace riftlab::render
