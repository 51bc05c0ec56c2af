#pragma once

// Dope sheet (as Blender's / Maya's): the current clip's keys in rows per
// character -> joint -> DOF, with summary rows (character, joint) that show
// the union of their keys and fold away. Click / Shift-click / box-select
// keys, drag to move them by whole frames, S to scale them about the
// playhead, Delete / X, Ctrl+C / Ctrl+V (paste at the playhead), A / Alt+A,
// Ctrl+D duplicate; the ruler scrubs. The selection is EditorState::
// selected_keys, shared with the curve editor. Every edit is one undo step,
// built by ui/edit/key_edits.h. Without a current clip the panel shows the
// timeline's tracks instead (ui/panels/clip_tracks.h).
//
// Anchors for UI scripts: "dope.key:<row id>:<k>" (a DOF row's id is the DOF
// name and k the key index; a summary row's id is the character or joint
// name and k its column), "dope.gap:<row id>:<k>" (empty space right of that
// key, to start a box), "dope.row:<row id>" (the row header),
// "dope.ruler:<frame>" (the ruler at labelled frames), "dope.empty" (a point
// of the key area right of the last key on the first row), "dope.snap" and
// "dope.scale" (the corner's Snap checkbox and Scale... button),
// "dope.only_selected" (its Sel checkbox) and
// "dope.area.min" / "dope.area.max" (the key area's corners).

#include <set>
#include <string>
#include <vector>

#include "imgui.h"
#include "ui/edit/key_edits.h"
#include "ui/edit/live_edit.h"
#include "ui/editor_state.h"
#include "ui/panels/clip_tracks.h"
#include "ui/panels/time_ruler.h"

namespace kinevo::ui {

class DopeSheet {
 public:
  // Draws into the remaining content region of the current window.
  void Draw(EditorState& s);
  // The time axis of the last Draw (the label track above the ruler follows it).
  const TimeAxis& axis() const { return axis_; }

  // For scripts and tests: what was copied last.
  const KeyClipboard& clipboard() const { return clipboard_; }

 private:
  enum class Drag { kNone, kScrub, kBox, kPendingMove, kMove, kScale };

  void DrawBackground(ImDrawList* dl, size_t row_count, ImVec2 origin, ImVec2 keys_lo,
                      ImVec2 end) const;
  void DrawHeader(EditorState& s, const std::vector<DopeRow>& rows, ImVec2 lo, ImVec2 hi);
  void DrawKeys(EditorState& s, const core::Clip& clip, const std::vector<DopeRow>& rows, ImVec2 lo,
                ImVec2 hi);
  void HandleKeyArea(EditorState& s, const core::Clip& clip, const std::vector<DopeRow>& rows,
                     ImVec2 lo, ImVec2 hi, bool hovered);
  void HandleShortcuts(EditorState& s, const core::Clip& clip);
  void DrawContextMenu(EditorState& s, const core::Clip& clip);
  // Copies, pastes, deletes and duplicates the selection (one undo step each).
  void Copy(EditorState& s, const core::Clip& clip);
  void Paste(EditorState& s);
  void Delete(EditorState& s, const core::Clip& clip);
  void Duplicate(EditorState& s, const core::Clip& clip);
  void ApplyScale(EditorState& s, float factor);
  // The keys of the row under screen y at the key column nearest x (within
  // a few pixels); empty when none.
  bool DrawDenseRow(ImDrawList* dl, const core::Clip& clip, const DopeRow& row,
                    const SelectedSet& selected, ImVec2 lo, ImVec2 hi, float cy, float t0,
                    float t1) const;
  std::vector<core::KeyRef> HitKeys(const core::Clip& clip, const std::vector<DopeRow>& rows,
                                    ImVec2 p) const;
  int RowAt(float y) const;  // -1 outside the rows

  ClipTracks tracks_;
  std::set<std::string> collapsed_;
  TimeAxis axis_;
  float view_t0_ = 0.0f, view_t1_ = 1.0f;
  float view_range_t0_ = 0.0f, view_range_t1_ = -1.0f;  // the range the view was fitted to
  float rows_y0_ = 0.0f;                                // screen y of the first row (scrolled)
  float scroll_ = 0.0f;
  float row_h_ = 18.0f;
  bool keys_hovered_ = false;  // the key area was hovered this frame
  int last_clip_ = -2;
  Selection last_selection_{-2, -2};

  Drag drag_ = Drag::kNone;
  ImVec2 press_{0, 0};
  bool press_shift_ = false;
  std::vector<core::KeyRef> press_keys_;  // the keys under the press, if any
  std::vector<core::KeyRef> drag_keys_;   // the selection the move / scale began with
  std::vector<core::KeyRef> box_before_;  // the selection before a Shift box
  int applied_frames_ = 0;
  float applied_scale_ = 1.0f;
  float scale_pivot_ = 0.0f;
  LiveEdit live_;

  bool snap_ = true;
  bool only_selected_ = false;  // list only the selected joint (Blender's Only Show Selected)
  float scale_field_ = 1.0f;
  KeyClipboard clipboard_;
};

}  // namespace kinevo::ui
