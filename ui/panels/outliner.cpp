#include "ui/panels/outliner.h"

#include <algorithm>
#include <cstdio>

#include "core/project/project_io.h"
#include "ui/backend/key_input.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {

// ---- the panel ---------------------------------------------------------------------

void Outliner::DrawContextMenu(EditorState& s, const OutlinerRow& row, int index) {
  const std::string label = OutlinerLabel(s.project.scene, row);
  ImGui::TextDisabled("%s", label.c_str());
  ImGui::Separator();
  if (ImGui::MenuItem("Frame selected", "F")) {
    SelectOutlinerRow(s, row);
    s.frame_selected_requested = true;
  }
  PublishItemAnchor(s, "outliner.menu:frame");
  if (row.kind == OutlinerRowKind::kJoint) {
    if (ImGui::MenuItem("Insert keys", "I")) {
      SelectOutlinerRow(s, row);
      s.KeySelectedJoint();
    }
    PublishItemAnchor(s, "outliner.menu:key");
  }
  if (row.kind == OutlinerRowKind::kCharacter && row.end > index + 1) {
    if (ImGui::MenuItem("Expand all joints")) {
      open_first_ = index + 1;
      open_end_ = row.end;
      open_value_ = true;
    }
    PublishItemAnchor(s, "outliner.menu:expand");
    if (ImGui::MenuItem("Collapse all joints")) {
      open_first_ = index + 1;
      open_end_ = row.end;
      open_value_ = false;
    }
    PublishItemAnchor(s, "outliner.menu:collapse");
  }
}

void Outliner::DrawRows(EditorState& s, int first, int last) {
  const core::Scene& scene = s.project.scene;
  for (int i = first; i < last; i = std::max(rows_[i].end, i + 1)) {
    const OutlinerRow& row = rows_[i];
    const bool leaf = row.end <= i + 1;
    const bool selected = OutlinerRowSelected(s, row);
    ImGuiTreeNodeFlags flags = ImGuiTreeNodeFlags_OpenOnArrow | ImGuiTreeNodeFlags_SpanAvailWidth;
    if (row.kind != OutlinerRowKind::kCharacter) flags |= ImGuiTreeNodeFlags_DefaultOpen;
    if (leaf) flags |= ImGuiTreeNodeFlags_Leaf | ImGuiTreeNodeFlags_NoTreePushOnOpen;
    if (selected) flags |= ImGuiTreeNodeFlags_Selected;
    if (row.kind == OutlinerRowKind::kCharacter) ImGui::SetNextItemOpen(true, ImGuiCond_Once);
    if (i >= apply_first_ && i < apply_end_ && !leaf) ImGui::SetNextItemOpen(apply_value_);
    if (!reveal_.empty() && std::binary_search(reveal_.begin(), reveal_.end(), i)) {
      ImGui::SetNextItemOpen(true);
    }
    // Joint and node rows can be siblings (a character's child nodes and its
    // root joint): keep their IDs apart.
    ImGui::PushID(row.kind == OutlinerRowKind::kJoint ? -(row.joint + 1) : row.node);
    const std::string label = OutlinerLabel(scene, row);
    const unsigned int id = ImGui::GetID("row");
    const bool open = ImGui::TreeNodeEx("row", flags, "%s", label.c_str());
    const bool toggled = ImGui::IsItemToggledOpen();
    const bool hovered = ImGui::IsItemHovered();
    PublishItemAnchor(s, OutlinerAnchor(scene, row));
    if (selected && scroll_pending_) {
      if (!ImGui::IsItemVisible()) ImGui::SetScrollHereY(0.5f);
      scroll_pending_ = false;
    }
    if (!toggled && (ImGui::IsItemClicked(ImGuiMouseButton_Left) ||
                     ImGui::IsItemClicked(ImGuiMouseButton_Right))) {
      if (!OutlinerRowSelected(s, row) && row.kind != OutlinerRowKind::kJoint) {
        s.Log("Selected " + label);
      }
      SelectOutlinerRow(s, row);
    }
    if (hovered && !toggled && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
      s.frame_selected_requested = true;
    }
    if (ImGui::BeginPopupContextItem("context")) {
      DrawContextMenu(s, row, i);
      ImGui::EndPopup();
    }
    // The kind after the name, dimmed, as Blender's outliner shows data.
    const char* detail = nullptr;
    char dof_text[32];
    if (row.kind == OutlinerRowKind::kProp && row.payload >= 0 &&
        row.payload < static_cast<int>(scene.props.size())) {
      detail = core::PropKindName(scene.props[row.payload].kind).data();
    } else if (row.kind == OutlinerRowKind::kCharacter) {
      std::snprintf(dof_text, sizeof(dof_text), "%d DOF",
                    scene.characters[row.character].skeleton.DofCount());
      detail = dof_text;
    } else if (row.kind == OutlinerRowKind::kCamera) {
      detail = "camera";
    } else if (row.kind == OutlinerRowKind::kGroup) {
      detail = "group";
    }
    // A prop named after its kind ("box") needs no tag; the tooltip has it.
    if (detail != nullptr && label != detail) {
      ImGui::SameLine();
      ImGui::TextDisabled("%s", detail);
    }
    // Tooltips after a short rest on the row, so moving through the list
    // does not flash one per row.
    if (hovered) {
      if (hovered_id_ != id) {
        hovered_id_ = id;
        hover_since_ = ImGui::GetTime();
      } else if (ImGui::GetTime() - hover_since_ > 0.4 && !ImGui::IsPopupOpen("context")) {
        ImGui::SetTooltip("%s", OutlinerTooltip(scene, row).c_str());
      }
      any_hovered_ = true;
    }
    if (open && !leaf) {
      DrawRows(s, i + 1, row.end);
      ImGui::TreePop();
    }
    ImGui::PopID();
  }
}

void Outliner::Draw(EditorState& s) {
  const EditorLayout& l = s.layout;
  ImGuiIO& io = ImGui::GetIO();
  BeginPanel("Outliner", {0, l.menu_h}, {l.left_w, io.DisplaySize.y - l.menu_h - l.status_h});
  const core::Scene& scene = s.project.scene;
  const uint64_t signature = OutlinerSignature(scene);
  if (!built_ || signature != signature_) {
    rows_ = BuildOutlinerRows(scene);
    signature_ = signature;
    built_ = true;
    open_first_ = open_end_ = -1;
  }
  apply_first_ = open_first_;
  apply_end_ = open_end_;
  apply_value_ = open_value_;
  open_first_ = open_end_ = -1;
  // A selection made elsewhere (the viewport, --select, a script): open the
  // way to it and scroll it into view.
  const bool changed = !(s.selection == last_selection_) || s.selected_node != last_node_;
  reveal_.clear();
  if (changed || s.scroll_to_selection) {
    const int selected = SelectedOutlinerRow(s, rows_);
    if (selected >= 0) {
      reveal_ = OutlinerAncestors(rows_, selected);
      scroll_pending_ = true;
    }
    s.scroll_to_selection = false;
  }
  if (rows_.empty()) {
    ImGui::TextDisabled("The scene is empty.");
    ImGui::TextDisabled("File > New or File > Open...");
  }
  any_hovered_ = false;
  DrawRows(s, 0, static_cast<int>(rows_.size()));
  if (!any_hovered_) hovered_id_ = 0;
  scroll_pending_ = false;
  // F over the outliner frames the selection, as over the viewport.
  if (ImGui::IsWindowHovered(ImGuiHoveredFlags_RootAndChildWindows) && !io.WantTextInput &&
      !io.KeyCtrl && !io.KeyAlt &&
      (KeyPressed(Key::kF, false) || KeyPressed(Key::kKeypadDecimal, false)) &&
      (s.selection.character >= 0 || s.selected_node >= 0)) {
    s.frame_selected_requested = true;
  }
  last_selection_ = s.selection;
  last_node_ = s.selected_node;
  ImGui::End();
}

}  // namespace kinevo::ui
