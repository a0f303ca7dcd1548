// LensAreaTest: the scissor bands the distortion pass draws (render/lens_area.hpp) cover every output pixel that
// shows anything, checked pixel by pixel with the pass's own mapping (distortionPassSample), with and without
// timewarp, for the DK1 and other optics; and they leave out what they should. GL-free.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include <glm/gtc/quaternion.hpp>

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
    long visible = 0;        // pixels whose sample (any channel) reaches the picture
    long missed = 0;         // ... of them outside every band
    long covered = 0;        // pixels inside the bands
    long eye_pixels = 0;
};

// Every pixel of the eye: with warp, the scan-line blend of G between warp_start and warp_end, as the shader does.
Coverage coverage(const StereoParams& params, Eye eye, const std::vector<PixelRect>& bands,
                  const glm::mat3* warp_start = nullptr, const glm::mat3* warp_end = nullptr, int stride = 1) {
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
            const bool in_band = insideBands(bands, x, y);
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

LensArea measure(const StereoParams& params, Eye eye) {
    const DerivedOptics d = deriveOptics(params.optics);
    return measureLensArea(distortionUniforms(params, d, eye), eyeSetup(params, d, eye), kOutput, picturePx(params, d));
}

}  // namespace

TEST_CASE("The lens-area bands cover every pixel that shows anything, and little else", "[render][lens_area]") {
    StereoParams dk1;
    StereoParams no_chroma;
    no_chroma.chroma_enabled = false;
    StereoParams narrow;  // a display report with another lens separation moves the lens axis
    narrow.optics.lens_separation_m = 0.060;
    StereoParams no_distortion;
    no_distortion.distortion_enabled = false;
    struct Case {
        const char* name;
        StereoParams params;
        double max_cover;  // share of the eye's pixels inside the bands
    };
    const std::vector<Case> cases = {{"dk1", dk1, 0.92}, {"no chroma", no_chroma, 0.92},
                                     {"60 mm lenses", narrow, 0.935}, {"no distortion", no_distortion, 1.0}};
    for (const Case& k : cases) {
        for (Eye eye : {Eye::kLeft, Eye::kRight}) {
            const LensArea area = measure(k.params, eye);
            const std::vector<PixelRect> bands = lensAreaBands(area, 0);
            const Coverage c = coverage(k.params, eye, bands);
            INFO(k.name << ", eye " << static_cast<int>(eye) << ": " << bands.size() << " bands, visible "
                        << c.visible << ", covered " << c.covered << " of " << c.eye_pixels);
            CHECK(c.missed == 0);
            CHECK(bands.size() <= 5);
            CHECK(static_cast<double>(c.covered) / c.eye_pixels <= k.max_cover);
            CHECK(c.covered >= c.visible);
        }
    }
    // On the DK1 the lens area is ~86 % of each eye, the bands ~91 %.
    const Coverage c = coverage(dk1, Eye::kLeft, lensAreaBands(measure(dk1, Eye::kLeft), 0));
    CHECK(static_cast<double>(c.visible) / c.eye_pixels == Approx(0.859).margin(0.01));
    CHECK(static_cast<double>(c.covered) / c.eye_pixels < 0.915);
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
                const Coverage c = coverage(params, eye, bands, &g0, &g1, 2);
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
    CHECK(timewarpMarginPx(area, std::nan("")) == 800);  // a broken pose: draw everything
}

TEST_CASE("Lens-area bands: nothing visible gives none, a margin larger than the eye gives the whole eye",
          "[render][lens_area]") {
    LensArea area;
    area.viewport = {640, 0, 640, 800};
    area.row_step_px = 4;
    area.left.assign(200, 640);
    area.right.assign(200, 0);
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
