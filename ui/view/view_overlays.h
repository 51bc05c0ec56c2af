#pragma once

// The editor's producer of the View menu's overlays: onion skin ghosts and
// the selected joint's motion path, from EditorState's view options, pushed
// into EditorState::overlays. The editor calls it once per frame after
// EvaluatePoses and before the viewport draws (ui/editor.cpp). Headless.

#include "ui/editor_state.h"

namespace kinevo::ui {

// The range the playhead moves in now (the current clip or the timeline).
ViewRange CurrentViewRange(const EditorState& state);

// Brings state.motion_paths up to date for the selected joint, the clip
// shown and the undo revision (a no-op when none of them changed). Returns
// true when it recomputed. Nothing to do without a selected joint.
bool UpdateMotionPath(EditorState& state);

// Appends the onion skin and motion path overlays the view options ask for;
// brings state.motion_paths up to date first (a no-op unless something it
// depends on changed). Draws nothing outside the Layout workspace.
void AddViewOverlays(EditorState& state);

}  // namespace kinevo::ui
