// Windows and monitors (GLFW 3.3 on X11/GLX, behind this header: nothing outside app/platform includes GLFW).
// A window is a GlContext; a second window can share the first one's GL objects (textures, buffers; not vertex
// arrays or framebuffers), so the eye textures rendered for the HMD window can be drawn in a desktop window.
// Built without GLFW (RIFTLAB_WITH_GLFW=OFF): no monitors, and createWindow says so.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "app/platform/gl_context.hpp"
#include "base/expected.hpp"

namespace riftlab::app::platform {

struct MonitorInfo {
    std::string name;                 // GLFW's name (the RandR output under X11, e.g. DUMMY1, HDMI-1)
    int x = 0, y = 0;                 // px, position on the virtual desktop
    int width_px = 0, height_px = 0;  // current video mode
    int refresh_hz = 0;
    int width_mm = 0, height_mm = 0;  // physical size as the monitor reports it (0: unknown)
    bool primary = false;
};

// The monitors GLFW sees, in its order (index 0 is the primary). Empty without a display or without GLFW.
std::vector<MonitorInfo> listMonitors();

// Which monitor is the Rift's. wanted: "" (automatic), a monitor's name or its index in `monitors`.
// Automatic: the monitors whose mode is the panel's resolution (width_px x height_px); among those the ones whose
// reported physical size is within 10 % of the panel's (panel_w_mm x panel_h_mm; a monitor reporting 0 mm is not
// ruled out); the primary only when it is the only monitor (never take over a desktop's main screen while a second
// one is there). index -1: none found; `line` says which was taken and why ("hmd monitor: ..."). Errors:
// kInvalidArgument (wanted names no monitor).
struct HmdMonitorChoice {
    int index = -1;
    std::string line;
};
Expected<HmdMonitorChoice> chooseHmdMonitor(const std::vector<MonitorInfo>& monitors, int width_px, int height_px,
                                            double panel_w_mm, double panel_h_mm, const std::string& wanted);

struct WindowOptions {
    int width_px = 1280, height_px = 800;  // windowed size (full screen: the monitor's mode)
    std::string title = "riftlab";
    int fullscreen_monitor = -1;  // index into listMonitors(): full screen there at its mode and refresh; -1 windowed
    int x = -1, y = -1;           // windowed position on the desktop (px); -1: where the system puts it
    int swap_interval = 1;        // vertical blanks per swap (0: never wait)
    GlContext* share = nullptr;   // a window made by createWindow whose GL objects this one shares
    // The HMD window (with fullscreen_monitor): never iconified when it loses the focus (GLFW_AUTO_ICONIFY off), no
    // decorations, above other windows, and put back full screen on its monitor at the next poll() when a window
    // manager iconified it or moved it off (at most twice a second, and not after 10 times in a row without the
    // window staying; counted by windowRestores).
    bool keep_on_monitor = false;
};

// A window with an OpenGL 3.3 core context, made current. Errors: kUnsupported (no display, no GL 3.3, no GLFW),
// kInvalidArgument (share is not a window).
Expected<std::unique_ptr<GlContext>> createWindow(const WindowOptions& options);

// A window made by createWindow, moved full screen onto listMonitors()[monitor] at its mode and refresh (with the
// HMD window's keep_on_monitor behaviour), or out of full screen to a decorated window of width x height px at x, y
// on the desktop (monitor -1; keep_on_monitor off). Errors: kInvalidArgument (not a window, no such monitor).
Expected<void> placeWindow(GlContext& window, int monitor, int x, int y, int width_px, int height_px);
// How many times a keep_on_monitor window was put back (restored from iconified, or full screen on its monitor
// again after a window manager moved it); 0 for anything else.
long windowRestores(const GlContext& window);
// True once after GLFW reported a monitor connected or disconnected (glfwSetMonitorCallback; seen while events are
// processed, i.e. in a window's poll()).
bool takeMonitorsChanged();

}  // namespace riftlab::app::platform
