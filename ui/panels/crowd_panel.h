#pragma once

// The Crowd window (Window > Crowd...): makes, tunes and plays the
// project's crowd (core/crowd, ui/crowd/crowd_player.h, docs/DIRECTING.md
// "Crowds"). Every change of the document — making it, the agent count,
// a weight, removing it — is one SetExtensionCommand, so one undo step;
// play, pause and reset only move the view's simulation.
//
// Anchors for UI scripts: crowd.make (while there is no crowd), crowd.play,
// crowd.reset, crowd.count, crowd.remove, crowd.bake.

#include "ui/editor_state.h"

namespace kinevo::ui {

class CrowdPanel {
 public:
  // Keeps the crowd in step with the project's document and advances it by
  // dt every frame (whether or not the window is open), then draws the
  // window while s.crowd_open.
  void Draw(EditorState& s, float dt);

 private:
  int count_ = 0;  // the count slider while it is dragged
  bool editing_count_ = false;
  float weight_edit_[5] = {};  // the weight sliders' values while one is dragged
  int active_weight_ = -1;
};

}  // namespace kinevo::ui
