#include "ui/panels/modifier_panel.h"

#include <algorithm>
#include <string>
#include <vector>

#include <imgui.h>

#include "ui/edit/modifier_edits.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {

void ModifierPanel::Draw(EditorState& s) {
  const core::Clip* current = s.CurrentClip();
  if (current == nullptr || s.selection.character < 0) return;
  const core::Clip& clip = *current;
  const core::Skeleton& sk = s.project.scene.characters[s.selection.character].skeleton;
  ImGui::Separator();
  ImGui::TextDisabled("Modifiers");
  if (s.curve_dof < 0 || s.curve_dof >= sk.DofCount()) {
    ImGui::SameLine();
    ImGui::TextDisabled("(pick a curve)");
    return;
  }
  const std::string name = sk.dof(s.curve_dof).name;
  ImGui::SameLine();
  ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.4f, 1.0f), "%s", name.c_str());
  const int channel = clip.FindChannel(name);
  if (channel < 0) {
    ImGui::TextDisabled("Key this curve to add modifiers.");
    return;
  }
  const auto run = [&](ModifierEdit e, bool merge = false) {
    if (e.command) {
      s.Execute(std::move(e.command), merge);
    } else if (!e.error.empty()) {
      s.LogError(e.error);
    }
  };
  ImGui::SetNextItemWidth(90);
  if (ImGui::BeginCombo("##mod_add", "Add...", ImGuiComboFlags_NoArrowButton)) {
    for (int k = 0; k < core::kModifierKindCount; ++k) {
      const std::string name(core::ModifierKindName(k));
      if (ImGui::Selectable(ModifierTitle(core::MakeModifier(k)).c_str())) {
        run(EditModifiers(clip, s.current_clip, channel, ModifierAction::kAdd, 0, k));
      }
      PublishItemAnchor(s, "mod.add:" + name);
    }
    ImGui::EndCombo();
  }
  PublishItemAnchor(s, "mod.add");
  const std::vector<core::Modifier>& stack = clip.channels[channel].modifiers;
  ImGui::SameLine();
  ImGui::BeginDisabled(stack.empty());
  if (ImGui::Button("Bake"))
    run(EditModifiers(clip, s.current_clip, channel, ModifierAction::kBake));
  ImGui::EndDisabled();
  PublishItemAnchor(s, "mod.bake");
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
    ImGui::SetTooltip(
        "Bake the curve that plays to keys at the clip's frame rate\n"
        "(within 1e-4) and remove the modifiers");
  }
  // Edits below act on a copy of the stack: the command replaces it whole.
  const std::vector<core::Modifier> copy = stack;
  for (int i = 0; i < static_cast<int>(copy.size()); ++i) {
    core::Modifier m = copy[i];
    const std::string id = std::to_string(i);
    ImGui::PushID(i);
    bool on = !m.muted;
    if (ImGui::Checkbox("##on", &on)) {
      run(EditModifiers(clip, s.current_clip, channel, ModifierAction::kToggleMute, i));
    }
    PublishItemAnchor(s, "mod.mute:" + id);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip(m.muted ? "Unmute" : "Mute");
    ImGui::SameLine();
    if (m.muted) {
      ImGui::TextDisabled("%d %s", i + 1, ModifierTitle(m).c_str());
    } else {
      ImGui::Text("%d %s", i + 1, ModifierTitle(m).c_str());
    }
    ImGui::SameLine();
    if (ImGui::SmallButton("^")) {
      run(EditModifiers(clip, s.current_clip, channel, ModifierAction::kMoveUp, i));
    }
    PublishItemAnchor(s, "mod.up:" + id);
    ImGui::SameLine();
    if (ImGui::SmallButton("v")) {
      run(EditModifiers(clip, s.current_clip, channel, ModifierAction::kMoveDown, i));
    }
    PublishItemAnchor(s, "mod.down:" + id);
    ImGui::SameLine();
    if (ImGui::SmallButton("x")) {
      run(EditModifiers(clip, s.current_clip, channel, ModifierAction::kRemove, i));
    }
    PublishItemAnchor(s, "mod.remove:" + id);
    // Parameters: a drag is one undo step (it merges until released).
    // The widget being dragged is editing_: a change while the same widget
    // stays active merges into its step; a new widget (or a new drag of the
    // same one, after it was released) starts a step.
    bool changed = false, merge = false;
    const auto track = [&](bool edited, const std::string& item) {
      if (edited) {
        changed = true;
        merge = item == editing_;
        editing_ = item;
      }
      if (ImGui::IsItemDeactivated() && editing_ == item) editing_.clear();
    };
    const auto field = [&](const char* label, float* v, float speed, float lo, float hi,
                           const char* format) {
      ImGui::SetNextItemWidth(110);
      track(ImGui::DragFloat(label, v, speed, lo, hi, format, ImGuiSliderFlags_AlwaysClamp),
            id + label);
      PublishItemAnchor(s, std::string("mod.") + label + ":" + id);
    };
    if (auto* n = std::get_if<core::NoiseModifier>(&m.params)) {
      field("amplitude", &n->amplitude, 0.001f, 0.0f, 10.0f, "%.3f");
      field("scale", &n->scale, 0.005f, 0.01f, 10.0f, "%.2f s");
      field("phase", &n->phase, 0.01f, -100.0f, 100.0f, "%.2f");
      ImGui::SetNextItemWidth(110);
      track(ImGui::DragInt("seed", &n->seed, 0.2f), id + "seed");
    } else if (auto* c = std::get_if<core::CyclesModifier>(&m.params)) {
      static constexpr const char* kModes[] = {"none", "repeat", "repeat + offset", "mirror"};
      for (int side = 0; side < 2; ++side) {
        core::CycleMode& mode = side == 0 ? c->before : c->after;
        int v = static_cast<int>(mode);
        ImGui::SetNextItemWidth(110);
        if (ImGui::Combo(side == 0 ? "before" : "after", &v, kModes, 4)) {
          mode = static_cast<core::CycleMode>(v);
          changed = true;
        }
        PublishItemAnchor(s, std::string("mod.") + (side == 0 ? "before:" : "after:") + id);
      }
    } else if (auto* e = std::get_if<core::EnvelopeModifier>(&m.params)) {
      field("reference", &e->reference, 0.01f, -1000.0f, 1000.0f, "%.2f");
      for (size_t p = 0; p < e->points.size() && p < 4; ++p) {
        ImGui::PushID(static_cast<int>(p));
        ImGui::SetNextItemWidth(52);
        track(ImGui::DragFloat("##t", &e->points[p].time, 0.01f, -1000.0f, 1000.0f, "%.2fs"),
              id + "t" + std::to_string(p));
        ImGui::SameLine();
        ImGui::SetNextItemWidth(52);
        track(ImGui::DragFloat("x##s", &e->points[p].scale, 0.01f, -100.0f, 100.0f, "%.2f"),
              id + "s" + std::to_string(p));
        ImGui::PopID();
      }
    } else if (auto* st = std::get_if<core::SteppedModifier>(&m.params)) {
      field("step", &st->step, 0.05f, 1.0f, 1000.0f, "%.0f frames");
      field("offset", &st->offset, 0.05f, -1000.0f, 1000.0f, "%.0f frames");
    } else if (auto* g = std::get_if<core::GeneratorModifier>(&m.params)) {
      for (size_t k = 0; k < g->coefficients.size(); ++k) {
        const std::string label = "c" + std::to_string(k);
        field(label.c_str(), &g->coefficients[k], 0.01f, -1000.0f, 1000.0f, "%.3f");
      }
      if (ImGui::Checkbox("additive", &g->additive)) changed = true;
    }
    // Times out of order (an envelope point dragged past its neighbour)
    // would be refused: keep the points sorted as the user drags.
    if (auto* e = std::get_if<core::EnvelopeModifier>(&m.params)) {
      for (size_t p = 1; p < e->points.size(); ++p) {
        e->points[p].time = std::max(e->points[p].time, e->points[p - 1].time + 1e-3f);
      }
    }
    if (changed) run(SetModifier(clip, s.current_clip, channel, i, m), merge);
    ImGui::PopID();
    // One change a frame: the stack copy above is stale after a command.
    if (changed || clip.channels[channel].modifiers != copy) break;
  }
}

}  // namespace kinevo::ui
