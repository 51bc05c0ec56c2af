#pragma once

// The inspector's Key section (Blender's Graph Editor sidebar, "F-Curve >
// Active Keyframe"): the active key — the last of EditorState::selected_keys
// — with its channel, a frame field (typing a frame moves the key; a frame
// another key of the channel holds is refused with a message in the log),
// its value (degrees for rotations, metres for translations), interpolation
// and easing, and the left / right handle types with the handles' frame
// offset and value where the type lets the animator place them. With several
// keys selected, value, interpolation, easing and handle types apply to all
// of them. Every change is one undo step: a drag (or typing) in a field is
// one live step replaced frame by frame (ui/edit/live_edit.h), a combo choice
// or a typed frame one command. The edits themselves are the plain functions
// of ui/edit/key_edits.h.

#include <string>

#include "ui/edit/live_edit.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

class KeyProperties {
 public:
  // Draws the section into the current window when keys of the current clip
  // are selected; draws nothing otherwise.
  void Draw(EditorState& s);

 private:
  // Runs the field drawn last as one live undo step: `make` computes its
  // edit from the project as it was when the field was activated (the live
  // step is taken back first), `changed` says whether the widget changed.
  template <typename Make>
  void Live(EditorState& s, const char* field, bool changed, Make make);
  // Moves `key` to `frame` (one undo step); a refusal goes to the log.
  void CommitFrame(EditorState& s, core::KeyRef key, int frame);
  void Report(EditorState& s, const std::string& error, bool refused);

  LiveEdit live_;
  std::string live_field_;            // the field whose edit is live, "" when none
  core::KeyRef pending_key_{-1, -1};  // the key whose frame is being typed
  float pending_frame_ = 0.0f;        // the frame typed so far
  float pending_from_ = 0.0f;         // the frame shown when typing began
  std::string reported_;              // the last message logged by a live field, not repeated
};

}  // namespace kinevo::ui
