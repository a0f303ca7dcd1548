#include "app/demo/demo_display.hpp"

#include <imgui.h>

#include <algorithm>
#include <cstdint>
#include <utility>

#include "app/platform/window.hpp"
#include "render/gl.hpp"

namespace riftlab::app::demo {

namespace {

std::string size(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// The desktop window: on the first monitor that is not the Rift's, a little in from its corner.
void placeOnDesktop(platform::WindowOptions& w, const std::vector<platform::MonitorInfo>& monitors, int hmd) {
    for (std::size_t k = 0; k < monitors.size(); ++k) {
        if (static_cast<int>(k) == hmd) continue;
        w.x = monitors[k].x + 40;
        w.y = monitors[k].y + 40;
        return;
    }
}

}  // namespace

Expected<std::unique_ptr<DemoDisplay>> DemoDisplay::open(const DisplayOptions& o) {
    std::unique_ptr<DemoDisplay> d(new DemoDisplay());
    d->options_ = o;
    d->headless_ = o.headless || !platform::displayAvailable();
    d->desktop_period_s_ = o.desktop_fps > 0.0 ? 1.0 / o.desktop_fps : 0.0;
    d->desktop_threaded_ = o.desktop_thread;
    d->desktop_share_ = std::clamp(o.desktop_share, 0.01, 1.0);
    if (!d->headless_) {
        if (auto ok = d->openWindows(o); !ok) {
            if (ok.error().code == ErrorCode::kInvalidArgument) return ok.error();
            d->lines_.push_back("output: no window (" + ok.error().message + "), rendering headless");
            d->headless_ = true;
        }
    }
    if (d->headless_) {
        if (auto ok = d->openHeadless(o); !ok) return ok.error();
    }
    if (auto ok = d->startUi(); !ok) {
        return makeError(ok.error().code, "the UI cannot start: " + ok.error().message);
    }
    return d;
}

Expected<void> DemoDisplay::openWindows(const DisplayOptions& o) {
    const std::vector<platform::MonitorInfo> monitors = platform::listMonitors();
    int hmd = -1;
    if (o.fullscreen_on_rift || !o.hmd_monitor.empty()) {
        auto choice = platform::chooseHmdMonitor(monitors, o.panel_width_px, o.panel_height_px, o.panel_width_mm,
                                                 o.panel_height_mm, o.hmd_monitor);
        if (!choice) return choice.error();
        hmd = choice->index;
        lines_.push_back(choice->line);
    }
    platform::WindowOptions w;
    w.width_px = o.window_width_px;
    w.height_px = o.window_height_px;
    w.title = "riftlab demo";
    w.fullscreen_monitor = hmd;
    w.keep_on_monitor = true;  // full screen: never iconified or moved off by a window manager
    const bool two = hmd >= 0 && monitors.size() > 1 && o.two_windows;
    if (two) w.title = "riftlab demo (HMD)";
    auto window = platform::createWindow(w);
    if (!window) return window.error();
    hmd_ = std::move(*window);
    if (!two) {
        ui_ = hmd_.get();
        one_fullscreen_ = hmd >= 0;
        lines_.push_back(hmd >= 0 ? "output: full screen on " + monitors[hmd].name
                                  : "output: window " + size(hmd_->width(), hmd_->height()));
        return {};
    }
    if (auto ok = openDesktopWindow(monitors, hmd); !ok) return ok;
    lines_.push_back(twoWindowsLine(monitors[hmd]));
    hmd_->makeCurrent();
    return {};
}

Expected<void> DemoDisplay::openDesktopWindow(const std::vector<platform::MonitorInfo>& monitors, int hmd) {
    platform::WindowOptions dw;
    dw.width_px = options_.window_width_px;
    dw.height_px = options_.window_height_px;
    dw.title = "riftlab demo (tuning)";
    dw.swap_interval = 0;  // never waits for a vertical blank: the HMD window's swap is the only one that does
    dw.share = hmd_.get();
    placeOnDesktop(dw, monitors, hmd);
    auto desktop = platform::createWindow(dw);
    if (!desktop) return desktop.error();
    desktop_ = std::move(*desktop);
    ui_ = desktop_.get();
    hmd_name_ = monitors[hmd].name;
    return {};
}

std::string DemoDisplay::twoWindowsLine(const platform::MonitorInfo& m) const {
    return "output: HMD window full screen on " + m.name + " (" + size(m.width_px, m.height_px) + " at " +
           std::to_string(m.refresh_hz) + " Hz, swap interval 1), desktop window " +
           size(desktop_->width(), desktop_->height()) + " (tuning UI, mirror and plots, swap interval 0, " +
           "redrawn at most " + std::to_string(static_cast<int>(1.0 / std::max(1e-9, desktop_period_s_) + 0.5)) +
           " times a second, " + (desktop_threaded_ ? "on its own thread)" : "on the loop's thread)");
}

// The desktop window's thread and the mirror's framebuffer (the HMD context current on this thread).
Expected<void> DemoDisplay::startDesktop() {
    hmd_->makeCurrent();  // the desktop window current nowhere, for its thread
    auto thread = platform::DesktopThread::start(*desktop_, *hmd_, desktop_threaded_);
    if (!thread) return thread.error();
    desktop_thread_ = std::move(*thread);
    GLuint id = 0;
    glGenFramebuffers(1, &id);
    mirror_read_ = render::GlFramebuffer(id);
    return {};
}

void DemoDisplay::stopDesktop() {
    desktop_thread_.reset();  // its drawing done, the desktop window current nowhere
    hmd_->makeCurrent();
    if (mirror_ready_ != nullptr) glDeleteSync(mirror_ready_);
    mirror_ready_ = nullptr;
    mirror_[0].reset();
    mirror_[1].reset();
    mirror_read_.reset();
}

std::string DemoDisplay::checkMonitors() {
    if (headless_ || !platform::takeMonitorsChanged()) return "";
    const std::vector<platform::MonitorInfo> monitors = platform::listMonitors();
    int hmd = -1;
    if (options_.fullscreen_on_rift || !options_.hmd_monitor.empty()) {
        auto choice =
            platform::chooseHmdMonitor(monitors, options_.panel_width_px, options_.panel_height_px,
                                       options_.panel_width_mm, options_.panel_height_mm, options_.hmd_monitor);
        if (choice) hmd = choice->index;
    }
    const bool two = hmd >= 0 && monitors.size() > 1 && options_.two_windows;
    std::string line;
    if (desktop_ && !two) {  // the Rift's monitor went away: one window on the desktop, the UI over the view
        stopDesktop();
        ui_->shutdownUi();
        desktop_.reset();
        const int x = monitors.empty() ? 40 : monitors[0].x + 40, y = monitors.empty() ? 40 : monitors[0].y + 40;
        if (auto ok = platform::placeWindow(*hmd_, -1, x, y, options_.window_width_px, options_.window_height_px);
            !ok) {
            line = ok.error().message + "; ";
        }
        ui_ = hmd_.get();
        ui_->initUi();
        one_fullscreen_ = false;
        line = "monitors: the Rift's monitor " + hmd_name_ + " went away: one window " +
               size(options_.window_width_px, options_.window_height_px) + " with the UI over the distorted view" +
               (line.empty() ? "" : " (" + line + ")");
        hmd_name_.clear();
    } else if (!desktop_ && two) {  // the Rift's monitor came: the HMD window full screen there, a desktop window
        ui_->shutdownUi();
        if (auto ok = platform::placeWindow(*hmd_, hmd, 0, 0, 0, 0); !ok) {
            ui_->initUi();
            return "monitors: the Rift's monitor " + monitors[hmd].name + " came, but: " + ok.error().message;
        }
        Expected<void> ok = openDesktopWindow(monitors, hmd);
        if (ok) ok = startDesktop();
        if (!ok) {  // one window, full screen on the Rift
            desktop_thread_.reset();
            desktop_.reset();
            ui_ = hmd_.get();
            ui_->initUi();
            hmd_->makeCurrent();
            return "monitors: the Rift's monitor " + monitors[hmd].name +
                   " came; no desktop window: " + ok.error().message;
        }
        ui_->initUi();
        line = "monitors: the Rift's monitor came: " + twoWindowsLine(monitors[hmd]).substr(8);
    } else if (desktop_) {  // two windows before and after: the HMD window (back) full screen on the Rift's monitor
        if (auto ok = platform::placeWindow(*hmd_, hmd, 0, 0, 0, 0); !ok) return "monitors: " + ok.error().message;
        line = "monitors: changed; the HMD window full screen on " + monitors[hmd].name;
        hmd_name_ = monitors[hmd].name;
    } else if (hmd >= 0) {  // one window (--one-window, or the Rift's the only monitor): full screen on the Rift
        if (auto ok = platform::placeWindow(*hmd_, hmd, 0, 0, 0, 0); !ok) return "monitors: " + ok.error().message;
        one_fullscreen_ = true;
        line = "monitors: changed; one window full screen on " + monitors[hmd].name;
    } else if (one_fullscreen_) {  // it was full screen on the Rift's monitor, which went away
        const int x = monitors.empty() ? 40 : monitors[0].x + 40, y = monitors.empty() ? 40 : monitors[0].y + 40;
        if (auto ok = platform::placeWindow(*hmd_, -1, x, y, options_.window_width_px, options_.window_height_px);
            !ok) {
            return "monitors: " + ok.error().message;
        }
        one_fullscreen_ = false;
        line = "monitors: the Rift's monitor went away: one window " +
               size(options_.window_width_px, options_.window_height_px);
    } else {
        line = "monitors: changed (" + std::to_string(monitors.size()) + " now); no Rift monitor";
    }
    hmd_->makeCurrent();
    lines_.push_back(line);
    return line;
}

long DemoDisplay::hmdRestores() const { return hmd_ ? platform::windowRestores(*hmd_) : 0; }

Expected<void> DemoDisplay::openHeadless(const DisplayOptions& o) {
    desktop_.reset();
    hmd_.reset();
    auto ctx = platform::createOsmesaContext(o.window_width_px, o.window_height_px);
    if (!ctx) return ctx.error();
    hmd_ = std::move(*ctx);
    ui_ = hmd_.get();
    auto target = render::makeRenderTarget(o.window_width_px, o.window_height_px, false);
    if (!target) return target.error();
    offscreen_ = std::move(*target);
    lines_.push_back("output: headless (OSMesa " + size(o.window_width_px, o.window_height_px) + ")");
    return {};
}

Expected<void> DemoDisplay::startUi() {
    beginHmd();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 4.0f;
    imgui_ = true;
    if (auto ok = backend_.init(); !ok) return ok;
    ui_->initUi();
    if (desktop_) return startDesktop();
    return {};
}

DemoDisplay::~DemoDisplay() {
    if (hmd_) stopDesktop();
    if (imgui_) {
        ui_->shutdownUi();
        backend_.shutdown();
        ImGui::DestroyContext();
    }
    desktop_.reset();  // before the window whose GL objects it shares
    if (hmd_) hmd_->makeCurrent();
    offscreen_.reset();
}

void DemoDisplay::beginHmd() { hmd_->makeCurrent(); }
GLuint DemoDisplay::hmdFramebuffer() const { return offscreen_ ? offscreen_->framebuffer.id() : 0; }
int DemoDisplay::hmdWidth() const { return offscreen_ ? offscreen_->width : hmd_->width(); }
int DemoDisplay::hmdHeight() const { return offscreen_ ? offscreen_->height : hmd_->height(); }
void DemoDisplay::presentHmd() { hmd_->present(); }

bool DemoDisplay::poll() {
    const bool hmd_open = hmd_->poll();  // GLFW processes every window's events here
    return hmd_open && (!desktop_ || desktop_->poll());
}

void DemoDisplay::takeKeys(std::vector<platform::KeyEvent>& out) {
    hmd_->takeKeyEvents(out);
    if (desktop_) desktop_->takeKeyEvents(out);
}

bool DemoDisplay::uiDue(double now_s, bool force) {
    if (!desktop_thread_) return true;
    // When the desktop thread is free, at most desktop_fps, and at most desktop_share of the time: a drawing that
    // costs more (a CPU renderer shares the cores with the HMD window's) comes less often.
    if (force) {
        desktop_thread_->waitIdle();
    } else {
        const double gap_s = std::max(desktop_period_s_, desktop_thread_->lastCostS() / desktop_share_);
        if (!desktop_thread_->idle() || now_s - last_desktop_s_ < gap_s) return false;
    }
    last_desktop_s_ = now_s;
    return true;
}

void DemoDisplay::beginUi(float delta_s) {
    beginHmd();
    backend_.newFrame();
    ui_->uiNewFrame(delta_s);
    ImGui::NewFrame();
}

float DemoDisplay::uiWidth() const { return ImGui::GetIO().DisplaySize.x; }
float DemoDisplay::uiHeight() const { return ImGui::GetIO().DisplaySize.y; }

// The eye textures copied into the mirror's own (the HMD window renders the next frame's eyes while the desktop
// thread draws): on the GPU, after the desktop's last drawing has read the copies; then a fence for the next drawing.
void DemoDisplay::copyEyes(const GLuint (&eyes)[2]) {
    if (GLsync done = desktop_thread_->takeDoneFence()) {
        glWaitSync(done, 0, GL_TIMEOUT_IGNORED);
        glDeleteSync(done);
    }
    for (int e = 0; e < 2; ++e) {
        GLint w = 0, h = 0;
        glBindTexture(GL_TEXTURE_2D, eyes[e]);
        glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_WIDTH, &w);
        glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_HEIGHT, &h);
        glBindTexture(GL_TEXTURE_2D, 0);
        if (w <= 0 || h <= 0) continue;
        if (!mirror_[e] || mirror_[e]->width != w || mirror_[e]->height != h) {
            auto target = render::makeRenderTarget(w, h, false);
            if (!target) continue;
            mirror_[e] = std::move(*target);
        }
        glBindFramebuffer(GL_READ_FRAMEBUFFER, mirror_read_.id());
        glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, eyes[e], 0);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, mirror_[e]->framebuffer.id());
        glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, mirror_read_.id());
    glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, 0, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, hmdFramebuffer());
    if (mirror_ready_ != nullptr) glDeleteSync(mirror_ready_);
    mirror_ready_ = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
    glFlush();  // the fence must reach the GPU for the desktop context's wait to end
}

void DemoDisplay::mirror(GLuint left, GLuint right, int eye_w, int eye_h) {
    if (!desktop_thread_ || eye_w <= 0 || eye_h <= 0) return;
    copyEyes({left, right});
    // Both eyes side by side, as large as the window allows at the eye buffers' aspect, centred. The textures (copies
    // of the eye buffers) hold the picture inside a 1-px ring, rows bottom first.
    const float W = uiWidth(), H = uiHeight();
    const float scale = std::min(W / (2.0f * eye_w), H / static_cast<float>(eye_h));
    const float w = eye_w * scale, h = eye_h * scale;
    const float x0 = 0.5f * (W - 2.0f * w), y0 = 0.5f * (H - h);
    const float tw = eye_w + 2.0f, th = eye_h + 2.0f;
    const ImVec2 uv0(1.0f / tw, (eye_h + 1.0f) / th), uv1((eye_w + 1.0f) / tw, 1.0f / th);
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    for (int e = 0; e < 2; ++e) {
        if (!mirror_[e]) continue;
        const float x = x0 + e * w;
        dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(mirror_[e]->color.id())), ImVec2(x, y0),
                     ImVec2(x + w, y0 + h), uv0, uv1);
    }
}

void DemoDisplay::endUi(bool read_back) {
    ImGui::Render();
    if (desktop_thread_) {
        desktop_thread_->submit(*ImGui::GetDrawData(), desktop_->width(), desktop_->height(),
                                std::exchange(mirror_ready_, nullptr), read_back);
        return;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, hmdFramebuffer());
    backend_.render(ImGui::GetDrawData());
}

std::vector<double> DemoDisplay::takeDesktopCostsS() {
    return desktop_thread_ ? desktop_thread_->takeCostsS() : std::vector<double>{};
}

void DemoDisplay::prepareHmdOverlay() {
    beginHmd();
    // A rebuilt atlas replaces the font texture: not while the desktop thread may be drawing with the old one.
    if (desktop_thread_ && !ImGui::GetIO().Fonts->IsBuilt()) desktop_thread_->waitIdle();
    backend_.newFrame();
}

void DemoDisplay::drawHmdOverlay(const ImDrawData* draw_data, int x_px, int y_px) {
    backend_.render(draw_data, x_px, y_px);
}

render::Image DemoDisplay::readHmd() {
    beginHmd();
    return render::readPixels(hmdFramebuffer(), hmdWidth(), hmdHeight());
}

render::Image DemoDisplay::readDesktop() {
    if (!desktop_thread_) return readHmd();
    return desktop_thread_->readBack();
}

}  // namespace riftlab::app::demo
