#pragma once

// Dope sheet: a frame ruler, one row per DOF of the selected joint with its
// keys in the current clip, and the playhead; click or drag to scrub.

#include "ui/editor_state.h"

namespace kinevo::ui {

class DopeSheet {
 public:
  // Draws into the remaining content region of the current window.
  void Draw(EditorState& s);
};

}  // namespace kinevo::ui
