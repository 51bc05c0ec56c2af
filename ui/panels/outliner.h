#pragma once

// Outliner: the scene graph as a tree (characters and their joints, props,
// cameras); clicking a joint selects it.

#include "ui/editor_state.h"

namespace kinevo::ui {

class Outliner {
 public:
  void Draw(EditorState& s);

 private:
  void JointTree(EditorState& s, int character, int joint);
};

}  // namespace kinevo::ui
