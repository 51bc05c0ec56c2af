#pragma once

// Inspector: the selected joint's DOF sliders (within their limits) with a
// key button each, and the current clip's properties.

#include "ui/editor_state.h"

namespace kinevo::ui {

class Inspector {
 public:
  void Draw(EditorState& s);
};

}  // namespace kinevo::ui
