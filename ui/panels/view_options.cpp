#include "ui/panels/view_options.h"

#include <algorithm>

#include "ui/panels/panel.h"

namespace kinevo::ui {
namespace {

// True when the last item finished an edit (a click, a released drag, a
// typed value confirmed).
bool Committed() {
  return ImGui::IsItemDeactivatedAfterEdit();
}

bool Checkbox(EditorState& s, const char* label, bool* value, const char* anchor) {
  const bool changed = ImGui::Checkbox(label, value);
  PublishItemAnchor(s, anchor);
  return changed;
}

bool SliderInt(EditorState& s, const char* label, int* value, int lo, int hi, const char* anchor) {
  ImGui::SliderInt(label, value, lo, hi, "%d", ImGuiSliderFlags_AlwaysClamp);
  PublishItemAnchor(s, anchor);
  return Committed();
}

bool Colour(const char* label, glm::vec3* rgb) {
  ImGui::ColorEdit3(label, &rgb->x, ImGuiColorEditFlags_NoInputs);
  return Committed();
}

}  // namespace

bool ViewOptionsPanel::Draw(EditorState& s) {
  if (!s.view_options_open) return false;
  const EditorLayout& l = s.layout;
  ImGui::SetNextWindowPos(ImVec2(l.view_pos.x + 8, l.view_pos.y + 8), ImGuiCond_Appearing);
  ImGui::SetNextWindowBgAlpha(0.96f);
  bool committed = false;
  if (!ImGui::Begin("View options", &s.view_options_open,
                    ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    return false;
  }
  ImGui::PushItemWidth(130.0f);
  OnionSkinOptions& o = s.preferences.view.onion;
  ImGui::TextUnformatted("Onion skin");
  ImGui::Separator();
  committed |= Checkbox(s, "Show ghosts", &o.enabled, "view.onion.enabled");
  ImGui::SameLine();
  ImGui::TextDisabled("(%s)", s.keymap.Label(Action::kToggleOnionSkin).c_str());
  committed |= SliderInt(s, "Before", &o.before, 0, kMaxGhostsPerSide, "view.onion.before");
  committed |= SliderInt(s, "After", &o.after, 0, kMaxGhostsPerSide, "view.onion.after");
  committed |= Checkbox(s, "At keyed frames", &o.keyed, "view.onion.keyed");
  ImGui::BeginDisabled(o.keyed);
  committed |= SliderInt(s, "Every N frames", &o.step, 1, kMaxGhostStep, "view.onion.step");
  ImGui::EndDisabled();
  committed |= Checkbox(s, "Selected character only", &o.selected_only, "view.onion.selected");
  ImGui::SliderFloat("Opacity", &o.opacity, 0.05f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  PublishItemAnchor(s, "view.onion.opacity");
  committed |= Committed();
  committed |= Colour("Past", &o.past_color);
  ImGui::SameLine();
  committed |= Colour("Future", &o.future_color);

  MotionPathOptions& p = s.preferences.view.paths;
  ImGui::Spacing();
  ImGui::TextUnformatted("Motion paths");
  ImGui::Separator();
  committed |= Checkbox(s, "Show path of the selected joint", &p.enabled, "view.paths.enabled");
  ImGui::SameLine();
  ImGui::TextDisabled("(%s)", s.keymap.Label(Action::kToggleMotionPaths).c_str());
  committed |= Checkbox(s, "Whole range", &p.whole_range, "view.paths.whole_range");
  ImGui::BeginDisabled(p.whole_range);
  committed |= SliderInt(s, "Frames before", &p.before, 0, 120, "view.paths.before");
  committed |= SliderInt(s, "Frames after", &p.after, 0, 120, "view.paths.after");
  ImGui::EndDisabled();
  committed |= Checkbox(s, "Frame ticks and keys", &p.frame_ticks, "view.paths.ticks");
  committed |= Colour("Past##path", &p.past_color);
  ImGui::SameLine();
  committed |= Colour("Future##path", &p.future_color);
  if (p.enabled) {
    if (s.selection.character < 0) {
      ImGui::TextDisabled("Select a joint to see its path");
    } else {
      const auto& sk = s.project.scene.characters[s.selection.character].skeleton;
      ImGui::TextDisabled("%s: %d frames", sk.joint(s.selection.joint).name.c_str(),
                          static_cast<int>(s.motion_paths.points().size()));
    }
  }
  ImGui::PopItemWidth();
  if (ImGui::Button("Close")) s.view_options_open = false;
  PublishItemAnchor(s, "view.close");
  ImGui::End();
  return committed;
}

}  // namespace kinevo::ui
