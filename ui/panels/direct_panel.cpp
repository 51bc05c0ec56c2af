#include "ui/panels/direct_panel.h"

#include <cstdio>
#include <string>

#include "imgui.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {

void DirectPanel::Poll(EditorState& s) {
  if (!snapshot_ || !job_.Finished()) return;
  auto result = std::move(result_);
  snapshot_.reset();
  if (!result->ok()) {
    report_ = result->message();
    s.LogError("Direct: " + report_);
    return;
  }
  if (s.undo.revision() != revision_) {
    s.Log("Direct: the project changed while solving; press Solve again");
    return;
  }
  auto scene = core::direct::ReadDirectScene(s.project.extensions.at(core::direct::kExtensionName),
                                             "direct");
  report_ = scene.ok() ? (*result)->report.Text(*scene) : std::string();
  const size_t n = (*result)->clips.size();
  if (s.Execute(core::direct::SolveCommand(std::move((*result)->clips))))
    s.Log("Direct: solved " + std::to_string(n) + " characters");
}

void DirectPanel::Draw(EditorState& s) {
  Poll(s);
  if (!s.direct_open) return;
  ImGui::SetNextWindowSize(ImVec2(520, 420), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Direct", &s.direct_open)) {
    ImGui::End();
    return;
  }
  auto it = s.project.extensions.find(core::direct::kExtensionName);
  if (it == s.project.extensions.end()) {
    ImGui::TextWrapped(
        "Nothing is directed: the project has no \"direct\" document (see "
        "docs/DIRECTING.md; assets/direct/figure6.kinevo has one).");
    ImGui::End();
    return;
  }
  auto scene = core::direct::ReadDirectScene(it->second, "direct");
  if (!scene.ok()) {
    ImGui::TextWrapped("%s", scene.message().c_str());
    ImGui::End();
    return;
  }
  if (snapshot_) {
    ImGui::TextDisabled("Solving...");
  } else {
    if (ImGui::Button("Solve")) {
      snapshot_ = std::make_unique<core::Project>(s.project);
      revision_ = s.undo.revision();
      result_.reset();
      core::Project* snapshot = snapshot_.get();
      auto* out = &result_;
      job_.Start([snapshot, out](const std::atomic<bool>&) {
        *out = std::make_unique<core::Expected<core::direct::SolveResult>>(
            core::direct::SolveProject(*snapshot));
      });
    }
    PublishItemAnchor(s, "direct.solve");
  }
  ImGui::Separator();
  ImGui::TextDisabled("Characters");
  if (ImGui::BeginTable("direct.characters", 5,
                        ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
    ImGui::TableSetupColumn("character");
    ImGui::TableSetupColumn("clip");
    ImGui::TableSetupColumn("path");
    ImGui::TableSetupColumn("avoidance");
    ImGui::TableSetupColumn("priority");
    ImGui::TableHeadersRow();
    for (const core::direct::DirectedCharacter& c : scene->characters) {
      const core::direct::GroundPath path(c.path);
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(c.character.c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(c.clip.c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%zu points, %.1f m", c.path.size(), path.Length());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(core::direct::AvoidanceName(c.avoidance));
      ImGui::TableNextColumn();
      ImGui::Text("%d", c.priority);
    }
    ImGui::EndTable();
  }
  ImGui::Separator();
  ImGui::TextDisabled("Props and handshakes");
  for (const core::direct::DirectProp& p : scene->props)
    ImGui::BulletText("%s %s at (%.1f, %.1f), %.2f m high", core::direct::PropKindName(p.kind),
                      p.name.c_str(), p.xz.x, p.xz.y, p.height);
  for (const core::direct::Collaboration& h : scene->collaborations)
    ImGui::BulletText("%s shakes hands with %s at (%.1f, %.1f)", h.a.c_str(), h.b.c_str(), h.xz.x,
                      h.xz.y);
  if (!report_.empty()) {
    ImGui::Separator();
    ImGui::TextDisabled("Last solve");
    ImGui::TextWrapped("%s", report_.c_str());
  }
  ImGui::End();
}

}  // namespace kinevo::ui
