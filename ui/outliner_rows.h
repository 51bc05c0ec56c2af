#pragma once

// The outliner's tree as data (headless): the scene graph's nodes and the
// characters' joints as pre-order rows, their labels, tooltips, script
// anchors and selection. The panel (ui/panels/outliner.h) draws these rows
// and rebuilds them only when OutlinerSignature says the scene's structure
// changed; tests/editor/outliner_rows_test.cpp tests them without a window.

#include <cstdint>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

enum class OutlinerRowKind { kGroup, kCharacter, kJoint, kProp, kCamera };

// One row of the tree in pre-order: a row's subtree is the rows
// (index, end). Rows refer to the scene by index and hold no names, so the
// labels always show the scene as it is now.
struct OutlinerRow {
  OutlinerRowKind kind = OutlinerRowKind::kGroup;
  int depth = 0;       // 0 for top-level nodes
  int end = 0;         // one past the last row of this row's subtree
  int node = -1;       // the scene node; -1 on joint rows
  int character = -1;  // on character and joint rows
  int joint = -1;      // on joint rows
  int payload = -1;    // the prop / camera index on those rows
};

// The scene's nodes in parent order (children in index order), a
// character's joints under its node after its child nodes. Nodes whose
// parent index is out of range are listed at the top level, so a damaged
// graph still shows every node.
std::vector<OutlinerRow> BuildOutlinerRows(const core::Scene& scene);
// Changes whenever the rows BuildOutlinerRows gives would change (node names,
// parents, kinds, payloads; characters' joint names and parents).
uint64_t OutlinerSignature(const core::Scene& scene);

// The row's label and its tooltip ("Prop: box, 0.40 x 0.30 x 0.40 m").
std::string OutlinerLabel(const core::Scene& scene, const OutlinerRow& row);
std::string OutlinerTooltip(const core::Scene& scene, const OutlinerRow& row);
// The script anchor of the row: "outliner:box", "outliner:humanoid/l_knee".
std::string OutlinerAnchor(const core::Scene& scene, const OutlinerRow& row);

// Whether the row is what `s` has selected (a joint wins over a node, as in
// the inspector).
bool OutlinerRowSelected(const EditorState& s, const OutlinerRow& row);
// Selects the row's joint or node and clears the other kind of selection.
void SelectOutlinerRow(EditorState& s, const OutlinerRow& row);
// The index of the selected row, -1 when nothing listed is selected.
int SelectedOutlinerRow(const EditorState& s, const std::vector<OutlinerRow>& rows);
// The rows whose subtrees hold row `i`, outermost first.
std::vector<int> OutlinerAncestors(const std::vector<OutlinerRow>& rows, int i);

}  // namespace kinevo::ui
