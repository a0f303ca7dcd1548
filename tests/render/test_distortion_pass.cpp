// DistortionPassTest: the distortion pass's per-fragment math (distortionPassSample, the C++ twin of
// shaders/distortion.*) against the reference formulas of stereo_math.cpp (distortedSample, timewarpSample), and the
// interpolation error of meshes carrying the distorted points per vertex (render/distortion_mesh.hpp). GL-free.
#include <catch2/catch.hpp>
#include <cmath>
#include <glm/geometric.hpp>

#include "render/distortion_mesh.hpp"
#include "render/optics.hpp"
#include "render/stereo_math.hpp"

using namespace riftlab::render;

namespace {

glm::vec2 toBuffer(const glm::vec4& vp, const glm::vec2& p) {
    return (p - glm::vec2(vp.x, vp.y)) / glm::vec2(vp.z, vp.w);
}

bool insideUnit(const glm::vec2& p) { return p.x >= 0.0f && p.x <= 1.0f && p.y >= 0.0f && p.y <= 1.0f; }

}  // namespace

TEST_CASE("Per-fragment distortion equals the reference formula (no mesh interpolation)", "[render][distortion]") {
    const StereoParams params;
    const DerivedOptics d = deriveOptics(params.optics);
    const glm::vec2 buffer_px(1098.0f, 1372.0f);
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
        const EyeSetup s = eyeSetup(params, d, eye);
        const DistortionUniforms u = distortionUniforms(params, d, eye);
        double worst_px = 0.0;
        for (int j = 0; j <= 40; ++j) {
            for (int i = 0; i <= 32; ++i) {
                const glm::vec2 tc(s.viewport.x + s.viewport.z * i / 32.0f, s.viewport.y + s.viewport.w * j / 40.0f);
                for (int c = 0; c < 3; ++c) {
                    const auto pass = distortionPassSample(u, s.viewport, nullptr, nullptr, tc, c);
                    REQUIRE(pass);
                    const glm::vec2 ref = toBuffer(s.viewport, distortedSampleUnclamped(u, tc, c));
                    worst_px = std::max(worst_px, static_cast<double>(glm::length((*pass - ref) * buffer_px)));
                    // And the lens-area test agrees: inside the buffer exactly where distortedSample says so.
                    const bool pass_inside = insideUnit(*pass);
                    const bool ref_inside = distortedSample(u, tc, c).has_value();
                    if (std::abs(pass->x - 0.5f) < 0.499f && std::abs(pass->y - 0.5f) < 0.499f) {
                        CHECK(ref_inside);
                    }
                    if (!pass_inside)
                        CHECK_FALSE((ref_inside && std::abs(ref.x - 0.5f) < 0.499f && std::abs(ref.y - 0.5f) < 0.499f));
                }
            }
        }
        INFO("eye " << static_cast<int>(eye) << ": worst " << worst_px << " eye-buffer px");
        CHECK(worst_px < 0.01);  // float rounding only
    }
}

TEST_CASE("Timewarp as a 3x3 matrix on buffer coordinates equals timewarpSample", "[render][timewarp]") {
    const StereoParams params;
    const DerivedOptics d = deriveOptics(params.optics);
    const glm::vec2 buffer_px(1098.0f, 1372.0f);
    const glm::quat rendered = orientationFromYawPitchRollDeg(20, -5, 3);
    const glm::quat start = orientationFromYawPitchRollDeg(23, -4, 3), end = orientationFromYawPitchRollDeg(28, -2, 2);
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
        const EyeSetup s = eyeSetup(params, d, eye);
        const DistortionUniforms u = distortionUniforms(params, d, eye);
        const glm::mat3 r0 = timewarpRotation(rendered, start), r1 = timewarpRotation(rendered, end);
        const glm::mat3 g0 = timewarpBufferMatrix(s, r0), g1 = timewarpBufferMatrix(s, r1);
        double worst_frame = 0.0, worst_top = 0.0, worst_bottom = 0.0;
        int compared = 0;
        for (int j = 0; j <= 40; ++j) {
            for (int i = 0; i <= 32; ++i) {
                const glm::vec2 tc(s.viewport.x + s.viewport.z * i / 32.0f, s.viewport.y + s.viewport.w * j / 40.0f);
                for (int c = 0; c < 3; ++c) {
                    const glm::vec2 p = distortedSampleUnclamped(u, tc, c);
                    // Per frame (start = end): the whole output uses r0.
                    const auto ref = timewarpSample(s, r0, p);
                    const auto pass = distortionPassSample(u, s.viewport, &g0, &g0, tc, c);
                    REQUIRE(ref.has_value() == pass.has_value());
                    if (!ref) continue;
                    ++compared;
                    worst_frame =
                        std::max(worst_frame,
                                 static_cast<double>(glm::length((*pass - toBuffer(s.viewport, *ref)) * buffer_px)));
                }
            }
        }
        // Per scan line: the top row (tc.y = 1) is scanned first and uses the start pose, the bottom row the end.
        for (int i = 0; i <= 32; ++i) {
            const float x = s.viewport.x + s.viewport.z * i / 32.0f;
            const glm::vec2 top(x, 1.0f), bottom(x, 0.0f);
            const auto t_ref = timewarpSample(s, r0, distortedSampleUnclamped(u, top, 1));
            const auto b_ref = timewarpSample(s, r1, distortedSampleUnclamped(u, bottom, 1));
            const auto t = distortionPassSample(u, s.viewport, &g0, &g1, top, 1);
            const auto b = distortionPassSample(u, s.viewport, &g0, &g1, bottom, 1);
            REQUIRE((t_ref && t && b_ref && b));
            worst_top =
                std::max(worst_top, static_cast<double>(glm::length((*t - toBuffer(s.viewport, *t_ref)) * buffer_px)));
            worst_bottom = std::max(worst_bottom,
                                    static_cast<double>(glm::length((*b - toBuffer(s.viewport, *b_ref)) * buffer_px)));
        }
        INFO("eye " << static_cast<int>(eye) << ": " << compared << " points, worst " << worst_frame << " / top "
                    << worst_top << " / bottom " << worst_bottom << " eye-buffer px");
        CHECK(compared > 1000);
        CHECK(worst_frame < 0.05);
        CHECK(worst_top < 0.05);
        CHECK(worst_bottom < 0.05);
    }
    // A rotation that turns the view away: directions behind the eye give nullopt (black), as in timewarpSample.
    const EyeSetup s = eyeSetup(params, d, Eye::kLeft);
    const glm::mat3 away =
        timewarpBufferMatrix(s, timewarpRotation(glm::quat(1, 0, 0, 0), orientationFromYawPitchRollDeg(180, 0, 0)));
    const DistortionUniforms u = distortionUniforms(params, d, Eye::kLeft);
    CHECK_FALSE(distortionPassSample(u, s.viewport, &away, &away, u.lens_center, 1).has_value());
}

TEST_CASE("A mesh carrying the distorted points per vertex would be off by pixels unless fine",
          "[render][distortion]") {
    // Why distortion.frag computes the polynomial per fragment: linear interpolation between mapped cell corners, at
    // 1280 x 800 with the 1098 x 1372 eye buffer. The old 40 x 50 mesh stayed within about half an output pixel; a
    // 16 x 20 one is off by several.
    const StereoParams params;
    const DerivedOptics d = deriveOptics(params.optics);
    const EyeSetup s = eyeSetup(params, d, Eye::kLeft);
    const DistortionUniforms u = distortionUniforms(params, d, Eye::kLeft);
    const auto maps = distortionMappings(u, s.viewport);
    const auto worst = [&](int columns, int rows) {
        const DistortionMesh mesh = distortionGrid(columns, rows);
        MeshError w;
        for (const auto& m : maps) {
            const MeshError e = meshInterpolationError(m, s.viewport, mesh, {1098, 1372}, {1280, 800}, 6);
            w.buffer_px = std::max(w.buffer_px, e.buffer_px);
            w.output_px = std::max(w.output_px, e.output_px);
        }
        return w;
    };
    const MeshError fine = worst(40, 50), coarse = worst(16, 20);
    INFO("40 x 50: " << fine.output_px << " output px (" << fine.buffer_px
                     << " eye-buffer px); 16 x 20: " << coarse.output_px << " (" << coarse.buffer_px << ")");
    CHECK(fine.output_px < 0.6);
    CHECK(coarse.output_px > 2.0);
}
