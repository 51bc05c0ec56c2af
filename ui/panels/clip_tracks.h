#pragma once

// The timeline's tracks (the dope sheet tab when no clip is current,
// "Timeline (all tracks)"), as Blender's NLA editor: one row per track with
// its clip strips. Drag a strip to move it, its edges to trim it, the small
// handles on its top corners to set the blend in / out; double-click a strip
// to edit its clip; right-click for speed, loop, blends and Remove; the track
// header mutes a track, sets its weight and adds strips (+). Each drag is one
// undo step (SetStripCommand through LiveEdit); the values come from
// ui/edit/strip_edits.h.
//
// Anchors for UI scripts: "strip:<track>:<i>" (the strip's middle),
// "strip.in:..." / "strip.out:..." (its edges), "strip.blend_in:..." /
// "strip.blend_out:..." (the blend handles), "track:<t>" (the header),
// "track.add:<t>" (its + button), "track.mute:<t>", "tracks.add" (+ Track)
// and "tracks.ruler:<frame>".

#include "imgui.h"
#include "ui/edit/live_edit.h"
#include "ui/edit/strip_edits.h"
#include "ui/editor_state.h"
#include "ui/panels/time_ruler.h"

namespace kinevo::ui {

class ClipTracks {
 public:
  // Draws into the remaining content region of the current window.
  void Draw(EditorState& s);

 private:
  struct Hit {
    int track = -1;
    int strip = -1;
    StripPart part = StripPart::kBody;
  };
  Hit HitStrip(const EditorState& s, ImVec2 p) const;
  void DrawHeader(EditorState& s, ImVec2 lo, ImVec2 hi);
  void DrawStrips(EditorState& s, ImVec2 lo, ImVec2 hi);
  void HandleInput(EditorState& s, ImVec2 lo, bool hovered);
  void DrawStripMenu(EditorState& s);
  // The strip's rectangle on screen.
  void StripRect(int track, const core::ClipStrip& strip, ImVec2* a, ImVec2* b) const;

  TimeAxis axis_;
  float view_t0_ = 0.0f, view_t1_ = 1.0f;
  float fitted_t0_ = 0.0f, fitted_t1_ = -1.0f;
  float rows_y0_ = 0.0f;
  float scroll_ = 0.0f;
  float track_h_ = 34.0f;

  bool scrubbing_ = false;
  bool pending_ = false;  // pressed on a strip, not yet dragged
  bool dragging_ = false;
  Hit drag_;
  ImVec2 press_{0, 0};
  core::ClipStrip drag_original_;
  core::ClipStrip drag_applied_;
  LiveEdit live_;
  bool snap_ = true;

  int selected_track_ = -1, selected_strip_ = -1;
  int menu_track_ = -1, menu_strip_ = -1;
  bool menu_edit_active_ = false;  // a menu slider drag in progress (merges into one step)
};

}  // namespace kinevo::ui
