#include "app/ui/toasts.hpp"

#include <imgui.h>

#include <algorithm>
#include <cstdio>

namespace riftlab::app::ui {

void Toasts::push(std::string text, ToastKind kind, double now_s) {
    if (text.empty()) return;
    const double life = kind == ToastKind::kError ? timing_.error_s : timing_.info_s;
    for (auto it = toasts_.begin(); it != toasts_.end(); ++it) {
        if (it->text == text && it->kind == kind) {  // a repeat: one toast, counted, moved to the top, life renewed
            Toast t = *it;
            toasts_.erase(it);
            t.start_s = now_s;
            t.life_s = life;
            ++t.repeats;
            toasts_.push_front(std::move(t));
            return;
        }
    }
    toasts_.push_front(Toast{std::move(text), kind, now_s, life, 1});
    while (toasts_.size() > std::max<std::size_t>(1, timing_.max_shown)) toasts_.pop_back();
}

void Toasts::expire(double now_s) {
    toasts_.erase(
        std::remove_if(toasts_.begin(), toasts_.end(), [&](const Toast& t) { return now_s - t.start_s >= t.life_s; }),
        toasts_.end());
}

double Toasts::alpha(const Toast& t, double now_s) const {
    const double left = t.start_s + t.life_s - now_s;
    if (left <= 0.0) return 0.0;
    const double fade = std::min(timing_.fade_s, t.life_s);
    return fade > 0.0 ? std::clamp(left / fade, 0.0, 1.0) : 1.0;
}

void Toasts::draw(double now_s, float display_w_px) {
    expire(now_s);
    if (toasts_.empty()) return;
    const float w = std::min(560.0f, display_w_px - 16.0f);
    ImGui::SetNextWindowPos(ImVec2(0.5f * display_w_px, 8.0f), ImGuiCond_Always, ImVec2(0.5f, 0.0f));
    ImGui::SetNextWindowSizeConstraints(ImVec2(w, 0.0f), ImVec2(w, 1e4f));
    ImGui::SetNextWindowBgAlpha(0.0f);
    const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                                   ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoMove;
    if (ImGui::Begin("##riftlab_toasts", nullptr, flags)) {
        ImDrawList* dl = ImGui::GetWindowDrawList();
        for (const Toast& t : toasts_) {
            const float a = static_cast<float>(alpha(t, now_s));
            const bool err = t.kind == ToastKind::kError;
            char prefix[32] = "";
            if (t.repeats > 1) std::snprintf(prefix, sizeof prefix, "(x%d) ", t.repeats);
            const std::string text = std::string(err ? "error: " : "") + prefix + t.text;
            const ImVec2 p = ImGui::GetCursorScreenPos();
            const float wrap = w - 24.0f;
            const ImVec2 size = ImGui::CalcTextSize(text.c_str(), nullptr, false, wrap);
            const ImU32 bg = err ? IM_COL32(150, 30, 30, static_cast<int>(235 * a))
                                 : IM_COL32(30, 70, 120, static_cast<int>(225 * a));
            dl->AddRectFilled(p, ImVec2(p.x + w - 8.0f, p.y + size.y + 12.0f), bg, 5.0f);
            ImGui::SetCursorScreenPos(ImVec2(p.x + 8.0f, p.y + 6.0f));
            ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 1.0f, 1.0f, a));
            ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + wrap);
            ImGui::TextUnformatted(text.c_str());
            ImGui::PopTextWrapPos();
            ImGui::PopStyleColor();
            ImGui::SetCursorScreenPos(ImVec2(p.x, p.y + size.y + 16.0f));
        }
        ImGui::Dummy(ImVec2(w - 8.0f, 0.0f));
    }
    ImGui::End();
}

}  // namespace riftlab::app::ui
