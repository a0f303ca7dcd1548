#include "app/ui/plot_widget.hpp"

#include <algorithm>
#include <array>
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

double AxisScale::fraction(double v) const {
    if (!log) return (v - lo) / (hi - lo);
    if (!(v > 0.0)) return 0.0;
    return (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
}

AxisScale linearAxis(double lo, double hi, int max_ticks) {
    AxisScale a;
    if (!std::isfinite(lo)) lo = 0.0;
    if (!std::isfinite(hi) || !(hi > lo)) hi = lo + 1.0;
    max_ticks = std::max(2, max_ticks);
    // The smallest 1-2-5 step whose widened range has at most max_ticks ticks; starts below the range / max_ticks.
    const double p = std::pow(10.0, std::floor(std::log10((hi - lo) / max_ticks)) - 1.0);
    double step = p, a_lo = lo, a_hi = hi;
    for (int k = 0; k < 60; ++k) {
        step = std::array<double, 3>{1.0, 2.0, 5.0}[static_cast<std::size_t>(k % 3)] * p * std::pow(10.0, k / 3);
        a_lo = std::floor(lo / step + 1e-9) * step;
        a_hi = std::ceil(hi / step - 1e-9) * step;
        // Across zero two ticks cannot cover the range (0 is a multiple of every step): three then.
        const int most = lo < 0.0 && hi > 0.0 ? std::max(max_ticks, 3) : max_ticks;
        if (std::lround((a_hi - a_lo) / step) + 1 <= most) break;
    }
    a.lo = a_lo;
    a.hi = a_hi > a_lo ? a_hi : a_lo + step;
    const long n = std::lround((a.hi - a.lo) / step);
    for (long i = 0; i <= n; ++i) {
        const double t = a.lo + static_cast<double>(i) * step;
        a.ticks.push_back(std::abs(t) < 1e-9 * step ? 0.0 : t);
    }
    return a;
}

AxisScale logAxis(double lo, double hi, int max_decades) {
    AxisScale a;
    a.log = true;
    if (!std::isfinite(hi) || !(hi > 0.0)) hi = 1.0;
    if (!std::isfinite(lo) || !(lo > 0.0) || !(lo < hi)) lo = hi / 10.0;
    double d_lo = std::floor(std::log10(lo) + 1e-9), d_hi = std::ceil(std::log10(hi) - 1e-9);
    if (d_hi <= d_lo) d_hi = d_lo + 1.0;
    d_lo = std::max(d_lo, d_hi - std::max(1, max_decades));
    a.lo = std::pow(10.0, d_lo);
    a.hi = std::pow(10.0, d_hi);
    for (double d = d_lo; d <= d_hi + 0.5; d += 1.0) {
        const double t = std::pow(10.0, d);
        a.ticks.push_back(t);
        if (d_hi - d_lo < 1.5 && d < d_hi - 0.5) {
            a.ticks.push_back(2.0 * t);
            a.ticks.push_back(5.0 * t);
        }
    }
    return a;
}

std::string formatTick(double v, const std::string& unit) {
    char text[64];
    if (std::abs(v) < 1e-12) v = 0.0;  // no "-0"
    if (std::abs(v) >= 1000.0 && std::abs(v) < 1e6) {
        std::snprintf(text, sizeof text, "%.0f", v);
    } else {
        std::snprintf(text, sizeof text, "%.3g", v);
    }
    return unit.empty() ? std::string(text) : std::string(text) + " " + unit;
}

void drawPlot(const char* id, const std::vector<PlotLine>& lines, const PlotAxis& axis, float height_px) {
    ImGui::PushID(id);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const float w = ImGui::GetContentRegionAvail().x;
    // The y range: the data's (0 included when linear) and the references', unless given.
    double lo = 0.0, hi = 0.0, min_pos = std::numeric_limits<double>::quiet_NaN();
    bool any = false;
    double window_s = 0.0;
    for (const PlotLine& l : lines) {
        if (l.series == nullptr) continue;
        window_s = std::max(window_s, l.series->windowS());
        if (l.series->size() == 0) continue;
        const SeriesStats st = l.series->stats();
        lo = any ? std::min(lo, st.min) : std::min(0.0, st.min);
        hi = any ? std::max(hi, st.max) : st.max;
        const double r = l.series->maxReference();
        if (std::isfinite(r)) hi = std::max(hi, r);
        const double mp = l.series->minPositive();
        if (mp > 0.0 && !(mp >= min_pos)) min_pos = mp;
        any = true;
    }
    if (std::isfinite(axis.reference)) hi = std::max(hi, axis.reference);
    if (std::isfinite(axis.lo)) lo = axis.lo;
    if (std::isfinite(axis.hi)) hi = axis.hi;
    const float line_h = ImGui::GetTextLineHeight();
    const AxisScale scale =
        axis.log_scale ? logAxis(std::isfinite(axis.lo) ? axis.lo : min_pos, hi, 3)
                       : linearAxis(lo, hi > lo ? hi : lo + 1.0, std::max(2, static_cast<int>(height_px / 16.0f)));
    float axis_w = ImGui::CalcTextSize("0.05 deg").x + 6.0f;  // the widest tick label, at least this (aligned plots)
    for (double t : scale.ticks)
        axis_w = std::max(axis_w, ImGui::CalcTextSize(formatTick(t, axis.unit).c_str()).x + 6.0f);
    const ImVec2 a(origin.x + axis_w, origin.y), b(origin.x + w, origin.y + height_px);
    ImGui::Dummy(ImVec2(w, height_px));
    dl->AddRectFilled(a, b, ImGui::GetColorU32(ImGuiCol_FrameBg));
    // A little room above the top tick inside the frame; the data never reach the frame's edge unseen.
    const float top = a.y + 0.25f * line_h;
    const auto yOf = [&](double v) {
        const double f = std::clamp(scale.fraction(v), -0.05, 1.05);
        return static_cast<float>(b.y - f * (b.y - top));
    };
    // Grid lines at every tick; labels from the top down, each at least a text line below the last one drawn (the
    // top one always: the axis's extent is read there).
    float last_label_y = -1e9f;
    for (std::size_t k = scale.ticks.size(); k-- > 0;) {
        const double t = scale.ticks[k];
        const float y = yOf(t);
        dl->AddLine(ImVec2(a.x, y), ImVec2(b.x, y), IM_COL32(255, 255, 255, 28));
        if (y - last_label_y < line_h) continue;
        const std::string label = formatTick(t, axis.unit);
        const ImVec2 ts = ImGui::CalcTextSize(label.c_str());
        dl->AddText(ImVec2(a.x - ts.x - 4.0f, std::clamp(y - 0.5f * ts.y, a.y, b.y - ts.y)),
                    ImGui::GetColorU32(ImGuiCol_Text), label.c_str());
        last_label_y = y;
    }
    dl->PushClipRect(a, b, true);
    const std::size_t n = static_cast<std::size_t>(std::max(2.0f, (b.x - a.x) / 2.0f));
    const auto xOf = [&](std::size_t i, std::size_t count) {
        return a.x + (b.x - a.x) * static_cast<float>(i) / static_cast<float>(std::max<std::size_t>(1, count - 1));
    };
    for (const PlotLine& l : lines) {
        if (l.series == nullptr) continue;
        // The reference (a bound) as it was at each sample, red, under the line.
        const std::vector<float> r = l.series->resampledReference(n);
        std::vector<ImVec2> pts;
        for (std::size_t i = 0; i <= r.size(); ++i) {
            if (i < r.size() && std::isfinite(r[i])) {
                pts.emplace_back(xOf(i, r.size()), yOf(r[i]));
                continue;
            }
            if (pts.size() >= 2) {
                dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), IM_COL32(230, 80, 60, 255), 0, 1.5f);
            }
            pts.clear();
        }
        const std::vector<float> v = l.series->resampled(n);
        pts.clear();
        for (std::size_t i = 0; i < v.size(); ++i) pts.emplace_back(xOf(i, v.size()), yOf(v[i]));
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
    if (axis.time_labels && window_s > 0.0) {  // s before the newest point, under the plot
        const AxisScale t = linearAxis(-window_s, 0.0, std::max(2, static_cast<int>((b.x - a.x) / 48.0f)));
        for (double tick : t.ticks) {
            if (tick < -window_s - 1e-9) continue;
            const float x = a.x + static_cast<float>((tick + window_s) / window_s) * (b.x - a.x);
            dl->AddLine(ImVec2(x, b.y), ImVec2(x, b.y + 3.0f), ImGui::GetColorU32(ImGuiCol_Text));
            const std::string label = formatTick(tick, "s");
            const ImVec2 ts = ImGui::CalcTextSize(label.c_str());
            dl->AddText(ImVec2(std::clamp(x - 0.5f * ts.x, a.x, b.x - ts.x), b.y + 3.0f),
                        ImGui::GetColorU32(ImGuiCol_Text), label.c_str());
        }
        ImGui::Dummy(ImVec2(w, line_h + 3.0f));
    }
    // Legend: one entry per named line, wrapped onto lines as needed.
    char text[160];
    bool first = true;
    for (const PlotLine& l : lines) {
        if (l.legend.empty() && !std::isfinite(l.mean)) continue;
        if (l.legend.empty()) {
            std::snprintf(text, sizeof text, "mean %s", formatTick(l.mean, axis.unit).c_str());
        } else if (std::isfinite(l.mean)) {
            std::snprintf(text, sizeof text, "%s  mean %s", l.legend.c_str(), formatTick(l.mean, axis.unit).c_str());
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
