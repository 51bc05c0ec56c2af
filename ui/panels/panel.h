#pragma once

// What every panel of the fixed layout shares: how a panel window is opened
// and how it publishes named screen points for UI scripts.

#include <string>

#include "imgui.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

inline constexpr ImGuiWindowFlags kPanelFlags =
    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
    ImGuiWindowFlags_NoBringToFrontOnFocus;

// Opens a panel window at a fixed place; always call ImGui::End() after it.
inline void BeginPanel(const char* name, ImVec2 pos, ImVec2 size, ImGuiWindowFlags extra = 0) {
  ImGui::SetNextWindowPos(pos);
  ImGui::SetNextWindowSize(size);
  ImGui::Begin(name, nullptr, kPanelFlags | extra);
}

// Publishes the centre of the last ImGui item under `name`, so a UI script
// can `click @name` it (see ui/script/ui_script.h).
inline void PublishItemAnchor(EditorState& s, const std::string& name) {
  ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  s.anchors[name] = glm::vec2(0.5f * (lo.x + hi.x), 0.5f * (lo.y + hi.y));
}
inline void PublishAnchor(EditorState& s, const std::string& name, ImVec2 p) {
  s.anchors[name] = glm::vec2(p.x, p.y);
}

}  // namespace kinevo::ui
