#include "ui/view/view_overlays.h"

#include "ui/view/onion_skin.h"

namespace kinevo::ui {

ViewRange CurrentViewRange(const EditorState& s) {
  return {s.TimeStart(), s.TimeEnd(), s.FrameRate(), s.loop};
}

bool UpdateMotionPath(EditorState& s) {
  if (s.selection.character < 0) return false;
  const MotionPathKey key{s.undo.revision(), s.project_serial, s.current_clip, s.selection,
                          CurrentViewRange(s)};
  return s.motion_paths.Update(s.project, key);
}

void AddViewOverlays(EditorState& s) {
  if (s.workspace != Workspace::kLayout) return;
  const ViewOptions& view = s.preferences.view;
  const ViewRange range = CurrentViewRange(s);
  AddOnionSkin(s.project, s.CurrentClip(), range, s.time, s.selection.character, view.onion,
               &s.overlays);
  if (!view.paths.enabled || s.selection.character < 0) return;
  UpdateMotionPath(s);
  s.motion_paths.AppendTo(view.paths, s.time, &s.overlays);
}

}  // namespace kinevo::ui
