// An ImGui renderer backend on riftlab's glad loader (OpenGL 3.3 core), so the UI draws the same in a GLFW window
// and in an OSMesa buffer. Debian's prebuilt imgui_impl_opengl3 loads GL through libGL/GLX and fails under OSMesa.
// Shape as ImGui documents for engines: a font atlas texture, one VBO/IBO, ImDrawData drawn with scissor rects.
// Use: ImGui::CreateContext(); backend.init(); per frame: backend.newFrame(); [platform NewFrame or
// headlessNewFrame()]; ImGui::NewFrame(); ...; ImGui::Render(); backend.render(ImGui::GetDrawData());
// Thread: the GL context's thread. Needs a current context with GL loaded (render/gl_loader.hpp).
#pragma once

#include <imgui.h>

#include "base/expected.hpp"
#include "render/gl_objects.hpp"

namespace riftlab::app::platform {

class ImGuiGlBackend {
public:
    ImGuiGlBackend() = default;
    ~ImGuiGlBackend();
    ImGuiGlBackend(const ImGuiGlBackend&) = delete;
    ImGuiGlBackend& operator=(const ImGuiGlBackend&) = delete;

    // Compiles the (built-in) shaders, makes the buffers and the font atlas texture for the current ImGui context.
    // Errors: kParse (shader), kInvalidArgument (no ImGui context).
    Expected<void> init();
    // Only the shaders and buffers, for drawing copies of another context's draw data on another thread (the
    // textures the commands name, the font atlas's included, belong to a context sharing this one's objects): never
    // touches the ImGui context, here or in render and shutdown. Errors: kParse (shader).
    Expected<void> initDrawOnly();
    // Rebuilds the font texture if the atlas changed (fonts added after init).
    void newFrame();
    // Draws into the bound framebuffer (size from draw_data's DisplaySize * FramebufferScale), its top left corner
    // at viewport_x_px, viewport_y_px (GL coordinates of the viewport's lower left corner: an eye buffer's picture
    // starts at 1, 1; see render::EyeOverlayTarget). Restores the GL state it changes (program, VAO, texture, blend,
    // scissor, viewport, depth, cull).
    void render(const ImDrawData* draw_data, int viewport_x_px = 0, int viewport_y_px = 0);
    void shutdown();

private:
    void createFontTexture();
    Expected<void> initGl();
    void setupState(const ImDrawData* draw_data, int x, int y, int fb_w, int fb_h);

    render::GlProgram program_;
    render::GlVertexArray vao_;
    render::GlBuffer vbo_;
    render::GlBuffer ibo_;
    render::GlTexture font_;
    GLint loc_projection_ = -1;
    GLint loc_texture_ = -1;
    bool initialized_ = false;
    bool owns_font_ = false;  // init(): the atlas's texture and io's backend fields are this backend's
};

// For headless frames (no platform backend): sets the display size, framebuffer scale 1 and the frame's time step.
void headlessNewFrame(float width_px, float height_px, float delta_s);

}  // namespace riftlab::app::platform
