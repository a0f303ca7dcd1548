#include "app/demo/demo_display.hpp"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdint>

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
    d->headless_ = o.headless || !platform::displayAvailable();
    d->desktop_period_s_ = o.desktop_fps > 0.0 ? 1.0 / o.desktop_fps : 0.0;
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
    const bool two = hmd >= 0 && monitors.size() > 1 && o.two_windows;
    if (two) w.title = "riftlab demo (HMD)";
    auto window = platform::createWindow(w);
    if (!window) return window.error();
    hmd_ = std::move(*window);
    if (!two) {
        ui_ = hmd_.get();
        lines_.push_back(hmd >= 0 ? "output: full screen on " + monitors[hmd].name
                                  : "output: window " + size(hmd_->width(), hmd_->height()));
        return {};
    }
    platform::WindowOptions dw;
    dw.width_px = o.window_width_px;
    dw.height_px = o.window_height_px;
    dw.title = "riftlab demo (tuning)";
    dw.swap_interval = 0;  // never waits for a vertical blank: the HMD window's swap is the only one that does
    dw.share = hmd_.get();
    placeOnDesktop(dw, monitors, hmd);
    auto desktop = platform::createWindow(dw);
    if (!desktop) return desktop.error();
    desktop_ = std::move(*desktop);
    ui_ = desktop_.get();
    const platform::MonitorInfo& m = monitors[hmd];
    lines_.push_back("output: HMD window full screen on " + m.name + " (" + size(m.width_px, m.height_px) + " at " +
                     std::to_string(m.refresh_hz) + " Hz, swap interval 1), desktop window " +
                     size(desktop_->width(), desktop_->height()) + " (tuning UI, mirror and plots, swap interval 0, " +
                     "redrawn at most " +
                     std::to_string(static_cast<int>(1.0 / std::max(1e-9, desktop_period_s_) + 0.5)) +
                     " times a second)");
    hmd_->makeCurrent();
    return {};
}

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
    ui_->makeCurrent();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 4.0f;
    imgui_ = true;
    if (auto ok = backend_.init(); !ok) return ok;
    ui_->initUi();
    beginHmd();
    if (desktop_) {
        hmd_backend_ = std::make_unique<platform::ImGuiGlBackend>();
        if (auto ok = hmd_backend_->init(); !ok) return ok;
    }
    return {};
}

DemoDisplay::~DemoDisplay() {
    if (hmd_backend_) {
        hmd_->makeCurrent();
        hmd_backend_->shutdown();
    }
    if (imgui_) {
        ui_->makeCurrent();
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
    if (!desktop_) return true;
    // At most desktop_fps, and at most kDesktopShare of the loop's time: a desktop redraw that costs more (a CPU
    // renderer) comes less often, so the HMD window keeps most of its frames.
    const double gap_s = std::max(desktop_period_s_, desktop_cost_s_ / kDesktopShare);
    if (!force && now_s - last_desktop_s_ < gap_s) return false;
    last_desktop_s_ = now_s;
    return true;
}

void DemoDisplay::beginUi(float delta_s) {
    ui_start_ = std::chrono::steady_clock::now();
    ui_->makeCurrent();
    backend_.newFrame();
    ui_->uiNewFrame(delta_s);
    ImGui::NewFrame();
}

float DemoDisplay::uiWidth() const { return ImGui::GetIO().DisplaySize.x; }
float DemoDisplay::uiHeight() const { return ImGui::GetIO().DisplaySize.y; }

void DemoDisplay::mirror(GLuint left, GLuint right, int eye_w, int eye_h) {
    if (!desktop_ || eye_w <= 0 || eye_h <= 0) return;
    // Both eyes side by side, as large as the window allows at the eye buffers' aspect, centred. The textures hold
    // the picture inside a 1-px ring, rows bottom first.
    const float W = uiWidth(), H = uiHeight();
    const float scale = std::min(W / (2.0f * eye_w), H / static_cast<float>(eye_h));
    const float w = eye_w * scale, h = eye_h * scale;
    const float x0 = 0.5f * (W - 2.0f * w), y0 = 0.5f * (H - h);
    const float tw = eye_w + 2.0f, th = eye_h + 2.0f;
    const ImVec2 uv0(1.0f / tw, (eye_h + 1.0f) / th), uv1((eye_w + 1.0f) / tw, 1.0f / th);
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    const GLuint tex[2] = {left, right};
    for (int e = 0; e < 2; ++e) {
        const float x = x0 + e * w;
        dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(tex[e])), ImVec2(x, y0),
                     ImVec2(x + w, y0 + h), uv0, uv1);
    }
}

void DemoDisplay::endUi() {
    ImGui::Render();
    if (desktop_) {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glViewport(0, 0, desktop_->width(), desktop_->height());
        glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
    } else {
        glBindFramebuffer(GL_FRAMEBUFFER, hmdFramebuffer());
    }
    backend_.render(ImGui::GetDrawData());
}

void DemoDisplay::prepareHmdOverlay() {
    beginHmd();
    (hmd_backend_ ? *hmd_backend_ : backend_).newFrame();
}

void DemoDisplay::drawHmdOverlay(const ImDrawData* draw_data, int x_px, int y_px) {
    (hmd_backend_ ? *hmd_backend_ : backend_).render(draw_data, x_px, y_px);
}

void DemoDisplay::presentDesktop() {
    if (!desktop_) return;
    desktop_->present();
    desktop_cost_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - ui_start_).count();
}

render::Image DemoDisplay::readHmd() {
    beginHmd();
    return render::readPixels(hmdFramebuffer(), hmdWidth(), hmdHeight());
}

render::Image DemoDisplay::readDesktop() {
    if (!desktop_) return readHmd();
    desktop_->makeCurrent();
    return render::readPixels(0, desktop_->width(), desktop_->height());
}

}  // namespace riftlab::app::demo
