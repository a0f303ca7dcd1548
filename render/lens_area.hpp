// Which output pixels of an eye show anything: those whose distortion-pass sample, in any colour channel, falls on
// the eye's picture (elsewhere the pass writes black, ~14 % of the DK1's output). The pass draws a few triangles,
// each under a scissor rectangle, that cover these pixels, over an output cleared black, so llvmpipe shades only
// ~88 % of the pixels and no block twice (every triangle edge inside the eye costs a row of 4x4 blocks shaded
// by both triangles: the 8 x 10 grid this replaces spent ~6 % of the pass on its diagonals; docs/render.md).
// With timewarp every visible pixel moves by at most the warp angle times the largest output px per radian, so the
// rectangles grow by that margin. Pure GLM, no GL. Pixels: output px, origin bottom-left (glScissor's).
#pragma once

#include <array>
#include <glm/vec2.hpp>
#include <vector>

#include "render/stereo_math.hpp"

namespace riftlab::render {

struct PixelRect {
    int x = 0, y = 0, width = 0, height = 0;  // output px, origin bottom-left
};

struct LensArea {
    PixelRect viewport;   // the eye's viewport, output px
    int row_step_px = 4;  // px, rows are grouped by this (llvmpipe's block height)
    // Per row group (rows viewport.y + i * row_step_px ...): visible columns [left, right), relative to viewport.x;
    // left >= right where no pixel of the group is visible. Every visible pixel is inside; gaps are not looked for.
    std::vector<int> left, right;
    double px_per_rad = 0.0;  // output px per radian of view direction, the largest over the viewport
};

// Measures an eye's lens area exactly, pixel by pixel from each row's ends inwards, with the distortion pass's own
// mapping (distortionPassSample) and bilinear reach: a sample within one texel of the picture (picture_px, one eye's
// picture in its buffer) counts as visible, since the black ring blends into it. output_px: the whole output.
LensArea measureLensArea(const DistortionUniforms& u, const EyeSetup& eye, const glm::ivec2& output_px,
                         const glm::ivec2& picture_px, int row_step_px = 4);

// Output px that a timewarp of up to angle_rad (the larger of the first and last scan line's rotation angles: the
// scan-line blend stays between them) can move a visible pixel by, rounded up, plus 1 px. Beyond
// kMaxMarginAngleRad, for NaN, or with no px_per_rad measured: the whole eye.
constexpr double kMaxMarginAngleRad = 0.0977;  // rad, 5.6 deg
int timewarpMarginPx(const LensArea& area, double angle_rad);

// At most max_bands rectangles, each a run of whole row groups, covering every visible pixel grown by margin_px in
// every direction (clipped to the viewport), with the least area (dynamic programming over the row groups).
// Columns are rounded out to multiples of 4 output px. Empty when nothing is visible.
std::vector<PixelRect> lensAreaBands(const LensArea& area, int margin_px, int max_bands = 5);

// One draw of the distortion pass: a triangle under a scissor rectangle (a band of lensAreaBands). Where the band
// crosses the lens area's curved top or bottom, the triangle's two sides follow the visible rows' left and right ends
// (each the best line on or beyond all of them: an edge of their convex hull), so the pass also skips the wedges
// between the rectangle's corners and the curve; elsewhere the triangle covers the whole rectangle. Either way no
// triangle edge crosses a visible pixel (no 4x4 block is shaded twice). Vertices in output px, y up; they stay inside
// the eye's viewport grown by kCoverViewportGrowth of its size on each side, which the pass uses as its GL viewport,
// so no triangle is clipped (a clipped triangle becomes a fan, whose inner edges would shade blocks twice).
struct CoverBand {
    PixelRect scissor;
    std::array<glm::vec2, 3> triangle_px;
    bool follows_curve = false;  // false: the triangle covers the whole scissor rectangle
};
constexpr float kCoverViewportGrowth = 1.5f;
std::vector<CoverBand> lensAreaCover(const LensArea& area, int margin_px, int max_bands = 8);

// Whether output pixel (x, y)'s centre is inside one band's scissor rectangle and triangle.
bool coverContains(const std::vector<CoverBand>& cover, int x, int y);

}  // namespace riftlab::render
