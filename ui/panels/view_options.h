#pragma once

// The View Options window (View > Onion Skin & Motion Path Settings...): the
// onion skin's ghost counts, step or keyed mode, opacity and colours, and
// the motion path's range, ticks and colours, as Blender's Onion Skinning
// and Motion Paths panels. It edits EditorState::preferences.view (view
// state, never the project) and floats over the viewport's top left.
//
// Anchors for UI scripts: view.onion.enabled, view.onion.before,
// view.onion.after, view.onion.step, view.onion.keyed, view.onion.selected,
// view.onion.opacity, view.paths.enabled, view.paths.before,
// view.paths.after, view.paths.whole_range, view.paths.ticks, view.close.

#include "ui/editor_state.h"

namespace kinevo::ui {

class ViewOptionsPanel {
 public:
  // Draws the window while s.view_options_open. Returns true when a change
  // was committed this frame (a box ticked, a slider released, a colour
  // picked), so the caller saves the preferences then and not every frame
  // of a drag.
  bool Draw(EditorState& s);
};

}  // namespace kinevo::ui
