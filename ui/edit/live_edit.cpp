#include "ui/edit/live_edit.h"

namespace kinevo::ui {

bool LiveEdit::Update(EditorState& s, std::unique_ptr<core::Command> command) {
  // Something else moved the stack since (an undo pressed mid-drag): the
  // step is no longer on top, and undoing now would take back another edit.
  if (applied_ && s.undo.revision() != revision_) applied_ = false;
  if (applied_) {
    // Raw undo: the step being replaced was never shown to the animator as
    // one of their own, so it is not logged.
    s.undo.Undo(s.project);
    applied_ = false;
  }
  if (command == nullptr) return true;
  label_ = command->Label();
  core::Status st = s.undo.Execute(s.project, std::move(command));
  if (!st) {
    s.LogError(st.message());
    return false;
  }
  applied_ = true;
  revision_ = s.undo.revision();
  return true;
}

void LiveEdit::Finish(EditorState& s) {
  if (applied_ && s.undo.revision() == revision_) s.Log(label_);
  applied_ = false;
  s.ValidateKeySelection();
}

void LiveEdit::Cancel(EditorState& s) {
  Update(s, nullptr);
  s.ValidateKeySelection();
}

}  // namespace kinevo::ui
