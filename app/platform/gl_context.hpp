// The GL contexts riftlab draws into: an OSMesa buffer (headless: no GPU, no display) or a window (app/platform/
// window.hpp). Both load the GL functions through riftlab_render's glad loader, so riftlab_render and the ImGui
// backend work the same in either. Nothing outside app/platform sees GLFW: a window's keys, its ImGui platform frame
// and its swap interval are reached through this interface. Threads: a context is current on one thread at a time; a
// window's events, size, keys and ImGui platform frame belong to the thread that created it (GLFW's main thread),
// while makeCurrent, doneCurrent and present may run on another thread (the desktop window's drawing thread).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "app/common/keys.hpp"
#include "base/expected.hpp"
#include "render/gl_loader.hpp"

namespace riftlab::app::platform {

// The keys the demo acts on: app/common/keys.hpp's table (names, GLFW codes, what each does). A window queues every
// press (GLFW's key callback), so a tap shorter than a frame is never lost; key repeat is not queued.
using ::riftlab::app::Key;
struct KeyEvent {
    Key key = Key::kF1;
};

class GlContext {
public:
    virtual ~GlContext() = default;
    virtual bool headless() const = 0;
    // Size of the default framebuffer in px (the window's or the OSMesa buffer's).
    virtual int width() const = 0;
    virtual int height() const = 0;
    // Window: swaps; OSMesa: glFinish (the frame is complete and readable).
    virtual void present() = 0;
    // Window: processes the events of every window; returns false once the user asked to close this one. OSMesa:
    // always true.
    virtual bool poll() = 0;
    // Makes this context current on the calling thread (two windows share one thread).
    virtual void makeCurrent() {}
    // Leaves the calling thread with no current context (before another thread makes this one current).
    virtual void doneCurrent() {}
    // Swaps wait for this many vertical blanks (0: never wait). Makes the context current. OSMesa: ignored.
    virtual void setSwapInterval(int) {}
    // Moves the key presses queued since the last call to `out` (appended, oldest first). OSMesa: none.
    virtual void takeKeyEvents(std::vector<KeyEvent>& out) { (void)out; }

    // The ImGui platform side for the current ImGui context: input and display size from this window (its callbacks
    // chained after the key queue's), or for OSMesa a fixed display of the buffer's size. Call initUi once after
    // ImGui::CreateContext, uiNewFrame before each ImGui::NewFrame (delta_s: the frame's time step, used headless),
    // shutdownUi before ImGui::DestroyContext.
    virtual bool initUi() { return true; }
    virtual void uiNewFrame(float delta_s);
    virtual void shutdownUi() {}

    const render::GlInfo& glInfo() const { return gl_info_; }

protected:
    render::GlInfo gl_info_;
};

// A headless OpenGL 3.3 core context (Mesa llvmpipe through OSMesaCreateContextAttribs) with a width x height RGBA
// buffer, made current on the calling thread. Errors: kUnsupported (OSMesa cannot make a core 3.3 context).
Expected<std::unique_ptr<GlContext>> createOsmesaContext(int width, int height);

// True when the environment names a display (DISPLAY or WAYLAND_DISPLAY set and not empty).
bool displayAvailable();

}  // namespace riftlab::app::platform
