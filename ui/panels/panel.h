#pragma once

// What every panel of the fixed layout shares: how a panel window is opened
// and how it publishes named screen points for UI scripts.

#include <string>
#include <vector>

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

// A combo over `items` choosing `*value` by text; "" shown as `empty`.
// Anchors: `anchor` on the combo, `anchor:ITEM` on each item while open.
inline bool NameCombo(EditorState& s, const char* label, const std::string& anchor,
                      const std::vector<std::string>& items, std::string* value,
                      const char* empty = "(none)") {
  bool changed = false;
  const std::string shown = value->empty() ? empty : *value;
  if (ImGui::BeginCombo(label, shown.c_str())) {
    for (const std::string& item : items) {
      const std::string text = item.empty() ? empty : item;
      if (ImGui::Selectable(text.c_str(), item == *value)) {
        changed = item != *value;
        *value = item;
      }
      PublishItemAnchor(s, anchor + ":" + (item.empty() ? std::string("none") : item));
    }
    ImGui::EndCombo();
  }
  PublishItemAnchor(s, anchor);
  return changed;
}

}  // namespace kinevo::ui
