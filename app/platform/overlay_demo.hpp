// A small fixed ImGui window drawn over a frame: what `riftlab render --ui` shows and what the UI golden test
// checks (the real tuning panels come from app/ui). Deterministic: fixed position, size and contents.
#pragma once

#include <string>

namespace riftlab::app::platform {

// Between ImGui::NewFrame() and ImGui::Render(): a window titled "riftlab" with the given lines and a slider.
void drawOverlayDemo(const std::string& line1, const std::string& line2);

}  // namespace riftlab::app::platform
