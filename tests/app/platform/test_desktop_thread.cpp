// The desktop window's drawing thread (app/platform/desktop_thread.hpp) on two OSMesa contexts, so it runs without a
// display: a UI frame built on the caller's thread is drawn on the other thread into its own context and read back
// there, the same picture as drawn on the caller's thread; submissions are taken one at a time, each drawing's cost
// is recorded, and the thread leaves its context current nowhere. Also built with ThreadSanitizer (scripts/ci/tsan.sh).
#include <imgui.h>

#include <catch2/catch.hpp>
#include <memory>

#include "app/platform/desktop_thread.hpp"
#include "render/gl.hpp"

namespace riftlab::app::platform {

namespace {

constexpr int kW = 64, kH = 48;

// One ImGui frame of kW x kH px with a filled rectangle at x 10-30, y 8-24 (white times the texture: the font atlas
// is not a texture in the drawing context, so the rectangle draws black over the clear colour).
struct UiFrame {
    UiFrame() {
        ImGui::CreateContext();
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;
        unsigned char* pixels = nullptr;
        int w = 0, h = 0;
        io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
        io.Fonts->SetTexID(nullptr);
    }
    ~UiFrame() { ImGui::DestroyContext(); }
    const ImDrawData& build(float x0) {
        headlessNewFrame(static_cast<float>(kW), static_cast<float>(kH), 1.0f / 60.0f);
        ImGui::NewFrame();
        ImGui::GetForegroundDrawList()->AddRectFilled(ImVec2(x0, 8.0f), ImVec2(x0 + 20.0f, 24.0f),
                                                      IM_COL32(255, 255, 255, 255));
        ImGui::Render();
        return *ImGui::GetDrawData();
    }
};

int channel(const render::Image& img, int x, int y) { return img.pixel(x, y)[0]; }

struct Contexts {
    std::unique_ptr<GlContext> caller, window;
    Contexts() {
        auto c = createOsmesaContext(kW, kH);
        auto w = createOsmesaContext(kW, kH);
        REQUIRE(c);
        REQUIRE(w);
        caller = std::move(*c);
        window = std::move(*w);
        window->doneCurrent();
        caller->makeCurrent();
    }
};

render::Image drawOnce(bool threaded) {
    Contexts gl;
    UiFrame ui;
    auto thread = DesktopThread::start(*gl.window, *gl.caller, threaded);
    REQUIRE(thread);
    (*thread)->submit(ui.build(10.0f), kW, kH, nullptr, true);
    return (*thread)->readBack();
}

}  // namespace

TEST_CASE("desktop thread: a UI frame handed over is drawn and read back on the thread, as drawn inline",
          "[desktop_thread]") {
    const render::Image threaded = drawOnce(true);
    const render::Image inline_ = drawOnce(false);
    REQUIRE(threaded.width == kW);
    REQUIRE(threaded.height == kH);
    // The clear colour (0.08: 20 of 255) outside the rectangle, the rectangle black, the same picture both ways.
    CHECK(channel(threaded, 2, 2) >= 19);
    CHECK(channel(threaded, 2, 2) <= 21);
    CHECK(channel(threaded, 20, 16) == 0);
    CHECK(channel(threaded, 40, 16) >= 19);
    REQUIRE(inline_.rgb.size() == threaded.rgb.size());
    CHECK(inline_.rgb == threaded.rgb);
}

TEST_CASE("desktop thread: one drawing at a time, each drawing's cost recorded, the last picture kept",
          "[desktop_thread]") {
    Contexts gl;
    UiFrame ui;
    auto started = DesktopThread::start(*gl.window, *gl.caller, true);
    REQUIRE(started);
    DesktopThread& thread = **started;
    CHECK(thread.threaded());
    CHECK(thread.idle());
    constexpr int kFrames = 40;
    int submitted = 0;
    for (int k = 0; k < kFrames; ++k) {
        // The loop's rule: hand a frame over only when the thread is free (the first one always).
        if (!thread.idle() && k + 1 < kFrames) continue;
        thread.submit(ui.build(static_cast<float>(k % 40)), kW, kH, nullptr, k + 1 == kFrames);
        ++submitted;
    }
    const render::Image last = thread.readBack();
    CHECK(thread.idle());
    const std::vector<double> costs = thread.takeCostsS();
    CHECK(static_cast<int>(costs.size()) == submitted);
    for (double c : costs) CHECK(c > 0.0);
    CHECK(thread.takeCostsS().empty());
    CHECK(thread.lastCostS() > 0.0);
    // The last frame's rectangle (x 39-59), not an earlier one's.
    REQUIRE(last.width == kW);
    CHECK(channel(last, 49, 16) == 0);
    CHECK(channel(last, 20, 16) >= 19);
}

TEST_CASE("desktop thread: stopped, its context is current nowhere and usable on this thread", "[desktop_thread]") {
    Contexts gl;
    UiFrame ui;
    {
        auto thread = DesktopThread::start(*gl.window, *gl.caller, true);
        REQUIRE(thread);
        (*thread)->submit(ui.build(10.0f), kW, kH, nullptr, false);
    }  // the destructor waits for the drawing, then the thread lets go of the context
    gl.window->makeCurrent();
    glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    const render::Image img = render::readPixels(0, kW, kH);
    CHECK(glGetError() == GL_NO_ERROR);
    CHECK(channel(img, 5, 5) == 255);
}

}  // namespace riftlab::app::platform
