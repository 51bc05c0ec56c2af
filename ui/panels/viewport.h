#pragma once

// The 3D viewport's input and overlay: Blender-like camera controls, joint
// and prop picking, the posing tools and the text / axis overlay drawn over
// the rendered scene.
//
// Tools (header toolbar, or R / G while the viewport is hovered):
// - Rotate: one ring per rotational DOF of the selected joint (X red, Y green,
//   Z blue), each about the world axis that DOF turns at the current pose;
//   dragging a ring changes its DOF by the angle swept around the joint on
//   screen, within the limits.
// - IK: dragging an end effector (a hand, foot or tip) moves it in the view
//   plane and solves its chain with core IK. Ctrl + drag does the same in
//   the Rotate tool.
// - Direct: the paths and props of the "direct" document on the ground
//   (ui/direct/direct_tool.h): a click adds a path point for the selected
//   character (or places a prop, or plans to the clicked goal, as the Direct
//   window's mode says), a drag moves a point or a prop, Delete removes it.
// Rotate and IK edit like the inspector's sliders: unkeyed overrides until keyed (I,
// or "Key chain" in the inspector after IK). Escape or a right click during
// a drag cancels it and restores the pose from before it.
// Frame all (Home, View menu, on opening a project) and frame selected (F,
// numpad period) are applied here because only the viewport knows its aspect.

#include <map>
#include <utility>
#include <vector>

#include "ui/editor_state.h"
#include "ui/gizmo.h"
#include "ui/scene_mesh.h"

namespace kinevo::ui {

enum class ViewportTool { kRotate, kIk, kDirect };

class Viewport {
 public:
  // Call after the panels have drawn (so ImGui knows which window is hovered)
  // and before ImGui::Render().
  void HandleInput(EditorState& s, const SceneGeometry& geometry, const glm::mat4& view_proj);
  // Writes where the selected joint projects into *selected_pixel (if any).
  void DrawOverlay(EditorState& s, const SceneGeometry& geometry, const glm::mat4& view_proj,
                   glm::vec2* selected_pixel);

  ViewportTool tool() const { return tool_; }

 private:
  struct RingDrag {
    bool active = false;
    int character = -1;
    int dof = -1;
    int axis = 0;
    float start_value = 0.0f;
    float swept = 0.0f;  // radians, counter-clockwise on screen, summed per frame
    float direction = 1.0f;
    glm::vec2 center_px{0.0f}, start_px{0.0f}, last_px{0.0f};
  };
  struct IkDrag {
    bool active = false;
    int character = -1;
    std::vector<int> chain;
    glm::vec3 plane_point{0.0f}, plane_normal{0.0f, 0.0f, 1.0f};
    glm::vec3 grab_offset{0.0f};  // effector minus the cursor's plane point at the press
    glm::vec3 target{0.0f};
    std::vector<float> start_pose;
    glm::vec2 press_px{0.0f};
    bool moved = false;  // nothing is solved until the cursor leaves the press point
    core::IkResult result;
  };

  bool MouseInViewport(const EditorState& s) const;
  void ApplyFraming(EditorState& s);
  // The selected joint's rings and their projections at the current pose.
  void UpdateRings(const EditorState& s, const glm::mat4& view_proj);
  void StartIkDrag(EditorState& s, int character, int joint, const glm::mat4& view_proj);
  void UpdateIkDrag(EditorState& s, const glm::mat4& view_proj);
  void CancelDrag(EditorState& s);
  void DrawToolbar(EditorState& s);
  void DrawRings(EditorState& s, const glm::mat4& view_proj);
  void DrawIk(EditorState& s, const SceneGeometry& geometry, const glm::mat4& view_proj);
  // The Direct tool's clicks, drags and Delete (the viewport hovered).
  void HandleDirect(EditorState& s, const SceneGeometry& geometry, const glm::mat4& view_proj,
                    bool hovered);
  // The paths, props, mode strip and collision circles (while the tool is on
  // or the Direct window is open).
  void DrawDirect(EditorState& s, const glm::mat4& view_proj);

  ViewportTool tool_ = ViewportTool::kRotate;
  bool dragging_camera_ = false;
  RingDrag ring_drag_;
  IkDrag ik_drag_;
  // The overrides from before the current drag, restored when it is cancelled.
  std::map<std::pair<int, int>, float> overrides_before_;
  std::vector<GizmoRing> rings_;
  std::vector<ScreenRing> screen_rings_;
  int hovered_ring_ = -1;
  // The end effector under the cursor while the IK tool is on (-1: none).
  int hovered_effector_ = -1;
  int hovered_effector_character_ = -1;
};

}  // namespace kinevo::ui
