// The HUD's placement (pure): the text line is char_height_deg of visual angle, and each eye sees the block with the
// disparity of the plane's distance (the left eye's image of it right of the point at infinity, the right eye's left).
#include <catch2/catch.hpp>
#include <cmath>

#include "app/ui/hud.hpp"
#include "render/optics.hpp"
#include "render/stereo_math.hpp"
#include "tracker/units.hpp"

using namespace riftlab;
using namespace riftlab::app::ui;

namespace {

HudEyeView eyeView(render::Eye eye, int w, int h) {
    const render::StereoParams params;
    const render::EyeSetup setup = render::eyeSetup(params, render::deriveOptics(params.optics), eye);
    return HudEyeView{static_cast<int>(eye), w, h, setup.clip_from_view, setup.head_from_eye};
}

// Pixel x of the direction (azimuth 0, elevation el) seen from the eye, for a point at distance d.
double pixelX(const HudEyeView& v, double el_deg, double d) {
    HudLayout far;
    far.distance_m = d;
    far.elevation_deg = el_deg;
    return placeHud(far, v).origin_px.x;
}

}  // namespace

TEST_CASE("HUD: line height in visual angle, disparity of its distance in each eye", "[app][ui][hud]") {
    const HudLayout layout;  // 1.5 m, 2.2 deg, 10 deg below
    for (render::Eye eye : {render::Eye::kLeft, render::Eye::kRight}) {
        const HudEyeView v = eyeView(eye, 1100, 1380);
        const HudPlacement p = placeHud(layout, v);
        // Pixels per degree at the block, from two points 1 deg apart in elevation as seen from this eye.
        HudLayout lo = layout, hi = layout;
        lo.elevation_deg -= 0.5;
        hi.elevation_deg += 0.5;
        const double px_per_deg = placeHud(lo, v).origin_px.y - placeHud(hi, v).origin_px.y;
        INFO("eye " << v.eye << ": font " << p.font_px << " px, " << px_per_deg << " px/deg");
        CHECK(px_per_deg > 5.0);
        CHECK(p.font_px == Approx(layout.char_height_deg * px_per_deg).epsilon(0.03));
        // Disparity: against the same direction at 1 km, the block moves by atan(|eye x| / d) towards the nose.
        const double shift_px = p.origin_px.x - pixelX(v, layout.elevation_deg, 1000.0);
        const double expected_deg = std::atan(0.5 * 0.064 / layout.distance_m) * kRadToDeg;  // 1.22 deg
        const double shift_deg = shift_px / px_per_deg;
        INFO("shift " << shift_deg << " deg, expected " << expected_deg);
        CHECK(std::abs(shift_deg) == Approx(expected_deg).epsilon(0.1));
        CHECK((eye == render::Eye::kLeft ? shift_px > 0.0 : shift_px < 0.0));
    }
}

TEST_CASE("HUD: the lines name the predictor, horizon, error, age and fps; unknown figures are dashes",
          "[app][ui][hud]") {
    HudFigures f;
    f.predictor = "adaptive";
    f.horizon_ms = 40.0;
    f.error_deg = 0.4234;
    f.sample_age_ms = 1.26;
    f.fps = 59.7;
    std::vector<std::string> lines = hudLines(f);
    REQUIRE(lines.size() == 3);
    CHECK(lines[0] == "adaptive  40 ms");
    CHECK(lines[1] == "error 0.42 deg");
    CHECK(lines[2] == "age 1.3 ms  60 fps");
    f.error_deg = std::nan("");
    f.note = "END OF LOG";
    lines = hudLines(f);
    REQUIRE(lines.size() == 4);
    CHECK(lines[1] == "error --");
    CHECK(lines[3] == "END OF LOG");
}
