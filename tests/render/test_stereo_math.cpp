// StereoMathTest: DK1 optics, projection, view offsets, distortion and timewarp mapping, against the constants of
// dk1-reference.md section 4 and values worked out by hand in the comments.
#include <catch2/catch.hpp>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "render/optics.hpp"
#include "render/stereo_math.hpp"

using namespace riftlab::render;
using Catch::Matchers::WithinAbs;

namespace {
constexpr double kDeg = M_PI / 180.0;
}

TEST_CASE("DK1 derived optics match the SDK 0.2.x constants", "[render][optics]") {
    const DerivedOptics d = deriveOptics(DisplayOptics{});
    CHECK_THAT(d.lens_center_offset, WithinAbs(0.15198, 1e-4));  // 4 (0.03744 - 0.03175) / 0.14976
    CHECK_THAT(d.fit_radius, WithinAbs(1.152, 1e-3));
    CHECK_THAT(d.distortion_scale, WithinAbs(1.7146, 5e-4));
    CHECK_THAT(d.y_fov_rad / kDeg, WithinAbs(125.9, 0.1));
    CHECK_THAT(d.eye_aspect, WithinAbs(0.8, 1e-12));
}

TEST_CASE("Other lens constants change the scale and FOV the right way", "[render][optics]") {
    DisplayOptics weaker;
    weaker.distortion_k = {1.0, 0.18, 0.115, 0.0};  // the SDK's other prototype lenses
    const DerivedOptics dk1 = deriveOptics(DisplayOptics{});
    const DerivedOptics d = deriveOptics(weaker);
    CHECK(d.distortion_scale < dk1.distortion_scale);
    CHECK(d.y_fov_rad < dk1.y_fov_rad);
    DisplayOptics centred;
    centred.lens_separation_m = centred.h_screen_size_m / 2.0;  // lens axes at the eye viewport centres
    CHECK_THAT(deriveOptics(centred).lens_center_offset, WithinAbs(0.0, 1e-12));
}

TEST_CASE("Per-eye projection: FOV, aspect and lens centre offset", "[render][projection]") {
    const StereoParams params;
    const DerivedOptics d = deriveOptics(params.optics);
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
        const EyeSetup s = eyeSetup(params, d, eye);
        const double fov = 2.0 * std::atan(1.0 / s.clip_from_view[1][1]);
        CHECK_THAT(fov / kDeg, WithinAbs(125.9, 0.1));
        CHECK_THAT(s.clip_from_view[1][1] / s.clip_from_view[0][0], WithinAbs(0.8, 1e-5));
        // The optical axis (straight ahead) lands at NDC x = +0.152 (left) / -0.152 (right).
        const glm::vec4 clip = s.clip_from_view * glm::vec4(0.0f, 0.0f, -5.0f, 1.0f);
        const double expected = eye == Eye::kLeft ? 0.15198 : -0.15198;
        CHECK_THAT(clip.x / clip.w, WithinAbs(expected, 1e-4));
        CHECK_THAT(clip.y / clip.w, WithinAbs(0.0, 1e-6));
        // Near plane maps to depth -1 (OpenGL).
        const glm::vec4 n = s.clip_from_view * glm::vec4(0.0f, 0.0f, -0.01f, 1.0f);
        CHECK_THAT(n.z / n.w, WithinAbs(-1.0, 1e-4));
    }
}

TEST_CASE("Eyes sit half the IPD left and right of the centre eye; IPD switchable", "[render][view]") {
    StereoParams params;
    params.ipd_m = 0.07;
    const DerivedOptics d = deriveOptics(params.optics);
    CHECK_THAT(eyeSetup(params, d, Eye::kLeft).head_from_eye.x, WithinAbs(-0.035, 1e-7));
    CHECK_THAT(eyeSetup(params, d, Eye::kRight).head_from_eye.x, WithinAbs(0.035, 1e-7));
    params.ipd_enabled = false;
    CHECK(eyeSetup(params, d, Eye::kLeft).head_from_eye == glm::vec3(0.0f));

    // Yaw 90 deg (turned left, facing west = -X): the left eye is then on the south side (+Z) of the centre eye.
    params.ipd_enabled = true;
    HeadPose pose;
    pose.world_from_head = orientationFromYawPitchRollDeg(90.0, 0.0, 0.0);
    pose.head_world = glm::vec3(1.0f, 1.6f, -2.0f);
    const glm::mat4 view = viewFromWorld(pose, eyeSetup(params, d, Eye::kLeft).head_from_eye);
    const glm::vec3 eye_world = glm::vec3(glm::inverse(view)[3]);
    CHECK_THAT(eye_world.x, WithinAbs(1.0, 1e-6));
    CHECK_THAT(eye_world.y, WithinAbs(1.6, 1e-6));
    CHECK_THAT(eye_world.z, WithinAbs(-2.0 + 0.035, 1e-6));
    // And it looks west: the world point 3 m west is straight ahead (view -Z).
    const glm::vec4 p = view * glm::vec4(pose.head_world + glm::vec3(-3.0f, 0.0f, 0.0f), 1.0f);
    CHECK_THAT(p.z, WithinAbs(-3.0, 1e-5));
    CHECK_THAT(p.y, WithinAbs(0.0, 1e-5));
}

TEST_CASE("Yaw, pitch and roll turn the head the documented way", "[render][view]") {
    const glm::vec3 fwd(0.0f, 0.0f, -1.0f), up(0.0f, 1.0f, 0.0f);
    const glm::vec3 yawed = orientationFromYawPitchRollDeg(30.0, 0.0, 0.0) * fwd;
    CHECK_THAT(yawed.x, WithinAbs(-0.5, 1e-6));  // positive yaw turns left (-X)
    const glm::vec3 pitched = orientationFromYawPitchRollDeg(0.0, 30.0, 0.0) * fwd;
    CHECK_THAT(pitched.y, WithinAbs(0.5, 1e-6));  // positive pitch looks up
    const glm::vec3 rolled = orientationFromYawPitchRollDeg(0.0, 0.0, 30.0) * up;
    CHECK_THAT(rolled.x, WithinAbs(-0.5, 1e-6));  // positive roll tilts the head's top to the left
}

TEST_CASE("Distortion mapping: centre fixed, fit point at the buffer edge, chroma spreads red and blue",
          "[render][distortion]") {
    const StereoParams params;
    const DerivedOptics d = deriveOptics(params.optics);
    const DistortionUniforms u = distortionUniforms(params, d, Eye::kLeft);
    CHECK_THAT(u.lens_center.x, WithinAbs(0.25 + 0.25 * 0.15198, 1e-5));

    const auto centre = distortedSample(u, u.lens_center, 1);
    REQUIRE(centre);
    CHECK_THAT(centre->x, WithinAbs(u.lens_center.x, 1e-6));

    // The fit point (left edge of the left eye, lens height) samples the left edge of the eye buffer.
    const auto edge = distortedSample(u, glm::vec2(0.0f, 0.5f), 1);
    REQUIRE(edge);
    CHECK_THAT(edge->x, WithinAbs(0.0, 1e-4));

    // Chroma (0.996 red, 1.014 blue): blue is sampled further out than green, red further in.
    const glm::vec2 tc(0.05f, 0.5f);
    const auto r = distortedSample(u, tc, 0), g = distortedSample(u, tc, 1), b = distortedSample(u, tc, 2);
    REQUIRE((r && g && b));
    CHECK(b->x < g->x);
    CHECK(r->x > g->x);

    // Beyond the fit point the sample leaves the eye buffer: black.
    CHECK_FALSE(distortedSample(u, glm::vec2(0.02f, 0.02f), 1));

    // Off: the identity (the whole eye buffer shown undistorted), and no chroma.
    StereoParams off = params;
    off.distortion_enabled = false;
    const DistortionUniforms uo = distortionUniforms(off, d, Eye::kLeft);
    for (const glm::vec2 p : {glm::vec2(0.1f, 0.2f), glm::vec2(0.4f, 0.9f)}) {
        for (int c = 0; c < 3; ++c) {
            const auto s = distortedSample(uo, p, c);
            REQUIRE(s);
            CHECK_THAT(s->x, WithinAbs(p.x, 1e-6));
            CHECK_THAT(s->y, WithinAbs(p.y, 1e-6));
        }
    }
}

TEST_CASE("Right eye mirrors the left", "[render][distortion]") {
    const StereoParams params;
    const DerivedOptics d = deriveOptics(params.optics);
    const DistortionUniforms l = distortionUniforms(params, d, Eye::kLeft);
    const DistortionUniforms r = distortionUniforms(params, d, Eye::kRight);
    CHECK_THAT(r.lens_center.x, WithinAbs(1.0 - l.lens_center.x, 1e-6));
    const auto sl = distortedSample(l, glm::vec2(0.1f, 0.3f), 1);
    const auto sr = distortedSample(r, glm::vec2(0.9f, 0.3f), 1);
    REQUIRE((sl && sr));
    CHECK_THAT(sr->x, WithinAbs(1.0 - sl->x, 1e-5));
    CHECK_THAT(sr->y, WithinAbs(sl->y, 1e-6));
}

TEST_CASE("A known world point lands on the expected output pixel in each eye", "[render][projection]") {
    const StereoParams params;
    const DerivedOptics d = deriveOptics(params.optics);
    HeadPose pose;  // identity, eye height 1.675
    const int w = 1280, h = 800;

    // Far straight ahead: the lens centre of each eye, 368.6 px (left) and 911.4 px (right), row 400.
    const glm::vec3 far_ahead(0.0f, pose.head_world.y, -1000.0f);
    const auto left = outputPositionOfWorldPoint(params, d, Eye::kLeft, pose, far_ahead);
    const auto right = outputPositionOfWorldPoint(params, d, Eye::kRight, pose, far_ahead);
    REQUIRE((left && right));
    CHECK_THAT(left->x * w, WithinAbs(368.6, 0.5));
    CHECK_THAT(right->x * w, WithinAbs(911.4, 0.5));
    CHECK_THAT(left->y * h, WithinAbs(400.0, 0.5));

    // Far ahead and up by tan = 0.5. By hand: NDC y = P11 * 0.5 = 0.2555; buffer y - 0.5 = 0.12775;
    // a = 0.12775 / (0.4 / 1.7146) = 0.5476 = r (1 + 0.22 r^2 + 0.24 r^4) -> r = 0.5102; output y - 0.5 = r / 2.5
    // = 0.2041 -> 563.3 px from the bottom (GL rows).
    const glm::vec3 up_half(0.0f, pose.head_world.y + 500.0f, -1000.0f);
    const auto lu = outputPositionOfWorldPoint(params, d, Eye::kLeft, pose, up_half);
    REQUIRE(lu);
    CHECK_THAT(lu->y * h, WithinAbs(563.3, 0.5));
    CHECK_THAT(lu->x * w, WithinAbs(368.6, 0.5));

    // The round trip through the shader twin lands where the projection put the point in the eye buffer.
    const glm::vec3 p(0.7f, 1.2f, -2.5f);
    const auto out = outputPositionOfWorldPoint(params, d, Eye::kRight, pose, p);
    REQUIRE(out);
    const EyeSetup s = eyeSetup(params, d, Eye::kRight);
    const glm::vec4 clip = s.clip_from_view * viewFromWorld(pose, s.head_from_eye) * glm::vec4(p, 1.0f);
    const glm::vec2 buffer = glm::vec2(0.5f, 0.0f) + (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * glm::vec2(0.5f, 1.0f);
    const auto back = distortedSample(distortionUniforms(params, d, Eye::kRight), *out, 1);
    REQUIRE(back);
    CHECK_THAT(back->x, WithinAbs(buffer.x, 1e-4));
    CHECK_THAT(back->y, WithinAbs(buffer.y, 1e-4));

    // Stereo disparity: a near point sits further left in the right eye than a far one (relative to the lens
    // centres), by about ipd * f / distance.
    const glm::vec3 near_ahead(0.0f, pose.head_world.y, -0.5f);
    const auto nl = outputPositionOfWorldPoint(params, d, Eye::kLeft, pose, near_ahead);
    const auto nr = outputPositionOfWorldPoint(params, d, Eye::kRight, pose, near_ahead);
    REQUIRE((nl && nr));
    CHECK(nl->x > left->x);  // seen from the left eye, a near centred point is to the right
    CHECK(nr->x < right->x);

    // Behind the head: nowhere.
    CHECK_FALSE(outputPositionOfWorldPoint(params, d, Eye::kLeft, pose, glm::vec3(0.0f, 1.675f, 5.0f)));
}

TEST_CASE("Timewarp rotation and sample mapping", "[render][timewarp]") {
    const StereoParams params;
    const DerivedOptics d = deriveOptics(params.optics);
    const EyeSetup s = eyeSetup(params, d, Eye::kLeft);
    const glm::quat q = orientationFromYawPitchRollDeg(20.0, -5.0, 3.0);

    // Same pose: identity mapping.
    const glm::mat3 same = timewarpRotation(q, q);
    const auto id = timewarpSample(s, same, glm::vec2(0.3f, 0.6f));
    REQUIRE(id);
    CHECK_THAT(id->x, WithinAbs(0.3, 1e-5));
    CHECK_THAT(id->y, WithinAbs(0.6, 1e-5));

    // Head turned 10 deg further left at display time: the lens-axis pixel shows what was rendered 10 deg left of
    // the axis, at NDC x = off - P00 tan(10 deg).
    const glm::quat display = q * glm::angleAxis(static_cast<float>(10.0 * kDeg), glm::vec3(0.0f, 1.0f, 0.0f));
    const glm::mat3 m = timewarpRotation(q, display);
    const float axis_x = 0.25f * (1.0f + s.projection_center_offset);  // eye-buffer x of the lens axis
    const auto w = timewarpSample(s, m, glm::vec2(axis_x, 0.5f));
    REQUIRE(w);
    const double expected_ndc = s.projection_center_offset - s.clip_from_view[0][0] * std::tan(10.0 * kDeg);
    CHECK_THAT((w->x / 0.5 - 0.5) * 2.0, WithinAbs(expected_ndc, 1e-4));
    CHECK_THAT(w->y, WithinAbs(0.5, 1e-5));

    // A 180 deg turn leaves nothing in front.
    const glm::mat3 back = timewarpRotation(q, q * glm::angleAxis(static_cast<float>(M_PI), glm::vec3(0, 1, 0)));
    CHECK_FALSE(timewarpSample(s, back, glm::vec2(axis_x, 0.5f)));
}
