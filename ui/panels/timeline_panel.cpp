#include "ui/panels/timeline_panel.h"

#include "ui/panels/panel.h"

namespace kinevo::ui {

void TimelinePanel::DrawTransport(EditorState& s) {
  if (ImGui::Button("|<")) s.ChangeTime(s.TimeStart());
  ImGui::SameLine();
  if (ImGui::Button("<")) s.ChangeTime(s.time - 1.0f / s.FrameRate());
  ImGui::SameLine();
  if (ImGui::Button(s.playing ? "Pause" : "Play", ImVec2(56, 0))) s.playing = !s.playing;
  PublishItemAnchor(s, "timeline.play");
  ImGui::SameLine();
  if (ImGui::Button(">")) s.ChangeTime(s.time + 1.0f / s.FrameRate());
  ImGui::SameLine();
  if (ImGui::Button(">|")) s.ChangeTime(s.TimeEnd());
  ImGui::SameLine();
  ImGui::Checkbox("Loop", &s.loop);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(170);
  const char* preview = s.CurrentClip() ? s.CurrentClip()->name.c_str() : "Timeline (all tracks)";
  if (ImGui::BeginCombo("##clip", preview)) {
    if (ImGui::Selectable("Timeline (all tracks)", s.current_clip < 0)) s.SwitchClip(-1);
    for (size_t i = 0; i < s.project.clips.size(); ++i) {
      std::string label = s.project.clips[i].name + "  (" + s.project.clips[i].character + ")";
      if (ImGui::Selectable(label.c_str(), s.current_clip == static_cast<int>(i))) {
        s.SwitchClip(static_cast<int>(i));
      }
    }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  int frame = s.Frame();
  ImGui::SetNextItemWidth(80);
  if (ImGui::InputInt("##frame", &frame, 0, 0)) {
    s.ChangeTime(s.TimeStart() + frame / s.FrameRate());
  }
  ImGui::SameLine();
  ImGui::Text("/ %d   %.2f s   %.0f fps", s.FrameCount(), s.time, s.FrameRate());
}

void TimelinePanel::DrawLog(EditorState& s) {
  ImGui::BeginChild("##log");
  for (const LogLine& line : s.log) {
    ImGui::TextColored(
        line.error ? ImVec4(1.0f, 0.55f, 0.5f, 1.0f) : ImVec4(0.8f, 0.8f, 0.84f, 1.0f), "%s",
        line.text.c_str());
  }
  if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
  ImGui::EndChild();
}

void TimelinePanel::Draw(EditorState& s) {
  const EditorLayout& l = s.layout;
  ImGuiIO& io = ImGui::GetIO();
  BeginPanel("Timeline", {l.left_w, io.DisplaySize.y - l.timeline_h - l.status_h},
             {io.DisplaySize.x - l.left_w, l.timeline_h});
  DrawTransport(s);
  if (ImGui::BeginTabBar("##views")) {
    // Each tab publishes its anchor right after BeginTabItem, while the tab
    // button is the last item.
    bool open = ImGui::BeginTabItem("Dope sheet");
    PublishItemAnchor(s, "tab:Dope sheet");
    if (open) {
      dope_sheet_.Draw(s);
      ImGui::EndTabItem();
    }
    ImGuiTabItemFlags curves_flags = s.show_curves ? ImGuiTabItemFlags_SetSelected : 0;
    s.show_curves = false;
    open = ImGui::BeginTabItem("Curves", nullptr, curves_flags);
    PublishItemAnchor(s, "tab:Curves");
    if (open) {
      curve_editor_.Draw(s);
      ImGui::EndTabItem();
    }
    open = ImGui::BeginTabItem("Log");
    PublishItemAnchor(s, "tab:Log");
    if (open) {
      DrawLog(s);
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  ImGui::End();
}

}  // namespace kinevo::ui
