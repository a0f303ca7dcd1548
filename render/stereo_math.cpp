#include "render/stereo_math.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace riftlab::render {

namespace {

constexpr float kHalfEyeWidth = 0.25f;  // half of an eye viewport in normalized output units (side by side)
constexpr float kHalfEyeHeight = 0.5f;

float eyeSign(Eye eye) { return eye == Eye::kLeft ? 1.0f : -1.0f; }

}  // namespace

glm::quat orientationFromYawPitchRollDeg(double yaw_deg, double pitch_deg, double roll_deg) {
    const float to_rad = static_cast<float>(M_PI / 180.0);
    const glm::quat yaw = glm::angleAxis(static_cast<float>(yaw_deg) * to_rad, glm::vec3(0.0f, 1.0f, 0.0f));
    const glm::quat pitch = glm::angleAxis(static_cast<float>(pitch_deg) * to_rad, glm::vec3(1.0f, 0.0f, 0.0f));
    const glm::quat roll = glm::angleAxis(static_cast<float>(roll_deg) * to_rad, glm::vec3(0.0f, 0.0f, 1.0f));
    return yaw * pitch * roll;
}

EyeSetup eyeSetup(const StereoParams& params, const DerivedOptics& derived, Eye eye) {
    EyeSetup s;
    s.viewport = eye == Eye::kLeft ? glm::vec4(0.0f, 0.0f, 0.5f, 1.0f) : glm::vec4(0.5f, 0.0f, 0.5f, 1.0f);
    s.projection_center_offset = eyeSign(eye) * static_cast<float>(derived.lens_center_offset);
    const glm::mat4 perspective =
        glm::perspective(static_cast<float>(derived.y_fov_rad), static_cast<float>(derived.eye_aspect),
                         static_cast<float>(params.z_near_m), static_cast<float>(params.z_far_m));
    s.clip_from_view = glm::translate(glm::mat4(1.0f), glm::vec3(s.projection_center_offset, 0.0f, 0.0f)) * perspective;
    const float half_ipd = params.ipd_enabled ? static_cast<float>(0.5 * params.ipd_m) : 0.0f;
    s.head_from_eye = glm::vec3(-eyeSign(eye) * half_ipd, 0.0f, 0.0f);
    return s;
}

DistortionUniforms distortionUniforms(const StereoParams& params, const DerivedOptics& derived, Eye eye) {
    const EyeSetup setup = eyeSetup(params, derived, eye);
    const float x = setup.viewport.x, y = setup.viewport.y, w = setup.viewport.z, h = setup.viewport.w;
    const float as = static_cast<float>(derived.eye_aspect);
    // Off: S = 1 and k = (1, 0, 0, 0) make the mapping the identity, so the whole eye buffer is shown undistorted.
    const float scale = params.distortion_enabled ? static_cast<float>(derived.distortion_scale) : 1.0f;
    DistortionUniforms u;
    u.lens_center = glm::vec2(x + (w + setup.projection_center_offset * 0.5f) * 0.5f, y + h * 0.5f);
    u.screen_center = glm::vec2(x + w * 0.5f, y + h * 0.5f);
    u.scale_in = glm::vec2(2.0f / w, 2.0f / h / as);
    u.scale = glm::vec2(w / 2.0f / scale, h / 2.0f * as / scale);
    const auto& k = params.optics.distortion_k;
    u.k = params.distortion_enabled ? glm::vec4(static_cast<float>(k[0]), static_cast<float>(k[1]),
                                                static_cast<float>(k[2]), static_cast<float>(k[3]))
                                    : glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
    const auto& c = params.optics.chroma_ab;
    // Chroma correction only makes sense through the lens: off with the distortion.
    u.chroma = params.chroma_enabled && params.distortion_enabled
                   ? glm::vec4(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]),
                               static_cast<float>(c[3]))
                   : glm::vec4(1.0f, 0.0f, 1.0f, 0.0f);
    return u;
}

glm::mat4 viewFromWorld(const HeadPose& pose, const glm::vec3& head_from_eye) {
    const glm::mat4 world_from_head =
        glm::translate(glm::mat4(1.0f), pose.head_world) * glm::mat4_cast(pose.world_from_head);
    const glm::mat4 world_from_eye = world_from_head * glm::translate(glm::mat4(1.0f), head_from_eye);
    return glm::inverse(world_from_eye);
}

glm::ivec2 eyeBufferSize(const StereoParams& params, const DerivedOptics& derived, int out_w, int out_h) {
    const double f = derived.distortion_scale * params.render_target_scale;
    return glm::ivec2(static_cast<int>(std::ceil(out_w * f)), static_cast<int>(std::ceil(out_h * f)));
}

glm::vec2 distortedSampleUnclamped(const DistortionUniforms& u, const glm::vec2& tc, int channel) {
    const glm::vec2 theta = (tc - u.lens_center) * u.scale_in;
    const float r2 = glm::dot(theta, theta);
    glm::vec2 theta1 = theta * (u.k.x + r2 * (u.k.y + r2 * (u.k.z + r2 * u.k.w)));
    if (channel == 0) theta1 *= u.chroma.x + u.chroma.y * r2;
    if (channel == 2) theta1 *= u.chroma.z + u.chroma.w * r2;
    return u.lens_center + u.scale * theta1;
}

std::optional<glm::vec2> distortedSample(const DistortionUniforms& u, const glm::vec2& tc, int channel) {
    const glm::vec2 sample = distortedSampleUnclamped(u, tc, channel);
    const glm::vec2 off = glm::abs(sample - u.screen_center);
    if (off.x > kHalfEyeWidth || off.y > kHalfEyeHeight) return std::nullopt;
    return sample;
}

std::optional<glm::vec2> outputPositionOfWorldPoint(const StereoParams& params, const DerivedOptics& derived, Eye eye,
                                                    const HeadPose& pose, const glm::vec3& point_world) {
    const EyeSetup setup = eyeSetup(params, derived, eye);
    const glm::vec4 clip =
        setup.clip_from_view * viewFromWorld(pose, setup.head_from_eye) * glm::vec4(point_world, 1.0f);
    if (clip.w <= 0.0f) return std::nullopt;
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    const glm::vec2 tex =
        glm::vec2(setup.viewport) + (ndc * 0.5f + 0.5f) * glm::vec2(setup.viewport.z, setup.viewport.w);

    // Invert sample = lc + scale * theta * g(|theta|^2) radially: |a| = r g(r^2) is increasing for the DK1's k.
    const DistortionUniforms u = distortionUniforms(params, derived, eye);
    const glm::vec2 a = (tex - u.lens_center) / u.scale;
    const double a_len = glm::length(a);
    glm::vec2 theta(0.0f);
    if (a_len > 0.0) {
        const std::array<double, 4> k = {u.k.x, u.k.y, u.k.z, u.k.w};
        double lo = 0.0, hi = a_len / std::max(k[0], 1e-6) + 1.0;
        for (int i = 0; i < 100; ++i) {
            const double mid = 0.5 * (lo + hi);
            if (mid * distortionFactor(k, mid * mid) < a_len)
                lo = mid;
            else
                hi = mid;
        }
        theta = a * static_cast<float>(0.5 * (lo + hi) / a_len);
    }
    const glm::vec2 tc = u.lens_center + theta / u.scale_in;
    const glm::vec4 vp = setup.viewport;
    if (tc.x < vp.x || tc.x > vp.x + vp.z || tc.y < vp.y || tc.y > vp.y + vp.w) return std::nullopt;
    if (!distortedSample(u, tc, 1)) return std::nullopt;
    return tc;
}

glm::mat3 timewarpRotation(const glm::quat& world_from_render_head, const glm::quat& world_from_display_head) {
    return glm::mat3_cast(glm::conjugate(world_from_render_head) * world_from_display_head);
}

std::optional<glm::vec2> timewarpSample(const EyeSetup& eye, const glm::mat3& render_from_display,
                                        const glm::vec2& tex_coord) {
    const glm::vec2 origin(eye.viewport.x, eye.viewport.y);
    const glm::vec2 size(eye.viewport.z, eye.viewport.w);
    const glm::vec2 ndc = (tex_coord - origin) / size * 2.0f - 1.0f;
    const float p00 = eye.clip_from_view[0][0], p11 = eye.clip_from_view[1][1];
    const float off = eye.projection_center_offset;
    const glm::vec3 dir_display((ndc.x - off) / p00, ndc.y / p11, -1.0f);
    const glm::vec3 dir_render = render_from_display * dir_display;
    if (dir_render.z > -1e-6f) return std::nullopt;
    const glm::vec2 ndc_render(p00 * dir_render.x / -dir_render.z + off, p11 * dir_render.y / -dir_render.z);
    return origin + (ndc_render * 0.5f + 0.5f) * size;
}

glm::mat3 timewarpBufferMatrix(const EyeSetup& eye, const glm::mat3& render_from_display) {
    const float p00 = eye.clip_from_view[0][0], p11 = eye.clip_from_view[1][1];
    const float off = eye.projection_center_offset;
    // b (0..1) -> display direction ((2 b.x - 1 - off) / P00, (2 b.y - 1) / P11, -1).
    const glm::mat3 direction_from_buffer(glm::vec3(2.0f / p00, 0.0f, 0.0f), glm::vec3(0.0f, 2.0f / p11, 0.0f),
                                          glm::vec3((-1.0f - off) / p00, -1.0f / p11, -1.0f));
    // rendered direction d -> homogeneous buffer point (0.5 (P00 d.x - off d.z) + 0.5 (-d.z), 0.5 P11 d.y + 0.5 (-d.z),
    // -d.z).
    const glm::mat3 buffer_from_direction(glm::vec3(0.5f * p00, 0.0f, 0.0f), glm::vec3(0.0f, 0.5f * p11, 0.0f),
                                          glm::vec3(-0.5f * (off + 1.0f), -0.5f, -1.0f));
    return buffer_from_direction * render_from_display * direction_from_buffer;
}

std::optional<glm::vec2> distortionPassSample(const DistortionUniforms& u, const glm::vec4& viewport,
                                              const glm::mat3* warp_start, const glm::mat3* warp_end,
                                              const glm::vec2& tc, int channel) {
    const glm::vec2 vp_origin(viewport.x, viewport.y), vp_size(viewport.z, viewport.w);
    const glm::vec2 lens_buf = (u.lens_center - vp_origin) / vp_size;
    const glm::vec2 scale_buf = u.scale / vp_size;
    const glm::vec2 theta = (tc - u.lens_center) * u.scale_in;  // affine in tc: interpolated exactly
    const float r2 = glm::dot(theta, theta);
    const glm::vec2 t = theta * (u.k.x + r2 * (u.k.y + r2 * (u.k.z + r2 * u.k.w))) * scale_buf;
    const float kc = channel == 0 ? u.chroma.x + u.chroma.y * r2 : channel == 2 ? u.chroma.z + u.chroma.w * r2 : 1.0f;
    if (warp_start == nullptr || warp_end == nullptr) return lens_buf + kc * t;
    const float f = 1.0f - tc.y;  // scan fraction: the top row first
    const glm::mat3 g = *warp_start + (*warp_end - *warp_start) * f;
    const glm::vec3 q = g * glm::vec3(lens_buf, 1.0f) + kc * (g[0] * t.x + g[1] * t.y);
    if (q.z <= 1e-6f) return std::nullopt;
    return glm::vec2(q) / q.z;
}

}  // namespace riftlab::render
