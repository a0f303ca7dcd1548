// Windowed GL through GLFW 3.3 (X11/GLX). GLFW 3.3 has no null platform, so headless runs use OSMesa instead.
// GLFW is initialised while a window exists (or for listMonitors) and terminated with the last window.
#include "app/platform/window.hpp"

#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>

#include "app/common/keys.hpp"
#include "app/platform/imgui_gl_backend.hpp"

#ifdef RIFTLAB_HAVE_GLFW
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#endif

namespace riftlab::app::platform {

void GlContext::uiNewFrame(float delta_s) {
    headlessNewFrame(static_cast<float>(width()), static_cast<float>(height()), delta_s);
}

bool displayAvailable() {
    const char* x = std::getenv("DISPLAY");
    const char* w = std::getenv("WAYLAND_DISPLAY");
    return (x && *x) || (w && *w);
}

namespace {

bool sizeClose(double monitor_mm, double panel_mm) {
    return monitor_mm <= 0.0 || panel_mm <= 0.0 || std::abs(monitor_mm - panel_mm) <= 0.1 * panel_mm;
}

std::string describe(const MonitorInfo& m, int index) {
    return "#" + std::to_string(index) + " " + m.name + " (" + std::to_string(m.width_px) + "x" +
           std::to_string(m.height_px) + " at " + std::to_string(m.x) + "," + std::to_string(m.y) + ")";
}

}  // namespace

Expected<HmdMonitorChoice> chooseHmdMonitor(const std::vector<MonitorInfo>& monitors, int width_px, int height_px,
                                            double panel_w_mm, double panel_h_mm, const std::string& wanted) {
    HmdMonitorChoice c;
    if (!wanted.empty()) {
        char* end = nullptr;
        const long i = std::strtol(wanted.c_str(), &end, 10);
        const bool numeric = end != wanted.c_str() && *end == '\0';
        for (std::size_t k = 0; k < monitors.size(); ++k) {
            if ((numeric && static_cast<long>(k) == i) || monitors[k].name == wanted) {
                c.index = static_cast<int>(k);
                c.line = "hmd monitor: " + describe(monitors[k], c.index) + " (--hmd-monitor " + wanted + ")";
                return c;
            }
        }
        std::string names;
        for (std::size_t k = 0; k < monitors.size(); ++k) names += (k ? ", " : "") + describe(monitors[k], int(k));
        return makeError(ErrorCode::kInvalidArgument, "--hmd-monitor " + wanted + ": no such monitor (there are " +
                                                          (names.empty() ? std::string("none") : names) + ")");
    }
    int by_size = -1, by_mode = -1;
    for (std::size_t k = 0; k < monitors.size(); ++k) {
        const MonitorInfo& m = monitors[k];
        if (m.primary && monitors.size() > 1) continue;
        if (m.width_px != width_px || m.height_px != height_px) continue;
        if (by_mode < 0) by_mode = static_cast<int>(k);
        if (by_size < 0 && sizeClose(m.width_mm, panel_w_mm) && sizeClose(m.height_mm, panel_h_mm)) {
            by_size = static_cast<int>(k);
        }
    }
    c.index = by_size >= 0 ? by_size : by_mode;
    const std::string panel = std::to_string(width_px) + "x" + std::to_string(height_px);
    if (c.index < 0) {
        c.line = "hmd monitor: none (no monitor besides the primary runs the panel's " + panel + ")";
    } else {
        c.line = "hmd monitor: " + describe(monitors[c.index], c.index) + ", the panel's " + panel +
                 (by_size >= 0 ? "" : " (its reported size differs from the panel's)");
    }
    return c;
}

#ifdef RIFTLAB_HAVE_GLFW
namespace {

std::string g_last_glfw_error;
int g_glfw_users = 0;             // windows alive (plus one for listMonitors, g_listed)
bool g_monitors_changed = false;  // a monitor was connected or disconnected since takeMonitorsChanged()

void onGlfwError(int code, const char* description) {
    g_last_glfw_error = "GLFW error " + std::to_string(code) + ": " + (description ? description : "?");
}

void onMonitor(GLFWmonitor*, int) { g_monitors_changed = true; }

bool acquireGlfw() {
    if (g_glfw_users == 0) {
        glfwSetErrorCallback(onGlfwError);
        if (glfwInit() != GLFW_TRUE) return false;
        glfwSetMonitorCallback(onMonitor);
    }
    ++g_glfw_users;
    return true;
}

// listMonitors keeps GLFW (and its X connection) until the last window is gone: a program that lists the monitors,
// then opens its windows never reconnects in between (Xvfb resets when its last client leaves and refuses the next
// connection for a moment: the window then failed to open about one time in two).
bool g_listed = false;

void releaseGlfw() {
    --g_glfw_users;
    if (g_glfw_users == 1 && g_listed) {
        g_listed = false;
        --g_glfw_users;
    }
    if (g_glfw_users == 0) glfwTerminate();
}

// Full screen on `monitor` under any window manager: a window manager without _NET_WM_FULLSCREEN_MONITORS (openbox,
// most of the small ones) makes a window full screen on the monitor it stands on when asked, and keeps a full-screen
// window where it is, so the window is first shown windowed, then moved, at the mode's size, to the monitor's corner
// (a window manager places a new window where it likes, openbox at 0,0, but follows a mapped window's move request)
// and only then made full screen; the window manager takes the requests in that order.
void fullscreenOn(GLFWwindow* window, GLFWmonitor* monitor) {
    const GLFWvidmode* mode = glfwGetVideoMode(monitor);
    if (mode == nullptr) return;
    int mx = 0, my = 0;
    glfwGetMonitorPos(monitor, &mx, &my);
    if (glfwGetWindowAttrib(window, GLFW_VISIBLE) == GLFW_FALSE) glfwShowWindow(window);
    if (glfwGetWindowMonitor(window) != nullptr) {
        glfwSetWindowMonitor(window, nullptr, mx, my, mode->width, mode->height, GLFW_DONT_CARE);
    } else {
        glfwSetWindowSize(window, mode->width, mode->height);
        glfwSetWindowPos(window, mx, my);
    }
    glfwSetWindowMonitor(window, monitor, mx, my, mode->width, mode->height, mode->refreshRate);
}

class GlfwWindow final : public GlContext {
public:
    explicit GlfwWindow(GLFWwindow* window) : window_(window) {
        glfwSetWindowUserPointer(window_, this);
        glfwSetKeyCallback(window_, onKey);  // before ImGui's, which chains to it
    }
    ~GlfwWindow() override {
        glfwDestroyWindow(window_);
        releaseGlfw();
    }
    GlfwWindow(const GlfwWindow&) = delete;
    GlfwWindow& operator=(const GlfwWindow&) = delete;
    void setInfo(const render::GlInfo& info) { gl_info_ = info; }
    bool headless() const override { return false; }
    int width() const override { return framebufferSize().first; }
    int height() const override { return framebufferSize().second; }
    void present() override { glfwSwapBuffers(window_); }
    bool poll() override {
        glfwPollEvents();
        if (keep_) keepOnMonitor();
        return glfwWindowShouldClose(window_) == 0;
    }
    // The HMD window's attributes: nothing a window manager does on a focus change may take it off its monitor.
    void setKeepOnMonitor(bool keep) {
        keep_ = keep;
        last_restore_s_ = glfwGetTime();  // the window manager's own moves first: checked from 0.5 s on
        glfwSetWindowAttrib(window_, GLFW_AUTO_ICONIFY, keep ? GLFW_FALSE : GLFW_TRUE);
        glfwSetWindowAttrib(window_, GLFW_DECORATED, keep ? GLFW_FALSE : GLFW_TRUE);
        glfwSetWindowAttrib(window_, GLFW_FLOATING, keep ? GLFW_TRUE : GLFW_FALSE);
    }
    long restores() const { return restores_; }
    void makeCurrent() override {
        if (glfwGetCurrentContext() != window_) glfwMakeContextCurrent(window_);
    }
    void doneCurrent() override {
        if (glfwGetCurrentContext() == window_) glfwMakeContextCurrent(nullptr);
    }
    void setSwapInterval(int interval) override {
        makeCurrent();
        glfwSwapInterval(interval);
    }
    void takeKeyEvents(std::vector<KeyEvent>& out) override {
        out.insert(out.end(), keys_.begin(), keys_.end());
        keys_.clear();
    }
    bool initUi() override {
        ui_ = ImGui_ImplGlfw_InitForOpenGL(window_, true);
        glfwSetMonitorCallback(onMonitor);  // ImGui 1.86 puts its own (empty, not chained) in place of it
        return ui_;
    }
    void uiNewFrame(float) override { ImGui_ImplGlfw_NewFrame(); }
    void shutdownUi() override {
        if (ui_) ImGui_ImplGlfw_Shutdown();
        ui_ = false;
    }
    GLFWwindow* window() const { return window_; }

private:
    std::pair<int, int> framebufferSize() const {
        int w = 0, h = 0;
        glfwGetFramebufferSize(window_, &w, &h);
        return {w, h};
    }
    static void onKey(GLFWwindow* w, int key, int, int action, int) {
        if (action != GLFW_PRESS) return;
        auto* self = static_cast<GlfwWindow*>(glfwGetWindowUserPointer(w));
        if (const std::optional<Key> k = keyForGlfw(key)) self->keys_.push_back({*k});  // app/common/keys.hpp's table
    }

    // Iconified, or moved off its monitor (a window manager's doing): full screen on its monitor again, at most twice
    // a second and 10 times in a row. A window GLFW took out of full screen (its monitor was disconnected) is left to
    // the caller.
    void keepOnMonitor() {
        GLFWmonitor* monitor = glfwGetWindowMonitor(window_);
        if (monitor == nullptr) return;
        const double now = glfwGetTime();
        if (now - last_restore_s_ < 0.5) return;
        int x = 0, y = 0, mx = 0, my = 0;
        glfwGetWindowPos(window_, &x, &y);
        glfwGetMonitorPos(monitor, &mx, &my);
        const bool iconified = glfwGetWindowAttrib(window_, GLFW_ICONIFIED) == GLFW_TRUE;
        if (!iconified && x == mx && y == my) {
            restores_in_row_ = 0;
            return;
        }
        // A window manager that never lets it stay (a tiling one): given up after 10 tries in a row, not fought
        // twice a second for ever.
        if (restores_in_row_ >= 10) return;
        last_restore_s_ = now;
        ++restores_;
        ++restores_in_row_;
        if (iconified) glfwRestoreWindow(window_);
        fullscreenOn(window_, monitor);
    }

    GLFWwindow* window_;
    std::vector<KeyEvent> keys_;
    bool ui_ = false;
    bool keep_ = false;
    long restores_ = 0;
    int restores_in_row_ = 0;  // put back since the window was last found in place
    double last_restore_s_ = -1e300;
};

}  // namespace

std::vector<MonitorInfo> listMonitors() {
    std::vector<MonitorInfo> out;
    if (!displayAvailable()) return out;
    if (!g_listed) {
        if (!acquireGlfw()) return out;
        g_listed = true;
    }
    int count = 0;
    GLFWmonitor** monitors = glfwGetMonitors(&count);
    GLFWmonitor* primary = glfwGetPrimaryMonitor();
    for (int i = 0; i < count; ++i) {
        MonitorInfo m;
        const char* name = glfwGetMonitorName(monitors[i]);
        m.name = name ? name : "monitor " + std::to_string(i);
        glfwGetMonitorPos(monitors[i], &m.x, &m.y);
        if (const GLFWvidmode* mode = glfwGetVideoMode(monitors[i])) {
            m.width_px = mode->width;
            m.height_px = mode->height;
            m.refresh_hz = mode->refreshRate;
        }
        glfwGetMonitorPhysicalSize(monitors[i], &m.width_mm, &m.height_mm);
        m.primary = monitors[i] == primary;
        out.push_back(m);
    }
    return out;
}

Expected<std::unique_ptr<GlContext>> createWindow(const WindowOptions& o) {
    GLFWwindow* share = nullptr;
    if (o.share != nullptr) {
        auto* w = dynamic_cast<GlfwWindow*>(o.share);
        if (w == nullptr) return makeError(ErrorCode::kInvalidArgument, "a window can only share another window's GL");
        share = w->window();
    }
    if (!acquireGlfw()) {
        return makeError(ErrorCode::kUnsupported,
                         "cannot open a window (no display?): " + g_last_glfw_error + "; use --headless");
    }
    GLFWmonitor* monitor = nullptr;
    int width = o.width_px, height = o.height_px;
    if (o.fullscreen_monitor >= 0) {
        int count = 0;
        GLFWmonitor** monitors = glfwGetMonitors(&count);
        if (o.fullscreen_monitor < count) monitor = monitors[o.fullscreen_monitor];
        if (const GLFWvidmode* mode = monitor ? glfwGetVideoMode(monitor) : nullptr) {
            width = mode->width;
            height = mode->height;
            glfwWindowHint(GLFW_REFRESH_RATE, mode->refreshRate);
        }
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    const bool keep = o.keep_on_monitor && monitor != nullptr;
    if (keep) {
        glfwWindowHint(GLFW_AUTO_ICONIFY, GLFW_FALSE);  // GLFW's default iconifies a full-screen window on focus loss
        glfwWindowHint(GLFW_DECORATED, GLFW_FALSE);
        glfwWindowHint(GLFW_FLOATING, GLFW_TRUE);
        glfwWindowHint(GLFW_FOCUS_ON_SHOW, GLFW_FALSE);
        glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);  // shown by fullscreenOn
    }
    GLFWwindow* window = glfwCreateWindow(width, height, o.title.c_str(), keep ? nullptr : monitor, share);
    glfwDefaultWindowHints();
    if (window == nullptr) {
        releaseGlfw();
        return makeError(ErrorCode::kUnsupported, "cannot create an OpenGL 3.3 core window: " + g_last_glfw_error);
    }
    if (monitor == nullptr && o.x >= 0 && o.y >= 0) glfwSetWindowPos(window, o.x, o.y);
    if (keep) fullscreenOn(window, monitor);
    auto context = std::make_unique<GlfwWindow>(window);
    if (keep) context->setKeepOnMonitor(true);
    context->setSwapInterval(o.swap_interval);
    auto info = render::loadGl(reinterpret_cast<render::GlGetProcAddress>(&glfwGetProcAddress));
    if (!info) return info.error();
    context->setInfo(*info);
    return std::unique_ptr<GlContext>(std::move(context));
}

Expected<void> placeWindow(GlContext& window, int monitor, int x, int y, int width_px, int height_px) {
    auto* w = dynamic_cast<GlfwWindow*>(&window);
    if (w == nullptr) return makeError(ErrorCode::kInvalidArgument, "placeWindow: not a window");
    if (monitor < 0) {
        w->setKeepOnMonitor(false);
        glfwSetWindowMonitor(w->window(), nullptr, x, y, width_px, height_px, GLFW_DONT_CARE);
        return {};
    }
    int count = 0;
    GLFWmonitor** monitors = glfwGetMonitors(&count);
    const GLFWvidmode* mode = monitor < count ? glfwGetVideoMode(monitors[monitor]) : nullptr;
    if (mode == nullptr) {
        return makeError(ErrorCode::kInvalidArgument, "placeWindow: no monitor #" + std::to_string(monitor));
    }
    w->setKeepOnMonitor(true);
    fullscreenOn(w->window(), monitors[monitor]);
    return {};
}

long windowRestores(const GlContext& window) {
    const auto* w = dynamic_cast<const GlfwWindow*>(&window);
    return w ? w->restores() : 0;
}

bool takeMonitorsChanged() { return std::exchange(g_monitors_changed, false); }

#else

std::vector<MonitorInfo> listMonitors() { return {}; }
Expected<void> placeWindow(GlContext&, int, int, int, int, int) {
    return makeError(ErrorCode::kUnsupported, "riftlab was built without GLFW");
}
long windowRestores(const GlContext&) { return 0; }
bool takeMonitorsChanged() { return false; }

Expected<std::unique_ptr<GlContext>> createWindow(const WindowOptions&) {
    return makeError(ErrorCode::kUnsupported, "riftlab was built without GLFW (RIFTLAB_WITH_GLFW=OFF); use --headless");
}

#endif

}  // namespace riftlab::app::platform
