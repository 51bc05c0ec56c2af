#include "ui/panels/dope_sheet.h"

#include <algorithm>
#include <cstdio>

#include "ui/panels/panel.h"

namespace kinevo::ui {

void DopeSheet::Draw(EditorState& s) {
  ImGuiIO& io = ImGui::GetIO();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float label_w = 90.0f;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float x0 = origin.x + label_w, x1 = origin.x + avail.x - 8.0f;
  const float ruler_h = 20.0f, row_h = 16.0f;
  const float y_end = origin.y + avail.y;
  const float t0 = s.TimeStart(), t1 = s.TimeEnd();
  auto time_to_x = [&](float t) { return x0 + (t - t0) / std::max(t1 - t0, 1e-3f) * (x1 - x0); };
  dl->AddRectFilled(ImVec2(origin.x, origin.y), ImVec2(x1 + 8, y_end), IM_COL32(34, 35, 38, 255));
  dl->AddRectFilled(ImVec2(x0, origin.y), ImVec2(x1, origin.y + ruler_h),
                    IM_COL32(48, 49, 53, 255));
  const int frames = s.FrameCount();
  const int step = frames > 200 ? 20 : frames > 60 ? 10 : 5;
  for (int f = 0; f <= frames; ++f) {
    float x = time_to_x(t0 + f / s.FrameRate());
    bool major = f % step == 0;
    dl->AddLine(ImVec2(x, origin.y + (major ? 4.0f : 13.0f)), ImVec2(x, origin.y + ruler_h),
                IM_COL32(120, 120, 128, 255));
    if (major) {
      char buf[16];
      std::snprintf(buf, sizeof(buf), "%d", f);
      dl->AddText(ImVec2(x + 3, origin.y + 2), IM_COL32(170, 170, 178, 255), buf);
      dl->AddLine(ImVec2(x, origin.y + ruler_h), ImVec2(x, y_end), IM_COL32(44, 45, 49, 255));
    }
  }
  float y = origin.y + ruler_h + 4.0f;
  const core::Clip* clip = s.CurrentClip();
  if (s.selection.character >= 0) {
    const core::Skeleton& sk = s.project.scene.characters[s.selection.character].skeleton;
    for (int d : s.SelectedDofs()) {
      if (y + row_h > y_end) break;
      dl->AddText(ImVec2(origin.x + 6, y), IM_COL32(190, 190, 196, 255), sk.dof(d).name.c_str());
      int ch = clip ? clip->FindChannel(sk.dof(d).name) : -1;
      if (ch >= 0) {
        const auto& keys = clip->channels[ch].curve.keys();
        for (int k = 0; k < static_cast<int>(keys.size()); ++k) {
          float x = time_to_x(keys[k].time), cy = y + row_h * 0.5f;
          dl->AddQuadFilled(ImVec2(x, cy - 5), ImVec2(x + 5, cy), ImVec2(x, cy + 5),
                            ImVec2(x - 5, cy), IM_COL32(230, 200, 90, 255));
          PublishAnchor(s, "dope.key:" + sk.dof(d).name + ":" + std::to_string(k), ImVec2(x, cy));
        }
      }
      y += row_h;
    }
    if (clip == nullptr) {
      dl->AddText(ImVec2(x0 + 6, y + 2), IM_COL32(140, 140, 148, 255),
                  "Pick a clip above to see and edit its keys.");
    }
  } else {
    dl->AddText(ImVec2(x0 + 6, y + 2), IM_COL32(140, 140, 148, 255),
                "Select a joint to see its keys.");
  }
  float px = time_to_x(s.time);
  dl->AddLine(ImVec2(px, origin.y), ImVec2(px, y_end), IM_COL32(90, 150, 255, 255), 2.0f);
  dl->AddRectFilled(ImVec2(px - 4, origin.y), ImVec2(px + 4, origin.y + 8),
                    IM_COL32(90, 150, 255, 255));
  ImGui::SetCursorScreenPos(ImVec2(x0, origin.y));
  ImGui::InvisibleButton("scrub",
                         ImVec2(std::max(x1 - x0, 1.0f), std::max(y_end - origin.y, 1.0f)));
  if (ImGui::IsItemActive()) {
    float t = t0 + (io.MousePos.x - x0) / std::max(x1 - x0, 1.0f) * (t1 - t0);
    s.ChangeTime(s.SnapTime(t));
  }
}

}  // namespace kinevo::ui
