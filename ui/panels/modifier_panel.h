#pragma once

// The Modifiers section of the Inspector (Properties): the modifier stack of
// the active curve (EditorState::curve_dof, the DOF last touched in the
// inspector or picked in the curve editor) in the current clip — add (noise,
// cycles, envelope, stepped, generator), edit parameters, mute, reorder,
// remove, and Bake to keys; each change one undo step (ui/edit/
// modifier_edits.h). The curve editor draws the modified curve over the keys.
// Anchors for UI scripts: mod.add, mod.add:KIND, mod.bake, mod.mute:I,
// mod.up:I, mod.down:I, mod.remove:I, mod.PARAMETER:I (amplitude, scale,
// phase, reference, step, offset, c0, c1, ...), mod.before:I, mod.after:I.

#include <string>

#include "ui/editor_state.h"

namespace kinevo::ui {

class ModifierPanel {
 public:
  // Draws inside the current window (the inspector).
  void Draw(EditorState& s);

 private:
  std::string editing_;  // the parameter widget being dragged ("0amplitude")
};

}  // namespace kinevo::ui
