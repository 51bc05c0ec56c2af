#include "ui/panels/crowd_panel.h"

#include <algorithm>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "core/command/command.h"
#include "imgui.h"
#include "ui/crowd/crowd_player.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {
namespace {

void Store(EditorState& s, const core::crowd::CrowdSpec& spec, const std::string& label) {
  s.Execute(core::SetExtensionCommand(core::crowd::kExtensionName,
                                      core::crowd::WriteCrowdSpec(spec), label));
}

}  // namespace

void CrowdPanel::Draw(EditorState& s, float dt) {
  CrowdPlayer& crowd = s.crowd();
  crowd.Sync(s.project);
  crowd.Advance(dt);
  if (!s.crowd_open) return;
  // First shown at the viewport's top right, over the scene, not the outliner.
  const EditorLayout& l = s.layout;
  ImGui::SetNextWindowPos(
      ImVec2(l.view_pos.x + std::max(l.view_size.x - 370.0f, 0.0f), l.view_pos.y + 40.0f),
      ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(360, 300), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Crowd", &s.crowd_open)) {
    ImGui::End();
    return;
  }
  if (!crowd.has_crowd() && crowd.error().empty()) {
    ImGui::TextWrapped(
        "No crowd: the project has no \"crowd\" document. Make one: agents of the first "
        "character with a walk, on a path (docs/DIRECTING.md, Crowds).");
    if (ImGui::Button("Make crowd")) {
      if (auto spec = DefaultCrowdSpec(s.project)) {
        Store(s, *spec, "Crowd: make " + std::to_string(spec->count) + " agents");
        // Frame the spawn and the first stretch of the path from higher up,
        // so the crowd reads as a crowd and not as the nearest few.
        OrbitCamera base = s.camera;
        base.pitch = 0.42f;
        const glm::vec2 lo = spec->spawn_centre - 0.5f * spec->spawn_size;
        const glm::vec2 hi = spec->spawn_centre + 0.5f * spec->spawn_size;
        const float aspect = s.layout.view_size.x / std::max(s.layout.view_size.y, 1.0f);
        s.camera = FrameBounds(glm::vec3(lo.x - 1.0f, 0.0f, lo.y),
                               glm::vec3(hi.x + 1.0f, 1.8f, hi.y + 4.0f), aspect, base, 0.02f);
      } else {
        s.LogError("Crowd: no character has a clip named or labelled \"walk\"");
      }
    }
    PublishItemAnchor(s, "crowd.make");
    ImGui::End();
    return;
  }
  if (!crowd.error().empty()) {
    ImGui::TextColored(ImVec4(1.0f, 0.55f, 0.5f, 1.0f), "%s", crowd.error().c_str());
  }
  if (crowd.has_crowd()) {
    if (ImGui::Button(crowd.playing() ? "Pause" : "Play")) crowd.SetPlaying(!crowd.playing());
    PublishItemAnchor(s, "crowd.play");
    ImGui::SameLine();
    if (ImGui::Button("Reset")) crowd.Reset();
    PublishItemAnchor(s, "crowd.reset");
  }
  ImGui::SameLine();
  if (ImGui::Button("Remove")) {
    s.Execute(
        core::SetExtensionCommand(core::crowd::kExtensionName, std::nullopt, "Crowd: remove"));
    ImGui::End();
    return;
  }
  PublishItemAnchor(s, "crowd.remove");
  if (!crowd.spec()) {
    ImGui::End();
    return;
  }
  core::crowd::CrowdSpec spec = *crowd.spec();
  ImGui::Separator();
  ImGui::Text("%s playing '%s'", spec.character.c_str(), spec.clip.c_str());
  // The count and weights change the document when a drag ends, so a drag
  // is one undo step, not one per frame.
  if (!editing_count_) count_ = spec.count;
  ImGui::SliderInt("agents", &count_, 1, core::crowd::kMaxAgents, "%d",
                   ImGuiSliderFlags_Logarithmic);
  PublishItemAnchor(s, "crowd.count");
  editing_count_ = ImGui::IsItemActive();
  if (ImGui::IsItemDeactivatedAfterEdit() && count_ != spec.count) {
    spec.count = count_;
    Store(s, spec, "Crowd: " + std::to_string(count_) + " agents");
  }
  spec = *crowd.spec();
  float* values[5] = {&spec.weights.separation, &spec.weights.alignment, &spec.weights.cohesion,
                      &spec.weights.goal, &spec.weights.obstacles};
  const char* names[5] = {"separation", "alignment", "cohesion", "goal / path", "obstacles"};
  for (int k = 0; k < 5; ++k) {
    if (active_weight_ != k) weight_edit_[k] = *values[k];
    ImGui::SliderFloat(names[k], &weight_edit_[k], 0.0f, 5.0f, "%.2f");
    if (ImGui::IsItemActive()) {
      active_weight_ = k;
    } else if (active_weight_ == k) {
      active_weight_ = -1;
    }
    if (ImGui::IsItemDeactivatedAfterEdit() && weight_edit_[k] != *values[k]) {
      *values[k] = weight_edit_[k];
      Store(s, spec, std::string("Crowd: ") + names[k] + " weight");
      break;  // the document changed: read it again next frame
    }
  }
  ImGui::Separator();
  // The agents nearest the camera's target become ordinary characters with
  // their walk solved along their first 10 s (one undo step).
  if (ImGui::Button("Bake nearest 8 to characters") && crowd.flock() != nullptr) {
    const core::crowd::AgentState& a = crowd.flock()->state();
    const glm::vec2 focus(s.camera.target.x, s.camera.target.z);
    std::vector<int> nearest(static_cast<size_t>(a.size()));
    for (int i = 0; i < a.size(); ++i) nearest[static_cast<size_t>(i)] = i;
    const size_t keep = std::min<size_t>(8, nearest.size());
    std::partial_sort(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(keep),
                      nearest.end(), [&](int x, int y) {
                        const float dx = glm::distance(a.position[static_cast<size_t>(x)], focus);
                        const float dy = glm::distance(a.position[static_cast<size_t>(y)], focus);
                        return dx != dy ? dx < dy : x < y;
                      });
    nearest.resize(keep);
    auto baked = core::crowd::BakeAgents(s.project, spec, nearest);
    if (baked.ok()) {
      s.Execute(BakeCrowdCommand(std::move(*baked)));
    } else {
      s.LogError("Crowd: " + baked.message());
    }
  }
  PublishItemAnchor(s, "crowd.bake");
  const CrowdStats st = crowd.Stats();
  ImGui::Separator();
  ImGui::Text("%d agents, %.1f s", st.agents, st.seconds);
  ImGui::Text("closest pair %.2f m, mean travel %.1f m", st.min_distance, st.mean_travel);
  ImGui::Text("step %.2f ms, pose + instances %.2f ms", st.step_ms, st.pose_ms);
  ImGui::End();
}

}  // namespace kinevo::ui
