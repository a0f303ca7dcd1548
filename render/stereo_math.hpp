// Per-eye stereo math for the DK1 (SDK 0.2.x StereoConfig): projection, view offsets, the barrel-distortion and
// chromatic-aberration mapping the distortion shader applies, timewarp rotations. Pure GLM, no GL.
// Frames: world (+Y up), head (+X right, +Y up, -Z forward), eye (head axes, shifted by half the IPD), view = eye
// (OpenGL camera), clip. Texture/screen coordinates are normalized [0, 1] over the whole 1280 x 800 output, y up.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <optional>

#include "render/head_pose.hpp"
#include "render/optics.hpp"

namespace riftlab::render {

enum class Eye { kLeft = 0, kRight = 1 };

// Tunable stereo settings (the ImGui panel edits a copy and hands it back through StereoRenderer::setParams()).
struct StereoParams {
    DisplayOptics optics;               // lens and panel constants (DK1 defaults; from display report 9 when attached)
    double ipd_m = 0.064;               // m, interpupillary distance (SDK profile default 0.064)
    bool ipd_enabled = true;            // false: both eyes at the centre eye (no parallax), for comparisons
    bool distortion_enabled = true;     // barrel distortion; false maps the eye buffer linearly onto the eye viewport
    bool chroma_enabled = true;         // chromatic aberration correction (only applied with distortion_enabled)
    bool timewarp_enabled = false;      // re-read the pose before the distortion pass and rotate the image
    bool timewarp_per_scanline = true;  // interpolate the correction between scan-out start and end
    double z_near_m = 0.01;             // m, near plane (SDK 0.01)
    double z_far_m = 2000.0;            // m, far plane (SDK 2000)
    double render_target_scale = 1.0;   // 1, extra factor on the eye buffer size (1: exactly the distortion scale)
};

// Where an eye's image goes and how it is projected. Viewports normalized [0, 1] over the output.
struct EyeSetup {
    glm::vec4 viewport{0.0f};               // (x, y, w, h) of the eye in the output and in the eye-buffer texture
    glm::mat4 clip_from_view{1.0f};         // projection, with the lens centre offset applied in NDC x
    glm::vec3 head_from_eye{0.0f};          // m, eye position in the head frame (-ipd/2 left, +ipd/2 right)
    float projection_center_offset = 0.0f;  // NDC x of the lens axis in the eye buffer (+0.152 left, -0.152 right)
};

// The distortion shader's inputs for one eye (the SDK's FinishScene1 uniforms).
struct DistortionUniforms {
    glm::vec2 lens_center{0.0f};               // normalized output coordinates of the lens axis
    glm::vec2 screen_center{0.0f};             // centre of the eye viewport
    glm::vec2 scale{1.0f};                     // from distorted radius back to texture units
    glm::vec2 scale_in{1.0f};                  // from texture units to the polynomial's normalized radius
    glm::vec4 k{1.0f, 0.0f, 0.0f, 0.0f};       // distortion polynomial
    glm::vec4 chroma{1.0f, 0.0f, 1.0f, 0.0f};  // red c0 + c1 r^2, blue c2 + c3 r^2
};

EyeSetup eyeSetup(const StereoParams& params, const DerivedOptics& derived, Eye eye);
DistortionUniforms distortionUniforms(const StereoParams& params, const DerivedOptics& derived, Eye eye);

// view_from_world for an eye of a head at `pose`: the inverse of world_from_head * translate(head_from_eye).
glm::mat4 viewFromWorld(const HeadPose& pose, const glm::vec3& head_from_eye);

// The eye-buffer texture (both eyes side by side) for an output of out_w x out_h pixels.
glm::ivec2 eyeBufferSize(const StereoParams& params, const DerivedOptics& derived, int out_w, int out_h);

// C++ twin of the distortion shader: the eye-buffer texture coordinate sampled for output coordinate tc, for one
// colour channel (0 red, 1 green, 2 blue). nullopt where the shader writes black (outside the eye's buffer).
std::optional<glm::vec2> distortedSample(const DistortionUniforms& u, const glm::vec2& tc, int channel);
// The same point before the lens-area test (what the distortion mesh's vertices carry): also defined outside.
glm::vec2 distortedSampleUnclamped(const DistortionUniforms& u, const glm::vec2& tc, int channel);

// Where a world point appears in the output (normalized, green channel), through the projection and the inverse of
// the distortion. nullopt when it is behind the eye or outside the eye's visible area.
std::optional<glm::vec2> outputPositionOfWorldPoint(const StereoParams& params, const DerivedOptics& derived, Eye eye,
                                                    const HeadPose& pose, const glm::vec3& point_world);

// Timewarp: the rotation applied to view directions of the displayed frame to find them in the rendered one,
// render_head_from_display_head = inverse(world_from_render_head) * world_from_display_head.
glm::mat3 timewarpRotation(const glm::quat& world_from_render_head, const glm::quat& world_from_display_head);

// C++ twin of the shader's timewarp of an eye-buffer coordinate (normalized over the whole texture): unproject with
// the eye's projection, rotate by render_from_display, project again. nullopt when the direction leaves the front.
std::optional<glm::vec2> timewarpSample(const EyeSetup& eye, const glm::mat3& render_from_display,
                                        const glm::vec2& tex_coord);

// The same timewarp as one 3x3 matrix G on the eye's own buffer coordinates b (0..1 over that eye's buffer),
// homogeneous: q = G (b, 1), the warped point q.xy / q.z, in front where q.z > 1e-6 (q.z = -z of the rendered
// direction). Linear in render_from_display, so the per-scan-line blend of two rotations is the blend of two G.
glm::mat3 timewarpBufferMatrix(const EyeSetup& eye, const glm::mat3& render_from_display);

// C++ twin of the distortion shaders' per-fragment math (distortion.vert / .frag): the point sampled in the eye's
// own buffer (0..1, unclamped; outside it the pixel is black) for output coordinate tc and one channel, from the
// exactly interpolated theta and, with timewarp (warp_start and warp_end non-null: the G matrices at the first and
// last scan line), the scan-line blend of G. nullopt where the warped direction leaves the front.
std::optional<glm::vec2> distortionPassSample(const DistortionUniforms& u, const glm::vec4& viewport,
                                              const glm::mat3* warp_start, const glm::mat3* warp_end,
                                              const glm::vec2& tc, int channel);

}  // namespace riftlab::render
