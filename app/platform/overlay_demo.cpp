#include "app/platform/overlay_demo.hpp"

#include <imgui.h>

namespace riftlab::app::platform {

void drawOverlayDemo(const std::string& line1, const std::string& line2) {
    ImGui::SetNextWindowPos(ImVec2(16.0f, 16.0f), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(260.0f, 110.0f), ImGuiCond_Always);
    ImGui::Begin("riftlab", nullptr, ImGuiWindowFlags_NoSavedSettings);
    ImGui::TextUnformatted(line1.c_str());
    ImGui::TextUnformatted(line2.c_str());
    static float prediction_ms = 40.0f;
    ImGui::SliderFloat("lookahead ms", &prediction_ms, 0.0f, 100.0f, "%.0f");
    ImGui::End();
}

}  // namespace riftlab::app::platform
