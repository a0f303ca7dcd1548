// LensAreaTest: the scissor bands and the cover triangles the distortion pass draws (render/lens_area.hpp) cover
// every output pixel that shows anything, checked pixel by pixel with the pass's own mapping (distortionPassSample),
// with and without timewarp, for the DK1 and other optics; and they leave out what they should. GL-free.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <glm/gtc/quaternion.hpp>
#include <random>
#include <vector>

#include "render/lens_area.hpp"
#include "render/optics.hpp"
#include "render/stereo_math.hpp"

using namespace riftlab::render;

namespace {

const glm::ivec2 kOutput(1280, 800);

glm::ivec2 picturePx(const StereoParams& params, const DerivedOptics& d) {
    const glm::ivec2 size = eyeBufferSize(params, d, kOutput.x, kOutput.y);
    return {(size.x + 1) / 2, size.y};
}

bool insideBands(const std::vector<PixelRect>& bands, int x, int y) {
    for (const PixelRect& b : bands) {
        if (x >= b.x && x < b.x + b.width && y >= b.y && y < b.y + b.height) return true;
    }
    return false;
}

struct Coverage {
    long visible = 0;  // pixels whose sample (any channel) reaches the picture
    long missed = 0;   // ... of them outside every band
    long covered = 0;  // pixels inside the bands
    long eye_pixels = 0;
};

// Every pixel of the eye: with warp, the scan-line blend of G between warp_start and warp_end, as the shader does.
using Inside = std::function<bool(int x, int y)>;

Inside inBands(const std::vector<PixelRect>& bands) {
    return [&bands](int x, int y) { return insideBands(bands, x, y); };
}

Inside inCover(const std::vector<CoverBand>& cover) {
    return [&cover](int x, int y) { return coverContains(cover, x, y); };
}

Coverage coverage(const StereoParams& params, Eye eye, const Inside& inside, const glm::mat3* warp_start = nullptr,
                  const glm::mat3* warp_end = nullptr, int stride = 1) {
    const DerivedOptics d = deriveOptics(params.optics);
    const EyeSetup s = eyeSetup(params, d, eye);
    const DistortionUniforms u = distortionUniforms(params, d, eye);
    const glm::ivec2 picture = picturePx(params, d);
    const glm::vec2 reach(1.0f / picture.x, 1.0f / picture.y);
    Coverage c;
    const int x0 = static_cast<int>(std::lround(s.viewport.x * kOutput.x));
    const int w = static_cast<int>(std::lround(s.viewport.z * kOutput.x));
    for (int y = 0; y < kOutput.y; y += stride) {
        for (int x = x0; x < x0 + w; x += stride) {
            ++c.eye_pixels;
            const bool in_band = inside(x, y);
            c.covered += in_band;
            const glm::vec2 tc((x + 0.5f) / kOutput.x, (y + 0.5f) / kOutput.y);
            bool vis = false;
            for (int ch = 0; ch < 3 && !vis; ++ch) {
                const auto q = distortionPassSample(u, s.viewport, warp_start, warp_end, tc, ch);
                vis = q && q->x >= -reach.x && q->x <= 1.0f + reach.x && q->y >= -reach.y && q->y <= 1.0f + reach.y;
            }
            c.visible += vis;
            c.missed += vis && !in_band;
        }
    }
    return c;
}

// The DK1, without chroma, with a display report's other lens separation (which moves the lens axis), without
// distortion; with the share of the eye's pixels the bands (rectangles) and the cover (triangles) may take.
struct OpticsCase {
    const char* name;
    StereoParams params;
    double max_bands_cover, max_cover;
};
std::vector<OpticsCase> opticsCases() {
    StereoParams no_chroma, narrow, no_distortion;
    no_chroma.chroma_enabled = false;
    narrow.optics.lens_separation_m = 0.060;
    no_distortion.distortion_enabled = false;
    return {{"dk1", StereoParams{}, 0.92, 0.89},
            {"no chroma", no_chroma, 0.92, 0.89},
            {"60 mm lenses", narrow, 0.935, 0.92},
            {"no distortion", no_distortion, 1.0, 1.0}};
}

// The right eye of a 1280 x 800 output with nothing visible.
LensArea nothingVisible() {
    LensArea area;
    area.viewport = {640, 0, 640, 800};
    area.row_step_px = 4;
    area.left.assign(200, 640);
    area.right.assign(200, 0);
    return area;
}

LensArea measure(const StereoParams& params, Eye eye) {
    const DerivedOptics d = deriveOptics(params.optics);
    return measureLensArea(distortionUniforms(params, d, eye), eyeSetup(params, d, eye), kOutput, picturePx(params, d));
}

}  // namespace

TEST_CASE(
    "The bands and the cover triangles contain every pixel that shows anything, and little else; the "
    "triangles skip the curved corners and are never clipped",
    "[render][lens_area]") {
    for (const OpticsCase& k : opticsCases()) {
        for (Eye eye : {Eye::kLeft, Eye::kRight}) {
            const LensArea area = measure(k.params, eye);
            const std::vector<PixelRect> bands = lensAreaBands(area, 0);
            const std::vector<CoverBand> cover = lensAreaCover(area, 0);
            const Coverage b = coverage(k.params, eye, inBands(bands));
            const Coverage c = coverage(k.params, eye, inCover(cover));
            INFO(k.name << ", eye " << static_cast<int>(eye) << ": visible " << c.visible << " of " << c.eye_pixels
                        << "; " << bands.size() << " bands cover " << b.covered << ", " << cover.size() << " triangles "
                        << c.covered);
            CHECK(b.missed == 0);
            CHECK(c.missed == 0);
            CHECK(bands.size() <= 5);
            CHECK(cover.size() <= 8);
            CHECK(static_cast<double>(b.covered) / b.eye_pixels <= k.max_bands_cover);
            CHECK(static_cast<double>(c.covered) / c.eye_pixels <= k.max_cover);
            CHECK(c.covered >= c.visible);
            // Inside the GL viewport the pass draws with (the eye's grown by kCoverViewportGrowth each side).
            const PixelRect& vp = area.viewport;
            for (const CoverBand& band : cover) {
                for (const glm::vec2& v : band.triangle_px) {
                    CHECK(v.x > vp.x - kCoverViewportGrowth * vp.width);
                    CHECK(v.x < vp.x + (1.0f + kCoverViewportGrowth) * vp.width);
                    CHECK(v.y > vp.y - kCoverViewportGrowth * vp.height);
                    CHECK(v.y < vp.y + (1.0f + kCoverViewportGrowth) * vp.height);
                }
            }
        }
    }
    // On the DK1 the lens area is ~86 % of each eye; the bands' rectangles cover ~91 %, the triangles, whose sides
    // follow the curved top and bottom, ~88 %.
    const StereoParams dk1;
    const LensArea area = measure(dk1, Eye::kLeft);
    const std::vector<PixelRect> dk1_bands = lensAreaBands(area, 0);
    const std::vector<CoverBand> cover = lensAreaCover(area, 0);
    const Coverage b = coverage(dk1, Eye::kLeft, inBands(dk1_bands));
    const Coverage c = coverage(dk1, Eye::kLeft, inCover(cover));
    CHECK(static_cast<double>(b.visible) / b.eye_pixels == Approx(0.859).margin(0.01));
    CHECK(static_cast<double>(b.covered) / b.eye_pixels < 0.915);
    CHECK(static_cast<double>(c.covered) / c.eye_pixels < 0.885);
    int curved = 0;
    for (const CoverBand& band : cover) curved += band.follows_curve ? 1 : 0;
    CHECK(curved >= 2);
}

TEST_CASE("Cover triangles: nothing visible gives none, a margin larger than the eye covers all of it",
          "[render][lens_area]") {
    LensArea area = nothingVisible();
    CHECK(lensAreaCover(area, 0).empty());
    // A diamond: the sides must follow it, and every pixel of it must be inside.
    for (int g = 0; g < 200; ++g) {
        const int half = 300 - std::abs(g - 100) * 3;
        if (half <= 0) continue;
        area.left[g] = 320 - half;
        area.right[g] = 320 + half;
    }
    const auto diamond = lensAreaCover(area, 0);
    REQUIRE_FALSE(diamond.empty());
    const std::vector<PixelRect> rectangles = lensAreaBands(area, 0, 8);
    long inside = 0, in_rectangles = 0, shape = 0;
    for (int g = 0; g < 200; ++g) {
        for (int y = 4 * g; y < 4 * g + 4; ++y) {
            for (int x = area.left[g]; x < area.right[g]; ++x) CHECK(coverContains(diamond, 640 + x, y));
            shape += std::max(0, area.right[g] - area.left[g]);
            for (int x = 0; x < 640; ++x) {
                inside += coverContains(diamond, 640 + x, y) ? 1 : 0;
                in_rectangles += insideBands(rectangles, 640 + x, y) ? 1 : 0;
            }
        }
    }
    // The diamond is 47 % of the eye: the triangles add ~1 % to it, the 8 rectangles they sit in ~6 %.
    const double eye = 640.0 * 800.0;
    INFO("diamond " << shape / eye << ", cover " << inside / eye << ", rectangles " << in_rectangles / eye);
    CHECK((inside - shape) / eye < 0.02);
    CHECK((in_rectangles - inside) / eye > 0.04);
    const auto all = lensAreaCover(area, 2000);
    long all_inside = 0;
    for (int y = 0; y < 800; ++y) {
        for (int x = 640; x < 1280; ++x) all_inside += coverContains(all, x, y) ? 1 : 0;
    }
    CHECK(all_inside == 640L * 800);
}

TEST_CASE("With timewarp the bands grown by the margin cover what the rotation brings in", "[render][lens_area]") {
    const StereoParams params;
    const DerivedOptics d = deriveOptics(params.optics);
    std::mt19937 rng(7);
    std::normal_distribution<float> axis(0.0f, 1.0f);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
        const EyeSetup s = eyeSetup(params, d, eye);
        const LensArea area = measure(params, eye);
        // Output px per radian: 350 on the lens axis (1 output px per eye-buffer px there, 2 / P00 / 1098 rad per
        // buffer px); more towards the lens area's edge, where the projection's tangent stretch beats the barrel.
        CHECK(area.px_per_rad > 350.0);
        CHECK(area.px_per_rad < 800.0);
        for (double angle_deg : {0.5, 2.0, 5.0, 12.0}) {
            for (int trial = 0; trial < 2; ++trial) {
                // Start and end of scan-out: two rotations up to angle_deg about random axes (the blend between them).
                const auto rotation = [&](double a_deg) {
                    const glm::vec3 ax = glm::normalize(glm::vec3(axis(rng), axis(rng), axis(rng)));
                    return glm::mat3_cast(glm::angleAxis(static_cast<float>(glm::radians(a_deg)), ax));
                };
                const double a0 = angle_deg, a1 = angle_deg * unit(rng);
                const glm::mat3 g0 = timewarpBufferMatrix(s, rotation(a0)), g1 = timewarpBufferMatrix(s, rotation(a1));
                const int margin = timewarpMarginPx(area, glm::radians(std::max(a0, a1)));
                const std::vector<PixelRect> bands = lensAreaBands(area, (margin + 3) / 4 * 4);
                const Coverage c = coverage(params, eye, inBands(bands), &g0, &g1, 2);
                const std::vector<CoverBand> cover = lensAreaCover(area, (margin + 3) / 4 * 4);
                const Coverage t = coverage(params, eye, inCover(cover), &g0, &g1, 2);
                CHECK(t.missed == 0);
                INFO("eye " << static_cast<int>(eye) << ", " << angle_deg << " deg, margin " << margin
                            << " px: visible " << c.visible << ", missed " << c.missed);
                CHECK(c.missed == 0);
                CHECK(c.visible > 0);
            }
        }
    }
    // The margin is what a rotation moves the image by: about 1 px per 0.1 deg near the lens centre.
    const LensArea area = measure(params, Eye::kLeft);
    CHECK(timewarpMarginPx(area, 0.0) == 1);
    CHECK(timewarpMarginPx(area, glm::radians(2.0)) < 30);
    CHECK(timewarpMarginPx(area, glm::radians(10.0)) == 800);  // beyond kMaxMarginAngleRad: the whole eye
    CHECK(timewarpMarginPx(area, std::nan("")) == 800);        // a broken pose: draw everything
}

TEST_CASE("Lens-area bands: nothing visible gives none, a margin larger than the eye gives the whole eye",
          "[render][lens_area]") {
    LensArea area = nothingVisible();
    CHECK(lensAreaBands(area, 0).empty());
    area.left[100] = 300;
    area.right[100] = 301;
    const auto one = lensAreaBands(area, 0);
    REQUIRE(one.size() == 1);
    CHECK(one[0].x == 640 + 300);
    CHECK(one[0].width == 4);
    CHECK(one[0].y == 400);
    CHECK(one[0].height == 4);
    const auto all = lensAreaBands(area, 2000);
    REQUIRE(all.size() == 1);
    CHECK(all[0].x == 640);
    CHECK(all[0].width == 640);
    CHECK(all[0].y == 0);
    CHECK(all[0].height == 800);
}
