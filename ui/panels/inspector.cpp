#include "ui/panels/inspector.h"

#include "ui/panels/panel.h"

namespace kinevo::ui {

void Inspector::Draw(EditorState& s) {
  const EditorLayout& l = s.layout;
  ImGuiIO& io = ImGui::GetIO();
  BeginPanel("Inspector", {io.DisplaySize.x - l.right_w, l.menu_h},
             {l.right_w, io.DisplaySize.y - l.menu_h - l.timeline_h - l.status_h});
  if (s.selection.character < 0) {
    ImGui::TextDisabled("Select a joint in the outliner or the viewport.");
  } else {
    const core::Character& ch = s.project.scene.characters[s.selection.character];
    const core::Skeleton& sk = ch.skeleton;
    const core::Joint& joint = sk.joint(s.selection.joint);
    ImGui::TextColored(ImVec4(kSelectionColor.r, kSelectionColor.g, kSelectionColor.b, 1.0f), "%s",
                       joint.name.c_str());
    ImGui::SameLine();
    ImGui::TextDisabled(
        "on %s%s", ch.name.c_str(),
        joint.parent >= 0 ? (", child of " + sk.joint(joint.parent).name).c_str() : "");
    ImGui::Separator();
    std::vector<int> dofs = s.SelectedDofs();
    if (dofs.empty()) ImGui::TextDisabled("This joint has no degrees of freedom.");
    if (!dofs.empty() && ImGui::Button("Key all (I)")) s.KeySelectedJoint();
    for (int d : dofs) {
      const core::Dof& dof = sk.dof(d);
      ImGui::PushID(d);
      const bool rot = core::IsRotation(dof.kind);
      const bool keyed = s.HasKeyAt(d);
      const bool overridden = s.overrides.count({s.selection.character, d}) > 0;
      ImGui::PushStyleColor(ImGuiCol_Button, keyed ? ImVec4(0.85f, 0.7f, 0.2f, 1.0f)
                                                   : ImVec4(0.3f, 0.3f, 0.33f, 1.0f));
      if (ImGui::Button(keyed ? "K" : "k", ImVec2(ImGui::GetFrameHeight(), 0))) s.KeyDof(d);
      ImGui::PopStyleColor();
      PublishItemAnchor(s, "inspector.key:" + dof.name);
      if (ImGui::IsItemActivated()) s.curve_dof = d;
      if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("Insert a key on %s at frame %d", dof.name.c_str(), s.Frame());
      }
      ImGui::SameLine();
      float scale = rot ? kRadToDeg : 1.0f;
      float v = s.poses[s.selection.character][d] * scale;
      ImGui::SetNextItemWidth(-70.0f);
      if (overridden) ImGui::PushStyleColor(ImGuiCol_FrameBg, ImVec4(0.45f, 0.32f, 0.15f, 1.0f));
      if (ImGui::SliderFloat("##v", &v, dof.min * scale, dof.max * scale,
                             rot ? "%.1f°" : "%.3f m")) {
        s.overrides[{s.selection.character, d}] = dof.Clamp(v / scale);
      }
      PublishItemAnchor(s, "inspector.slider:" + dof.name);
      if (ImGui::IsItemActivated()) s.curve_dof = d;
      if (overridden) ImGui::PopStyleColor();
      ImGui::SameLine();
      ImGui::TextUnformatted(core::DofKindSuffix(dof.kind));
      ImGui::PopID();
    }
    if (!s.overrides.empty()) {
      ImGui::TextDisabled("Brown sliders are unkeyed edits: press I to keep them.");
    }
  }
  ImGui::Spacing();
  if (const core::Clip* clip = s.CurrentClip()) {
    ImGui::Separator();
    ImGui::Text("%s  (%s)", clip->name.c_str(), clip->character.c_str());
    float duration = clip->duration, rate = clip->frame_rate;
    bool loop = clip->loop;
    bool commit = false;
    ImGui::SetNextItemWidth(100);
    ImGui::InputFloat("Duration (s)", &duration, 0, 0, "%.2f");
    commit |= ImGui::IsItemDeactivatedAfterEdit();
    ImGui::SetNextItemWidth(100);
    ImGui::InputFloat("Frame rate", &rate, 0, 0, "%.1f");
    commit |= ImGui::IsItemDeactivatedAfterEdit();
    commit |= ImGui::Checkbox("Cycle", &loop);
    ImGui::Text("%zu channels", clip->channels.size());
    if (commit) {
      s.Execute(core::SetClipPropertiesCommand(s.current_clip, clip->name, duration, rate, loop));
    }
  }
  ImGui::End();
}

}  // namespace kinevo::ui
