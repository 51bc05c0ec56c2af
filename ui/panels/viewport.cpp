#include "ui/panels/viewport.h"

#include <cstdio>
#include <string>

#include "imgui.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {

bool Viewport::MouseInViewport(const EditorState& s) const {
  ImVec2 m = ImGui::GetIO().MousePos;
  const EditorLayout& l = s.layout;
  return m.x >= l.view_pos.x && m.y >= l.view_pos.y && m.x < l.view_pos.x + l.view_size.x &&
         m.y < l.view_pos.y + l.view_size.y;
}

void Viewport::HandleInput(EditorState& s, const SceneGeometry& geometry,
                           const glm::mat4& view_proj) {
  ImGuiIO& io = ImGui::GetIO();
  const EditorLayout& l = s.layout;
  const bool hovered = MouseInViewport(s) && !ImGui::IsWindowHovered(ImGuiHoveredFlags_AnyWindow) &&
                       !ImGui::IsAnyItemActive();
  if (hovered && (ImGui::IsMouseClicked(ImGuiMouseButton_Middle) ||
                  (io.KeyAlt && ImGui::IsMouseClicked(ImGuiMouseButton_Left)))) {
    dragging_camera_ = true;
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Middle) && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    dragging_camera_ = false;
  }
  if (dragging_camera_) {
    if (io.KeyShift) {
      s.camera.Pan(io.MouseDelta.x, io.MouseDelta.y, l.view_size.y);
    } else if (io.KeyCtrl) {
      s.camera.Zoom(-io.MouseDelta.y * 0.05f);
    } else {
      s.camera.Orbit(io.MouseDelta.x, io.MouseDelta.y);
    }
  }
  if (hovered && io.MouseWheel != 0.0f) s.camera.Zoom(io.MouseWheel);
  if (hovered && !io.KeyAlt && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    // Pick the joint nearest the cursor on screen, within 14 px.
    float best = 14.0f * 14.0f;
    Selection picked;
    for (const JointMarker& m : geometry.joints) {
      glm::vec2 p;
      if (!ProjectToViewport(view_proj, m.world, l.view_pos, l.view_size, &p)) continue;
      glm::vec2 d = p - glm::vec2(io.MousePos.x, io.MousePos.y);
      if (glm::dot(d, d) < best) {
        best = glm::dot(d, d);
        picked = {m.character, m.joint};
      }
    }
    // Pressing on the already selected joint starts a rotate drag.
    rotating_joint_ = picked.character >= 0 && picked == s.selection;
    s.selection = picked;
    s.scroll_to_selection = picked.character >= 0;
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) rotating_joint_ = false;
  if (rotating_joint_ && s.selection.character >= 0 &&
      (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
    // Drag rotates: horizontal motion drives the joint's first rotational
    // DOF, vertical motion its second, 0.5 degree per pixel, within limits.
    // The result is an unkeyed edit until keyed with I, as a slider edit.
    const core::Skeleton& sk = s.project.scene.characters[s.selection.character].skeleton;
    const core::Joint& j = sk.joint(s.selection.joint);
    std::vector<int> rot;
    for (int d : j.rotation_dof) {
      if (d >= 0) rot.push_back(d);
    }
    const float deltas[2] = {io.MouseDelta.x, io.MouseDelta.y};
    for (size_t i = 0; i < rot.size() && i < 2; ++i) {
      const int d = rot[i];
      float v = s.poses[s.selection.character][d] + deltas[i] * 0.5f / kRadToDeg;
      s.overrides[{s.selection.character, d}] = sk.dof(d).Clamp(v);
    }
  }
}

void Viewport::DrawOverlay(EditorState& s, const SceneGeometry& geometry,
                           const glm::mat4& view_proj, glm::vec2* selected_pixel) {
  const EditorLayout& l = s.layout;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ImVec2 p(l.view_pos.x + 10, l.view_pos.y + 8);
  dl->AddText(p, IM_COL32(210, 210, 215, 255), "User Perspective");
  std::string mode = s.CurrentClip() ? "Clip: " + s.CurrentClip()->name : "Timeline";
  if (s.playing) mode += "   > playing";
  dl->AddText(ImVec2(p.x, p.y + 18), IM_COL32(150, 150, 158, 255), mode.c_str());
  char frame[48];
  std::snprintf(frame, sizeof(frame), "Frame %d", s.Frame());
  ImVec2 fs = ImGui::CalcTextSize(frame);
  dl->AddText(ImVec2(l.view_pos.x + l.view_size.x - fs.x - 12, p.y), IM_COL32(210, 210, 215, 255),
              frame);
  // Axis gizmo in the lower-left corner.
  const glm::mat4 view = s.camera.View();
  const ImVec2 c(l.view_pos.x + 40, l.view_pos.y + l.view_size.y - 40);
  const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const ImU32 colors[3] = {IM_COL32(220, 80, 90, 255), IM_COL32(120, 200, 90, 255),
                           IM_COL32(80, 130, 230, 255)};
  const char* names[3] = {"X", "Y", "Z"};
  for (int i = 0; i < 3; ++i) {
    glm::vec3 v = glm::mat3(view) * axes[i];
    ImVec2 e(c.x + v.x * 24, c.y - v.y * 24);
    dl->AddLine(c, e, colors[i], 2.0f);
    dl->AddText(ImVec2(e.x - 3, e.y - 7), colors[i], names[i]);
  }
  for (const JointMarker& m : geometry.joints) {
    glm::vec2 px;
    if (!ProjectToViewport(view_proj, m.world, l.view_pos, l.view_size, &px)) continue;
    const core::Character& ch = s.project.scene.characters[m.character];
    const std::string& name = ch.skeleton.joint(m.joint).name;
    PublishAnchor(s, "joint:" + ch.name + "/" + name, ImVec2(px.x, px.y));
    if (s.anchors.count("joint:" + name) == 0)
      PublishAnchor(s, "joint:" + name, ImVec2(px.x, px.y));
    if (m.character == s.selection.character && m.joint == s.selection.joint) {
      dl->AddText(ImVec2(px.x + 10, px.y - 18), IM_COL32(255, 170, 60, 255), name.c_str());
      if (selected_pixel != nullptr) *selected_pixel = px;
    }
  }
}

}  // namespace kinevo::ui
