#pragma once

// Curve editor: the selected DOF's curve over the time range, keys as points
// with their bezier handles; drag a key to move it in time and value (one
// MoveKeysCommand on release, so one undo step).

#include "imgui.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

class CurveEditor {
 public:
  // Draws into the remaining content region of the current window.
  void Draw(EditorState& s);

 private:
  // The DOF shown: the last one touched in the inspector, else the selected
  // joint's first.
  int CurveDof(const EditorState& s) const;

  int drag_key_ = -1;
  ImVec2 drag_start_{0, 0};
};

}  // namespace kinevo::ui
