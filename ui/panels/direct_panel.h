#pragma once

// The Direct window (Window > Direct...): the editor's front end of motion
// fusion (core/direct, docs/DIRECTING.md) beside the viewport's Direct tool
// (ui/direct/direct_tool.h). It picks what a click on the ground does (add
// a path point, place a prop of a kind, plan a path by A* to the clicked
// goal), edits each point's time and each prop's size (one undo step per
// field edit), lists the characters, and after a solve shows per character
// the strip of motion modes along its path with the constraint that
// triggered each, and the predicted collisions with how each was avoided.
// Its Solve button that solves it on a background job (the UI thread only
// polls) and applies the clips as one undo step (Edit > Undo "Direct: solve
// N characters"), then shows the report. A solve started on a project that
// has changed by the time it ends is dropped, with a log line.
//
// The mode table (a button opens it as its own window over the viewport):
// paper 002's δ as a grid, a row per mode and a column per input, each cell
// a combo of the next mode (entries that differ from the paper's figure 2
// highlighted; entries ModeTable::Refusal refuses shown disabled with the
// reason), a hold time per mode, Reset; each edit one undo step.
// Handshakes: pick the two characters, then a click on the ground (mode
// "places a handshake") or the list's fields (duration, delete).
// Solve keeps a core::direct::SolveCache across solves, so solving again
// fits only the characters whose inputs changed.
//
// Anchors for UI scripts: direct.solve (the button, while there is a
// document and no solve is running), direct.mode:path|prop|plan|handshake,
// direct.plan (Plan path), direct.table (opens the mode table),
// direct.cell:MODE:INPUT (a cell's combo), direct.option:MODE (an entry of
// the open combo), direct.table_reset.

#include <memory>
#include <string>

#include "core/base/background_job.h"
#include "core/direct/solver.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

class DirectPanel {
 public:
  // Polls a running solve every frame (whether or not the window is open)
  // and draws the window while s.direct_open.
  void Draw(EditorState& s);

 private:
  void Poll(EditorState& s);
  void DrawTools(EditorState& s, const core::direct::DirectScene& scene);
  void DrawSelected(EditorState& s, const core::direct::DirectScene& scene);
  void DrawDecisions(EditorState& s, const core::direct::DirectScene& scene);
  void DrawHandshakes(EditorState& s, const core::direct::DirectScene& scene);
  void DrawTable(EditorState& s, const core::direct::DirectScene& scene);
  // A float field that commits once, when the edit ends (one undo step).
  // Returns true on that frame with the value in *out.
  bool Field(const char* label, const std::string& id, float value, float speed, float lo, float hi,
             const char* format, float* out);

  // What the running job reads and writes (the job owns them until it ends).
  std::unique_ptr<core::Project> snapshot_;
  std::unique_ptr<core::Expected<core::direct::SolveResult>> result_;
  // The per-character fits of the last solve; the running job owns it.
  std::unique_ptr<core::direct::SolveCache> cache_ = std::make_unique<core::direct::SolveCache>();
  int last_fitted_ = -1, last_reused_ = 0;
  bool table_open_ = false;
  std::string table_message_;     // why the last table edit was refused
  uint64_t revision_ = 0;         // the undo revision the snapshot was taken at
  std::string report_;            // the last solve's report, or its error
  std::string solving_document_;  // the "direct" text the running job solves
  double solve_started_ = 0.0, solve_ms_ = -1.0;
  // The field being edited and its value while it is (Field()).
  std::string editing_;
  float editing_value_ = 0.0f;
  // Last, so it is destroyed first: its destructor waits for a running job,
  // which still writes result_.
  core::BackgroundJob job_;
};

}  // namespace kinevo::ui
