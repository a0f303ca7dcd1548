#include "render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>
#include <iterator>
#include <vector>

#include "render/data_dir.hpp"

namespace riftlab::render {

namespace {

// Angle of a rotation matrix, rad.
double rotationAngle(const glm::mat3& r) {
    const double c = 0.5 * (static_cast<double>(r[0][0]) + r[1][1] + r[2][2] - 1.0);
    return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace

Expected<StereoRenderer::DistortionProgram> StereoRenderer::loadDistortion(const std::string& shader_dir,
                                                                           bool timewarp) {
    auto program =
        loadProgram(shader_dir, "distortion.vert", "distortion.frag", timewarp ? "#define TIMEWARP 1\n" : "");
    if (!program) return program.error();
    DistortionProgram d;
    d.program = std::move(*program);
    const GlProgram& p = d.program;
    d.eye_buffer = uniformLocation(p, "u_eye_buffer");
    d.output_px = uniformLocation(p, "u_output_px");
    d.ndc_from_px = uniformLocation(p, "u_ndc_from_px");
    d.lens_center = uniformLocation(p, "u_lens_center");
    d.scale_in = uniformLocation(p, "u_scale_in");
    d.lens_center_buf = uniformLocation(p, "u_lens_center_buf");
    d.scale_buf = uniformLocation(p, "u_scale_buf");
    d.k = uniformLocation(p, "u_k");
    d.chroma = uniformLocation(p, "u_chroma");
    d.warp_start = uniformLocation(p, "u_warp_start");
    d.warp_end = uniformLocation(p, "u_warp_end");
    return d;
}

Expected<std::unique_ptr<StereoRenderer>> StereoRenderer::create(const RenderConfig& config,
                                                                 const StereoParams& params) {
    RenderConfig resolved = config;
    if (resolved.shader_dir.empty() || resolved.scene_path.empty()) {
        auto data = findDataDir();
        if (!data) return data.error();
        if (resolved.shader_dir.empty()) resolved.shader_dir = data->shaders().string();
        if (resolved.scene_path.empty()) resolved.scene_path = (data->assets() / "scene.txt").string();
    }
    auto description = loadSceneDescription(resolved.scene_path);
    if (!description) return description.error();
    auto scene = Scene::create(*description, resolved.shader_dir);
    if (!scene) return scene.error();
    auto distortion = loadDistortion(resolved.shader_dir, false);
    if (!distortion) return distortion.error();
    auto distortion_warp = loadDistortion(resolved.shader_dir, true);
    if (!distortion_warp) return distortion_warp.error();

    std::unique_ptr<StereoRenderer> r(new StereoRenderer());
    r->config_ = resolved;
    r->scene_ = std::move(*scene);
    r->distortion_ = std::move(*distortion);
    r->distortion_warp_ = std::move(*distortion_warp);
    r->cover_vao_ = makeVertexArray();
    r->cover_vbo_ = makeBuffer();
    glBindVertexArray(r->cover_vao_.id());
    glBindBuffer(GL_ARRAY_BUFFER, r->cover_vbo_.id());
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);

    if (auto ok = r->setParams(params); !ok) return ok.error();
    return r;
}

Expected<void> StereoRenderer::setParams(const StereoParams& params) {
    if (!(params.render_target_scale > 0.05 && params.render_target_scale <= 4.0)) {
        return makeError(ErrorCode::kInvalidArgument, "render_target_scale must be in (0.05, 4]");
    }
    if (!(params.ipd_m >= 0.0 && params.ipd_m < 0.2) || !(params.z_near_m > 0.0 && params.z_far_m > params.z_near_m)) {
        return makeError(ErrorCode::kInvalidArgument, "bad stereo parameters (ipd_m in [0, 0.2), 0 < near < far)");
    }
    params_ = params;
    derived_ = deriveOptics(params_.optics);
    auto ok = rebuildEyeBuffer();
    rebuildLensArea();
    return ok;
}

Expected<void> StereoRenderer::setOutputSize(int width_px, int height_px) {
    if (width_px < 2 || height_px < 1) return makeError(ErrorCode::kInvalidArgument, "output size too small");
    config_.output_width_px = width_px;
    config_.output_height_px = height_px;
    auto ok = rebuildEyeBuffer();
    rebuildLensArea();
    return ok;
}

void StereoRenderer::rebuildLensArea() {
    const std::array<DistortionUniforms, 2> u = {distortionUniforms(params_, derived_, Eye::kLeft),
                                                 distortionUniforms(params_, derived_, Eye::kRight)};
    const auto same = [](const DistortionUniforms& a, const DistortionUniforms& b) {
        return a.lens_center == b.lens_center && a.scale == b.scale && a.scale_in == b.scale_in && a.k == b.k &&
               a.chroma == b.chroma;
    };
    const glm::ivec2 output(config_.output_width_px, config_.output_height_px);
    if (same(u[0], lens_area_for_[0]) && same(u[1], lens_area_for_[1]) && output == lens_area_output_ &&
        content_size_ == lens_area_picture_ && !lens_cover_[0].empty()) {
        return;
    }
    for (int e = 0; e < 2; ++e) {
        lens_area_[e] = measureLensArea(u[e], eyeSetup(params_, derived_, static_cast<Eye>(e)), output, content_size_);
        lens_cover_[e].clear();
        lens_cover_[e][0] = lensAreaCover(lens_area_[e], 0);
    }
    lens_area_for_ = u;
    lens_area_output_ = output;
    lens_area_picture_ = content_size_;
}

const std::vector<CoverBand>& StereoRenderer::lensCover(Eye eye, int margin_px) {
    auto& cache = lens_cover_[static_cast<int>(eye)];
    margin_px = margin_px <= 0 ? 0 : (margin_px + 3) / 4 * 4;
    if (auto it = cache.find(margin_px); it != cache.end()) return it->second;
    if (cache.size() > 64) cache.erase(std::prev(cache.end()));  // margins come and go with head speed
    return cache[margin_px] = lensAreaCover(lens_area_[static_cast<int>(eye)], margin_px);
}

Expected<void> StereoRenderer::rebuildEyeBuffer() {
    const glm::ivec2 size = render::eyeBufferSize(params_, derived_, config_.output_width_px, config_.output_height_px);
    const int half = (size.x + 1) / 2;
    if (half == content_size_.x && size.y == content_size_.y && eye_buffer_[0].framebuffer) return {};
    for (RenderTarget& buffer : eye_buffer_) {
        // The scene goes into the inner half x size.y pixels; makeRenderTarget clamps to edge, so the 1-px black
        // ring renderEye clears around them is what sampling past the picture gives (the lens area's edge and what
        // timewarp uncovers), as a black GL_CLAMP_TO_BORDER would, but llvmpipe's fast bilinear paths do not handle
        // a border colour (docs/render.md).
        auto target = makeRenderTarget(half + 2, size.y + 2, true);
        if (!target) return target.error();
        buffer = std::move(*target);
    }
    content_size_ = {half, size.y};
    return {};
}

void StereoRenderer::renderEye(Eye eye, const HeadPose& pose) {
    const EyeSetup setup = eyeSetup(params_, derived_, eye);
    const RenderTarget& buffer = eye_buffer_[static_cast<int>(eye)];
    glBindFramebuffer(GL_FRAMEBUFFER, buffer.framebuffer.id());
    glViewport(1, 1, content_size_.x, content_size_.y);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    const glm::mat4 view_from_world = viewFromWorld(pose, setup.head_from_eye);
    const glm::mat4 clip_from_world = setup.clip_from_view * view_from_world;
    // Back to front without a depth buffer where that is exact (llvmpipe: ~14 % of the pass is the depth test).
    const glm::vec3 eye_world = pose.head_world + pose.world_from_head * setup.head_from_eye;
    // (It clears colour itself, with the colour of the room face it leaves out.)
    if (!scene_->drawBackToFront(clip_from_world, eye_world, static_cast<float>(params_.z_near_m))) {
        const glm::vec3 c = scene_->description().clear_color;
        glClearColor(c.r, c.g, c.b, 1.0f);
        glClearDepth(1.0);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        scene_->draw(clip_from_world);
    }
    glDisable(GL_DEPTH_TEST);
    // The 1-px black ring around the picture, which clamp-to-edge repeats beyond it.
    glEnable(GL_SCISSOR_TEST);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    const int w = buffer.width, h = buffer.height;
    const int frame[4][4] = {{0, 0, w, 1}, {0, h - 1, w, 1}, {0, 0, 1, h}, {w - 1, 0, 1, h}};
    for (const auto& rect : frame) {
        glScissor(rect[0], rect[1], rect[2], rect[3]);
        glClear(GL_COLOR_BUFFER_BIT);
    }
    glDisable(GL_SCISSOR_TEST);
}

void StereoRenderer::distort(GLuint target_framebuffer, const std::array<HeadPose, 2>& rendered,
                             const std::array<HeadPose, 2>* warp_start, const std::array<HeadPose, 2>* warp_end) {
    const int out_w = config_.output_width_px, out_h = config_.output_height_px;
    glBindFramebuffer(GL_FRAMEBUFFER, target_framebuffer);
    glViewport(0, 0, out_w, out_h);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glDisable(GL_SCISSOR_TEST);
    const bool warp = warp_start != nullptr && warp_end != nullptr;
    // Outside the bands the output stays black.
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);

    const DistortionProgram& d = warp ? distortion_warp_ : distortion_;
    glUseProgram(d.program.id());
    glActiveTexture(GL_TEXTURE0);
    glUniform1i(d.eye_buffer, 0);
    glBindVertexArray(cover_vao_.id());
    glBindBuffer(GL_ARRAY_BUFFER, cover_vbo_.id());
    glUniform2f(d.output_px, static_cast<float>(out_w), static_cast<float>(out_h));
    glEnable(GL_SCISSOR_TEST);
    std::vector<float> vertices;
    for (int e = 0; e < 2; ++e) {
        const Eye eye = static_cast<Eye>(e);
        const EyeSetup setup = eyeSetup(params_, derived_, eye);
        const DistortionUniforms u = distortionUniforms(params_, derived_, eye);
        const glm::vec2 vp_origin(setup.viewport.x, setup.viewport.y), vp_size(setup.viewport.z, setup.viewport.w);
        // distortionPassSample's coordinates are 0..1 over the picture; the texture has the 1-px ring around it.
        const glm::vec2 total(static_cast<float>(eye_buffer_[e].width), static_cast<float>(eye_buffer_[e].height));
        const glm::vec2 inset_scale = (total - 2.0f) / total, inset_offset = 1.0f / total;
        const glm::mat3 inset(glm::vec3(inset_scale.x, 0.0f, 0.0f), glm::vec3(0.0f, inset_scale.y, 0.0f),
                              glm::vec3(inset_offset, 1.0f));
        const glm::vec2 lens_buf = (u.lens_center - vp_origin) / vp_size;  // 0..1 over the picture
        const glm::vec2 lens_tex = lens_buf * inset_scale + inset_offset;
        const glm::vec2 scale_tex = u.scale / vp_size * inset_scale;
        glBindTexture(GL_TEXTURE_2D, eye_buffer_[e].color.id());
        glUniform2fv(d.lens_center, 1, glm::value_ptr(u.lens_center));
        glUniform2fv(d.scale_in, 1, glm::value_ptr(u.scale_in));
        // Without timewarp the inset folds into lens centre and scale; with it, into G (G' = inset G), and the
        // vertex shader's G (lens, 1) needs the lens centre on the picture.
        glUniform2fv(d.lens_center_buf, 1, glm::value_ptr(warp ? lens_buf : lens_tex));
        glUniform2fv(d.scale_buf, 1, glm::value_ptr(warp ? u.scale / vp_size : scale_tex));
        glUniform4fv(d.k, 1, glm::value_ptr(u.k));
        glUniform4fv(d.chroma, 1, glm::value_ptr(u.chroma));
        int margin_px = 0;
        if (warp) {
            const glm::mat3 w0 = timewarpRotation(rendered[e].world_from_head, (*warp_start)[e].world_from_head);
            const glm::mat3 w1 = timewarpRotation(rendered[e].world_from_head, (*warp_end)[e].world_from_head);
            glUniformMatrix3fv(d.warp_start, 1, GL_FALSE, glm::value_ptr(inset * timewarpBufferMatrix(setup, w0)));
            glUniformMatrix3fv(d.warp_end, 1, GL_FALSE, glm::value_ptr(inset * timewarpBufferMatrix(setup, w1)));
            // The scan-line blend of the two rotations turns a direction by at most the larger angle.
            margin_px = timewarpMarginPx(lens_area_[e], std::max(rotationAngle(w0), rotationAngle(w1)));
        }
        // The GL viewport is the eye's grown by kCoverViewportGrowth on each side, so that no cover triangle is
        // clipped; vertices are in output px.
        const std::vector<CoverBand>& cover = lensCover(eye, margin_px);
        const PixelRect& vp = lens_area_[e].viewport;
        const float grow = kCoverViewportGrowth, span = 1.0f + 2.0f * kCoverViewportGrowth;
        const glm::vec2 gl_origin(vp.x - grow * vp.width, vp.y - grow * vp.height);
        const glm::vec2 gl_size(span * vp.width, span * vp.height);
        glViewport(static_cast<GLint>(gl_origin.x), static_cast<GLint>(gl_origin.y), static_cast<GLsizei>(gl_size.x),
                   static_cast<GLsizei>(gl_size.y));
        const glm::vec4 ndc_from_px(2.0f / gl_size.x, 2.0f / gl_size.y, -1.0f - 2.0f * gl_origin.x / gl_size.x,
                                    -1.0f - 2.0f * gl_origin.y / gl_size.y);
        glUniform4fv(d.ndc_from_px, 1, glm::value_ptr(ndc_from_px));
        vertices.clear();
        for (const CoverBand& band : cover) {
            for (const glm::vec2& v : band.triangle_px) {
                vertices.push_back(v.x);
                vertices.push_back(v.y);
            }
        }
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
                     GL_STREAM_DRAW);
        for (size_t i = 0; i < cover.size(); ++i) {
            const PixelRect& band = cover[i].scissor;
            glScissor(band.x, band.y, band.width, band.height);
            glDrawArrays(GL_TRIANGLES, static_cast<GLint>(3 * i), 3);
        }
    }
    glDisable(GL_SCISSOR_TEST);
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindTexture(GL_TEXTURE_2D, 0);
    glViewport(0, 0, out_w, out_h);
}

FrameReport StereoRenderer::renderFrame(const PoseProvider& poses, const FrameTiming& timing, GLuint target_framebuffer,
                                        const std::function<void()>& before_distortion) {
    FrameReport report;
    report.timing = timing;
    for (int e = 0; e < 2; ++e) {
        report.scene_pose[e] = poses(timing.eye_mid_s[e]);
        renderEye(static_cast<Eye>(e), report.scene_pose[e]);
        if (eye_overlay_) {
            const EyeSetup setup = eyeSetup(params_, derived_, static_cast<Eye>(e));
            const RenderTarget& buffer = eye_buffer_[e];
            glBindFramebuffer(GL_FRAMEBUFFER, buffer.framebuffer.id());
            eye_overlay_(EyeOverlayTarget{static_cast<Eye>(e), buffer.framebuffer.id(),
                                          glm::ivec4(1, 1, content_size_.x, content_size_.y), setup.clip_from_view,
                                          setup.head_from_eye});
        }
    }
    if (before_distortion) before_distortion();
    if (params_.timewarp_enabled) {
        // Re-read the latest prediction for the same display times, now that the scene is drawn.
        for (int e = 0; e < 2; ++e) {
            if (params_.timewarp_per_scanline) {
                report.warp_start[e] = poses(timing.eye_start_s[e]);
                report.warp_end[e] = poses(timing.eye_end_s[e]);
            } else {
                report.warp_start[e] = poses(timing.eye_mid_s[e]);
                report.warp_end[e] = report.warp_start[e];
            }
        }
        report.timewarp_applied = true;
        distort(target_framebuffer, report.scene_pose, &report.warp_start, &report.warp_end);
    } else {
        report.warp_start = report.scene_pose;
        report.warp_end = report.scene_pose;
        distort(target_framebuffer, report.scene_pose, nullptr, nullptr);
    }
    return report;
}

}  // namespace riftlab::render
