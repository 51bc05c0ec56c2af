#include "ui/panels/curve_editor.h"

#include <algorithm>
#include <cstdio>

#include "ui/panels/panel.h"

namespace kinevo::ui {

int CurveEditor::CurveDof(const EditorState& s) const {
  std::vector<int> dofs = s.SelectedDofs();
  if (dofs.empty()) return -1;
  return std::find(dofs.begin(), dofs.end(), s.curve_dof) != dofs.end() ? s.curve_dof
                                                                        : dofs.front();
}

void CurveEditor::Draw(EditorState& s) {
  ImGuiIO& io = ImGui::GetIO();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 end(origin.x + avail.x, origin.y + avail.y);
  dl->AddRectFilled(origin, end, IM_COL32(30, 31, 34, 255));
  const core::Clip* clip = s.CurrentClip();
  const int dof = CurveDof(s);
  if (clip == nullptr || dof < 0) {
    dl->AddText(ImVec2(origin.x + 8, origin.y + 6), IM_COL32(140, 140, 148, 255),
                "Select a joint and pick a clip to edit its curves.");
    return;
  }
  const float t0 = s.TimeStart(), t1 = s.TimeEnd();
  const core::Skeleton& sk = s.project.scene.characters[s.selection.character].skeleton;
  const core::Dof& d = sk.dof(dof);
  const int channel = clip->FindChannel(d.name);
  const float scale = core::IsRotation(d.kind) ? kRadToDeg : 1.0f;
  const core::Curve* curve = channel >= 0 ? &clip->channels[channel].curve : nullptr;
  // Value range: the keys, handles and samples, padded; at least 10 units.
  float lo = 1e30f, hi = -1e30f;
  auto grow = [&](float v) {
    lo = std::min(lo, v * scale);
    hi = std::max(hi, v * scale);
  };
  grow(s.poses[s.selection.character][dof]);
  if (curve) {
    for (const core::Key& k : curve->keys()) grow(k.value);
    for (int i = 0; i <= 64; ++i) grow(curve->Evaluate(t0 + (t1 - t0) * i / 64.0f));
  }
  if (hi - lo < 10.0f * (scale > 1.0f ? 1.0f : 0.01f)) {
    float mid = 0.5f * (hi + lo), half = scale > 1.0f ? 5.0f : 0.05f;
    lo = mid - half;
    hi = mid + half;
  }
  const float pad = 0.12f * (hi - lo);
  lo -= pad;
  hi += pad;
  const float x0 = origin.x + 56, x1 = end.x - 10, y0 = origin.y + 8, y1 = end.y - 8;
  auto tx = [&](float t) { return x0 + (t - t0) / std::max(t1 - t0, 1e-3f) * (x1 - x0); };
  auto vy = [&](float v) { return y1 - (v * scale - lo) / (hi - lo) * (y1 - y0); };
  for (int i = 0; i <= 4; ++i) {
    float v = lo + (hi - lo) * i / 4.0f;
    float y = y1 - (y1 - y0) * i / 4.0f;
    dl->AddLine(ImVec2(x0, y), ImVec2(x1, y), IM_COL32(46, 47, 52, 255));
    char buf[24];
    std::snprintf(buf, sizeof(buf), scale > 1.0f ? "%.0f°" : "%.2f", v);
    dl->AddText(ImVec2(origin.x + 6, y - 8), IM_COL32(130, 130, 138, 255), buf);
  }
  dl->AddText(ImVec2(x0 + 6, y0), IM_COL32(200, 200, 206, 255), d.name.c_str());
  if (curve != nullptr && !curve->keys().empty()) {
    std::vector<ImVec2> pts;
    for (int i = 0; i <= 200; ++i) {
      float t = t0 + (t1 - t0) * i / 200.0f;
      pts.push_back(ImVec2(tx(t), vy(curve->Evaluate(t))));
    }
    dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), IM_COL32(110, 170, 255, 255), 0,
                    2.0f);
    const auto& keys = curve->keys();
    int hovered = -1;
    const ImVec2 drag(io.MousePos.x - drag_start_.x, io.MousePos.y - drag_start_.y);
    for (int k = 0; k < static_cast<int>(keys.size()); ++k) {
      ImVec2 p(tx(keys[k].time), vy(keys[k].value));
      if (drag_key_ == k) p = ImVec2(p.x + drag.x, p.y + drag.y);
      if (keys[k].interpolation == core::Interpolation::kBezier) {
        for (glm::vec2 h : {keys[k].left_handle, keys[k].right_handle}) {
          ImVec2 hp(tx(h.x), vy(h.y));
          if (drag_key_ == k) hp = ImVec2(hp.x + drag.x, hp.y + drag.y);
          dl->AddLine(p, hp, IM_COL32(120, 120, 128, 200));
          dl->AddCircleFilled(hp, 2.5f, IM_COL32(170, 170, 178, 255));
        }
      }
      PublishAnchor(s, "curve.key:" + std::to_string(k), p);
      float dx = io.MousePos.x - p.x, dy = io.MousePos.y - p.y;
      if (dx * dx + dy * dy < 36.0f) hovered = k;
      dl->AddRectFilled(ImVec2(p.x - 4, p.y - 4), ImVec2(p.x + 4, p.y + 4),
                        hovered == k || drag_key_ == k ? IM_COL32(255, 170, 60, 255)
                                                       : IM_COL32(235, 235, 240, 255));
    }
    ImGui::SetCursorScreenPos(origin);
    ImGui::InvisibleButton("curve", ImVec2(std::max(avail.x, 1.0f), std::max(avail.y, 1.0f)));
    if (ImGui::IsItemActivated() && hovered >= 0) {
      drag_key_ = hovered;
      drag_start_ = io.MousePos;
    }
    if (drag_key_ >= 0 && ImGui::IsItemDeactivated()) {
      float dt = (io.MousePos.x - drag_start_.x) / (x1 - x0) * (t1 - t0);
      float dv = -(io.MousePos.y - drag_start_.y) / (y1 - y0) * (hi - lo) / scale;
      dt = std::round(dt * s.FrameRate()) / s.FrameRate();
      if (dt != 0.0f || dv != 0.0f) {
        s.Execute(
            core::MoveKeysCommand(s.current_clip, {core::KeyRef{channel, drag_key_}}, dt, dv));
      }
      drag_key_ = -1;
    }
  } else {
    dl->AddText(ImVec2(x0 + 6, y0 + 20), IM_COL32(140, 140, 148, 255),
                "No keys yet: press I to key this joint.");
  }
  float px = tx(s.time);
  dl->AddLine(ImVec2(px, origin.y), ImVec2(px, end.y), IM_COL32(90, 150, 255, 160), 1.5f);
}

}  // namespace kinevo::ui
