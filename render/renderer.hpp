// The DK1 stereo renderer: per eye, the scene into an eye buffer enlarged by the distortion scale (inside a 1-px
// black ring, clamped to edge); then the distortion pass, a few triangles per eye, each under a scissor band, that
// cover its lens area (render/lens_area.hpp), which computes the barrel distortion, chromatic aberration correction
// and optional rotational timewarp per fragment (exact; C++ twin distortionPassSample in stereo_math.hpp) into the
// framebuffer it is handed (1280 x 800 side by side on the DK1). It does not know who made the GL context (GLFW or
// OSMesa).
// Times in s in the pose provider's time base; frames as in stereo_math.hpp.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "render/frame_timing.hpp"
#include "render/gl_objects.hpp"
#include "render/head_pose.hpp"
#include "render/lens_area.hpp"
#include "render/scene.hpp"
#include "render/stereo_math.hpp"

namespace riftlab::render {

struct RenderConfig {
    std::string shader_dir;      // scene.*, distortion.* live here; empty: <data dir>/shaders (render/data_dir.hpp)
    std::string scene_path;      // empty: <data dir>/assets/scene.txt
    int output_width_px = 1280;  // px, the side-by-side output (DK1 panel)
    int output_height_px = 800;  // px
};

// What one frame used, for the latency print-out and tests.
struct FrameReport {
    FrameTiming timing;
    std::array<HeadPose, 2> scene_pose;  // per eye [left, right], asked for at eye_mid_s
    std::array<HeadPose, 2> warp_start;  // per eye, re-read just before distortion (timewarp on), first scan line
    std::array<HeadPose, 2> warp_end;    // ... last scan line (equal to warp_start when not per scan line)
    bool timewarp_applied = false;
};

// What an eye overlay (a HUD) draws into: an eye's buffer after its scene is drawn and before distortion, so it is
// distorted (and timewarped) with the scene. Pixels of the picture: viewport_px inside the buffer's 1-px ring.
struct EyeOverlayTarget {
    Eye eye = Eye::kLeft;
    GLuint framebuffer = 0;          // the eye buffer, bound when the overlay is called
    glm::ivec4 viewport_px{0};       // (x, y, w, h) of the picture in it (GL: origin bottom left)
    glm::mat4 clip_from_view{1.0f};  // the eye's projection (lens centre offset applied)
    glm::vec3 head_from_eye{0.0f};   // m, the eye in the head frame (-ipd/2 left, +ipd/2 right)
};
// Called once per eye and frame (left, then right). It may change the GL state renderFrame sets per pass (blend,
// scissor, viewport, program, bindings) and must leave the eye buffer bound.
using EyeOverlay = std::function<void(const EyeOverlayTarget&)>;

class StereoRenderer {
public:
    // Loads the scene and shaders and creates the eye buffer. Needs a current context with GL loaded.
    // Errors: missing/invalid scene or shader files (with file name and driver log), framebuffer failures.
    static Expected<std::unique_ptr<StereoRenderer>> create(const RenderConfig& config, const StereoParams& params);

    // Recomputes the derived optics and, when the size changed, the eye buffer. Errors: bad sizes.
    Expected<void> setParams(const StereoParams& params);
    Expected<void> setOutputSize(int width_px, int height_px);
    const StereoParams& params() const { return params_; }
    const DerivedOptics& derived() const { return derived_; }
    const RenderConfig& config() const { return config_; }
    const Scene& scene() const { return *scene_; }
    // Both eye buffers side by side (each eye has its own buffer of half this width).
    // (The picture; each texture has a 1-px black ring around it on top.)
    glm::ivec2 eyeBufferSize() const { return {2 * content_size_.x, content_size_.y}; }
    // An eye's buffer texture (RGBA, its picture inside the 1-px ring): for a mirror in a context sharing this one's.
    GLuint eyeTexture(Eye eye) const { return eye_buffer_[static_cast<int>(eye)].color.id(); }

    // A whole frame: for each eye asks `poses` for eye_mid_s and draws the scene; then, with timewarp on, asks again
    // for the first and last scan line (or eye_mid_s when not per scan line) and distorts into target_framebuffer,
    // which must be output_width x output_height. Leaves target_framebuffer bound. before_distortion (optional) runs
    // after the scene is drawn and before the timewarp re-read, e.g. to drain new IMU samples into the tracker.
    FrameReport renderFrame(const PoseProvider& poses, const FrameTiming& timing, GLuint target_framebuffer,
                            const std::function<void()>& before_distortion = {});

    // An overlay drawn into each eye's buffer by renderFrame after the eye's scene (empty: none, the default).
    void setEyeOverlay(EyeOverlay overlay) { eye_overlay_ = std::move(overlay); }

    // The stages, for benchmarks and tests.
    void renderEye(Eye eye, const HeadPose& pose);
    // An eye's lens area and what the distortion pass draws over it (margin 0: without timewarp).
    const LensArea& lensArea(Eye eye) const { return lens_area_[static_cast<int>(eye)]; }
    const std::vector<CoverBand>& lensCover(Eye eye, int margin_px = 0);
    // warp_start / warp_end: nullptr (both) for no timewarp; otherwise the poses at the first and last scan line.
    void distort(GLuint target_framebuffer, const std::array<HeadPose, 2>& rendered,
                 const std::array<HeadPose, 2>* warp_start, const std::array<HeadPose, 2>* warp_end);

private:
    StereoRenderer() = default;
    Expected<void> rebuildEyeBuffer();
    void rebuildLensArea();

    struct DistortionProgram {
        GlProgram program;
        GLint eye_buffer = -1, output_px = -1, ndc_from_px = -1, lens_center = -1, scale_in = -1, lens_center_buf = -1,
              scale_buf = -1, k = -1, chroma = -1, warp_start = -1, warp_end = -1;
    };
    static Expected<DistortionProgram> loadDistortion(const std::string& shader_dir, bool timewarp);

    RenderConfig config_;
    StereoParams params_;
    DerivedOptics derived_;
    std::unique_ptr<Scene> scene_;
    std::array<RenderTarget, 2> eye_buffer_;  // [left, right], the picture inside a 1-px black ring, clamped to edge
    glm::ivec2 content_size_{0};              // px, one eye's picture (the texture is 2 px larger each way)
    DistortionProgram distortion_;            // without timewarp
    DistortionProgram distortion_warp_;       // the same files with TIMEWARP defined
    GlVertexArray cover_vao_;                 // the cover bands' triangles, output px (refilled per eye and frame)
    GlBuffer cover_vbo_;
    std::array<LensArea, 2> lens_area_;
    // Per eye: the cover by margin (0 without timewarp; timewarp margins are rounded up to 4 px).
    std::array<std::map<int, std::vector<CoverBand>>, 2> lens_cover_;
    std::array<DistortionUniforms, 2> lens_area_for_{};  // what lens_area_ was measured for
    glm::ivec2 lens_area_output_{0}, lens_area_picture_{0};
    EyeOverlay eye_overlay_;
};

}  // namespace riftlab::render
