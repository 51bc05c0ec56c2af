#pragma once

// The blend-space window (Window > Blend spaces...): makes a 1D speed space
// from the selected character's looping gaits (each placed at its measured
// speed), picks a point in a space with a slider (1D) or a parameter pad
// (2D: the clips as labelled points, a dot to drag), shows each clip's
// weight, previews the mix live on the character through the pose pipeline
// (EditorState::blend_preview, driven DOFs) at the playhead's phase, and
// bakes the mix to an ordinary clip. Every project change is one undo step
// ("New blend space 'locomotion'", "Bake blend space 'locomotion'"); the
// parameter itself is the window's, not the project's.
//
// Anchors for UI scripts: blend.new (New from clips), blend.clip:NAME (a
// clip's checkbox), blend.space (the space combo), blend.value (the x
// field), blend.value_y (the y field, 2D), blend.pad (the pad's centre, 2D),
// blend.bake.

#include <memory>
#include <set>
#include <string>

#include <glm/vec2.hpp>

#include "core/blend/blend_space.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

class BlendPanel {
 public:
  // Draws the window while s.blend_open and keeps s.blend_preview current
  // (cleared whenever the window is closed or has nothing to preview).
  void Draw(EditorState& s);

 private:
  void DrawNew(EditorState& s);
  void DrawPad(EditorState& s, const core::blend::BlendSpace& space);
  void Preview(EditorState& s);

  std::set<std::string> checked_;  // clips ticked for "New from clips"
  std::string space_;              // the space shown
  glm::vec2 value_{0.0f};          // the parameter
  bool preview_ = true;
  // Rebuilt when the project's revision or the space changes.
  std::unique_ptr<core::blend::BlendEvaluator> evaluator_;
  std::string error_;
  uint64_t built_revision_ = ~uint64_t(0);
  std::string built_space_;
  // The mix at value_, remade when value_ or the evaluator changes (MixAt
  // measures the mixed stride: not every frame).
  core::blend::BlendMix mix_;
  glm::vec2 mixed_at_{1e30f};
};

}  // namespace kinevo::ui
