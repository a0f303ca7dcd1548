// The in-headset HUD: the few figures a wearer needs (predictor, horizon, live prediction error, sample age, fps),
// drawn into each eye's view before distortion, head-locked on a plane facing the wearer at distance_m, so the two
// eyes see it with the disparity of that distance and it fuses there. A plane facing the eye projects affinely, so
// the text is laid out in metres on the plane and mapped to the eye's picture pixels through its projection: the
// lens-centre offset and the eye's horizontal position come from the renderer (render::EyeOverlayTarget).
// Text size: char_height_deg of visual angle per line (ImGui's default font at the size that gives it); the choice
// (2.2 deg, about 13 DK1 panel pixels there, the size ProggyClean is drawn for) is explained in docs/app.md.
// Builds an ImDrawData with ImGui's font atlas; knows nothing of GL (the platform's backend draws it).
//
// How the demo loop wires it (app/demo/demo_session.cpp): a Hud made after ImGui::CreateContext() (it adds its font
// to the atlas); the renderer's per-eye hook (render::StereoRenderer::setEyeOverlay) calls build() with the eye's
// HudEyeView and hands the draw data, when not nullptr, to the display's HMD overlay (DemoDisplay::drawHmdOverlay);
// once per frame, before renderFrame, setFigures() and DemoDisplay::prepareHmdOverlay() (which rebuilds the font
// texture when the atlas changed). build() returns nullptr until the font texture is built.
#pragma once

#include <imgui.h>

#include <glm/glm.hpp>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace riftlab::app::ui {

struct HudFigures {
    std::string predictor;                                            // "adaptive", ...
    double horizon_ms = std::numeric_limits<double>::quiet_NaN();     // ms
    double error_deg = std::numeric_limits<double>::quiet_NaN();      // deg, live prediction error (newest)
    double sample_age_ms = std::numeric_limits<double>::quiet_NaN();  // ms
    double fps = std::numeric_limits<double>::quiet_NaN();
    std::string note;  // an extra line ("end of log", "paused"), "" for none
    // The key help below the figures (app/common/keys.hpp's table: "F1 UI  H HUD", ...): the tuning UI's checkbox "keys
    // on the HUD" (TuningUi::hudKeysVisible()); the loop sets it with the other figures.
    bool show_keys = false;
};

struct HudLayout {
    double distance_m = 1.5;       // m, the plane's distance in front of the centre eye
    double char_height_deg = 2.2;  // deg, one text line's height (the font size)
    double elevation_deg = -10.0;  // deg, the block's centre below (negative) the straight-ahead view
    double azimuth_deg = 0.0;      // deg, to the right (positive) of straight ahead
};

// One eye's view: its picture's size in pixels and how it projects (render::EyeOverlayTarget's fields).
struct HudEyeView {
    int eye = 0;  // 0 left, 1 right
    int width_px = 0;
    int height_px = 0;
    glm::mat4 clip_from_view{1.0f};
    glm::vec3 head_from_eye{0.0f};  // m
};

// Where the HUD's text block lands in an eye's picture: the top left corner (px from the picture's top left) and
// the font size in px. Pure, for tests.
struct HudPlacement {
    ImVec2 origin_px{0.0f, 0.0f};  // the centre of the text block
    float font_px = 0.0f;
    float px_per_m = 0.0f;  // on the plane, horizontally
};
HudPlacement placeHud(const HudLayout& layout, const HudEyeView& eye);

// The text lines for the figures (what build() draws), e.g. "adaptive  40 ms"; with show_keys (or
// f.show_keys) the key help after them, a few keys a line (at most about 20 characters: 23 deg on the panel).
std::vector<std::string> hudLines(const HudFigures& f, bool show_keys = false);
// The key help's lines alone.
std::vector<std::string> hudKeyLines();

class Hud {
public:
    explicit Hud(HudLayout layout = {});
    ~Hud();
    Hud(const Hud&) = delete;
    Hud& operator=(const Hud&) = delete;

    void setFigures(const HudFigures& figures) { figures_ = figures; }
    const HudFigures& figures() const { return figures_; }
    const HudLayout& layout() const { return layout_; }
    void setLayout(const HudLayout& layout) { layout_ = layout; }

    // The HUD for one eye in its picture's pixels (DisplaySize = width x height, top left origin). Valid until the
    // next build(); nullptr when the font texture is not built yet or the view is empty.
    const ImDrawData* build(const HudEyeView& eye);

private:
    struct Impl;
    HudLayout layout_;
    HudFigures figures_;
    ImFont* font_ = nullptr;
    std::unique_ptr<Impl> impl_;
};

}  // namespace riftlab::app::ui
