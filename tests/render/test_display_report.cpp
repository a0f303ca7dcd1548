// DisplayReportTest: the renderer's optics from a DK1's display report (feature report 9) through the emulated DK1
// and the same Dk1Device open sequence a real Rift goes through (app/sources/device_source.hpp displayOpticsFor),
// and the fallback to the DK1 defaults for an absent or unusable report.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "app/sources/device_source.hpp"
#include "app/sources/sim_source.hpp"
#include "render/optics.hpp"
#include "render/stereo_math.hpp"

using namespace riftlab;
using namespace riftlab::render;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

namespace {

// The emulator answering `display` to GET report 9, opened the way `riftlab render --source emulator` opens it.
app::DisplayOpticsChoice choiceFromEmulator(const tracker::dk1::DisplayInfoReport& display) {
    tracker::hid::EmulatedBusParams bus;
    bus.firmware.display = display;
    auto source = app::DeviceSource::openEmulatorScenario("rest", 5.0, 1, false, {}, bus);
    INFO((source.ok() ? "" : source.error().message));
    REQUIRE(source.ok());
    return app::displayOpticsFor(**source);
}

bool allFinite(const DisplayOptics& o) {
    bool ok = std::isfinite(o.h_screen_size_m) && std::isfinite(o.v_screen_size_m) &&
              std::isfinite(o.v_screen_center_m) && std::isfinite(o.eye_to_screen_m) &&
              std::isfinite(o.lens_separation_m);
    for (double k : o.distortion_k) ok = ok && std::isfinite(k);
    for (double c : o.chroma_ab) ok = ok && std::isfinite(c);
    return ok;
}

}  // namespace

TEST_CASE("The emulator's stock report gives the DK1's optics, marked as from the report", "[render][display]") {
    const app::DisplayOpticsChoice c = choiceFromEmulator(tracker::dk1::DisplayInfoReport{});
    INFO(c.line);
    CHECK(c.from_report);
    CHECK_THAT(c.line, Contains("from the device's display report"));
    const DerivedOptics d = deriveOptics(c.optics);
    CHECK_THAT(d.lens_center_offset, WithinAbs(0.15198, 1e-4));
    CHECK_THAT(d.distortion_scale, WithinAbs(1.7146, 5e-4));
}

TEST_CASE("A report with another lens separation moves the renderer's projection centre", "[render][display]") {
    tracker::dk1::DisplayInfoReport display;
    display.lens_separation_um = 60000;  // 60 mm instead of the DK1's 63.5
    const app::DisplayOpticsChoice c = choiceFromEmulator(display);
    INFO(c.line);
    REQUIRE(c.from_report);
    CHECK_THAT(c.optics.lens_separation_m, WithinAbs(0.060, 1e-9));
    // What StereoRenderer::setParams derives from StereoParams::optics: 4 (0.14976 / 4 - 0.030) / 0.14976 = 0.19872
    // (the DK1's 63.5 mm: 0.15198), a larger fit radius, hence a larger distortion scale and FOV.
    StereoParams params;
    params.optics = c.optics;
    const DerivedOptics d = deriveOptics(params.optics);
    const DerivedOptics dk1 = deriveOptics(DisplayOptics{});
    CHECK_THAT(d.lens_center_offset, WithinAbs(0.19872, 1e-4));
    CHECK(d.distortion_scale > dk1.distortion_scale + 0.05);
    CHECK(d.y_fov_rad > dk1.y_fov_rad);
    const EyeSetup left = eyeSetup(params, d, Eye::kLeft), right = eyeSetup(params, d, Eye::kRight);
    CHECK_THAT(left.projection_center_offset, WithinAbs(0.19872, 1e-4));
    CHECK_THAT(right.projection_center_offset, WithinAbs(-0.19872, 1e-4));
    // The lens centre the distortion pass uses: x + (w + offset / 2) / 2 with x = 0, w = 0.5 for the left eye.
    const DistortionUniforms u = distortionUniforms(params, d, Eye::kLeft);
    CHECK_THAT(u.lens_center.x, WithinAbs(0.25 + 0.19872 / 4.0, 1e-4));
    CHECK(eyeBufferSize(params, d, 1280, 800).y > eyeBufferSize(StereoParams{}, dk1, 1280, 800).y);
}

TEST_CASE("A type 2 report's eye distance and K are used", "[render][display]") {
    tracker::dk1::DisplayInfoReport display;
    display.distortion_type = 2;
    display.eye_to_screen_left_um = display.eye_to_screen_right_um = 45000;
    display.distortion_k = {1.0f, 0.18f, 0.115f, 0.0f, 0.0f, 0.0f};
    const app::DisplayOpticsChoice c = choiceFromEmulator(display);
    INFO(c.line);
    REQUIRE(c.from_report);
    CHECK_THAT(c.optics.eye_to_screen_m, WithinAbs(0.045, 1e-9));
    CHECK_THAT(c.optics.distortion_k[1], WithinAbs(0.18, 1e-6));
    CHECK_THAT(c.optics.distortion_k[2], WithinAbs(0.115, 1e-6));
    CHECK_THAT(c.line, Contains("K from the report"));
    // Weaker lens, farther eye: a smaller scale and FOV than the DK1's.
    const DerivedOptics d = deriveOptics(c.optics), dk1 = deriveOptics(DisplayOptics{});
    CHECK(d.distortion_scale < dk1.distortion_scale);
    CHECK(d.y_fov_rad < dk1.y_fov_rad);
}

TEST_CASE("Unusable reports give the DK1 defaults and say so", "[render][display]") {
    const DisplayOptics defaults;
    const auto checkDefaults = [&](const app::DisplayOpticsChoice& c, const char* reason) {
        INFO(c.line);
        CHECK_FALSE(c.from_report);
        CHECK_THAT(c.line, Contains("DK1 defaults"));
        CHECK_THAT(c.line, Contains(reason));
        CHECK(allFinite(c.optics));
        CHECK(c.optics.lens_separation_m == defaults.lens_separation_m);
        CHECK(c.optics.h_screen_size_m == defaults.h_screen_size_m);
        CHECK(c.optics.distortion_k == defaults.distortion_k);
        CHECK(c.optics.eye_to_screen_m == defaults.eye_to_screen_m);
    };
    SECTION("lens separation wider than the panel") {
        tracker::dk1::DisplayInfoReport display;
        display.lens_separation_um = 400000;
        checkDefaults(choiceFromEmulator(display), "lens_separation_m");
    }
    SECTION("zero panel size") {
        tracker::dk1::DisplayInfoReport display;
        display.h_screen_size_um = 0;
        checkDefaults(choiceFromEmulator(display), "h_screen_size_m");
    }
    SECTION("type 2 with a K that bends too much (distortion scale > 3)") {
        tracker::dk1::DisplayInfoReport display;
        display.distortion_type = 2;
        display.distortion_k = {1.0f, 2.0f, 2.0f, 0.0f, 0.0f, 0.0f};
        checkDefaults(choiceFromEmulator(display), "distortion scale");
    }
    SECTION("type 0: no display information") {
        tracker::dk1::DisplayInfoReport display;
        display.distortion_type = 0;
        checkDefaults(choiceFromEmulator(display), "type 0");
    }
    SECTION("a source that is not a device") {
        auto sim = app::SimSource::create("rest", 1.0, 1);
        REQUIRE(sim.ok());
        checkDefaults(app::displayOpticsFor(*sim), "not a device");
    }
}

TEST_CASE("checkDisplayOptics rejects non-finite and out-of-range optics", "[render][display]") {
    CHECK(checkDisplayOptics(DisplayOptics{}).ok());
    DisplayOptics o;
    o.lens_separation_m = std::numeric_limits<double>::quiet_NaN();
    auto r = checkDisplayOptics(o);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Contains("lens_separation_m"));
    o = DisplayOptics{};
    o.distortion_k[3] = std::numeric_limits<double>::infinity();
    CHECK_FALSE(checkDisplayOptics(o).ok());
    o = DisplayOptics{};
    o.eye_to_screen_m = 0.0;
    CHECK_FALSE(checkDisplayOptics(o).ok());
    o = DisplayOptics{};
    o.v_screen_center_m = 0.2;  // above a 93.6 mm panel
    CHECK_FALSE(checkDisplayOptics(o).ok());
}
