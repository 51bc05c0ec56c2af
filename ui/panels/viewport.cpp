#include "ui/panels/viewport.h"

// Section index: helpers; framing; input (tools, camera, picking, drags);
// overlay (text, axes, toolbar, rings, IK).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "imgui.h"
#include "ui/camera_framing.h"
#include "ui/backend/key_input.h"
#include "ui/direct/direct_tool.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {
namespace {

// The character whose placement node is `node`, or -1.
int CharacterOfNode(const core::Scene& scene, int node) {
  if (node < 0) return -1;
  for (size_t c = 0; c < scene.characters.size(); ++c) {
    if (scene.characters[c].node == node) return static_cast<int>(c);
  }
  return -1;
}

constexpr float kPi = 3.14159265f;
constexpr float kPickPixels = 14.0f;   // joint picking radius
constexpr float kRingPixels = 104.0f;  // gizmo diameter on screen
constexpr float kRingTolerance = 7.0f;

const ImU32 kAxisColors[3] = {IM_COL32(232, 72, 84, 255), IM_COL32(128, 208, 72, 255),
                              IM_COL32(72, 136, 242, 255)};
const ImU32 kIkColor = IM_COL32(80, 210, 255, 255);
const ImU32 kTargetColor = IM_COL32(255, 214, 64, 255);

ImU32 WithAlpha(ImU32 c, int alpha) {
  return (c & ~IM_COL32_A_MASK) | (static_cast<ImU32>(alpha) << IM_COL32_A_SHIFT);
}

// Mixes a colour towards white by t in [0, 1].
ImU32 Lighter(ImU32 c, float t) {
  ImVec4 v = ImGui::ColorConvertU32ToFloat4(c);
  v.x += (1.0f - v.x) * t;
  v.y += (1.0f - v.y) * t;
  v.z += (1.0f - v.z) * t;
  return ImGui::ColorConvertFloat4ToU32(v);
}

ImVec2 Im(const glm::vec2& p) {
  return ImVec2(p.x, p.y);
}

glm::mat4 CharacterWorld(const core::Scene& scene, int character) {
  const int node = scene.characters[character].node;
  if (node < 0) return glm::mat4(1.0f);
  return scene.WorldMatrices()[node];
}

bool ValidCharacter(const EditorState& s, int c) {
  return c >= 0 && c < static_cast<int>(s.project.scene.characters.size()) &&
         c < static_cast<int>(s.poses.size());
}

// Text with a dark rounded backing, readable over the figure and the grid.
void Label(ImDrawList* dl, ImVec2 at, ImU32 color, const char* text) {
  const ImVec2 size = ImGui::CalcTextSize(text);
  dl->AddRectFilled(ImVec2(at.x - 4, at.y - 2), ImVec2(at.x + size.x + 4, at.y + size.y + 2),
                    IM_COL32(20, 21, 24, 210), 3.0f);
  dl->AddText(at, color, text);
}

// The prop whose box or sphere the ray through `pixel` meets first; -1 for none.
int PickProp(const EditorState& s, const glm::mat4& view_proj, const glm::vec2& pixel) {
  const EditorLayout& l = s.layout;
  const glm::vec2 ndc = (pixel - l.view_pos) / glm::max(l.view_size, glm::vec2(1.0f)) * 2.0f - 1.0f;
  const glm::mat4 inv = glm::inverse(view_proj);
  glm::vec4 n = inv * glm::vec4(ndc, 0.0f, 1.0f), f = inv * glm::vec4(ndc, 1.0f, 1.0f);
  const glm::vec3 a = glm::vec3(n) / n.w, b = glm::vec3(f) / f.w;
  const core::Scene& scene = s.project.scene;
  const std::vector<glm::mat4> world = scene.WorldMatrices();
  int best = -1;
  float best_t = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < scene.props.size(); ++i) {
    const core::Prop& prop = scene.props[i];
    if (prop.node < 0 || !scene.nodes[prop.node].visible) continue;
    const glm::mat4& m = world[prop.node];
    float t = std::numeric_limits<float>::infinity();
    if (prop.kind == core::PropKind::kTarget) {
      const glm::vec3 c(m[3]), d = b - a;
      const float r = std::max(prop.size.x, 0.02f);
      const float qa = glm::dot(d, d), qb = 2.0f * glm::dot(d, a - c),
                  qc = glm::dot(a - c, a - c) - r * r;
      const float disc = qb * qb - 4.0f * qa * qc;
      if (disc >= 0.0f) t = (-qb - std::sqrt(disc)) / (2.0f * qa);
    } else {
      // Slab test in the prop's own space, where its box is axis-aligned.
      const glm::mat4 to_local = glm::inverse(m);
      const glm::vec3 la(to_local * glm::vec4(a, 1.0f)), lb(to_local * glm::vec4(b, 1.0f));
      const glm::vec3 d = lb - la, half = 0.5f * prop.size;
      float t0 = 0.0f, t1 = 1.0f;
      bool hit = true;
      for (int k = 0; k < 3 && hit; ++k) {
        if (std::abs(d[k]) < 1e-12f) {
          hit = std::abs(la[k]) <= half[k];
          continue;
        }
        float u0 = (-half[k] - la[k]) / d[k], u1 = (half[k] - la[k]) / d[k];
        if (u0 > u1) std::swap(u0, u1);
        t0 = std::max(t0, u0);
        t1 = std::min(t1, u1);
        hit = t0 <= t1;
      }
      if (hit) t = t0;
    }
    if (t >= 0.0f && t < best_t) {
      best_t = t;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace

bool Viewport::MouseInViewport(const EditorState& s) const {
  ImVec2 m = ImGui::GetIO().MousePos;
  const EditorLayout& l = s.layout;
  return m.x >= l.view_pos.x && m.y >= l.view_pos.y && m.x < l.view_pos.x + l.view_size.x &&
         m.y < l.view_pos.y + l.view_size.y;
}

// ---- framing ----------------------------------------------------------------------

void Viewport::ApplyFraming(EditorState& s) {
  const EditorLayout& l = s.layout;
  const float aspect = l.view_size.x / std::max(l.view_size.y, 1.0f);
  if (s.frame_all_requested) {
    s.frame_all_requested = false;
    glm::vec3 lo, hi;
    SceneBounds(s.project, s.current_clip, s.TimeStart(), s.TimeEnd(), kFrameAllSamples, &lo, &hi);
    s.camera = FrameBox(lo, hi, aspect, s.camera, 0.5f);
  }
  if (s.frame_selected_requested) {
    s.frame_selected_requested = false;
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    const core::Scene& scene = s.project.scene;
    const int c = s.selection.character;
    if (ValidCharacter(s, c)) {
      // The joint, the limb above it and the limbs hanging off it, in at least
      // a 1.2 m box so a hand keeps its arm in view.
      const core::Skeleton& sk = scene.characters[c].skeleton;
      const glm::mat4 world = CharacterWorld(scene, c);
      const std::vector<glm::mat4> global = sk.Forward(s.poses[c]);
      std::vector<int> joints = sk.Children(s.selection.joint);
      joints.push_back(s.selection.joint);
      if (sk.joint(s.selection.joint).parent >= 0)
        joints.push_back(sk.joint(s.selection.joint).parent);
      for (int j : joints) {
        const glm::vec3 p(world * global[j][3]);
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
    } else if (const int owner = CharacterOfNode(scene, s.selected_node);
               owner >= 0 && owner < static_cast<int>(s.poses.size())) {
      // A character's own node (picked in the outliner): the whole figure in
      // its current pose.
      const core::Skeleton& sk = scene.characters[owner].skeleton;
      const glm::mat4 world = CharacterWorld(scene, owner);
      for (const glm::mat4& g : sk.Forward(s.poses[owner])) {
        const glm::vec3 p(world * g[3]);
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
    } else if (s.selected_node >= 0 && s.selected_node < static_cast<int>(scene.nodes.size())) {
      const glm::mat4 m = scene.WorldMatrices()[s.selected_node];
      glm::vec3 half(0.25f);
      for (const core::Prop& p : scene.props) {
        if (p.node == s.selected_node) half = 0.5f * p.size;
      }
      for (int k = 0; k < 8; ++k) {
        const glm::vec3 corner((k & 1) ? half.x : -half.x, (k & 2) ? half.y : -half.y,
                               (k & 4) ? half.z : -half.z);
        const glm::vec3 p(m * glm::vec4(corner, 1.0f));
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
    }
    s.camera = FrameBox(lo, hi, aspect, s.camera, 1.2f);
  }
}

// ---- input --------------------------------------------------------------------------

void Viewport::UpdateRings(const EditorState& s, const glm::mat4& view_proj) {
  rings_.clear();
  screen_rings_.clear();
  const int c = s.selection.character;
  if (tool_ != ViewportTool::kRotate || ik_drag_.active || !ValidCharacter(s, c)) return;
  const core::Skeleton& sk = s.project.scene.characters[c].skeleton;
  if (s.selection.joint < 0 || s.selection.joint >= sk.JointCount() ||
      static_cast<int>(s.poses[c].size()) != sk.DofCount()) {
    return;
  }
  rings_ = JointRings(sk, CharacterWorld(s.project.scene, c), s.selection.joint, s.poses[c]);
  const EditorLayout& l = s.layout;
  const glm::vec3 eye = s.camera.Eye();
  for (const GizmoRing& ring : rings_) {
    const float r =
        ScreenConstantRadius(ring.center, eye, s.camera.fov_y, l.view_size.y, kRingPixels);
    screen_rings_.push_back(ProjectRing(ring, r, eye, view_proj, l.view_pos, l.view_size));
  }
}

void Viewport::StartIkDrag(EditorState& s, int character, int joint, const glm::mat4& view_proj) {
  const core::Skeleton& sk = s.project.scene.characters[character].skeleton;
  std::vector<int> chain = EffectorChain(sk, joint);
  if (ChainDofs(sk, chain).empty()) {
    s.LogError("IK: no joint above " + sk.joint(joint).name + " has a rotational DOF to move it");
    return;
  }
  const glm::mat4 world = CharacterWorld(s.project.scene, character);
  const glm::vec3 effector(world * sk.Forward(s.poses[character])[joint][3]);
  const ImVec2 m = ImGui::GetIO().MousePos;
  IkDrag d;
  d.character = character;
  d.chain = std::move(chain);
  d.plane_point = effector;
  d.plane_normal = glm::normalize(s.camera.target - s.camera.Eye());
  glm::vec3 under;
  const EditorLayout& l = s.layout;
  if (!ViewPlanePoint(view_proj, l.view_pos, l.view_size, {m.x, m.y}, d.plane_point, d.plane_normal,
                      &under)) {
    return;
  }
  d.grab_offset = effector - under;
  d.target = effector;
  d.start_pose = s.poses[character];
  d.press_px = {m.x, m.y};
  d.result.reached = true;
  d.active = true;
  overrides_before_ = s.overrides;
  ik_drag_ = std::move(d);
}

void Viewport::UpdateIkDrag(EditorState& s, const glm::mat4& view_proj) {
  IkDrag& d = ik_drag_;
  if (!ValidCharacter(s, d.character)) {
    d.active = false;
    return;
  }
  const core::Skeleton& sk = s.project.scene.characters[d.character].skeleton;
  const std::string& effector = sk.joint(d.chain.back()).name;
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    d.active = false;
    if (!d.moved) return;
    char msg[200];
    std::snprintf(msg, sizeof(msg), "IK: moved %s with %s (%zu joints, %s)%s", effector.c_str(),
                  sk.joint(d.chain.front()).name.c_str(), d.chain.size(),
                  IsTwoBoneChain(sk, d.chain) ? "two-bone" : "CCD",
                  d.result.reached ? "" : ", target out of reach");
    s.Log(std::string(msg) + "; unkeyed: Key chain in the inspector keeps it");
    return;
  }
  const ImVec2 m = ImGui::GetIO().MousePos;
  d.moved = d.moved || glm::vec2(m.x, m.y) != d.press_px;
  if (!d.moved) return;  // a click on an effector selects it and leaves the pose alone
  const EditorLayout& l = s.layout;
  glm::vec3 under;
  if (!ViewPlanePoint(view_proj, l.view_pos, l.view_size, {m.x, m.y}, d.plane_point, d.plane_normal,
                      &under)) {
    return;
  }
  d.target = under + d.grab_offset;
  std::vector<float> q = s.poses[d.character];
  if (static_cast<int>(q.size()) != sk.DofCount()) return;
  d.result = SolveIkDrag(sk, CharacterWorld(s.project.scene, d.character), d.chain, d.target, q);
  for (int dof : ChainDofs(sk, d.chain)) {
    const std::pair<int, int> key{d.character, dof};
    if (q[dof] != d.start_pose[dof] || s.overrides.count(key) > 0) s.overrides[key] = q[dof];
  }
}

void Viewport::CancelDrag(EditorState& s) {
  if (!ring_drag_.active && !ik_drag_.active) return;
  s.overrides = overrides_before_;
  s.Log(ring_drag_.active ? "Rotation cancelled" : "IK drag cancelled");
  ring_drag_.active = false;
  ik_drag_.active = false;
}

void Viewport::HandleInput(EditorState& s, const SceneGeometry& geometry,
                           const glm::mat4& view_proj) {
  ImGuiIO& io = ImGui::GetIO();
  const EditorLayout& l = s.layout;
  const glm::vec2 mouse(io.MousePos.x, io.MousePos.y);
  const bool hovered = MouseInViewport(s) && !ImGui::IsWindowHovered(ImGuiHoveredFlags_AnyWindow) &&
                       !ImGui::IsAnyItemActive();
  if ((ring_drag_.active || ik_drag_.active) &&
      (KeyPressed(Key::kEscape, false) || ImGui::IsMouseClicked(ImGuiMouseButton_Right))) {
    CancelDrag(s);
  }
  const bool dragging = ring_drag_.active || ik_drag_.active;

  // Panel keys, Blender's: R rotate, G grab (IK), F / numpad . frame selected.
  if (hovered && !io.WantTextInput && !dragging && !io.KeyCtrl && !io.KeyAlt) {
    if (KeyPressed(Key::kR, false)) {
      tool_ = ViewportTool::kRotate;
      s.Log("Rotate: drag a ring of the selected joint (Esc or right click cancels)");
    }
    if (KeyPressed(Key::kG, false)) {
      tool_ = ViewportTool::kIk;
      s.Log("IK: drag a hand, foot or tip (Esc or right click cancels)");
    }
    if (KeyPressed(Key::kF, false) || KeyPressed(Key::kKeypadDecimal, false)) {
      s.frame_selected_requested = true;
    }
  }
  ApplyFraming(s);

  // Camera.
  if (hovered && !dragging &&
      (ImGui::IsMouseClicked(ImGuiMouseButton_Middle) ||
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

  if (s.direct_tool().activate_requested) {
    s.direct_tool().activate_requested = false;
    tool_ = ViewportTool::kDirect;
  }
  s.direct_tool().active = tool_ == ViewportTool::kDirect;
  if (tool_ == ViewportTool::kDirect) {
    rings_.clear();
    screen_rings_.clear();
    hovered_ring_ = hovered_effector_ = hovered_effector_character_ = -1;
    HandleDirect(s, geometry, view_proj, hovered);
    return;
  }
  if (s.direct_tool().dragging()) s.direct_tool().CancelDrag();

  UpdateRings(s, view_proj);
  hovered_ring_ = -1;
  if (ring_drag_.active) {
    for (size_t i = 0; i < rings_.size(); ++i) {
      if (rings_[i].dof == ring_drag_.dof) hovered_ring_ = static_cast<int>(i);
    }
  } else if (hovered && !dragging && !dragging_camera_ && !io.KeyCtrl) {
    hovered_ring_ = HitRing(screen_rings_, mouse, kRingTolerance);
  }

  // The joint nearest the cursor on screen, within kPickPixels.
  auto nearest_joint = [&](bool effectors_only) {
    float best = kPickPixels * kPickPixels;
    Selection picked;
    for (const JointMarker& m : geometry.joints) {
      if (!ValidCharacter(s, m.character)) continue;
      if (effectors_only &&
          !IsEndEffector(s.project.scene.characters[m.character].skeleton, m.joint)) {
        continue;
      }
      glm::vec2 p;
      if (!ProjectToViewport(view_proj, m.world, l.view_pos, l.view_size, &p)) continue;
      const glm::vec2 d = p - mouse;
      if (glm::dot(d, d) < best) {
        best = glm::dot(d, d);
        picked = {m.character, m.joint};
      }
    }
    return picked;
  };
  const bool ik_tool = tool_ == ViewportTool::kIk || io.KeyCtrl;
  hovered_effector_ = hovered_effector_character_ = -1;
  if (hovered && !dragging && ik_tool) {
    const Selection e = nearest_joint(true);
    hovered_effector_ = e.joint;
    hovered_effector_character_ = e.character;
  }

  if (hovered && !dragging && !dragging_camera_ && !io.KeyAlt &&
      ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    if (!ik_tool && hovered_ring_ >= 0) {
      const GizmoRing& ring = rings_[hovered_ring_];
      RingDrag d;
      d.active = true;
      d.character = s.selection.character;
      d.dof = ring.dof;
      d.axis = ring.axis;
      d.start_value = s.poses[d.character][ring.dof];
      d.direction = RingDirection(ring, s.camera.Eye());
      ProjectToViewport(view_proj, ring.center, l.view_pos, l.view_size, &d.center_px);
      d.start_px = d.last_px = mouse;
      overrides_before_ = s.overrides;
      ring_drag_ = d;
      s.curve_dof = ring.dof;
    } else {
      Selection picked = ik_tool && hovered_effector_ >= 0
                             ? Selection{hovered_effector_character_, hovered_effector_}
                             : nearest_joint(false);
      s.selection = picked;
      s.scroll_to_selection = picked.character >= 0;
      s.selected_node = -1;
      if (picked.character < 0) {
        const int prop = PickProp(s, view_proj, mouse);
        if (prop >= 0) {
          s.selected_node = s.project.scene.props[prop].node;
          s.Log("Selected " + s.project.scene.props[prop].name);
        }
      } else if (ik_tool) {
        const core::Skeleton& sk = s.project.scene.characters[picked.character].skeleton;
        if (IsEndEffector(sk, picked.joint)) {
          StartIkDrag(s, picked.character, picked.joint, view_proj);
        } else {
          s.Log("IK drags an end effector (a hand, foot or tip); " + sk.joint(picked.joint).name +
                " is selected: R rotates it");
        }
      }
    }
  }

  if (ring_drag_.active) {
    RingDrag& d = ring_drag_;
    if (!ValidCharacter(s, d.character)) {
      d.active = false;
    } else {
      const core::Skeleton& sk = s.project.scene.characters[d.character].skeleton;
      const core::Dof& dof = sk.dof(d.dof);
      if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
        d.active = false;
        const float v = RingDragValue(dof, d.start_value, d.swept, d.direction);
        char msg[160];
        std::snprintf(msg, sizeof(msg), "%s %.1f° (was %.1f°): unkeyed, I keys it",
                      dof.name.c_str(), v * kRadToDeg, d.start_value * kRadToDeg);
        s.Log(msg);
      } else if (mouse != d.last_px) {
        d.swept += ScreenAngle(d.center_px, d.last_px, mouse);
        d.last_px = mouse;
        s.overrides[{d.character, d.dof}] = RingDragValue(dof, d.start_value, d.swept, d.direction);
      }
    }
  }
  if (ik_drag_.active) UpdateIkDrag(s, view_proj);
}

// ---- overlay ------------------------------------------------------------------------

void Viewport::DrawToolbar(EditorState& s) {
  const EditorLayout& l = s.layout;
  ImGui::SetNextWindowPos(ImVec2(l.view_pos.x + 0.5f * l.view_size.x, l.view_pos.y + 6.0f),
                          ImGuiCond_Always, ImVec2(0.5f, 0.0f));
  ImGui::SetNextWindowBgAlpha(0.6f);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(4, 4));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowRounding, 4.0f);
  ImGui::Begin("##viewport_tools", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                   ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoMove);
  auto tool_button = [&](const char* label, ViewportTool tool, const char* anchor,
                         const char* tip) {
    const bool on = tool_ == tool;
    if (on) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
    if (ImGui::Button(label)) tool_ = tool;
    if (on) ImGui::PopStyleColor();
    PublishItemAnchor(s, anchor);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tip);
  };
  tool_button("Rotate  R", ViewportTool::kRotate, "viewport.tool:rotate",
              "Rings on the selected joint: drag one to turn that DOF within its limits");
  ImGui::SameLine();
  tool_button("IK  G", ViewportTool::kIk, "viewport.tool:ik",
              "Drag a hand, foot or tip: its limb follows (two-bone or CCD IK).\n"
              "Ctrl + drag does this in the Rotate tool too.");
  ImGui::SameLine();
  tool_button("Direct", ViewportTool::kDirect, "viewport.tool:direct",
              "Paths and props on the ground (Window > Direct...): click adds a path point\n"
              "for the selected character, drag moves a point or prop, Delete removes it.");
  ImGui::SameLine();
  if (ImGui::Button("Frame all")) s.frame_all_requested = true;
  PublishItemAnchor(s, "viewport.frame_all");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Fit every character over the whole clip (Home)");
  ImGui::End();
  ImGui::PopStyleVar(2);
}

void Viewport::DrawRings(EditorState& s, const glm::mat4& view_proj) {
  if (rings_.empty() || screen_rings_.size() != rings_.size()) return;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const core::Skeleton& sk = s.project.scene.characters[s.selection.character].skeleton;
  glm::vec2 center;
  const EditorLayout& l = s.layout;
  if (!ProjectToViewport(view_proj, rings_[0].center, l.view_pos, l.view_size, &center)) return;
  // The trackball outline, as Blender draws it: a faint screen-aligned circle.
  dl->AddCircle(Im(center), 0.5f * kRingPixels + 1.0f, IM_COL32(230, 230, 235, 70), 64, 1.0f);

  auto draw_runs = [&](const ScreenRing& ring, bool front, ImU32 color, float thickness) {
    std::vector<ImVec2> run;
    auto flush = [&] {
      if (run.size() >= 2)
        dl->AddPolyline(run.data(), static_cast<int>(run.size()), color, 0, thickness);
      run.clear();
    };
    for (size_t i = 0; i + 1 < ring.points.size(); ++i) {
      const bool seg_front = ring.front[i] || ring.front[i + 1];
      if (seg_front != front) {
        flush();
        continue;
      }
      if (run.empty()) run.push_back(Im(ring.points[i]));
      run.push_back(Im(ring.points[i + 1]));
    }
    flush();
  };
  // Back halves first (thin, faint), then the front halves over a dark edge.
  for (size_t i = 0; i < rings_.size(); ++i) {
    draw_runs(screen_rings_[i], false, WithAlpha(kAxisColors[rings_[i].axis], 80), 1.5f);
  }
  for (size_t i = 0; i < rings_.size(); ++i) {
    const bool hot = static_cast<int>(i) == hovered_ring_;
    // While one ring is dragged the others step back, as in Blender.
    const bool dim = ring_drag_.active && !hot;
    const float w = hot ? 4.5f : 2.5f;
    const ImU32 c = kAxisColors[rings_[i].axis];
    if (!dim) draw_runs(screen_rings_[i], true, IM_COL32(12, 12, 16, 150), w + 2.5f);
    draw_runs(screen_rings_[i], true, hot ? Lighter(c, 0.35f) : dim ? WithAlpha(c, 90) : c, w);
  }
  dl->AddCircleFilled(Im(center), 3.0f, IM_COL32(240, 240, 240, 220));

  // Anchors for UI scripts: a front point of each ring far from the others.
  for (size_t i = 0; i < rings_.size(); ++i) {
    const ScreenRing& ring = screen_rings_[i];
    float best = -1.0f;
    glm::vec2 at(0.0f);
    for (size_t k = 0; k + 1 < ring.points.size(); k += 2) {
      if (!ring.front[k]) continue;
      float clearance = std::numeric_limits<float>::infinity();
      for (size_t o = 0; o < rings_.size(); ++o) {
        if (o != i) clearance = std::min(clearance, RingDistance(screen_rings_[o], ring.points[k]));
      }
      if (clearance > best) {
        best = clearance;
        at = ring.points[k];
      }
    }
    if (best >= 0.0f) {
      const std::string suffix = core::DofKindSuffix(sk.dof(rings_[i].dof).kind);
      PublishAnchor(s, "gizmo.ring:" + suffix, Im(at));
      // The same point turned kScriptTurn around the centre in the sense that
      // raises the DOF: a straight drag ring -> ring_to sweeps exactly that.
      constexpr float kScriptTurn = 50.0f / kRadToDeg;
      const float a = kScriptTurn * RingDirection(rings_[i], s.camera.Eye());
      const glm::vec2 v(at.x - center.x, center.y - at.y);  // y up
      const glm::vec2 w(v.x * std::cos(a) - v.y * std::sin(a),
                        v.x * std::sin(a) + v.y * std::cos(a));
      PublishAnchor(s, "gizmo.ring_to:" + suffix, ImVec2(center.x + w.x, center.y - w.y));
    }
  }
  PublishAnchor(s, "gizmo.center", Im(center));

  const ImVec2 m = ImGui::GetIO().MousePos;
  if (ring_drag_.active) {
    const RingDrag& d = ring_drag_;
    const core::Dof& dof = sk.dof(d.dof);
    const float value = RingDragValue(dof, d.start_value, d.swept, d.direction);
    // The angle actually applied (the limits may stop it), as a wedge.
    const float applied = (value - d.start_value) * d.direction;
    const glm::vec2 from = d.start_px - d.center_px;
    const float a0 = std::atan2(-from.y, from.x);
    const float r = 0.5f * kRingPixels * 0.8f;
    const int steps = std::max(2, static_cast<int>(std::abs(applied) / (kPi / 48.0f)));
    const ImU32 c = kAxisColors[d.axis];
    ImVec2 prev(center.x + r * std::cos(a0), center.y - r * std::sin(a0));
    for (int k = 1; k <= steps; ++k) {
      const float a = a0 + applied * static_cast<float>(k) / static_cast<float>(steps);
      const ImVec2 p(center.x + r * std::cos(a), center.y - r * std::sin(a));
      dl->AddTriangleFilled(Im(center), prev, p, WithAlpha(c, 60));
      prev = p;
    }
    dl->AddLine(Im(center), ImVec2(center.x + r * std::cos(a0), center.y - r * std::sin(a0)),
                IM_COL32(200, 200, 205, 200), 1.5f);
    dl->AddLine(Im(center), prev, IM_COL32(255, 255, 255, 230), 2.0f);
    char text[160];
    const bool at_limit = value <= dof.min || value >= dof.max;
    std::snprintf(text, sizeof(text), "%s  %.1f°   %+.1f°%s", dof.name.c_str(), value * kRadToDeg,
                  (value - d.start_value) * kRadToDeg, at_limit ? "   at limit" : "");
    Label(dl, ImVec2(m.x + 18, m.y + 14),
          at_limit ? IM_COL32(255, 170, 60, 255) : IM_COL32(240, 240, 242, 255), text);
  } else if (hovered_ring_ >= 0) {
    const core::Dof& dof = sk.dof(rings_[hovered_ring_].dof);
    char text[160];
    std::snprintf(text, sizeof(text), "%s  %.1f°  [%.0f°, %.0f°]", dof.name.c_str(),
                  s.poses[s.selection.character][rings_[hovered_ring_].dof] * kRadToDeg,
                  dof.min * kRadToDeg, dof.max * kRadToDeg);
    Label(dl, ImVec2(m.x + 18, m.y + 14), Lighter(kAxisColors[rings_[hovered_ring_].axis], 0.5f),
          text);
  }
}

void Viewport::DrawIk(EditorState& s, const SceneGeometry& geometry, const glm::mat4& view_proj) {
  const EditorLayout& l = s.layout;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const bool ik_tool = tool_ == ViewportTool::kIk || (ImGui::GetIO().KeyCtrl && MouseInViewport(s));
  if (ik_tool && !ik_drag_.active) {
    // What can be grabbed: a ring on every end effector.
    for (const JointMarker& m : geometry.joints) {
      if (!ValidCharacter(s, m.character)) continue;
      const core::Skeleton& sk = s.project.scene.characters[m.character].skeleton;
      if (!IsEndEffector(sk, m.joint)) continue;
      glm::vec2 p;
      if (!ProjectToViewport(view_proj, m.world, l.view_pos, l.view_size, &p)) continue;
      const bool hot = m.character == hovered_effector_character_ && m.joint == hovered_effector_;
      dl->AddCircle(Im(p), hot ? 10.0f : 6.0f, hot ? kTargetColor : IM_COL32(120, 220, 255, 150),
                    20, hot ? 2.5f : 1.5f);
      if (hot) {
        Label(dl, ImVec2(p.x + 14, p.y - 22), kTargetColor,
              ("drag: IK on " + sk.joint(m.joint).name).c_str());
      }
    }
  }
  if (!ik_drag_.active || !ValidCharacter(s, ik_drag_.character)) return;
  const IkDrag& d = ik_drag_;
  const core::Skeleton& sk = s.project.scene.characters[d.character].skeleton;
  const glm::mat4 world = CharacterWorld(s.project.scene, d.character);
  const std::vector<glm::mat4> global = sk.Forward(s.poses[d.character]);
  std::vector<ImVec2> chain_px;
  for (int j : d.chain) {
    glm::vec2 p;
    if (ProjectToViewport(view_proj, glm::vec3(world * global[j][3]), l.view_pos, l.view_size,
                          &p)) {
      chain_px.push_back(Im(p));
    }
  }
  if (chain_px.size() >= 2) {
    dl->AddPolyline(chain_px.data(), static_cast<int>(chain_px.size()), IM_COL32(10, 10, 14, 160),
                    0, 7.0f);
    dl->AddPolyline(chain_px.data(), static_cast<int>(chain_px.size()), kIkColor, 0, 4.0f);
  }
  for (const ImVec2& p : chain_px) dl->AddCircleFilled(p, 4.5f, kIkColor);
  glm::vec2 t;
  if (ProjectToViewport(view_proj, d.target, l.view_pos, l.view_size, &t)) {
    if (!chain_px.empty() && !d.result.reached) {
      // Dashes from the effector to an unreachable target.
      const glm::vec2 e(chain_px.back().x, chain_px.back().y);
      const float len = glm::length(t - e);
      for (float u = 0.0f; u < len; u += 10.0f) {
        const glm::vec2 a = e + (t - e) * (u / len),
                        b = e + (t - e) * (std::min(u + 5.0f, len) / len);
        dl->AddLine(Im(a), Im(b), kTargetColor, 1.5f);
      }
    }
    dl->AddCircle(Im(t), 9.0f, kTargetColor, 24, 2.0f);
    dl->AddLine(ImVec2(t.x - 14, t.y), ImVec2(t.x - 5, t.y), kTargetColor, 2.0f);
    dl->AddLine(ImVec2(t.x + 5, t.y), ImVec2(t.x + 14, t.y), kTargetColor, 2.0f);
    dl->AddLine(ImVec2(t.x, t.y - 14), ImVec2(t.x, t.y - 5), kTargetColor, 2.0f);
    dl->AddLine(ImVec2(t.x, t.y + 5), ImVec2(t.x, t.y + 14), kTargetColor, 2.0f);
    char text[200];
    std::snprintf(text, sizeof(text), "IK %s  %s, %zu joints%s",
                  sk.joint(d.chain.back()).name.c_str(),
                  IsTwoBoneChain(sk, d.chain) ? "two-bone" : "CCD", d.chain.size(),
                  d.result.reached ? "" : "   out of reach");
    char extra[48] = "";
    if (!d.result.reached && std::isfinite(d.result.error)) {
      std::snprintf(extra, sizeof(extra), " by %.1f cm", d.result.error * 100.0f);
    }
    Label(dl, ImVec2(t.x + 18, t.y + 14), d.result.reached ? kIkColor : kTargetColor,
          (std::string(text) + extra).c_str());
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
  const char* names[3] = {"X", "Y", "Z"};
  for (int i = 0; i < 3; ++i) {
    glm::vec3 v = glm::mat3(view) * axes[i];
    ImVec2 e(c.x + v.x * 24, c.y - v.y * 24);
    dl->AddLine(c, e, kAxisColors[i], 2.0f);
    dl->AddText(ImVec2(e.x - 3, e.y - 7), kAxisColors[i], names[i]);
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
      // Above-left of the joint, clear of the gizmo's rings.
      const float off = rings_.empty() ? 10.0f : 0.5f * kRingPixels * 0.72f;
      dl->AddText(ImVec2(px.x + off, px.y - off - 12), IM_COL32(255, 170, 60, 255), name.c_str());
      if (selected_pixel != nullptr) *selected_pixel = px;
    }
  }
  // A selected prop: its name at its origin.
  if (s.selection.character < 0 && s.selected_node >= 0 &&
      s.selected_node < static_cast<int>(s.project.scene.nodes.size())) {
    glm::vec2 px;
    const glm::mat4 m = s.project.scene.WorldMatrices()[s.selected_node];
    const glm::vec3 at(m[3]);
    for (const core::Prop& prop : s.project.scene.props) {
      if (prop.node != s.selected_node || prop.kind == core::PropKind::kTarget) continue;
      // The selected box's edges in the selection colour.
      glm::vec2 corner[8];
      bool ok = true;
      for (int k = 0; k < 8 && ok; ++k) {
        const glm::vec3 h = 0.5f * prop.size;
        const glm::vec3 c((k & 1) ? h.x : -h.x, (k & 2) ? h.y : -h.y, (k & 4) ? h.z : -h.z);
        ok = ProjectToViewport(view_proj, glm::vec3(m * glm::vec4(c, 1.0f)), l.view_pos,
                               l.view_size, &corner[k]);
      }
      for (int a = 0; ok && a < 8; ++a) {
        for (int bit = 1; bit < 8; bit <<= 1) {
          if ((a & bit) == 0) {
            dl->AddLine(Im(corner[a]), Im(corner[a | bit]), IM_COL32(255, 150, 40, 255), 2.0f);
          }
        }
      }
    }
    if (ProjectToViewport(view_proj, at, l.view_pos, l.view_size, &px)) {
      Label(dl, ImVec2(px.x + 10, px.y - 20), IM_COL32(255, 170, 60, 255),
            s.project.scene.nodes[s.selected_node].name.c_str());
    }
  }
  UpdateRings(s, view_proj);
  DrawDirect(s, view_proj);
  DrawRings(s, view_proj);
  DrawIk(s, geometry, view_proj);
  DrawToolbar(s);
}

// ---- the Direct tool ----------------------------------------------------------------

void Viewport::HandleDirect(EditorState& s, const SceneGeometry& geometry,
                            const glm::mat4& view_proj, bool hovered) {
  ImGuiIO& io = ImGui::GetIO();
  const EditorLayout& l = s.layout;
  const glm::vec2 mouse(io.MousePos.x, io.MousePos.y);
  DirectTool& tool = s.direct_tool();
  glm::vec2 ground;
  const bool on_ground = GroundUnderPixel(view_proj, l.view_pos, l.view_size, mouse, &ground);
  if (tool.dragging()) {
    if (KeyPressed(Key::kEscape, false) || ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
      tool.CancelDrag();
      s.Log("Direct: drag cancelled");
    } else if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      tool.EndDrag(s);
    } else if (on_ground) {
      tool.MoveDrag(ground);
    }
    return;
  }
  if (!hovered || dragging_camera_ || io.KeyAlt) return;
  if (!io.WantTextInput && tool.selected.kind != DirectPick::Kind::kNone &&
      (KeyPressed(Key::kDelete, false) || KeyPressed(Key::kBackspace, false))) {
    tool.DeleteSelected(s);
  }
  if (!ImGui::IsMouseClicked(ImGuiMouseButton_Left)) return;
  const DirectPick pick = tool.Pick(s, view_proj, l.view_pos, l.view_size, mouse);
  if (pick.kind != DirectPick::Kind::kNone) {
    if (on_ground) tool.BeginDrag(s, pick, ground);
    tool.selected = pick;
    return;
  }
  // A click on a character selects it (whose path the next clicks draw);
  // placing a handshake, the click is where the pair meets, often beside one.
  float best = kPickPixels * kPickPixels;
  int character = -1;
  for (const JointMarker& m : geometry.joints) {
    if (tool.mode == DirectEditMode::kHandshake) break;
    glm::vec2 p;
    if (!ValidCharacter(s, m.character) ||
        !ProjectToViewport(view_proj, m.world, l.view_pos, l.view_size, &p)) {
      continue;
    }
    if (glm::dot(p - mouse, p - mouse) < best) {
      best = glm::dot(p - mouse, p - mouse);
      character = m.character;
    }
  }
  if (character >= 0) {
    s.selection = {character, 0};
    s.scroll_to_selection = true;
    s.Log("Direct: clicks on the ground draw " + s.project.scene.characters[character].name +
          "'s path");
    return;
  }
  if (!on_ground) return;
  tool.selected = {};
  switch (tool.mode) {
    case DirectEditMode::kPath:
      tool.AddPoint(s, ground);
      break;
    case DirectEditMode::kProp:
      tool.AddProp(s, ground);
      break;
    case DirectEditMode::kPlan:
      tool.PlanTo(s, ground);
      break;
    case DirectEditMode::kHandshake:
      tool.AddHandshake(s, ground);
      break;
  }
}

void Viewport::DrawDirect(EditorState& s, const glm::mat4& view_proj) {
  DirectTool& tool = s.direct_tool();
  if (!tool.active && !s.direct_open) return;
  auto scene = tool.Shown(s);
  if (!scene) return;
  const EditorLayout& l = s.layout;
  auto it = s.project.extensions.find(core::direct::kExtensionName);
  const bool current = tool.solved != nullptr && it != s.project.extensions.end() &&
                       it->second == tool.solved->document && !tool.dragging();
  const DirectDrawing d = BuildDirectDrawing(*scene, tool, current);
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  dl->PushClipRect(Im(l.view_pos), Im(l.view_pos + l.view_size), true);
  auto color = [](const glm::vec4& c) {
    return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, c.a));
  };
  // The strokes (paths, mode strips, circles, outlines) lie on the ground in
  // the scene's depth-tested geometry (AddDirectOverlays), so a character
  // walking over its path hides it; the points and labels stay on top, as
  // handles the animator grabs.
  for (const DirectDrawing::Dot& dot : d.dots) {
    glm::vec2 p;
    if (!ProjectToViewport(view_proj, dot.at, l.view_pos, l.view_size, &p)) continue;
    dl->AddCircleFilled(Im(p), dot.radius + 1.5f, IM_COL32(15, 15, 18, 220));
    dl->AddCircleFilled(Im(p), dot.radius, color(dot.color));
  }
  for (const DirectDrawing::Label& label : d.labels) {
    glm::vec2 p;
    if (!ProjectToViewport(view_proj, label.at, l.view_pos, l.view_size, &p)) continue;
    Label(dl, ImVec2(p.x + 8, p.y - 18), color(label.color), label.text.c_str());
  }
  dl->PopClipRect();
  // Anchors for UI scripts: each point and prop where it is on screen.
  for (size_t c = 0; c < scene->characters.size(); ++c) {
    const auto& path = scene->characters[c].path;
    for (size_t i = 0; i < path.size(); ++i) {
      glm::vec2 p;
      if (ProjectToViewport(view_proj, glm::vec3(path[i].xz.x, 0.0f, path[i].xz.y), l.view_pos,
                            l.view_size, &p)) {
        PublishAnchor(s, "direct.point:" + scene->characters[c].character + ":" + std::to_string(i),
                      Im(p));
      }
    }
  }
  for (const core::direct::DirectProp& prop : scene->props) {
    glm::vec2 p;
    if (ProjectToViewport(view_proj, glm::vec3(prop.xz.x, 0.0f, prop.xz.y), l.view_pos, l.view_size,
                          &p)) {
      PublishAnchor(s, "direct.prop:" + prop.name, Im(p));
    }
  }
}

}  // namespace kinevo::ui
