// Where the demo draws: headless (an OSMesa buffer and an offscreen target, read back as PNG), one window (the
// distorted stereo view with the tuning UI over it; full screen on the Rift's monitor when that is the only one), or
// two windows when the Rift's monitor is there besides another: the HMD window full screen on the Rift's monitor
// (swap interval 1: synced to its refresh) with only the distorted stereo view, and a desktop window (GL shared with
// the HMD window's, swap interval 0, redrawn at most desktop_fps times a second) with the tuning UI over an
// undistorted mirror of the two eye buffers. ImGui lives in the window that shows the UI.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/platform/gl_context.hpp"
#include "app/platform/imgui_gl_backend.hpp"
#include "render/gl_objects.hpp"
#include "render/image.hpp"
#include "tracker/expected.hpp"

namespace riftlab::app::demo {

struct DisplayOptions {
    bool headless = false;
    int window_width_px = 1280, window_height_px = 800;  // one window, the desktop window, the headless buffer
    bool fullscreen_on_rift = true;
    std::string hmd_monitor;                           // --hmd-monitor NAME|INDEX ("" automatic)
    int panel_width_px = 1280, panel_height_px = 800;  // the Rift's panel (the display report)
    double panel_width_mm = 149.76, panel_height_mm = 93.6;
    double desktop_fps = 30.0;  // two windows: the desktop window's redraw rate cap, Hz
    bool two_windows = true;    // false: one window even when the Rift's monitor is there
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
    void takeKeys(std::vector<platform::KeyEvent>& out);

    // The UI. Two windows: due at most desktop_fps times a second of now_s and at most a quarter of the time (the
    // last redraw's cost x 4 apart; force: now, e.g. for a screenshot);
    // one window or headless: every frame. beginUi makes the UI's context current and starts an ImGui frame of the
    // UI window's size; with two windows, mirror(...) draws the eye textures undistorted behind the panels; endUi
    // draws the UI into its framebuffer (over the HMD view with one window); presentDesktop swaps the desktop window
    // (nothing with one window: presentHmd shows both).
    bool uiDue(double now_s, bool force);
    void beginUi(float delta_s);
    float uiWidth() const;
    float uiHeight() const;
    void mirror(GLuint left_eye_texture, GLuint right_eye_texture, int eye_width_px, int eye_height_px);
    void endUi();
    void presentDesktop();

    // Overlays drawn into the HMD view (the HUD, per eye, inside renderFrame): call prepareHmdOverlay before
    // renderFrame (it rebuilds the font texture when the atlas changed), drawHmdOverlay with each eye's draw data and
    // picture offset. Two windows: a second ImGui renderer backend in the HMD window's context (vertex arrays are
    // not shared between contexts); one window: the UI's.
    void prepareHmdOverlay();
    void drawHmdOverlay(const ImDrawData* draw_data, int x_px, int y_px);

    // The HMD view's and the desktop window's current back buffers (call before their present), RGB, top row first.
    render::Image readHmd();
    render::Image readDesktop();

private:
    DemoDisplay() = default;
    Expected<void> openWindows(const DisplayOptions& o);
    Expected<void> openHeadless(const DisplayOptions& o);
    Expected<void> startUi();

    bool headless_ = false;
    std::unique_ptr<platform::GlContext> hmd_;
    std::unique_ptr<platform::GlContext> desktop_;   // two windows only
    std::optional<render::RenderTarget> offscreen_;  // headless only
    platform::GlContext* ui_ = nullptr;              // where ImGui draws: desktop_ or hmd_
    platform::ImGuiGlBackend backend_;
    std::unique_ptr<platform::ImGuiGlBackend> hmd_backend_;  // two windows only
    bool imgui_ = false;
    double desktop_period_s_ = 0.0;
    double last_desktop_s_ = -1e300;
    double desktop_cost_s_ = 0.0;  // s, the last desktop redraw (UI built, drawn, swapped)
    std::chrono::steady_clock::time_point ui_start_;
    static constexpr double kDesktopShare = 0.25;  // of the loop's time, at most, for the desktop window
    std::vector<std::string> lines_;
};

}  // namespace riftlab::app::demo
