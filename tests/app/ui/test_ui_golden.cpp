// TuningUiGLTest: the tuning overlay drawn headless (OSMesa) over the stereo scene, compared with a golden PNG
// (thresholds of tests/render/gl: the same llvmpipe renders both), and checked by pixel statistics.
// RIFTLAB_UPDATE_GOLDEN=1 rewrites the golden (review the image before committing it).
#include <imgui.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "app/config/config.hpp"
#include "app/platform/gl_context.hpp"
#include "app/platform/imgui_gl_backend.hpp"
#include "app/sources/sim_source.hpp"
#include "app/ui/live_comparison.hpp"
#include "app/ui/tuning_ui.hpp"
#include "render/gl.hpp"
#include "render/gl_loader.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "tests/app/screenshot_checks.hpp"
#include "tests/app/ui/ui_golden_check.hpp"
#include "tracker/tracker.hpp"
#include "tracker/units.hpp"

using namespace riftlab;

TEST_CASE("Golden: the tuning UI over the stereo scene, headless", "[app][ui][golden]") {
    constexpr int w = 1280, h = 800;
    test::GoldenScene scene(w, h);
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 4.0f;
    app::platform::ImGuiGlBackend backend;
    REQUIRE(backend.init().ok());
    app::AppConfig config;
    app::ui::TuningUi ui(config, "/tmp/riftlab-golden/config.json");
    ui.status().source = "source: simulated head 'look_around' (golden test)";
    // Deterministic telemetry: 3 s of a 0.5 Hz head turn at 60 frames per second.
    for (int k = 0; k < 180; ++k) {
        app::ui::LiveSample s;
        s.t_s = k / 60.0;
        s.angular_speed_deg_s = 120.0 * std::abs(std::sin(kPi * s.t_s));
        s.prediction_error_deg = 0.05 + 0.1 * std::abs(std::cos(kPi * s.t_s));
        s.sample_age_ms = 0.5 + 0.4 * (k % 3);
        s.horizon_ms = 32.5;
        s.packet_rate_hz = 500.0;
        s.lost_samples = k / 60;
        s.display_bound_deg_s = std::min(3.0, 0.5 + 0.05 * s.angular_speed_deg_s);
        s.display_correction_deg_s = 0.8 * s.display_bound_deg_s * std::abs(std::sin(2.0 * kPi * s.t_s));
        s.filter_correction_deg_s = 40.0 * std::abs(std::sin(2.0 * kPi * s.t_s));
        ui.addLive(s);
    }
    // Every predictor live on 3 s of the simulated head (40 ms ahead), for the prediction-error plot.
    auto sim = app::SimSource::create("look_around", 4.0, 1);
    REQUIRE(sim.ok());
    tracker::Tracker tracker(app::trackerParams(config));
    app::ui::LiveComparison comparison(config.prediction, config.app.plot_window_s);
    std::vector<tracker::ImuSample> samples;
    for (int k = 0; k < 180; ++k) {
        samples.clear();
        sim->read(0.1 + k / 60.0, samples);
        for (const auto& s : samples) tracker.addSample(s);
        comparison.update(tracker, tracker.diagnostics().newest_t_s + 0.040);
    }
    ui.setComparison(&comparison);
    ui.status().frame = 180;
    ui.status().fps = 60.0;
    render::Image image;
    // Two UI frames: ImGui lays out auto-sized items in the first.
    for (int frame = 0; frame < 2; ++frame) {
        scene.renderFrame();
        glBindFramebuffer(GL_FRAMEBUFFER, scene.target->framebuffer.id());
        backend.newFrame();
        app::platform::headlessNewFrame(static_cast<float>(w), static_cast<float>(h), 1.0f / 60.0f);
        ImGui::NewFrame();
        ui.draw(static_cast<float>(w), static_cast<float>(h));
        ImGui::Render();
        backend.render(ImGui::GetDrawData());
        CHECK(render::glErrors().empty());
        image = scene.read();
    }
    backend.shutdown();

    const std::string why = test::checkDemoFrame(image, true);
    INFO(why);
    CHECK(why.empty());

    test::checkAppGolden(image, "tuning_ui");
}
