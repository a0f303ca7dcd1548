#include "render/renderer.hpp"

#include <vector>

#include <glm/gtc/type_ptr.hpp>

namespace riftlab::render {

Expected<std::unique_ptr<StereoRenderer>> StereoRenderer::create(const RenderConfig& config,
                                                                 const StereoParams& params) {
    auto description = loadSceneDescription(config.scene_path);
    if (!description) return description.error();
    auto scene = Scene::create(*description, config.shader_dir);
    if (!scene) return scene.error();
    auto distortion = loadProgram(config.shader_dir, "distortion.vert", "distortion.frag");
    if (!distortion) return distortion.error();

    std::unique_ptr<StereoRenderer> r(new StereoRenderer());
    r->config_ = config;
    r->scene_ = std::move(*scene);
    r->distortion_ = std::move(*distortion);
    const GlProgram& p = r->distortion_;
    r->loc_ = {uniformLocation(p, "u_eye_buffer"),
               uniformLocation(p, "u_lens_center"),
               uniformLocation(p, "u_scale"), uniformLocation(p, "u_scale_in"), uniformLocation(p, "u_k"),
               uniformLocation(p, "u_chroma"), uniformLocation(p, "u_viewport"), uniformLocation(p, "u_projection"),
               uniformLocation(p, "u_timewarp"), uniformLocation(p, "u_warp_start"), uniformLocation(p, "u_warp_end")};

    // The distortion mesh: a grid of (kMeshColumns + 1) x (kMeshRows + 1) vertices over an eye's viewport, u, v in
    // 0..1. Fine enough that interpolating the distortion between vertices stays well under a pixel at 1280 x 800.
    std::vector<float> uv;
    for (int j = 0; j <= kMeshRows; ++j) {
        for (int i = 0; i <= kMeshColumns; ++i) {
            uv.push_back(static_cast<float>(i) / kMeshColumns);
            uv.push_back(static_cast<float>(j) / kMeshRows);
        }
    }
    std::vector<unsigned> indices;
    for (int j = 0; j < kMeshRows; ++j) {
        for (int i = 0; i < kMeshColumns; ++i) {
            const unsigned a = static_cast<unsigned>(j * (kMeshColumns + 1) + i), b = a + 1,
                           c = a + kMeshColumns + 1, d = c + 1;
            indices.insert(indices.end(), {a, b, d, a, d, c});
        }
    }
    r->mesh_index_count_ = static_cast<int>(indices.size());
    r->quad_vao_ = makeVertexArray();
    r->quad_vbo_ = makeBuffer();
    r->quad_ibo_ = makeBuffer();
    glBindVertexArray(r->quad_vao_.id());
    glBindBuffer(GL_ARRAY_BUFFER, r->quad_vbo_.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(uv.size() * sizeof(float)), uv.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, r->quad_ibo_.id());
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(unsigned)),
                 indices.data(), GL_STATIC_DRAW);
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
    return rebuildEyeBuffer();
}

Expected<void> StereoRenderer::setOutputSize(int width_px, int height_px) {
    if (width_px < 2 || height_px < 1) return makeError(ErrorCode::kInvalidArgument, "output size too small");
    config_.output_width_px = width_px;
    config_.output_height_px = height_px;
    return rebuildEyeBuffer();
}

Expected<void> StereoRenderer::rebuildEyeBuffer() {
    const glm::ivec2 size =
        render::eyeBufferSize(params_, derived_, config_.output_width_px, config_.output_height_px);
    const int half = (size.x + 1) / 2;
    if (half == eye_buffer_[0].width && size.y == eye_buffer_[0].height && eye_buffer_[0].framebuffer) return {};
    for (RenderTarget& buffer : eye_buffer_) {
        auto target = makeRenderTarget(half, size.y, true);
        if (!target) return target.error();
        buffer = std::move(*target);
        // Sampling past the buffer gives black: the lens area's edge and what timewarp uncovers.
        const float black[4] = {0.0f, 0.0f, 0.0f, 1.0f};
        glBindTexture(GL_TEXTURE_2D, buffer.color.id());
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
        glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, black);
        glBindTexture(GL_TEXTURE_2D, 0);
    }
    return {};
}

void StereoRenderer::renderEye(Eye eye, const HeadPose& pose) {
    const EyeSetup setup = eyeSetup(params_, derived_, eye);
    const RenderTarget& buffer = eye_buffer_[static_cast<int>(eye)];
    glBindFramebuffer(GL_FRAMEBUFFER, buffer.framebuffer.id());
    glViewport(0, 0, buffer.width, buffer.height);
    glDisable(GL_SCISSOR_TEST);
    const glm::vec3 c = scene_->description().clear_color;
    glClearColor(c.r, c.g, c.b, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    scene_->draw(setup.clip_from_view * viewFromWorld(pose, setup.head_from_eye));
    glDisable(GL_DEPTH_TEST);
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
    // No clear: the two eye meshes cover the whole output.

    glUseProgram(distortion_.id());
    glActiveTexture(GL_TEXTURE0);
    glUniform1i(loc_.eye_buffer, 0);
    glBindVertexArray(quad_vao_.id());
    const bool warp = warp_start != nullptr && warp_end != nullptr;
    for (int e = 0; e < 2; ++e) {
        const Eye eye = static_cast<Eye>(e);
        const EyeSetup setup = eyeSetup(params_, derived_, eye);
        const DistortionUniforms u = distortionUniforms(params_, derived_, eye);
        glUniform2fv(loc_.lens_center, 1, glm::value_ptr(u.lens_center));
        glBindTexture(GL_TEXTURE_2D, eye_buffer_[e].color.id());
        glUniform2fv(loc_.scale, 1, glm::value_ptr(u.scale));
        glUniform2fv(loc_.scale_in, 1, glm::value_ptr(u.scale_in));
        glUniform4fv(loc_.k, 1, glm::value_ptr(u.k));
        glUniform4fv(loc_.chroma, 1, glm::value_ptr(u.chroma));
        glUniform4fv(loc_.viewport, 1, glm::value_ptr(setup.viewport));
        glUniform3f(loc_.projection, setup.clip_from_view[0][0], setup.clip_from_view[1][1],
                    setup.projection_center_offset);
        glUniform1i(loc_.timewarp, warp ? 1 : 0);
        glm::mat3 m0(1.0f), m1(1.0f);
        if (warp) {
            m0 = timewarpRotation(rendered[e].world_from_head, (*warp_start)[e].world_from_head);
            m1 = timewarpRotation(rendered[e].world_from_head, (*warp_end)[e].world_from_head);
        }
        glUniformMatrix3fv(loc_.warp_start, 1, GL_FALSE, glm::value_ptr(m0));
        glUniformMatrix3fv(loc_.warp_end, 1, GL_FALSE, glm::value_ptr(m1));
        const int half = out_w / 2;
        glViewport(e == 0 ? 0 : half, 0, e == 0 ? half : out_w - half, out_h);
        glDrawElements(GL_TRIANGLES, mesh_index_count_, GL_UNSIGNED_INT, nullptr);
    }
    glBindVertexArray(0);
    glBindTexture(GL_TEXTURE_2D, 0);
    glViewport(0, 0, out_w, out_h);
}

FrameReport StereoRenderer::renderFrame(const PoseProvider& poses, const FrameTiming& timing,
                                        GLuint target_framebuffer, const std::function<void()>& before_distortion) {
    FrameReport report;
    report.timing = timing;
    for (int e = 0; e < 2; ++e) {
        report.scene_pose[e] = poses(timing.eye_mid_s[e]);
        renderEye(static_cast<Eye>(e), report.scene_pose[e]);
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
