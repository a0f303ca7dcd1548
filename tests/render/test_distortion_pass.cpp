// DistortionPassTest: the distortion pass's per-fragment math (distortionPassSample, the C++ twin of
// shaders/distortion.*) against the reference formulas of stereo_math.cpp (distortedSample, timewarpSample), and the
// coarse grid that leaves out the all-black cells (render/distortion_mesh.hpp). GL-free.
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
                    if (!pass_inside) CHECK_FALSE((ref_inside && std::abs(ref.x - 0.5f) < 0.499f && std::abs(ref.y - 0.5f) < 0.499f));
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
                    worst_frame = std::max(worst_frame, static_cast<double>(glm::length(
                                                            (*pass - toBuffer(s.viewport, *ref)) * buffer_px)));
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
            worst_top = std::max(worst_top, static_cast<double>(glm::length((*t - toBuffer(s.viewport, *t_ref)) * buffer_px)));
            worst_bottom = std::max(worst_bottom, static_cast<double>(glm::length((*b - toBuffer(s.viewport, *b_ref)) * buffer_px)));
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
    const glm::mat3 away = timewarpBufferMatrix(s, timewarpRotation(glm::quat(1, 0, 0, 0), orientationFromYawPitchRollDeg(180, 0, 0)));
    const DistortionUniforms u = distortionUniforms(params, d, Eye::kLeft);
    CHECK_FALSE(distortionPassSample(u, s.viewport, &away, &away, u.lens_center, 1).has_value());
}

TEST_CASE("The distortion grid leaves out only cells that show black", "[render][distortion]") {
    StereoParams params;
    const DerivedOptics d = deriveOptics(params.optics);
    // The default 8 x 10 grid (every cell reaches into the lens area, so none is left out for the DK1) and a
    // 16 x 20 one, which leaves out the black corners.
    for (const glm::ivec2 grid : {glm::ivec2(8, 10), glm::ivec2(16, 20)}) {
        for (Eye eye : {Eye::kLeft, Eye::kRight}) {
            const EyeSetup s = eyeSetup(params, d, eye);
            const DistortionUniforms u = distortionUniforms(params, d, eye);
            DistortionMeshParams mp;
            mp.columns = grid.x;
            mp.rows = grid.y;
            const DistortionMesh mesh = buildDistortionMesh(u, s.viewport, mp);
            const size_t cells = static_cast<size_t>(grid.x * grid.y);
            REQUIRE(mesh.cells.size() == cells);
            INFO(grid.x << " x " << grid.y << ", eye " << static_cast<int>(eye) << ": visible cells "
                        << mesh.visible_cells << " of " << cells);
            CHECK(mesh.indexCount() == static_cast<int>(6 * cells));
            CHECK(mesh.vertices().size() == 4 * cells);
            if (grid.x == 16) CHECK(mesh.visible_cells < static_cast<int>(cells) - 8);
            // Every pixel centre of the eye at 1280 x 800 that samples the buffer in some channel is in a visible
            // cell.
            int shown = 0, missed = 0;
            for (int y = 0; y < 800; y += 2) {
                for (int x = 0; x < 640; x += 2) {
                    const glm::vec2 uv((x + 0.5f) / 640.0f, (y + 0.5f) / 800.0f);
                    const glm::vec2 tc =
                        glm::vec2(s.viewport.x, s.viewport.y) + uv * glm::vec2(s.viewport.z, s.viewport.w);
                    bool inside = false;
                    for (int c = 0; c < 3; ++c) inside = inside || distortedSample(u, tc, c).has_value();
                    if (!inside) continue;
                    ++shown;
                    bool covered = false;
                    for (int k = 0; k < mesh.visible_cells && !covered; ++k) {
                        const auto& cell = mesh.cells[static_cast<size_t>(k)];
                        covered = uv.x >= cell.uv0.x && uv.x <= cell.uv1.x && uv.y >= cell.uv0.y && uv.y <= cell.uv1.y;
                    }
                    if (!covered) ++missed;
                }
            }
            CHECK(shown > 50000);
            CHECK(missed == 0);
        }
    }
    // Without distortion the whole buffer is shown: nothing is left out.
    params.distortion_enabled = false;
    const EyeSetup s = eyeSetup(params, d, Eye::kLeft);
    DistortionMeshParams mp;
    mp.columns = 16;
    mp.rows = 20;
    CHECK(buildDistortionMesh(distortionUniforms(params, d, Eye::kLeft), s.viewport, mp).visible_cells == 320);
}

TEST_CASE("A mesh carrying the distorted points per vertex would be off by pixels unless fine", "[render][distortion]") {
    // Why distortion.frag computes the polynomial per fragment: linear interpolation between mapped cell corners, at
    // 1280 x 800 with the 1098 x 1372 eye buffer. The old 40 x 50 mesh stayed within about half an output pixel; a
    // 16 x 20 one (as cheap to draw as the grid used now) is off by several.
    const StereoParams params;
    const DerivedOptics d = deriveOptics(params.optics);
    const EyeSetup s = eyeSetup(params, d, Eye::kLeft);
    const DistortionUniforms u = distortionUniforms(params, d, Eye::kLeft);
    const auto maps = distortionMappings(u, s.viewport);
    const auto worst = [&](int columns, int rows) {
        DistortionMeshParams mp;
        mp.columns = columns;
        mp.rows = rows;
        const DistortionMesh mesh = buildDistortionMesh(u, s.viewport, mp);
        MeshError w;
        for (const auto& m : maps) {
            const MeshError e = meshInterpolationError(m, s.viewport, mesh, {1098, 1372}, {1280, 800}, 6);
            w.buffer_px = std::max(w.buffer_px, e.buffer_px);
            w.output_px = std::max(w.output_px, e.output_px);
        }
        return w;
    };
    const MeshError fine = worst(40, 50), coarse = worst(16, 20);
    INFO("40 x 50: " << fine.output_px << " output px (" << fine.buffer_px << " eye-buffer px); 16 x 20: "
                     << coarse.output_px << " (" << coarse.buffer_px << ")");
    CHECK(fine.output_px < 0.6);
    CHECK(coarse.output_px > 2.0);
}
