#include "ui/panels/secondary_panel.h"

#include <string>

#include "core/secondary/secondary_commands.h"
#include "imgui.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {

namespace sec = core::secondary;

namespace {

// Runs a Make* result: its command, or its error in the log.
void Run(EditorState& s, core::Expected<std::unique_ptr<core::Command>> made) {
  if (!made.ok()) {
    s.LogError(made.message());
    return;
  }
  s.Execute(std::move(made).value());
}

}  // namespace

void SecondaryPanel::Draw(EditorState& s) {
  if (!s.secondary_open) {
    pending_.reset();
    return;
  }
  ImGui::SetNextWindowSize(ImVec2(430, 470), ImGuiCond_FirstUseEver);
  // Top right, clear of the character in the viewport's middle.
  const ImGuiViewport* view = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(view->WorkPos.x + view->WorkSize.x - 440, view->WorkPos.y + 30),
                          ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Secondary Motion", &s.secondary_open)) {
    ImGui::End();
    return;
  }
  auto stored = sec::ProjectSecondary(s.project, s.project.name);
  if (!stored.ok()) {
    ImGui::TextWrapped("%s", stored.message().c_str());
    ImGui::End();
    return;
  }
  sec::SecondaryDoc doc = pending_ ? *pending_ : *stored;
  bool changed = false, released = false;
  auto track = [&](bool edited) {
    changed |= edited;
    released |= ImGui::IsItemDeactivatedAfterEdit();
  };

  ImGui::TextDisabled("Spring chains");
  ImGui::SameLine();
  // View state, not project data: no undo step.
  ImGui::Checkbox("Live", &s.springs_live);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Simulate the chains while playing, as Bake will (until they are baked)");
  if (doc.chains.empty()) ImGui::TextWrapped("None yet: select a joint and add a spring tail.");
  int remove = -1;
  for (size_t i = 0; i < doc.chains.size(); ++i) {
    sec::SpringChain& c = doc.chains[i];
    const std::string id = std::to_string(i);
    ImGui::PushID(static_cast<int>(i));
    ImGui::Separator();
    ImGui::Text("%s  (%s, %zu links from %s)", c.name.c_str(), c.character.c_str(),
                c.joints.size() - 1, c.joints.front().c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("Remove")) remove = static_cast<int>(i);
    PublishItemAnchor(s, "secondary.remove:" + id);
    ImGui::SetNextItemWidth(180);
    track(ImGui::DragFloat("stiffness (N/m)", &c.stiffness, 0.2f, 0.0f, 200.0f, "%.1f",
                           ImGuiSliderFlags_AlwaysClamp));
    PublishItemAnchor(s, "secondary.stiffness:" + id);
    ImGui::SetNextItemWidth(180);
    track(ImGui::DragFloat("damping (N s/m)", &c.damping, 0.01f, 0.0f, 10.0f, "%.2f",
                           ImGuiSliderFlags_AlwaysClamp));
    PublishItemAnchor(s, "secondary.damping:" + id);
    ImGui::SetNextItemWidth(180);
    track(ImGui::DragFloat("gravity (m/s2)", &c.gravity, 0.05f, 0.0f, 30.0f, "%.2f",
                           ImGuiSliderFlags_AlwaysClamp));
    ImGui::SetNextItemWidth(180);
    track(ImGui::DragFloat("mass (kg/link)", &c.mass, 0.005f, 0.01f, 5.0f, "%.3f",
                           ImGuiSliderFlags_AlwaysClamp));
    ImGui::PopID();
  }
  if (changed) pending_ = doc;
  if (released && pending_) {
    auto made = sec::MakeSetSecondary(*pending_, "Edit spring chain");
    pending_.reset();
    Run(s, std::move(made));
  }
  if (remove >= 0) {
    sec::SecondaryDoc next = *stored;
    next.chains.erase(next.chains.begin() + remove);
    Run(s, sec::MakeSetSecondary(next, "Remove spring chain"));
  }

  ImGui::Separator();
  ImGui::TextDisabled("Add a spring tail");
  const bool has_joint =
      s.selection.character >= 0 && s.selection.joint >= 0 &&
      s.selection.character < static_cast<int>(s.project.scene.characters.size());
  ImGui::SetNextItemWidth(120);
  ImGui::SliderInt("links", &links_, 1, 20);
  PublishItemAnchor(s, "secondary.links");
  ImGui::SetNextItemWidth(120);
  ImGui::DragFloat("length (m)", &length_, 0.01f, 0.05f, 3.0f, "%.2f",
                   ImGuiSliderFlags_AlwaysClamp);
  PublishItemAnchor(s, "secondary.length");
  ImGui::BeginDisabled(!has_joint);
  const std::string parent =
      has_joint
          ? s.project.scene.characters[s.selection.character].skeleton.joint(s.selection.joint).name
          : std::string();
  if (ImGui::Button(has_joint ? ("Add spring tail under " + parent).c_str()
                              : "Add spring tail (select a joint)")) {
    sec::SpringTail tail;
    tail.character = s.selection.character;
    tail.parent = parent;
    tail.links = links_;
    tail.length = length_;
    Run(s, sec::MakeAddSpringTail(s.project, tail));
  }
  PublishItemAnchor(s, "secondary.add");
  ImGui::EndDisabled();

  ImGui::Separator();
  const bool has_clip =
      s.current_clip >= 0 && s.current_clip < static_cast<int>(s.project.clips.size());
  ImGui::TextDisabled("Bake (into the current clip)");
  if (!has_clip) ImGui::TextWrapped("Pick a clip to bake into.");
  ImGui::BeginDisabled(!has_clip || doc.chains.empty());
  if (ImGui::Button("Bake spring chains")) Run(s, sec::MakeBakeChains(s.project, s.current_clip));
  PublishItemAnchor(s, "secondary.bake");
  ImGui::EndDisabled();
  ImGui::BeginDisabled(!has_clip);
  ImGui::SameLine();
  if (ImGui::Button("Ragdoll from here"))
    Run(s, sec::MakeRagdoll(s.project, s.current_clip, s.time));
  PublishItemAnchor(s, "secondary.ragdoll");
  ImGui::EndDisabled();
  ImGui::TextWrapped(
      "Ragdoll: the character goes limp at the playhead and falls for %.1f s (friction %.2f); "
      "keys before the playhead stay.",
      doc.ragdoll.duration, doc.ragdoll.friction);
  ImGui::End();
}

}  // namespace kinevo::ui
