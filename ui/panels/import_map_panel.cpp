#include "ui/panels/import_map_panel.h"

#include <cstdio>
#include <filesystem>
#include <map>

#include <imgui.h>

#include "core/base/atomic_file.h"
#include "core/io/retarget/rig_map.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {

namespace {
constexpr const char* kTitle = "Import: joint map";
constexpr const char* kNone = "(at rest)";
}  // namespace

void ImportMapPanel::Open(std::string file, std::string onto, session::ImportMapping mapping) {
  file_ = std::move(file);
  onto_ = std::move(onto);
  mapping_ = std::move(mapping);
  std::filesystem::path p(file_);
  p.replace_extension(".map.json");
  std::snprintf(save_path_, sizeof(save_path_), "%s", p.string().c_str());
  message_.clear();
  open_ = true;
  just_opened_ = true;
}

bool ImportMapPanel::Draw(EditorState& s) {
  if (!open_) return false;
  if (just_opened_) {
    ImGui::OpenPopup(kTitle);
    just_opened_ = false;
  }
  const ImVec2 size(720, 600);
  ImGui::SetNextWindowSize(size, ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing,
                          ImVec2(0.5f, 0.5f));
  if (!ImGui::BeginPopupModal(kTitle, nullptr, ImGuiWindowFlags_NoSavedSettings)) {
    open_ = false;
    return false;
  }
  bool accepted = false, close = false;
  ImGui::Text("%s onto '%s'", std::filesystem::path(file_).filename().c_str(), onto_.c_str());
  ImGui::SameLine();
  if (mapping_.refusal.empty()) {
    ImGui::TextDisabled("automatic map, confidence %.2f", mapping_.automatic.confidence);
  }
  if (!mapping_.refusal.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", mapping_.refusal.c_str());
    ImGui::PopTextWrapPos();
  }
  std::map<std::string, const core::JointMapEntry*> automatic;
  for (const core::JointMapEntry& e : mapping_.automatic.entries) automatic[e.target] = &e;

  const float footer = ImGui::GetFrameHeightWithSpacing() * 3.5f;
  if (ImGui::BeginTable("##map", 3,
                        ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                            ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingStretchProp,
                        ImVec2(0, -footer))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("Target joint", ImGuiTableColumnFlags_WidthFixed, 130);
    ImGui::TableSetupColumn("Source joint", ImGuiTableColumnFlags_WidthFixed, 250);
    ImGui::TableSetupColumn("Confidence and reason");
    ImGui::TableHeadersRow();
    for (const std::string& target : mapping_.target_joints) {
      ImGui::PushID(target.c_str());
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::AlignTextToFramePadding();
      ImGui::TextUnformatted(target.c_str());
      ImGui::TableNextColumn();
      auto it = mapping_.map.find(target);
      const std::string current = it == mapping_.map.end() ? kNone : it->second;
      ImGui::SetNextItemWidth(-1);
      const bool combo = ImGui::BeginCombo("##source", current.c_str());
      PublishItemAnchor(s, "importmap:row:" + target);
      if (combo) {
        if (ImGui::Selectable(kNone, it == mapping_.map.end())) mapping_.map.erase(target);
        for (const std::string& source : mapping_.source_joints) {
          if (ImGui::Selectable(source.c_str(), source == current)) mapping_.map[target] = source;
        }
        ImGui::EndCombo();
      }
      ImGui::TableNextColumn();
      auto a = automatic.find(target);
      it = mapping_.map.find(target);
      if (it == mapping_.map.end()) {
        ImGui::TextDisabled("unmapped: kept at rest");
      } else if (a != automatic.end() && a->second->source == it->second) {
        const float c = a->second->confidence;
        const ImVec4 colour = c >= 0.95f  ? ImVec4(0.55f, 0.85f, 0.55f, 1.0f)
                              : c >= 0.7f ? ImVec4(0.9f, 0.8f, 0.45f, 1.0f)
                                          : ImVec4(1.0f, 0.55f, 0.4f, 1.0f);
        ImGui::TextColored(colour, "%.2f", c);
        ImGui::SameLine();
        ImGui::TextDisabled("%s", a->second->reason.c_str());
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", a->second->reason.c_str());
      } else {
        ImGui::TextDisabled("chosen by hand");
      }
      ImGui::PopID();
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled("%zu source joints skipped (twist, finger, toe digit, facial, end)",
                      mapping_.automatic.skipped_source.size());

  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("Map file");
  ImGui::SameLine(80);
  ImGui::SetNextItemWidth(-110);
  // The editor monkey may save the map only beside the capture, in the
  // folder its file dialog is confined to.
  ImGui::BeginDisabled(s.monkey_active);
  ImGui::InputText("##mapfile", save_path_, sizeof(save_path_));
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Save map", ImVec2(100, 0))) {
    const core::Status st =
        core::WriteFileAtomic(save_path_, core::JointMapToJson(mapping_.map), false);
    message_is_error_ = !st.ok();
    message_ = st.ok() ? std::string("Saved the joint map to ") + save_path_ +
                             " (kinevo-cli import --map reads it)"
                       : st.message();
    if (st.ok()) {
      s.Log(message_);
    } else {
      s.LogError("Save map failed: " + message_);
    }
  }
  PublishItemAnchor(s, "importmap:save");
  if (!message_.empty()) {
    ImGui::TextColored(
        message_is_error_ ? ImVec4(1.0f, 0.45f, 0.4f, 1.0f) : ImVec4(0.6f, 0.8f, 0.6f, 1.0f), "%s",
        message_.c_str());
  } else {
    ImGui::TextDisabled("%zu of %zu joints mapped", mapping_.map.size(),
                        mapping_.target_joints.size());
  }
  ImGui::SameLine(ImGui::GetWindowWidth() - 180);
  ImGui::BeginDisabled(mapping_.map.empty());
  if (ImGui::Button("Import", ImVec2(80, 0))) accepted = true;
  ImGui::EndDisabled();
  PublishItemAnchor(s, "importmap:import");
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(80, 0))) close = true;
  PublishItemAnchor(s, "importmap:cancel");
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) close = true;
  if (accepted || close) {
    open_ = false;
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
  return accepted;
}

}  // namespace kinevo::ui
