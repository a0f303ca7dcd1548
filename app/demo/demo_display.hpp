// Where the demo draws: headless (an OSMesa buffer and an offscreen target, read back as PNG), one window (the
// distorted stereo view with the tuning UI over it; full screen on the Rift's monitor when that is the only one), or
// two windows when the Rift's monitor is there besides another: the HMD window full screen on the Rift's monitor
// (swap interval 1: synced to its refresh) with only the distorted stereo view, and a desktop window (GL shared with
// the HMD window's, swap interval 0, redrawn at most desktop_fps times a second) with the tuning UI over an
// undistorted mirror of the two eye buffers. ImGui runs on the loop's thread; with two windows the desktop window is
// drawn and swapped on a thread of its own (app/platform/desktop_thread.hpp), so its drawing never holds back the HMD
// window's frames: the loop only builds the UI (when the desktop thread is free) and copies the eyes for the mirror.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/platform/desktop_thread.hpp"
#include "app/platform/gl_context.hpp"
#include "app/platform/imgui_gl_backend.hpp"
#include "app/platform/window.hpp"
#include "base/expected.hpp"
#include "render/gl_objects.hpp"
#include "render/image.hpp"

namespace riftlab::app::demo {

struct DisplayOptions {
    bool headless = false;
    int window_width_px = 1280, window_height_px = 800;  // one window, the desktop window, the headless buffer
    bool fullscreen_on_rift = true;
    std::string hmd_monitor;                           // --hmd-monitor NAME|INDEX ("" automatic)
    int panel_width_px = 1280, panel_height_px = 800;  // the Rift's panel (the display report)
    double panel_width_mm = 149.76, panel_height_mm = 93.6;
    double desktop_fps = 30.0;    // two windows: the desktop window's redraw rate cap, Hz
    bool two_windows = true;      // false: one window even when the Rift's monitor is there
    bool desktop_thread = true;   // two windows: the desktop window drawn on its own thread (false: on the loop's)
    double desktop_share = 0.25;  // two windows: the desktop drawing's share of the time, at most (1: no limit)
};

class DemoDisplay {
public:
    // Opens the windows (or, headless or when no window opens, the OSMesa buffer), loads GL and starts ImGui.
    // Errors: kInvalidArgument (--hmd-monitor names no monitor), kUnsupported (no GL context at all).
    static Expected<std::unique_ptr<DemoDisplay>> open(const DisplayOptions& options);
    ~DemoDisplay();
    DemoDisplay(const DemoDisplay&) = delete;
    DemoDisplay& operator=(const DemoDisplay&) = delete;

    bool headless() const { return headless_; }
    bool twoWindows() const { return desktop_ != nullptr; }
    // "output: ..." and, when windows were tried, "hmd monitor: ..." lines for the user (the monitor line first).
    const std::vector<std::string>& lines() const { return lines_; }
    void addLine(const std::string& line) { lines_.push_back(line); }

    // The HMD view: its context made current, its framebuffer (the offscreen target headless, else the window's)
    // and size.
    void beginHmd();
    GLuint hmdFramebuffer() const;
    int hmdWidth() const;
    int hmdHeight() const;
    void presentHmd();

    // Events of every window; false once one was asked to close. Key presses of both windows, in order per window.
    bool poll();
    // After poll(): when GLFW reported a monitor connected or disconnected, the windows follow the Rift's monitor
    // without a restart (chosen again as at open): it went away, one window on the desktop with the UI over the
    // distorted view; it came (or came back), the HMD window full screen on it and the UI in a new desktop window;
    // still there, the HMD window full screen on it again. One window (--one-window, or the Rift's monitor the only
    // one): full screen on the Rift's monitor while it is there, else a window on the first monitor. Returns the line
    // that says what happened ("" when no monitor changed), also appended to lines().
    std::string checkMonitors();
    // How many times the HMD window was put back full screen on its monitor after a window manager iconified or moved
    // it (app/platform/window.hpp: keep_on_monitor).
    long hmdRestores() const;
    void takeKeys(std::vector<platform::KeyEvent>& out);

    // The UI. Two windows: due when the desktop thread is free, at most desktop_fps times a second of now_s and at
    // most desktop_share of the time (a quarter: the last drawing's cost x 4 apart); force: now, once the drawing in
    // progress is done (e.g. for a screenshot). One window or headless: every frame. beginUi starts an ImGui frame of
    // the UI window's size (the HMD context current); with two windows, mirror(...) copies the eye textures (on the
    // GPU) and draws the copies undistorted behind the panels; endUi draws the UI: over the HMD view with one window
    // (presentHmd shows both), else hands it to the desktop thread, which draws and swaps the desktop window
    // (read_back: its picture kept for readDesktop).
    bool uiDue(double now_s, bool force);
    void beginUi(float delta_s);
    float uiWidth() const;
    float uiHeight() const;
    void mirror(GLuint left_eye_texture, GLuint right_eye_texture, int eye_width_px, int eye_height_px);
    void endUi(bool read_back = false);
    // Two windows: s, the desktop drawings' times on their thread since the last call (empty otherwise).
    std::vector<double> takeDesktopCostsS();

    // Overlays drawn into the HMD view (the HUD, per eye, inside renderFrame): call prepareHmdOverlay before
    // renderFrame (it rebuilds the font texture when the atlas changed), drawHmdOverlay with each eye's draw data and
    // picture offset. The ImGui renderer for these and for one window's UI lives in the HMD context.
    void prepareHmdOverlay();
    void drawHmdOverlay(const ImDrawData* draw_data, int x_px, int y_px);

    // RGB, top row first: the HMD view's current back buffer (call before presentHmd); the desktop window's picture
    // of the last endUi(true) (two windows; waits for it), else the HMD view's.
    render::Image readHmd();
    render::Image readDesktop();

private:
    DemoDisplay() = default;
    Expected<void> openWindows(const DisplayOptions& o);
    Expected<void> openHeadless(const DisplayOptions& o);
    Expected<void> openDesktopWindow(const std::vector<platform::MonitorInfo>& monitors, int hmd);
    std::string twoWindowsLine(const platform::MonitorInfo& m) const;
    Expected<void> startDesktop();
    void stopDesktop();
    Expected<void> startUi();
    void copyEyes(const GLuint (&eye_textures)[2]);

    DisplayOptions options_;
    std::string hmd_name_;         // two windows: the Rift's monitor's name
    bool one_fullscreen_ = false;  // one window, full screen on the Rift's monitor
    bool headless_ = false;
    std::unique_ptr<platform::GlContext> hmd_;
    std::unique_ptr<platform::GlContext> desktop_;             // two windows only
    std::optional<render::RenderTarget> offscreen_;            // headless only
    platform::GlContext* ui_ = nullptr;                        // whose input and size ImGui takes: desktop_ or hmd_
    platform::ImGuiGlBackend backend_;                         // the HMD context's (font atlas, HUD, one window's UI)
    std::unique_ptr<platform::DesktopThread> desktop_thread_;  // two windows only
    std::optional<render::RenderTarget> mirror_[2];  // two windows: copies of the eye textures the desktop draws
    render::GlFramebuffer mirror_read_;              // the eye texture being copied, attached for reading
    GLsync mirror_ready_ = nullptr;                  // after the copies, for the desktop thread to wait for
    bool imgui_ = false;
    bool desktop_threaded_ = true;
    double desktop_period_s_ = 0.0;
    double last_desktop_s_ = -1e300;
    double desktop_share_ = 0.25;
    std::vector<std::string> lines_;
};

}  // namespace riftlab::app::demo
