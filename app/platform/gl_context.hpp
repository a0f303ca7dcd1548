// The GL contexts riftlab draws into: an OSMesa buffer (headless: no GPU, no display) or a GLFW window. Both load the
// GL functions through riftlab_render's glad loader, so riftlab_render and the ImGui backend work the same in either.
// Thread: a context is used by the thread that created it.
#pragma once

#include <memory>
#include <string>

#include "render/gl_loader.hpp"
#include "tracker/expected.hpp"

namespace riftlab::app::platform {

class GlContext {
public:
    virtual ~GlContext() = default;
    virtual bool headless() const = 0;
    // Size of the default framebuffer in px (the window's or the OSMesa buffer's).
    virtual int width() const = 0;
    virtual int height() const = 0;
    // Window: swaps; OSMesa: glFinish (the frame is complete and readable).
    virtual void present() = 0;
    // Window: processes events; returns false once the user asked to close. OSMesa: always true.
    virtual bool poll() = 0;
    const render::GlInfo& glInfo() const { return gl_info_; }

protected:
    render::GlInfo gl_info_;
};

// A headless OpenGL 3.3 core context (Mesa llvmpipe through OSMesaCreateContextAttribs) with a width x height RGBA
// buffer, made current on the calling thread. Errors: kUnsupported (OSMesa cannot make a core 3.3 context).
Expected<std::unique_ptr<GlContext>> createOsmesaContext(int width, int height);

// A window with an OpenGL 3.3 core context, made current, vsync on. Errors: kUnsupported (no display, no GL 3.3).
// Only when built with RIFTLAB_WITH_GLFW; otherwise returns kUnsupported.
Expected<std::unique_ptr<GlContext>> createGlfwWindow(int width, int height, const std::string& title);

}  // namespace riftlab::app::platform
