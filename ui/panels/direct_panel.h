#pragma once

// The Direct window (Window > Direct...): a minimal front end of motion
// fusion (core/direct, docs/DIRECTING.md) until the Direct mode exists. It
// lists what the project's "direct" document directs — each character with
// its gait clip, path, strategy and priority, the props and the handshakes —
// and a Solve button that solves it on a background job (the UI thread only
// polls) and applies the clips as one undo step (Edit > Undo "Direct: solve
// N characters"), then shows the report. A solve started on a project that
// has changed by the time it ends is dropped, with a log line.
//
// Anchors for UI scripts: direct.solve (the button, while there is a
// document and no solve is running).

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

  // What the running job reads and writes (the job owns them until it ends).
  std::unique_ptr<core::Project> snapshot_;
  std::unique_ptr<core::Expected<core::direct::SolveResult>> result_;
  uint64_t revision_ = 0;  // the undo revision the snapshot was taken at
  std::string report_;     // the last solve's report, or its error
  // Last, so it is destroyed first: its destructor waits for a running job,
  // which still writes result_.
  core::BackgroundJob job_;
};

}  // namespace kinevo::ui
