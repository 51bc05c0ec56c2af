#pragma once

// The 3D viewport's input and overlay: Blender-like camera controls, joint
// picking, drag-rotation of the selected joint within its limits, and the
// text / axis overlay drawn over the rendered scene.

#include "ui/editor_state.h"
#include "ui/scene_mesh.h"

namespace kinevo::ui {

class Viewport {
 public:
  // Call after the panels have drawn (so ImGui knows which window is hovered)
  // and before ImGui::Render().
  void HandleInput(EditorState& s, const SceneGeometry& geometry, const glm::mat4& view_proj);
  // Writes where the selected joint projects into *selected_pixel (if any).
  void DrawOverlay(EditorState& s, const SceneGeometry& geometry, const glm::mat4& view_proj,
                   glm::vec2* selected_pixel);

 private:
  bool MouseInViewport(const EditorState& s) const;

  bool dragging_camera_ = false;
  bool rotating_joint_ = false;
};

}  // namespace kinevo::ui
