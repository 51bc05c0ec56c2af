#include "ui/panels/timeline_panel.h"

#include <algorithm>
#include <cstdio>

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
  ImGui::Checkbox("Labels", &label_track_.visible);
  PublishItemAnchor(s, "timeline.labels");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("Label track: what the project's classifier recognises over the clip");
  }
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
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Current frame (Left / Right step)");
  ImGui::SameLine();
  ImGui::Text("/ %d   %.2f s", s.FrameCount(), s.time);
  ImGui::SameLine();
  DrawFrameRate(s);
}

void TimelinePanel::DrawFrameRate(EditorState& s) {
  // The clip's (or, without one, the timeline's) frame rate; a drag is one
  // undo step. Keys keep their times in seconds, as in Blender.
  float rate = s.FrameRate();
  ImGui::SetNextItemWidth(70);
  if (ImGui::DragFloat("##rate", &rate, 0.1f, 1.0f, 240.0f, "%.0f fps",
                       ImGuiSliderFlags_AlwaysClamp) &&
      rate != s.FrameRate()) {
    const bool merge = !ImGui::IsItemActivated();
    if (const core::Clip* clip = s.CurrentClip()) {
      s.Execute(core::SetClipPropertiesCommand(s.current_clip, clip->name, clip->duration, rate,
                                               clip->loop),
                merge);
    } else {
      const core::Timeline& tl = s.project.timeline;
      s.Execute(core::SetTimelineRangeCommand(tl.start, tl.end, rate, tl.mode), merge);
    }
  }
  PublishItemAnchor(s, "timeline.fps");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(s.CurrentClip()
                          ? "Frame rate of the clip (drag or double-click to type)"
                          : "Frame rate of the timeline (drag or double-click to type)");
  }
}

void TimelinePanel::DrawSplitter(EditorState& s) {
  // The panel's top edge (its title bar's top rows) drags its height, as a
  // dock splitter does; the editor keeps the height in layout.timeline_user_h.
  ImGuiIO& io = ImGui::GetIO();
  const ImVec2 wp = ImGui::GetWindowPos();
  const ImVec2 lo(wp.x, wp.y), hi(wp.x + ImGui::GetWindowWidth(), wp.y + 5.0f);
  const bool hover = ImGui::IsMouseHoveringRect(lo, hi, false) && ImGui::IsWindowHovered();
  if (hover && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) resizing_ = true;
  if (resizing_ && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) resizing_ = false;
  if (hover || resizing_) {
    ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeNS);
    ImGui::GetForegroundDrawList()->AddLine(ImVec2(lo.x, lo.y + 1), ImVec2(hi.x, lo.y + 1),
                                            IM_COL32(90, 140, 250, 255), 2.0f);
  }
  if (resizing_) s.layout.timeline_user_h = io.DisplaySize.y - s.layout.status_h - io.MousePos.y;
  PublishAnchor(s, "timeline.splitter", ImVec2(0.5f * (lo.x + hi.x), lo.y + 2.0f));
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

void TimelinePanel::DrawLabelTrack(EditorState& s) {
  label_track_.Update(s.project, s.current_clip, s.undo.revision());
  // One band as wide as the dope sheet, its ranges on the dope sheet's time
  // axis (the last frame's: it moves only while zooming).
  const TimeAxis& axis = dope_sheet_.axis();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x;
  const float h = ImGui::GetTextLineHeight() + 6.0f;
  const ImVec2 hi(origin.x + width, origin.y + h);
  dl->AddRectFilled(origin, hi, IM_COL32(34, 34, 38, 255));
  dl->AddText(ImVec2(origin.x + 8.0f, origin.y + 3.0f), IM_COL32(170, 170, 180, 255), "Labels");
  const float left = std::max(axis.x0 - 12.0f, origin.x + 200.0f);
  if (!label_track_.status().empty()) {
    dl->AddText(ImVec2(left + 6.0f, origin.y + 3.0f), IM_COL32(200, 160, 120, 255),
                label_track_.status().c_str());
  }
  static const ImU32 kColours[] = {IM_COL32(70, 130, 200, 255), IM_COL32(200, 120, 60, 255),
                                   IM_COL32(190, 70, 80, 255),  IM_COL32(140, 90, 190, 255),
                                   IM_COL32(80, 160, 100, 255), IM_COL32(170, 160, 70, 255)};
  const float t0 = s.TimeStart();
  const std::vector<learn::LabelSegment>& segments = label_track_.segments();
  dl->PushClipRect(ImVec2(left, origin.y), hi, true);
  for (size_t i = 0; i < segments.size(); ++i) {
    const learn::LabelSegment& seg = segments[i];
    const float x0 = axis.ToX(t0 + static_cast<float>(seg.start));
    const float x1 = axis.ToX(t0 + static_cast<float>(seg.end));
    const ImU32 colour = kColours[static_cast<size_t>(std::max(seg.label, 0)) % 6];
    dl->AddRectFilled(ImVec2(x0 + 1.0f, origin.y + 2.0f), ImVec2(x1 - 1.0f, hi.y - 2.0f), colour,
                      3.0f);
    char text[96];
    std::snprintf(text, sizeof(text), "%s %.2f", seg.name.c_str(), seg.probability);
    if (ImGui::CalcTextSize(text).x + 8.0f < x1 - x0) {
      dl->AddText(ImVec2(x0 + 5.0f, origin.y + 3.0f), IM_COL32(245, 245, 250, 255), text);
    } else if (ImGui::CalcTextSize(seg.name.c_str()).x + 8.0f < x1 - x0) {
      dl->AddText(ImVec2(x0 + 5.0f, origin.y + 3.0f), IM_COL32(245, 245, 250, 255),
                  seg.name.c_str());
    }
    PublishAnchor(s, "labels.segment:" + std::to_string(i) + ":" + seg.name,
                  ImVec2(0.5f * (x0 + x1), origin.y + 0.5f * h));
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    if (mouse.x >= x0 && mouse.x < x1 && mouse.y >= origin.y && mouse.y < hi.y &&
        ImGui::IsWindowHovered()) {
      ImGui::SetTooltip("%.2f\xE2\x80\x93%.2f s  %s  (p = %.2f)", seg.start, seg.end,
                        seg.name.c_str(), seg.probability);
    }
  }
  dl->PopClipRect();
  ImGui::Dummy(ImVec2(width, h));
}

void TimelinePanel::Draw(EditorState& s) {
  const EditorLayout& l = s.layout;
  ImGuiIO& io = ImGui::GetIO();
  s.keys_panel_hovered = false;  // the dope sheet / track view set it again while drawing
  BeginPanel("Timeline", {l.left_w, io.DisplaySize.y - l.timeline_h - l.status_h},
             {io.DisplaySize.x - l.left_w, l.timeline_h});
  DrawSplitter(s);
  DrawTransport(s);
  if (ImGui::BeginTabBar("##views")) {
    // Each tab publishes its anchor right after BeginTabItem, while the tab
    // button is the last item.
    // The same tab shows the clip's keys, or the tracks without a clip.
    bool open = ImGui::BeginTabItem(s.CurrentClip() ? "Dope sheet###dope" : "Tracks###dope");
    PublishItemAnchor(s, "tab:Dope sheet");
    if (open) {
      if (label_track_.visible && s.CurrentClip() != nullptr) DrawLabelTrack(s);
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
    open = ImGui::BeginTabItem("Metrics");
    PublishItemAnchor(s, "tab:Metrics");
    if (open) {
      metrics_.Draw(s);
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
