#include "app/ui/plot_widget.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace riftlab::app::ui {

std::vector<double> niceTicks(double lo, double hi, int max_ticks) {
    std::vector<double> ticks;
    if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || max_ticks < 1) return ticks;
    const double raw = (hi - lo) / max_ticks;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    double step = p;
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
        step = m * p;
        if (step >= raw) break;
    }
    for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
        ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
    }
    return ticks;
}

namespace {

void tickLabel(char* out, std::size_t n, double v, const std::string& unit) {
    std::snprintf(out, n, "%.3g%s%s", v, unit.empty() ? "" : " ", unit.c_str());
}

}  // namespace

void drawPlot(const char* id, const std::vector<PlotLine>& lines, const PlotAxis& axis, float height_px) {
    ImGui::PushID(id);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const float w = ImGui::GetContentRegionAvail().x;
    // The y range: the data's (0 included) unless given, a little headroom.
    double lo = 0.0, hi = 0.0;
    bool any = false;
    for (const PlotLine& l : lines) {
        if (l.series == nullptr || l.series->size() == 0) continue;
        const SeriesStats st = l.series->stats();
        lo = any ? std::min(lo, st.min) : std::min(0.0, st.min);
        hi = any ? std::max(hi, st.max) : st.max;
        any = true;
    }
    if (std::isfinite(axis.reference)) hi = std::max(hi, 1.25 * axis.reference);
    if (std::isfinite(axis.lo)) lo = axis.lo;
    if (std::isfinite(axis.hi)) hi = axis.hi;
    hi = hi > lo ? lo + (hi - lo) * 1.08 : lo + 1.0;
    const std::vector<double> ticks = niceTicks(lo, hi, std::max(2, static_cast<int>(height_px / 28.0f)));
    char text[96];
    float axis_w = ImGui::CalcTextSize("0.05 deg").x + 6.0f;  // the widest tick label, at least this (aligned plots)
    for (double t : ticks) {
        tickLabel(text, sizeof text, t, axis.unit);
        axis_w = std::max(axis_w, ImGui::CalcTextSize(text).x + 6.0f);
    }
    const ImVec2 a(origin.x + axis_w, origin.y), b(origin.x + w, origin.y + height_px);
    ImGui::Dummy(ImVec2(w, height_px));
    dl->AddRectFilled(a, b, ImGui::GetColorU32(ImGuiCol_FrameBg));
    const auto yOf = [&](double v) { return static_cast<float>(b.y - (v - lo) / (hi - lo) * (b.y - a.y)); };
    for (double t : ticks) {
        const float y = yOf(t);
        dl->AddLine(ImVec2(a.x, y), ImVec2(b.x, y), IM_COL32(255, 255, 255, 28));
        tickLabel(text, sizeof text, t, axis.unit);
        const ImVec2 ts = ImGui::CalcTextSize(text);
        dl->AddText(ImVec2(a.x - ts.x - 4.0f, y - 0.5f * ts.y), ImGui::GetColorU32(ImGuiCol_Text), text);
    }
    dl->PushClipRect(a, b, true);
    for (const PlotLine& l : lines) {
        if (l.series == nullptr) continue;
        const std::vector<float> v = l.series->resampled(static_cast<std::size_t>(std::max(2.0f, (b.x - a.x) / 2.0f)));
        std::vector<ImVec2> pts;
        for (std::size_t i = 0; i < v.size(); ++i) {
            const float x =
                a.x + (b.x - a.x) * static_cast<float>(i) / static_cast<float>(std::max<std::size_t>(1, v.size() - 1));
            pts.emplace_back(x, yOf(v[i]));
        }
        if (pts.size() >= 2) dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), l.color, 0, l.thickness);
        if (std::isfinite(l.mean)) {  // dashed
            const float y = yOf(l.mean);
            for (float x = a.x; x < b.x; x += 12.0f)
                dl->AddLine(ImVec2(x, y), ImVec2(std::min(x + 7.0f, b.x), y), l.color, 1.0f);
        }
    }
    if (std::isfinite(axis.reference)) {
        const float y = yOf(axis.reference);
        dl->AddLine(ImVec2(a.x, y), ImVec2(b.x, y), IM_COL32(230, 80, 60, 255), 1.5f);
    }
    dl->PopClipRect();
    dl->AddText(ImVec2(a.x + 4.0f, a.y + 2.0f), ImGui::GetColorU32(ImGuiCol_Text), axis.title.c_str());
    // Legend: one entry per named line, wrapped onto lines as needed.
    bool first = true;
    for (const PlotLine& l : lines) {
        if (l.legend.empty() && !std::isfinite(l.mean)) continue;
        if (l.legend.empty()) {
            std::snprintf(text, sizeof text, "mean %.3g %s", l.mean, axis.unit.c_str());
        } else if (std::isfinite(l.mean)) {
            std::snprintf(text, sizeof text, "%s  mean %.3g %s", l.legend.c_str(), l.mean, axis.unit.c_str());
        } else {
            std::snprintf(text, sizeof text, "%s", l.legend.c_str());
        }
        const float entry_w = ImGui::CalcTextSize(text).x + 22.0f;
        if (!first && ImGui::GetItemRectMax().x + entry_w < origin.x + w) ImGui::SameLine();
        if (first) ImGui::SetCursorScreenPos(ImVec2(a.x, ImGui::GetCursorScreenPos().y));
        first = false;
        const ImVec2 p = ImGui::GetCursorScreenPos();
        const float ty = p.y + 0.5f * ImGui::GetTextLineHeight();
        dl->AddLine(ImVec2(p.x, ty), ImVec2(p.x + 14.0f, ty), l.color, 3.0f);
        ImGui::SetCursorScreenPos(ImVec2(p.x + 18.0f, p.y));
        ImGui::TextUnformatted(text);
    }
    ImGui::PopID();
}

}  // namespace riftlab::app::ui
