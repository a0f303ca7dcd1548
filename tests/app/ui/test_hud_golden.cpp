// HudGLTest: the in-headset HUD drawn into both eye buffers before distortion (renderer's eye overlay), headless
// (OSMesa, 1280 x 800, distortion and chroma on), compared with a golden PNG (tests/render/gl's thresholds), and
// checked: the HUD changes pixels in both eyes, below the centre, and nothing else.
// RIFTLAB_UPDATE_GOLDEN=1 rewrites the golden (review the image before committing it; docs/hud.png is a copy).
#include <imgui.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

#include "app/platform/gl_context.hpp"
#include "app/platform/imgui_gl_backend.hpp"
#include "app/ui/hud.hpp"
#include "render/gl.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "tests/app/ui/ui_golden_check.hpp"

using namespace riftlab;

namespace {

struct ChangedBox {
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
    long count = 0;
};

// Pixels that differ by more than 40 in some channel, in the columns [from, to). Rows from the top.
ChangedBox changed(const render::Image& a, const render::Image& b, int from, int to) {
    ChangedBox box;
    for (int y = 0; y < a.height; ++y) {
        for (int x = from; x < to; ++x) {
            const std::size_t i = 3 * (static_cast<std::size_t>(y) * a.width + x);
            int d = 0;
            for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.rgb[i + c]) - int(b.rgb[i + c])));
            if (d <= 40) continue;
            ++box.count;
            box.x0 = std::min(box.x0, x);
            box.x1 = std::max(box.x1, x);
            box.y0 = std::min(box.y0, y);
            box.y1 = std::max(box.y1, y);
        }
    }
    return box;
}

}  // namespace

TEST_CASE("Golden: the HUD in both eyes before distortion, headless", "[app][ui][hud][golden]") {
    constexpr int w = 1280, h = 800;
    test::GoldenScene scene(w, h);
    app::ui::Hud hud;  // adds its font before the backend builds the atlas texture
    app::platform::ImGuiGlBackend backend;
    REQUIRE(backend.init().ok());
    hud.setFigures({"adaptive", 40.0, 0.42, 1.3, 60.0, ""});
    int built = 0;
    (*scene.renderer)->setEyeOverlay([&](const render::EyeOverlayTarget& t) {
        const ImDrawData* d = hud.build(app::ui::HudEyeView{static_cast<int>(t.eye), t.viewport_px.z, t.viewport_px.w,
                                                            t.clip_from_view, t.head_from_eye});
        if (d == nullptr) return;
        ++built;
        backend.render(d, t.viewport_px.x, t.viewport_px.y);
    });
    scene.renderFrame();
    CHECK(render::glErrors().empty());
    const render::Image image = scene.read();
    CHECK(built == 2);
    (*scene.renderer)->setEyeOverlay({});
    scene.renderFrame();
    const render::Image plain = scene.read();
    backend.shutdown();

    // In each eye, a block below the eye's centre (10 deg down), a few degrees wide, nothing elsewhere.
    for (int eye = 0; eye < 2; ++eye) {
        const ChangedBox b = changed(image, plain, eye * w / 2, (eye + 1) * w / 2);
        INFO("eye " << eye << ": " << b.count << " pixels changed in x " << b.x0 << ".." << b.x1 << ", y " << b.y0
                    << ".." << b.y1);
        CHECK(b.count > 2000);
        CHECK(b.y0 > h / 2);  // below the middle
        CHECK(b.y1 < h - 60);
        CHECK(b.x1 - b.x0 > 60);  // text wide
        CHECK(b.x1 - b.x0 < w / 2 - 150);
    }

    test::checkAppGolden(image, "hud");
}
