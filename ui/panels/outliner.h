#pragma once

// Outliner: every node of the scene graph as a tree, as Blender's outliner
// shows objects — characters open onto their joint hierarchy, props show
// their kind, cameras and group nodes their place in the graph.
//
// - Click selects a joint (EditorState::selection) or any other node
//   (EditorState::selected_node, which the inspector edits); the other kind
//   of selection is cleared. The selected row is highlighted, and when the
//   selection changes elsewhere (the viewport) its ancestors open and the
//   list scrolls to it.
// - Double-click, or F while the outliner is hovered, frames the selection
//   (EditorState::frame_selected_requested).
// - Right click: the row's context menu (frame it; on a joint insert keys; on
//   a character expand / collapse its joints). Core has no command that
//   removes a prop or hides a node, so there is no Delete or visibility
//   toggle here: every edit must be an undoable core command.
// - Hovering a row shows its kind (and size, DOF count...) as a tooltip.
// - Anchors for UI scripts: "outliner:NODE" for a node row,
//   "outliner:CHARACTER/JOINT" for a joint row.
//
// The rows come from BuildOutlinerRows, a plain function of the scene
// (ui/outliner_rows.h, headless); the panel rebuilds them only when
// OutlinerSignature says the scene's structure changed.

#include <cstdint>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "ui/editor_state.h"
#include "ui/outliner_rows.h"

namespace kinevo::ui {

class Outliner {
 public:
  void Draw(EditorState& s);

 private:
  // Draws rows [first, last) of one level and, for open rows, their subtrees.
  void DrawRows(EditorState& s, int first, int last);
  void DrawContextMenu(EditorState& s, const OutlinerRow& row, int index);

  std::vector<OutlinerRow> rows_;
  uint64_t signature_ = 0;
  bool built_ = false;
  // What was selected when the outliner last drew: a change it did not make
  // itself (a pick in the viewport) opens the way to the new selection and
  // scrolls to it.
  Selection last_selection_;
  int last_node_ = -1;
  std::vector<int> reveal_;  // rows to open this frame (the new selection's ancestors)
  bool scroll_pending_ = false;
  // Expand all / Collapse all of a character: the rows [first, end) of its
  // subtree get this open state on the next frame (-1: none); apply_* is the
  // request being applied in this frame.
  int open_first_ = -1, open_end_ = -1, apply_first_ = -1, apply_end_ = -1;
  bool open_value_ = true, apply_value_ = true;
  // The row under the mouse and since when (ImGui time), for tooltips.
  unsigned int hovered_id_ = 0;
  double hover_since_ = 0.0;
  bool any_hovered_ = false;
};

}  // namespace kinevo::ui
