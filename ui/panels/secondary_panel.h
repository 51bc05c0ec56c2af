#pragma once

// The Secondary Motion window (Window > Secondary Motion...): spring-damper
// chains and a ragdoll fall (core/secondary, docs/PROCEDURAL.md "Secondary
// motion"). It lists the project's chains with their stiffness, damping,
// gravity and mass (a drag is one undo step, applied on release), removes a
// chain, adds a spring tail under the selected joint (links and length),
// bakes the chains of the current clip's character into it, and drops the
// character as a ragdoll from the playhead with the document's ragdoll
// settings. Every change is one undo step (Edit > Undo "Add spring tail",
// "Edit spring chain", "Bake spring chains", "Ragdoll fall").
//
// Not drawn live before baking: a chain has memory (its state at t depends
// on the whole motion before t), which the pose pipeline's stages 1-3 do
// not have; bake to see it play.
//
// Anchors for UI scripts: secondary.add (Add spring tail), secondary.links,
// secondary.length, secondary.bake, secondary.ragdoll, secondary.remove:I,
// secondary.stiffness:I, secondary.damping:I.

#include <optional>
#include <string>

#include "core/secondary/secondary_doc.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

class SecondaryPanel {
 public:
  // Draws the window while s.secondary_open.
  void Draw(EditorState& s);

 private:
  // The document being dragged, applied as one step when the drag ends.
  std::optional<core::secondary::SecondaryDoc> pending_;
  int links_ = 8;
  float length_ = 0.9f;
};

}  // namespace kinevo::ui
