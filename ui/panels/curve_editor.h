#pragma once

// Curve editor (Blender's Graph Editor): every DOF curve of the selected
// joint in the current clip, each in its own colour, with a channel list on
// the left (show / hide, pick the active one) and the active key's properties
// on the right. Click, Shift-click and box-select keys (s.selected_keys, shared
// with the dope sheet); drag them (time snapped to frames, value free) and drag
// the bezier handles of selected keys — each drag is one undo step, executed on
// release while the curves show the result live. Interpolation and easing per
// key from the right-click menu, T, Ctrl+E or the key strip, each choice with a
// plot of its shape; handle types from the right-click menu or V. Home /
// "Frame all" fits the visible curves; the wheel zooms time (Ctrl+wheel:
// values), middle-drag pans.
//
// The headless parts are in ui/edit/ so tests/ui/panels/curve_editor_test.cpp can
// check them without a window: the geometry (view transform, fitting, hit
// tests) in curve_geometry.h, the drags (preview and what a release executes)
// in curve_drag.h, interpolation edits and shape samples in
// interpolation_edits.h. This header includes them for its callers.

#include <memory>
#include <set>
#include <span>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "core/curve/curve.h"
#include "imgui.h"
#include "ui/edit/curve_drag.h"
#include "ui/edit/curve_geometry.h"
#include "ui/edit/interpolation_edits.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

// ---- the panel -------------------------------------------------------------------

class CurveEditor {
 public:
  // Draws into the remaining content region of the current window.
  void Draw(EditorState& s);

 private:
  struct Channel {
    int dof = -1;
    std::string name;
    ShownCurve shown;  // shown.curve is null when the DOF has no channel yet
    ImU32 colour = 0;
    bool visible = true;
  };

  std::vector<Channel> Channels(const EditorState& s) const;
  void DrawChannelList(EditorState& s, std::vector<Channel>& channels, ImVec2 pos, ImVec2 size);
  void DrawKeyStrip(EditorState& s, const std::vector<Channel>& channels, ImVec2 pos, ImVec2 size);
  // The active key's fields (interpolation, easing), top of the strip.
  void DrawKeyFields(EditorState& s, const std::vector<Channel>& channels);
  void DrawGraph(EditorState& s, const std::vector<Channel>& channels, ImVec2 pos, ImVec2 size);
  void DrawRulers(EditorState& s, ImDrawList* dl) const;
  void HandleGraphInput(EditorState& s, const std::vector<Channel>& channels,
                        std::span<const ShownCurve> shown, bool hovered);
  void FinishDrag(EditorState& s, const std::vector<Channel>& channels);
  // The drag's offset beside the cursor, or a tooltip for the key under it.
  void DrawFeedback(EditorState& s, const std::vector<Channel>& channels, const CurveHit& hover,
                    bool hovered);
  // The popups: T (interpolation), Ctrl+E (easing), V (handle type), right click (all three).
  void DrawPopups(EditorState& s);
  void ApplyInterpolation(EditorState& s, core::Interpolation interpolation, core::Easing easing);
  // Both handles of every selected key (V), one undo step.
  void ApplyHandleType(EditorState& s, core::HandleType type);
  void FrameAll(EditorState& s, std::span<const ShownCurve> shown);
  // Deletes the selected keys (one undo step).
  void DeleteSelected(EditorState& s);
  // The selected keys a drag moves: those on the visible curves shown here.
  std::vector<core::KeyRef> Movable(const EditorState& s,
                                    const std::vector<Channel>& channels) const;
  // Every channel's display scale (hidden ones too), for the drag functions.
  static std::vector<ShownCurve> Scales(const std::vector<Channel>& channels);

  CurveView view_;
  bool fitted_ = false;
  std::string fit_for_;  // clip + joint the view was fitted for
  size_t fit_keys_ = 0;  // visible key count when fitted
  bool user_view_ = false;
  std::set<std::string> hidden_;  // DOF names hidden in the channel list
  core::KeyRef active_{-1, -1};   // the key the strip shows

  CurveDrag drag_;
  core::KeyRef hover_ref_{-1, -1};  // the key under the pointer, and since when
  double hover_since_ = 0.0;
  bool open_interp_ = false, open_easing_ = false, open_handles_ = false, open_context_ = false;
};

}  // namespace kinevo::ui
