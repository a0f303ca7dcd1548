// The desktop window's drawing, on a thread of its own, so that it never holds back the HMD window (two windows:
// app/demo/demo_display.hpp). The loop's thread builds the tuning UI with ImGui as before and hands over a copy of
// the draw data; this thread draws it into the desktop window with its own ImGui renderer (vertex arrays are not
// shared between contexts) and swaps (interval 0). The textures the draw data names (the font atlas, the eye mirror)
// are the HMD context's, shared. Ordering between the two contexts is by GL fences, never by a CPU wait on the GPU:
// a submission carries the fence after the mirror's copy (waited for on the GPU before drawing), and each drawing
// leaves a fence after it that the loop's thread waits for on the GPU before it overwrites what the drawing read
// (takeDoneFence). One drawing at a time: the loop submits only when idle().
// threaded = false: the same drawing runs on the caller's thread inside submit (the desktop context made current and
// the caller's made current again), for comparison (riftlab-bench windows) and where threads are not wanted.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "app/platform/gl_context.hpp"
#include "app/platform/imgui_gl_backend.hpp"
#include "base/expected.hpp"
#include "render/gl.hpp"
#include "render/image.hpp"

namespace riftlab::app::platform {

class DesktopThread {
public:
    // window: the desktop window, current on no thread; caller: the context the caller's thread keeps current
    // (threaded = false: made current again after each drawing). Errors: those of the ImGui renderer's init.
    static Expected<std::unique_ptr<DesktopThread>> start(GlContext& window, GlContext& caller, bool threaded);
    ~DesktopThread();  // waits for the drawing in progress, then stops the thread (the window current nowhere)
    DesktopThread(const DesktopThread&) = delete;
    DesktopThread& operator=(const DesktopThread&) = delete;

    bool threaded() const { return threaded_; }
    // No drawing in progress (a submission may be made).
    bool idle() const;
    void waitIdle();
    // Copies draw_data and draws it into the window's framebuffer of width x height px, cleared first; read_back:
    // the picture is read before the swap (readBack). ready: a fence of the caller's context the drawing waits for
    // (0: none; taken over and deleted). Call only when idle().
    void submit(const ImDrawData& draw_data, int width_px, int height_px, GLsync ready, bool read_back);
    // The picture of the last submission with read_back (waits for it); empty when there was none.
    render::Image readBack();
    // The fence after the last drawing (0: none since the last call); the caller's context waits for it (glWaitSync)
    // before writing a texture the drawing read, then deletes it.
    GLsync takeDoneFence();
    // s, each drawing's time on this thread (wait for the mirror, draw, read back, swap) since the last call.
    std::vector<double> takeCostsS();
    // s, the last drawing's time.
    double lastCostS() const;

private:
    struct Job;
    DesktopThread(GlContext& window, GlContext& caller, bool threaded);
    void run();
    void draw(Job& job);

    GlContext& window_;
    GlContext& caller_;
    const bool threaded_;
    ImGuiGlBackend backend_;
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::unique_ptr<Job> job_;  // submitted, not yet drawn (guarded by mutex_)
    bool busy_ = false;         // a job submitted and not finished
    bool stop_ = false;
    bool started_ = false;
    std::string start_error_;
    render::Image picture_;
    GLsync done_ = nullptr;
    std::vector<double> costs_s_;
    double last_cost_s_ = 0.0;
    std::thread thread_;
};

}  // namespace riftlab::app::platform
