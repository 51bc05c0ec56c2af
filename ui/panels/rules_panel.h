#pragma once

// The Rules window (Window > Rules...): the project's rule systems
// (core/rules, docs/PROCEDURAL.md "Rule systems"), edited in the "rules"
// document. Two tabs:
//   Life: the rule in B/S notation, the board's size and edges, cells drawn
//     by clicking, seeded at random (seed, density) or cleared, stepped one
//     generation at a time, and baked into a "Life board" character whose
//     cells rise while alive.
//   L-system: axiom, rules (one "SYMBOL=SUCCESSOR [WEIGHT]" a line; several
//     for one symbol make it stochastic), angle, iterations and seed, a
//     preview of the plant, and a bake into a "Plant" character that grows.
//   Drive: bindings that drive a DOF of an existing character's clip from a
//     rule system (Life's population or one cell, the turtle's heading per
//     rewrite; offset + scale), each added, removed and baked to keys on
//     that channel as one undo step (core/rules/rule_drive.h).
// Every change is one undo step; each bake adds a character and its clip as
// one undo step (ui/edit/rules_edits.h). Refusals (a bad rule, a blow-up)
// are logged with their message and shown in the window.
//
// Anchors for UI scripts: rules.tab_life, rules.tab_lsystem, rules.step,
// rules.seed, rules.clear, rules.bake_life, rules.cell:X,Y (each cell's
// centre), rules.apply_lsystem, rules.bake_plant, rules.tab_drive,
// rules.drive_signal(:ITEM), rules.drive_clip(:ITEM), rules.drive_dof(:ITEM),
// rules.drive_add, rules.drive_bake:I, rules.drive_remove:I.

#include <string>

#include "ui/editor_state.h"

namespace kinevo::ui {

class RulesPanel {
 public:
  void Draw(EditorState& s);

 private:
  void DrawLife(EditorState& s);
  void DrawPlant(EditorState& s);
  void DrawDrive(EditorState& s);

  // Edit buffers, refilled from the document when it changes underneath
  // (undo, another edit).
  std::string synced_;  // the document text the buffers were filled from
  bool synced_valid_ = false;
  char rule_[32] = "B3/S23";
  int width_ = 16, height_ = 16, generations_ = 32;
  int seed_ = 1;
  float density_ = 0.3f;
  char axiom_[272] = "X";
  char rules_[4096] = "";
  float angle_ = 25.0f;
  int iterations_ = 4, plant_seed_ = 1;
  // The Drive tab's new binding.
  std::string drive_signal_ = "life_population";
  std::string drive_clip_, drive_dof_;
  int drive_cell_[2] = {0, 0};
  float drive_scale_ = 0.01f, drive_offset_ = 0.0f;
  std::string message_;  // the last refusal, shown under the buttons
};

}  // namespace kinevo::ui
