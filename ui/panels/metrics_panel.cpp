#include "ui/panels/metrics_panel.h"

#include <algorithm>
#include <string>

#include <imgui.h>

#include "ui/panels/panel.h"

namespace kinevo::ui {

void MetricsPanel::Measure(const EditorState& s) {
  clip_ = s.current_clip;
  revision_ = s.undo.revision();
  metrics_.reset();
  error_.clear();
  const core::Clip* clip = s.CurrentClip();
  if (clip == nullptr) return;
  core::Expected<core::ClipMetrics> m = core::MeasureClip(*clip);
  if (m.ok()) {
    metrics_ = std::move(*m);
  } else {
    error_ = m.message();
  }
}

void MetricsPanel::Draw(EditorState& s) {
  const core::Clip* clip = s.CurrentClip();
  if (clip == nullptr) {
    ImGui::TextDisabled("Pick a clip to measure its motion.");
    return;
  }
  size_t keys = 0;
  for (const core::Channel& ch : clip->channels) keys += ch.curve.keys().size();
  const bool stale = clip_ != s.current_clip || revision_ != s.undo.revision();
  if (stale && keys <= kAutoMeasureKeys) Measure(s);
  if (ImGui::Button("Measure")) Measure(s);
  PublishItemAnchor(s, "metrics.measure");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(
        "Deviation, Repetition, Control and Performance of the clip\n"
        "(the procedural-animation thesis's measures, docs/PROCEDURAL.md)");
  }
  ImGui::SameLine();
  if (stale && keys > kAutoMeasureKeys) {
    ImGui::TextDisabled("(out of date: %zu keys, press Measure)", keys);
  } else {
    ImGui::TextDisabled("%s", clip->name.c_str());
  }
  // Feel: the animator's own rating, stored with the clip.
  ImGui::SameLine(0.0f, 24.0f);
  ImGui::TextUnformatted("Feel");
  for (int f = 0; f <= 5; ++f) {
    ImGui::SameLine();
    const std::string label = f == 0 ? "-" : std::to_string(f);
    const bool on = clip->feel == f;
    if (on) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
    if (ImGui::SmallButton((label + "##feel").c_str()) && !on) {
      s.Execute(core::SetClipFeelCommand(s.current_clip, f));
    }
    if (on) ImGui::PopStyleColor();
    PublishItemAnchor(s, "metrics.feel:" + std::to_string(f));
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip(f == 0 ? "Clear the rating" : "How natural the motion feels: %d of 5", f);
    }
  }
  if (!error_.empty()) {
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", error_.c_str());
    return;
  }
  if (!metrics_) return;
  const core::ClipMetrics& m = *metrics_;
  // The selected joint's channels first, then the rest in clip order.
  std::vector<const core::ChannelMetrics*> rows;
  std::string joint;
  if (s.selection.character >= 0 && s.selection.joint >= 0) {
    joint =
        s.project.scene.characters[s.selection.character].skeleton.joint(s.selection.joint).name +
        ".";
  }
  for (const core::ChannelMetrics& c : m.channels) {
    if (!joint.empty() && c.target.rfind(joint, 0) == 0) rows.push_back(&c);
  }
  for (const core::ChannelMetrics& c : m.channels) {
    if (joint.empty() || c.target.rfind(joint, 0) != 0) rows.push_back(&c);
  }
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                                ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingFixedFit;
  if (!ImGui::BeginTable("##metrics", 6, flags, ImVec2(0, ImGui::GetContentRegionAvail().y))) {
    return;
  }
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableSetupColumn("channel", ImGuiTableColumnFlags_WidthFixed, 200.0f);
  ImGui::TableSetupColumn("Deviation D");
  ImGui::TableSetupColumn("Repetition period");
  ImGui::TableSetupColumn("Repetition R");
  ImGui::TableSetupColumn("Control C");
  ImGui::TableSetupColumn("Performance P");
  ImGui::TableHeadersRow();
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::Text("clip (%zu channels)", m.channels.size());
  ImGui::TableNextColumn();
  ImGui::Text("%.4f", m.deviation);
  PublishItemAnchor(s, "metrics.deviation");
  ImGui::TableNextColumn();
  ImGui::Text("%.3f s", m.repetition.period);
  ImGui::TableNextColumn();
  ImGui::Text("%.2f", m.repetition.strength);
  ImGui::TableNextColumn();
  ImGui::Text("%d", m.control);
  ImGui::TableNextColumn();
  ImGui::Text("%.0f ns / frame", m.ns_per_frame);
  for (const core::ChannelMetrics* c : rows) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    if (!joint.empty() && c->target.rfind(joint, 0) == 0) {
      ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.4f, 1.0f), "%s", c->target.c_str());
    } else {
      ImGui::TextUnformatted(c->target.c_str());
    }
    ImGui::TableNextColumn();
    ImGui::Text("%.4f", c->deviation);
    ImGui::TableNextColumn();
    ImGui::Text("%.3f s", c->repetition.period);
    ImGui::TableNextColumn();
    ImGui::Text("%.2f", c->repetition.strength);
    ImGui::TableNextColumn();
    ImGui::Text("%d", c->control);
    ImGui::TableNextColumn();
  }
  ImGui::EndTable();
}

}  // namespace kinevo::ui
