#pragma once

// Inspector: the selected joint's DOF sliders (within their limits) with a
// key button each, "Key chain" for an end effector's IK chain, the selected
// prop's (or the character's) node transform, and the current clip's
// properties and label. Every edit goes through a core command.

#include <vector>

#include "core/math/transform.h"
#include "ui/editor_state.h"
#include "ui/panels/key_properties.h"
#include "ui/panels/modifier_panel.h"

namespace kinevo::ui {

// Inserts keys at the current frame on every DOF of every joint of the IK
// chain that dragging `effector` moves (EffectorChain, ui/gizmo.h), as one
// undo step, and drops their unkeyed edits. Logs what to do when the current
// clip does not animate the character.
void KeyChain(EditorState& s, int character, int effector);

class Inspector {
 public:
  void Draw(EditorState& s);

 private:
  void DrawNodeTransform(EditorState& s, int node);
  void DrawClipLabel(EditorState& s);

  KeyProperties key_properties_;  // the Key section below the DOF sliders
  ModifierPanel modifiers_;       // the active curve's modifier stack, below the clip

  // The node transform being dragged merges into one undo step; a new drag
  // (a field activated again) starts a new step.
  bool drag_has_command_ = false;
  int euler_node_ = -1;
  glm::vec3 euler_degrees_{0.0f};  // the rotation as shown, kept so it does not flip

  // The label being typed: the field's text, shown from the clip again when
  // the field is not active or another clip is shown.
  char label_buffer_[64] = "";
  int label_clip_ = -1;
  bool label_active_ = false;       // the field was active last frame
  bool label_has_command_ = false;  // this activation made a step: further typing merges
};

}  // namespace kinevo::ui
