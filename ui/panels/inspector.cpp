#include "ui/panels/inspector.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "core/math/euler.h"
#include "core/project/project_io.h"
#include "ui/gizmo.h"
#include "ui/learn/classifier_training.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {
namespace {

std::vector<int> JointDofs(const core::Joint& j) {
  std::vector<int> dofs;
  for (int d : j.translation_dof) {
    if (d >= 0) dofs.push_back(d);
  }
  for (int d : j.rotation_dof) {
    if (d >= 0) dofs.push_back(d);
  }
  return dofs;
}

}  // namespace

void KeyChain(EditorState& s, int character, int effector) {
  if (character < 0 || character >= static_cast<int>(s.project.scene.characters.size())) return;
  const core::Skeleton& sk = s.project.scene.characters[character].skeleton;
  const int clip = s.KeyClip();
  if (clip < 0) return;
  s.EvaluatePoses();
  const std::vector<int> chain = EffectorChain(sk, effector);
  std::vector<int> dofs;
  for (int j : chain) {
    for (int d : JointDofs(sk.joint(j))) dofs.push_back(d);
  }
  std::vector<std::unique_ptr<core::Command>> commands;
  for (int d : dofs) {
    core::Key key = core::MakeKey(s.SnapTime(s.time), s.poses[character][d]);
    commands.push_back(core::InsertKeyCommand(clip, sk.dof(d).name, core::ChannelKind::kDof, key));
  }
  if (commands.empty()) return;
  if (!s.Execute(core::MacroCommand("Insert keys on the " + sk.joint(effector).name + " chain",
                                    std::move(commands)))) {
    return;
  }
  for (int d : dofs) s.overrides.erase({character, d});
}

void Inspector::DrawNodeTransform(EditorState& s, int node) {
  const core::Node& n = s.project.scene.nodes[node];
  glm::vec3 position = n.position, scale = n.scale;
  // Show the rotation as XYZ Euler degrees; keep the triple being edited so
  // that an equivalent quaternion does not flip the fields mid-drag.
  const glm::quat shown =
      core::EulerToQuat(core::RotationOrder::kXYZ, glm::radians(euler_degrees_));
  if (euler_node_ != node || std::abs(glm::dot(shown, n.rotation)) < 1.0f - 1e-6f) {
    euler_degrees_ = glm::degrees(
        core::QuatToEulerNear(core::RotationOrder::kXYZ, n.rotation, glm::radians(euler_degrees_)));
    euler_node_ = node;
  }
  glm::vec3 euler = euler_degrees_;
  bool changed = false, active = false;
  ImGui::PushID(node);
  ImGui::SetNextItemWidth(-80.0f);
  changed |= ImGui::DragFloat3("Position", &position.x, 0.01f, 0.0f, 0.0f, "%.3f m");
  active |= ImGui::IsItemActive();
  PublishItemAnchor(s, "inspector.node.position");
  ImGui::SetNextItemWidth(-80.0f);
  changed |= ImGui::DragFloat3("Rotation", &euler.x, 0.5f, 0.0f, 0.0f, "%.1f°");
  active |= ImGui::IsItemActive();
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Euler angles about X, Y, Z (applied in that order)");
  ImGui::SetNextItemWidth(-80.0f);
  changed |= ImGui::DragFloat3("Scale", &scale.x, 0.01f, 0.01f, 100.0f, "%.3f");
  active |= ImGui::IsItemActive();
  ImGui::PopID();
  if (changed) {
    scale = glm::max(scale, glm::vec3(0.01f));
    euler_degrees_ = euler;
    const glm::quat rotation =
        glm::normalize(core::EulerToQuat(core::RotationOrder::kXYZ, glm::radians(euler)));
    s.Execute(core::SetNodeTransformCommand(node, position, rotation, scale), drag_has_command_);
    drag_has_command_ = true;
  }
  if (!active) drag_has_command_ = false;
}

// The clip's label (its motion class for the classifier, Learn panel): a
// text field, and a menu of the labels the project uses. Typing is one undo
// step (SetClipLabelCommand merges); picking from the menu is one more.
void Inspector::DrawClipLabel(EditorState& s) {
  const core::Clip* clip = s.CurrentClip();
  if (clip == nullptr) return;
  if (label_clip_ != s.current_clip || (!label_active_ && clip->label != label_buffer_)) {
    std::snprintf(label_buffer_, sizeof(label_buffer_), "%s", clip->label.c_str());
    label_clip_ = s.current_clip;
  }
  ImGui::SetNextItemWidth(120);
  const bool edited =
      ImGui::InputTextWithHint("##label", "unlabelled", label_buffer_, sizeof(label_buffer_));
  PublishItemAnchor(s, "inspector.clip.label");
  const bool active = ImGui::IsItemActive();
  if (edited && clip->label != label_buffer_) {
    // The first change of this activation is a new step, the rest merge.
    s.Execute(core::SetClipLabelCommand(s.current_clip, label_buffer_), label_has_command_);
    label_has_command_ = true;
  }
  label_active_ = active;
  if (!active) label_has_command_ = false;
  ImGui::SameLine(0, 2);
  if (ImGui::ArrowButton("##labels", ImGuiDir_Down)) ImGui::OpenPopup("##label_menu");
  PublishItemAnchor(s, "inspector.clip.label_menu");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Labels the project uses");
  ImGui::SameLine();
  ImGui::TextUnformatted("Label");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(
        "What this motion is (walk, kick, ...): the Learn panel trains the\n"
        "classifier on the labelled clips of a character");
  }
  if (ImGui::BeginPopup("##label_menu")) {
    for (const std::string& label : ProjectLabels(s.project)) {
      if (ImGui::Selectable(label.c_str(), label == clip->label) && label != clip->label) {
        s.Execute(core::SetClipLabelCommand(s.current_clip, label));
      }
      PublishItemAnchor(s, "inspector.clip.label:" + label);
    }
    ImGui::Separator();
    if (ImGui::Selectable("(no label)", clip->label.empty()) && !clip->label.empty()) {
      s.Execute(core::SetClipLabelCommand(s.current_clip, ""));
    }
    PublishItemAnchor(s, "inspector.clip.label:-");
    ImGui::EndPopup();
  }
}

void Inspector::Draw(EditorState& s) {
  const EditorLayout& l = s.layout;
  ImGuiIO& io = ImGui::GetIO();
  BeginPanel("Inspector", {io.DisplaySize.x - l.right_w, l.menu_h},
             {l.right_w, io.DisplaySize.y - l.menu_h - l.timeline_h - l.status_h});
  const core::Scene& scene = s.project.scene;
  const ImVec4 orange(kSelectionColor.r, kSelectionColor.g, kSelectionColor.b, 1.0f);
  if (s.selection.character >= 0) {
    const int c = s.selection.character;
    const core::Character& ch = scene.characters[c];
    const core::Skeleton& sk = ch.skeleton;
    const core::Joint& joint = sk.joint(s.selection.joint);
    ImGui::TextColored(orange, "%s", joint.name.c_str());
    ImGui::SameLine();
    ImGui::TextDisabled(
        "on %s%s", ch.name.c_str(),
        joint.parent >= 0 ? (", child of " + sk.joint(joint.parent).name).c_str() : "");
    ImGui::Separator();
    std::vector<int> dofs = s.SelectedDofs();
    if (dofs.empty()) ImGui::TextDisabled("This joint has no degrees of freedom.");
    if (!dofs.empty() && ImGui::Button("Key all (I)")) s.KeySelectedJoint();
    if (!dofs.empty()) PublishItemAnchor(s, "inspector.key_all");
    if (IsEndEffector(sk, s.selection.joint)) {
      const std::vector<int> chain = EffectorChain(sk, s.selection.joint);
      const std::vector<int> chain_dofs = ChainDofs(sk, chain);
      if (!chain_dofs.empty()) {
        const bool edited = std::any_of(chain_dofs.begin(), chain_dofs.end(), [&](int d) {
          return s.overrides.count({c, d}) > 0;
        });
        if (!dofs.empty()) ImGui::SameLine();
        if (edited) ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.55f, 0.38f, 0.16f, 1.0f));
        const std::string label = "Key chain (" + std::to_string(chain.size()) + " joints)";
        if (ImGui::Button(label.c_str())) KeyChain(s, c, s.selection.joint);
        if (edited) ImGui::PopStyleColor();
        PublishItemAnchor(s, "inspector.key_chain");
        if (ImGui::IsItemHovered()) {
          std::string names;
          for (int j : chain) names += (names.empty() ? "" : " > ") + sk.joint(j).name;
          ImGui::SetTooltip("Insert keys on every DOF of %s\n(what an IK drag of %s moves)",
                            names.c_str(), joint.name.c_str());
        }
      }
    }
    if (joint.rotation_dof[0] >= 0 || joint.rotation_dof[1] >= 0 || joint.rotation_dof[2] >= 0) {
      ImGui::TextDisabled("Euler %s", std::string(core::RotationOrderName(joint.order)).c_str());
    }
    for (int d : dofs) {
      const core::Dof& dof = sk.dof(d);
      ImGui::PushID(d);
      const bool rot = core::IsRotation(dof.kind);
      const bool keyed = s.HasKeyAt(d);
      const bool overridden = s.overrides.count({c, d}) > 0;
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
      float v = s.poses[c][d] * scale;
      ImGui::SetNextItemWidth(-70.0f);
      if (overridden) ImGui::PushStyleColor(ImGuiCol_FrameBg, ImVec4(0.45f, 0.32f, 0.15f, 1.0f));
      if (ImGui::SliderFloat("##v", &v, dof.min * scale, dof.max * scale,
                             rot ? "%.1f°" : "%.3f m")) {
        s.overrides[{c, d}] = dof.Clamp(v / scale);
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
    if (ch.node >= 0 && ImGui::CollapsingHeader("Character placement")) {
      DrawNodeTransform(s, ch.node);
    }
  } else if (s.selected_node >= 0 && s.selected_node < static_cast<int>(scene.nodes.size())) {
    const core::Node& node = scene.nodes[s.selected_node];
    ImGui::TextColored(orange, "%s", node.name.c_str());
    for (const core::Prop& p : scene.props) {
      if (p.node != s.selected_node) continue;
      ImGui::SameLine();
      ImGui::TextDisabled("%s, %.2f x %.2f x %.2f m", core::PropKindName(p.kind).data(), p.size.x,
                          p.size.y, p.size.z);
    }
    ImGui::Separator();
    DrawNodeTransform(s, s.selected_node);
    if (ImGui::SmallButton("Deselect")) s.selected_node = -1;
  } else {
    ImGui::TextDisabled("Select a joint or a prop in the viewport, or a joint in the outliner.");
    if (!scene.props.empty()) {
      ImGui::Spacing();
      ImGui::TextDisabled("Props");
      for (const core::Prop& p : scene.props) {
        if (ImGui::Selectable(p.name.c_str(), s.selected_node == p.node)) s.selected_node = p.node;
        PublishItemAnchor(s, "inspector.prop:" + p.name);
      }
    }
  }
  // The active key's properties, when keys are selected (ui/panels/key_properties.h).
  key_properties_.Draw(s);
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
    DrawClipLabel(s);
    modifiers_.Draw(s);
  }
  ImGui::End();
}

}  // namespace kinevo::ui
