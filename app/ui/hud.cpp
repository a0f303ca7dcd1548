#include "app/ui/hud.hpp"

#include <imgui_internal.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>

#include "app/common/keys.hpp"
#include "tracker/units.hpp"

namespace riftlab::app::ui {

namespace {

constexpr float kFontBakePx = 26.0f;  // the atlas's HUD font; scaled to the size the layout asks for

ImVec2 projectPx(const HudEyeView& eye, const glm::vec3& head_point) {
    const glm::vec4 clip = eye.clip_from_view * glm::vec4(head_point - eye.head_from_eye, 1.0f);
    const float ndc_x = clip.x / clip.w, ndc_y = clip.y / clip.w;
    return ImVec2(0.5f * (ndc_x + 1.0f) * static_cast<float>(eye.width_px),
                  0.5f * (1.0f - ndc_y) * static_cast<float>(eye.height_px));
}

std::string figure(const char* fmt, double v, const char* unknown = "--") {
    if (!std::isfinite(v)) return unknown;
    char text[48];
    std::snprintf(text, sizeof text, fmt, v);
    return text;
}

}  // namespace

HudPlacement placeHud(const HudLayout& layout, const HudEyeView& eye) {
    HudPlacement p;
    if (eye.width_px <= 0 || eye.height_px <= 0 || !(layout.distance_m > 0.0)) return p;
    const double d = layout.distance_m;
    const glm::vec3 centre(static_cast<float>(d * std::tan(layout.azimuth_deg * kDegToRad)),
                           static_cast<float>(d * std::tan(layout.elevation_deg * kDegToRad)), static_cast<float>(-d));
    p.origin_px = projectPx(eye, centre);
    const float step_m = 0.1f;
    const ImVec2 right = projectPx(eye, centre + glm::vec3(step_m, 0.0f, 0.0f));
    const ImVec2 up = projectPx(eye, centre + glm::vec3(0.0f, step_m, 0.0f));
    p.px_per_m = (right.x - p.origin_px.x) / step_m;
    const float px_per_m_y = (p.origin_px.y - up.y) / step_m;
    // The plane is not square to the line of sight off centre: the line's height on it for char_height_deg there.
    const double el = layout.elevation_deg * kDegToRad, half = 0.5 * layout.char_height_deg * kDegToRad;
    const double line_m = d * (std::tan(el + half) - std::tan(el - half));
    p.font_px = static_cast<float>(line_m) * px_per_m_y;
    return p;
}

std::vector<std::string> hudKeyLines() {
    constexpr std::size_t kMaxChars = 20;
    std::vector<std::string> lines;
    for (const KeyBinding& b : kDemoKeys) {
        const std::string entry = std::string(b.name) + " " + b.short_action;
        if (!lines.empty() && lines.back().size() + 2 + entry.size() <= kMaxChars) {
            lines.back() += "  " + entry;
        } else {
            lines.push_back(entry);
        }
    }
    return lines;
}

std::vector<std::string> hudLines(const HudFigures& f, bool show_keys) {
    std::vector<std::string> lines;
    lines.push_back((f.predictor.empty() ? std::string("--") : f.predictor) + "  " + figure("%.0f ms", f.horizon_ms));
    lines.push_back("error " + figure("%.2f deg", f.error_deg));
    lines.push_back("age " + figure("%.1f ms", f.sample_age_ms) + "  " + figure("%.0f fps", f.fps));
    if (!f.note.empty()) lines.push_back(f.note);
    if (show_keys || f.show_keys) {
        for (std::string& l : hudKeyLines()) lines.push_back(std::move(l));
    }
    return lines;
}

struct Hud::Impl {
    ImDrawListSharedData shared;
    ImDrawList list{&shared};
    ImDrawList* lists[1] = {&list};
    ImDrawData data;
};

Hud::Hud(HudLayout layout) : layout_(layout), impl_(std::make_unique<Impl>()) {
    if (ImGui::GetCurrentContext() == nullptr) return;
    ImFontAtlas* atlas = ImGui::GetIO().Fonts;
    if (atlas->Fonts.empty()) atlas->AddFontDefault();  // stays the UI's font (the first one)
    ImFontConfig cfg;
    cfg.SizePixels = kFontBakePx;
    cfg.OversampleH = cfg.OversampleV = 2;
    std::snprintf(cfg.Name, sizeof cfg.Name, "riftlab HUD %.0f px", static_cast<double>(kFontBakePx));
    font_ = atlas->AddFontDefault(&cfg);  // the atlas is rebuilt by the backend's newFrame()
}

Hud::~Hud() = default;

const ImDrawData* Hud::build(const HudEyeView& eye) {
    if (font_ == nullptr || ImGui::GetCurrentContext() == nullptr) return nullptr;
    ImFontAtlas* atlas = ImGui::GetIO().Fonts;
    if (!atlas->IsBuilt() || atlas->TexID == nullptr || !font_->IsLoaded()) return nullptr;
    const HudPlacement place = placeHud(layout_, eye);
    if (!(place.font_px > 1.0f)) return nullptr;
    Impl& m = *impl_;
    m.shared.TexUvWhitePixel = atlas->TexUvWhitePixel;
    m.shared.TexUvLines = atlas->TexUvLines;
    m.shared.Font = font_;
    m.shared.FontSize = place.font_px;
    m.shared.CurveTessellationTol = 1.25f;
    m.shared.SetCircleTessellationMaxError(0.3f);
    const float w = static_cast<float>(eye.width_px), h = static_cast<float>(eye.height_px);
    m.shared.ClipRectFullscreen = ImVec4(0.0f, 0.0f, w, h);
    m.shared.InitialFlags = ImDrawListFlags_AntiAliasedLines | ImDrawListFlags_AntiAliasedFill;
    if (!(atlas->Flags & ImFontAtlasFlags_NoBakedLines))
        m.shared.InitialFlags |= ImDrawListFlags_AntiAliasedLinesUseTex;
    ImDrawList& dl = m.list;
    dl._ResetForNewFrame();
    dl.PushTextureID(atlas->TexID);
    dl.PushClipRect(ImVec2(0.0f, 0.0f), ImVec2(w, h));

    const std::vector<std::string> lines = hudLines(figures_);
    float block_w = 0.0f;
    for (const std::string& l : lines) {
        block_w = std::max(block_w, font_->CalcTextSizeA(place.font_px, FLT_MAX, 0.0f, l.c_str()).x);
    }
    const float block_h = place.font_px * static_cast<float>(lines.size());
    const float pad = 0.4f * place.font_px;
    const ImVec2 top_left(std::round(place.origin_px.x - 0.5f * block_w),
                          std::round(place.origin_px.y - 0.5f * block_h));
    dl.AddRectFilled(ImVec2(top_left.x - pad, top_left.y - pad),
                     ImVec2(top_left.x + block_w + pad, top_left.y + block_h + pad), IM_COL32(0, 0, 0, 170),
                     0.5f * pad);
    const std::size_t figure_lines = hudLines(HudFigures{figures_.predictor, 0, 0, 0, 0, figures_.note}).size();
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const bool note = !figures_.note.empty() && i + 1 == figure_lines;
        const bool key = i >= figure_lines;  // the key help, dimmer
        dl.AddText(font_, place.font_px, ImVec2(top_left.x, top_left.y + place.font_px * static_cast<float>(i)),
                   note  ? IM_COL32(255, 190, 70, 255)
                   : key ? IM_COL32(170, 200, 230, 255)
                         : IM_COL32(235, 245, 255, 255),
                   lines[i].c_str());
    }
    dl.PopClipRect();
    dl.PopTextureID();

    ImDrawData& d = m.data;
    d.Clear();
    d.Valid = true;
    d.CmdLists = m.lists;
    d.CmdListsCount = 1;
    d.TotalVtxCount = dl.VtxBuffer.Size;
    d.TotalIdxCount = dl.IdxBuffer.Size;
    d.DisplayPos = ImVec2(0.0f, 0.0f);
    d.DisplaySize = ImVec2(w, h);
    d.FramebufferScale = ImVec2(1.0f, 1.0f);
    return &d;
}

}  // namespace riftlab::app::ui
