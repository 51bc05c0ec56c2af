#pragma once

// A drag that edits the project live and leaves ONE undo step. Each frame of
// the drag computes the whole edit from the state the drag began in (never
// from the previous frame, so nothing accumulates) and Update() swaps it for
// the previous frame's: the previous step is undone and the new one executed.
// Finish() logs the edit once; Cancel() takes it back. An undo or another
// edit in the middle of the drag ends the live step's ownership: it is never
// undone behind the animator's back.

#include <cstdint>
#include <memory>
#include <string>

#include "core/command/command.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

class LiveEdit {
 public:
  bool active() const { return applied_; }
  // Replaces the step applied by the previous Update() (if any) with
  // `command`; a null command just takes the previous step back. Returns
  // false (and logs the error) when the command fails; the project is then
  // as it was when the drag began.
  bool Update(EditorState& s, std::unique_ptr<core::Command> command);
  // Ends the drag: the last step stays on the undo stack and is logged.
  void Finish(EditorState& s);
  // Ends the drag and takes its step back.
  void Cancel(EditorState& s);

 private:
  bool applied_ = false;
  uint64_t revision_ = 0;  // the undo stack's revision right after our step
  std::string label_;
};

}  // namespace kinevo::ui
