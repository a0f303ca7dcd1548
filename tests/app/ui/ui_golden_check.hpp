// The app's golden-image check (tuning UI, HUD): compare with tests/app/golden/NAME.png under tests/render/gl's
// thresholds (max 128 lets single flipped edge pixels through, mean 0.6 catches a moved panel or a changed value),
// writing NAME.actual.png and NAME.diff.png to the test output folder on failure. RIFTLAB_UPDATE_GOLDEN=1 rewrites
// the golden instead (review the image before committing it). Catch2 checks; needs RIFTLAB_APP_GOLDEN_DIR and
// RIFTLAB_APP_TEST_OUT_DIR.
#pragma once

#include <imgui.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "app/platform/gl_context.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "tests/render/gl/image_compare.hpp"

namespace riftlab::test {

// What both goldens draw: an OSMesa context, the stereo renderer at w x h, a target and the head at yaw 10, pitch
// -15 deg at the scene's eye height; and an ImGui context (no imgui.ini) for the scene's lifetime.
struct GoldenScene {
    Expected<std::unique_ptr<app::platform::GlContext>> ctx;
    Expected<std::unique_ptr<render::StereoRenderer>> renderer = makeError(ErrorCode::kUnsupported, "not made");
    Expected<render::RenderTarget> target = makeError(ErrorCode::kUnsupported, "not made");
    render::HeadPose pose;

    GoldenScene(int w, int h) : ctx(app::platform::createOsmesaContext(w, h)) {
        REQUIRE(ctx.ok());
        render::RenderConfig rc;
        rc.output_width_px = w;
        rc.output_height_px = h;
        renderer = render::StereoRenderer::create(rc, render::StereoParams{});
        REQUIRE(renderer.ok());
        target = render::makeRenderTarget(w, h, false);
        REQUIRE(target.ok());
        pose.world_from_head = render::orientationFromYawPitchRollDeg(10.0, -15.0, 0.0);
        pose.head_world.y = (*renderer)->scene().description().eye_height_m;
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;
    }
    ~GoldenScene() { ImGui::DestroyContext(); }
    GoldenScene(const GoldenScene&) = delete;
    GoldenScene& operator=(const GoldenScene&) = delete;

    // The scene for `pose` into the target; the target read back.
    void renderFrame() {
        (*renderer)->renderFrame(render::fixedPose(pose), render::frameTiming({}, 0.0), target->framebuffer.id());
    }
    render::Image read() const { return render::readPixels(target->framebuffer.id(), target->width, target->height); }
};

inline void checkAppGolden(const render::Image& image, const std::string& name) {
    constexpr int kMaxDelta = 128;
    constexpr double kMeanDelta = 0.6;
    const std::string golden = std::string(RIFTLAB_APP_GOLDEN_DIR) + "/" + name + ".png";
    const char* update = std::getenv("RIFTLAB_UPDATE_GOLDEN");
    if (update != nullptr && std::string(update) == "1") {
        std::filesystem::create_directories(RIFTLAB_APP_GOLDEN_DIR);
        REQUIRE(render::writePng(golden, image).ok());
        WARN("golden " << name << " rewritten (RIFTLAB_UPDATE_GOLDEN=1)");
        return;
    }
    auto expected = render::readPng(golden);
    INFO((expected.ok() ? "" : expected.error().message) << " (run with RIFTLAB_UPDATE_GOLDEN=1 to create it)");
    REQUIRE(expected.ok());
    const ImageDelta d = compareImages(image, *expected);
    REQUIRE(d.same_size);
    INFO(name << ": max delta " << d.max_delta << " (limit " << kMaxDelta << "), mean delta " << d.mean_delta
              << " (limit " << kMeanDelta << ")");
    if (d.max_delta > kMaxDelta || d.mean_delta > kMeanDelta) {
        std::filesystem::create_directories(RIFTLAB_APP_TEST_OUT_DIR);
        (void)render::writePng(std::string(RIFTLAB_APP_TEST_OUT_DIR) + "/" + name + ".actual.png", image);
        (void)render::writePng(std::string(RIFTLAB_APP_TEST_OUT_DIR) + "/" + name + ".diff.png", d.diff);
    }
    CHECK(d.max_delta <= kMaxDelta);
    CHECK(d.mean_delta <= kMeanDelta);
}

}  // namespace riftlab::test
