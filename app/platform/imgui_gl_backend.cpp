#include "app/platform/imgui_gl_backend.hpp"

#include <cstddef>
#include <cstdint>

namespace riftlab::app::platform {

namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 a_position;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_color;
uniform mat4 u_projection;
out vec2 v_uv;
out vec4 v_color;
void main() {
    v_uv = a_uv;
    v_color = a_color;
    gl_Position = u_projection * vec4(a_position, 0.0, 1.0);
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec2 v_uv;
in vec4 v_color;
uniform sampler2D u_texture;
out vec4 o_color;
void main() {
    o_color = v_color * texture(u_texture, v_uv);
}
)";

}  // namespace

ImGuiGlBackend::~ImGuiGlBackend() { shutdown(); }

Expected<void> ImGuiGlBackend::init() {
    if (ImGui::GetCurrentContext() == nullptr) {
        return makeError(ErrorCode::kInvalidArgument, "ImGuiGlBackend::init: call ImGui::CreateContext() first");
    }
    if (auto ok = initGl(); !ok) return ok;
    ImGuiIO& io = ImGui::GetIO();
    io.BackendRendererName = "riftlab_glad_gl33";
    io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;  // glDrawElementsBaseVertex (GL 3.2+)
    createFontTexture();
    owns_font_ = true;
    initialized_ = true;
    return {};
}

Expected<void> ImGuiGlBackend::initDrawOnly() {
    if (auto ok = initGl(); !ok) return ok;
    owns_font_ = false;
    initialized_ = true;
    return {};
}

Expected<void> ImGuiGlBackend::initGl() {
    auto program =
        render::buildProgram(kVertexShader, "imgui.vert (built in)", kFragmentShader, "imgui.frag (built in)");
    if (!program) return program.error();
    program_ = std::move(*program);
    loc_projection_ = render::uniformLocation(program_, "u_projection");
    loc_texture_ = render::uniformLocation(program_, "u_texture");
    vao_ = render::makeVertexArray();
    vbo_ = render::makeBuffer();
    ibo_ = render::makeBuffer();

    glBindVertexArray(vao_.id());
    glBindBuffer(GL_ARRAY_BUFFER, vbo_.id());
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_.id());
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(ImDrawVert),
                          reinterpret_cast<const void*>(offsetof(ImDrawVert, pos)));
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(ImDrawVert),
                          reinterpret_cast<const void*>(offsetof(ImDrawVert, uv)));
    glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(ImDrawVert),
                          reinterpret_cast<const void*>(offsetof(ImDrawVert, col)));
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    return {};
}

void ImGuiGlBackend::createFontTexture() {
    ImGuiIO& io = ImGui::GetIO();
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    GLuint id = 0;
    glGenTextures(1, &id);
    font_ = render::GlTexture(id);
    glBindTexture(GL_TEXTURE_2D, id);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
    glBindTexture(GL_TEXTURE_2D, 0);
    io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(id)));
}

void ImGuiGlBackend::newFrame() {
    if (!initialized_ || !owns_font_) return;
    ImGuiIO& io = ImGui::GetIO();
    if (!io.Fonts->IsBuilt()) createFontTexture();
}

void ImGuiGlBackend::setupState(const ImDrawData* d, int x, int y, int fb_w, int fb_h) {
    glEnable(GL_BLEND);
    glBlendEquation(GL_FUNC_ADD);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDisable(GL_CULL_FACE);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_STENCIL_TEST);
    glEnable(GL_SCISSOR_TEST);
    glViewport(x, y, fb_w, fb_h);
    const float l = d->DisplayPos.x, r = d->DisplayPos.x + d->DisplaySize.x;
    const float t = d->DisplayPos.y, b = d->DisplayPos.y + d->DisplaySize.y;
    const float ortho[4][4] = {
        {2.0f / (r - l), 0.0f, 0.0f, 0.0f},
        {0.0f, 2.0f / (t - b), 0.0f, 0.0f},
        {0.0f, 0.0f, -1.0f, 0.0f},
        {(r + l) / (l - r), (t + b) / (b - t), 0.0f, 1.0f},
    };
    glUseProgram(program_.id());
    glUniform1i(loc_texture_, 0);
    glUniformMatrix4fv(loc_projection_, 1, GL_FALSE, &ortho[0][0]);
    glBindVertexArray(vao_.id());
    glBindBuffer(GL_ARRAY_BUFFER, vbo_.id());
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_.id());
    glActiveTexture(GL_TEXTURE0);
}

void ImGuiGlBackend::render(const ImDrawData* d, int vx, int vy) {
    if (!initialized_ || d == nullptr) return;
    const int fb_w = static_cast<int>(d->DisplaySize.x * d->FramebufferScale.x);
    const int fb_h = static_cast<int>(d->DisplaySize.y * d->FramebufferScale.y);
    if (fb_w <= 0 || fb_h <= 0) return;

    // Save what we change, so the caller's state survives the overlay.
    GLint last_program = 0, last_vao = 0, last_texture = 0, last_array_buffer = 0, last_viewport[4] = {};
    GLint last_scissor[4] = {}, last_active_texture = 0;
    glGetIntegerv(GL_CURRENT_PROGRAM, &last_program);
    glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &last_vao);
    glGetIntegerv(GL_ACTIVE_TEXTURE, &last_active_texture);
    glActiveTexture(GL_TEXTURE0);
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &last_texture);
    glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &last_array_buffer);
    glGetIntegerv(GL_VIEWPORT, last_viewport);
    glGetIntegerv(GL_SCISSOR_BOX, last_scissor);
    const GLboolean last_blend = glIsEnabled(GL_BLEND), last_cull = glIsEnabled(GL_CULL_FACE),
                    last_depth = glIsEnabled(GL_DEPTH_TEST), last_stencil = glIsEnabled(GL_STENCIL_TEST),
                    last_scissor_test = glIsEnabled(GL_SCISSOR_TEST);

    setupState(d, vx, vy, fb_w, fb_h);
    const ImVec2 clip_off = d->DisplayPos, clip_scale = d->FramebufferScale;
    for (int n = 0; n < d->CmdListsCount; ++n) {
        const ImDrawList* list = d->CmdLists[n];
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(list->VtxBuffer.Size) * sizeof(ImDrawVert),
                     list->VtxBuffer.Data, GL_STREAM_DRAW);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(list->IdxBuffer.Size) * sizeof(ImDrawIdx),
                     list->IdxBuffer.Data, GL_STREAM_DRAW);
        for (int c = 0; c < list->CmdBuffer.Size; ++c) {
            const ImDrawCmd* cmd = &list->CmdBuffer[c];
            if (cmd->UserCallback != nullptr) {
                if (cmd->UserCallback == ImDrawCallback_ResetRenderState)
                    setupState(d, vx, vy, fb_w, fb_h);
                else
                    cmd->UserCallback(list, cmd);
                continue;
            }
            const float x0 = (cmd->ClipRect.x - clip_off.x) * clip_scale.x;
            const float y0 = (cmd->ClipRect.y - clip_off.y) * clip_scale.y;
            const float x1 = (cmd->ClipRect.z - clip_off.x) * clip_scale.x;
            const float y1 = (cmd->ClipRect.w - clip_off.y) * clip_scale.y;
            if (x1 <= x0 || y1 <= y0) continue;
            glScissor(vx + static_cast<GLint>(x0), vy + static_cast<GLint>(static_cast<float>(fb_h) - y1),
                      static_cast<GLsizei>(x1 - x0), static_cast<GLsizei>(y1 - y0));
            glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(reinterpret_cast<std::intptr_t>(cmd->GetTexID())));
            glDrawElementsBaseVertex(GL_TRIANGLES, static_cast<GLsizei>(cmd->ElemCount),
                                     sizeof(ImDrawIdx) == 2 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT,
                                     reinterpret_cast<const void*>(cmd->IdxOffset * sizeof(ImDrawIdx)),
                                     static_cast<GLint>(cmd->VtxOffset));
        }
    }

    glUseProgram(static_cast<GLuint>(last_program));
    glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(last_texture));
    glActiveTexture(static_cast<GLenum>(last_active_texture));
    glBindVertexArray(static_cast<GLuint>(last_vao));
    glBindBuffer(GL_ARRAY_BUFFER, static_cast<GLuint>(last_array_buffer));
    const auto restore = [](GLenum cap, GLboolean on) { on ? glEnable(cap) : glDisable(cap); };
    restore(GL_BLEND, last_blend);
    restore(GL_CULL_FACE, last_cull);
    restore(GL_DEPTH_TEST, last_depth);
    restore(GL_STENCIL_TEST, last_stencil);
    restore(GL_SCISSOR_TEST, last_scissor_test);
    glViewport(last_viewport[0], last_viewport[1], last_viewport[2], last_viewport[3]);
    glScissor(last_scissor[0], last_scissor[1], last_scissor[2], last_scissor[3]);
}

void ImGuiGlBackend::shutdown() {
    if (!initialized_) return;
    if (owns_font_ && ImGui::GetCurrentContext() != nullptr) {
        ImGuiIO& io = ImGui::GetIO();
        io.Fonts->SetTexID(nullptr);
        io.BackendRendererName = nullptr;
    }
    font_.reset();
    ibo_.reset();
    vbo_.reset();
    vao_.reset();
    program_.reset();
    initialized_ = false;
}

void headlessNewFrame(float width_px, float height_px, float delta_s) {
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(width_px, height_px);
    io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
    io.DeltaTime = delta_s > 0.0f ? delta_s : 1.0f / 60.0f;
}

}  // namespace riftlab::app::platform
