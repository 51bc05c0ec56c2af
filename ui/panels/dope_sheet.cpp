#include "ui/panels/dope_sheet.h"

// Section index: Draw (layout, input, drawing), the row header, the keys,
// the key-area input (click, box, move, scale), shortcuts and the context
// menu, and the edits (copy, paste, delete, scale).

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ui/backend/key_input.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {
namespace {

// Executes a key edit as one undo step and selects the keys it produced; a
// refused edit (no command) logs why, and a partial one logs what it skipped.
void ApplyKeyEdit(EditorState& s, KeyEdit e) {
  if (e.command == nullptr) {
    s.LogError(e.error);
    return;
  }
  if (s.Execute(std::move(e.command))) {
    s.selected_keys = e.selection;
    s.ValidateKeySelection();
    if (!e.error.empty()) s.LogError(e.error);
  }
}

constexpr float kLabelWidth = 200.0f;
constexpr float kIndent = 14.0f;
constexpr float kDragThreshold = 3.0f;
constexpr float kHitRadius = 6.0f;

constexpr ImU32 kSelectedKey = IM_COL32(255, 166, 48, 255);
constexpr ImU32 kKeyOutline = IM_COL32(16, 16, 18, 255);

ImU32 RowBackground(const DopeRow& row, int index) {
  switch (row.kind) {
    case DopeRowKind::kCharacter:
    case DopeRowKind::kEnvironment:
      return IM_COL32(50, 56, 70, 255);
    case DopeRowKind::kJoint:
      return IM_COL32(47, 48, 54, 255);
    default:
      return index % 2 ? IM_COL32(41, 42, 46, 255) : IM_COL32(44, 45, 49, 255);
  }
}

// `top` blended over the opaque `bottom` as the GPU's alpha blend does: one opaque
// rectangle instead of two for lavapipe to shade.
ImU32 Over(ImU32 top, ImU32 bottom) {
  const unsigned a = (top >> IM_COL32_A_SHIFT) & 0xFF;
  auto mix = [&](int shift) {
    const unsigned t = (top >> shift) & 0xFF, b = (bottom >> shift) & 0xFF;
    // Each term rounded on its own, as lavapipe's 8-bit blend does (so the pixels match).
    return ((t * a + 127) / 255 + (b * (255 - a) + 127) / 255) << shift;
  };
  return mix(IM_COL32_R_SHIFT) | mix(IM_COL32_G_SHIFT) | mix(IM_COL32_B_SHIFT) | IM_COL32_A_MASK;
}

void Diamond(ImDrawList* dl, ImVec2 c, float r, ImU32 fill, ImU32 outline) {
  dl->AddQuadFilled(ImVec2(c.x, c.y - r - 1), ImVec2(c.x + r + 1, c.y), ImVec2(c.x, c.y + r + 1),
                    ImVec2(c.x - r - 1, c.y), outline);
  dl->AddQuadFilled(ImVec2(c.x, c.y - r), ImVec2(c.x + r, c.y), ImVec2(c.x, c.y + r),
                    ImVec2(c.x - r, c.y), fill);
}

std::string Plural(int n, const char* what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

// Blender's "Only Show Selected": the character summary, the selected
// joint's rows and the environment channels.
void KeepSelectedJoint(std::vector<DopeRow>& rows, int joint) {
  std::erase_if(rows, [&](const DopeRow& r) {
    return (r.kind == DopeRowKind::kJoint || r.kind == DopeRowKind::kDof) && r.joint != joint;
  });
}

}  // namespace

// ---- Draw ------------------------------------------------------------------------

void DopeSheet::Draw(EditorState& s) {
  const core::Clip* clip_ptr = s.CurrentClip();
  if (clip_ptr == nullptr) {
    live_.Cancel(s);
    drag_ = Drag::kNone;
    tracks_.Draw(s);
    return;
  }
  ImGuiIO& io = ImGui::GetIO();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 end(origin.x + avail.x, origin.y + std::max(avail.y, 40.0f));
  const float ruler_h = ImGui::GetFrameHeight() + 2.0f;
  row_h_ = std::round(ImGui::GetTextLineHeight() + 5.0f);

  // The view fits the clip's range when the clip (or its duration) changes.
  const float range_t0 = s.TimeStart(), range_t1 = s.TimeEnd();
  if (s.current_clip != last_clip_ || range_t0 != view_range_t0_ || range_t1 != view_range_t1_) {
    if (s.current_clip != last_clip_) scroll_ = 0.0f;
    view_t0_ = range_t0;
    view_t1_ = std::max(range_t1, range_t0 + 1e-2f);
    view_range_t0_ = range_t0;
    view_range_t1_ = range_t1;
    last_clip_ = s.current_clip;
  }
  const ImVec2 keys_lo(origin.x + kLabelWidth, origin.y + ruler_h);
  const ImVec2 keys_hi(end.x, end.y);
  axis_ = TimeAxis{keys_lo.x + 12.0f, keys_hi.x - 18.0f, view_t0_, view_t1_, s.FrameRate()};

  // Rows; the selected joint's are always listed, and scrolled to when it changes.
  const int character = s.project.scene.FindCharacter(clip_ptr->character);
  const core::Skeleton* skeleton = s.project.SkeletonFor(*clip_ptr);
  const int always_joint = s.selection.character == character ? s.selection.joint : -1;
  std::vector<DopeRow> rows = BuildDopeRows(*clip_ptr, skeleton, collapsed_, always_joint);
  if (only_selected_ && always_joint >= 0) KeepSelectedJoint(rows, always_joint);
  const float area_h = keys_hi.y - keys_lo.y;
  const float content_h = rows.size() * row_h_;
  if (!(s.selection == last_selection_)) {
    last_selection_ = s.selection;
    for (size_t r = 0; r < rows.size(); ++r) {
      if (rows[r].kind == DopeRowKind::kJoint && rows[r].joint == always_joint) {
        const float top = r * row_h_;
        // Show the joint row and as many of its DOF rows as fit.
        if (top < scroll_ || top + 4 * row_h_ > scroll_ + area_h) {
          scroll_ = top - row_h_;
        }
        break;
      }
    }
  }

  // Input first, so what is drawn is this frame's state.
  // Below the corner's widgets (an earlier item over them would take their clicks).
  ImGui::SetCursorScreenPos(ImVec2(origin.x, keys_lo.y));
  ImGui::InvisibleButton("##dope_header", ImVec2(kLabelWidth, std::max(end.y - keys_lo.y, 1.0f)));
  const bool header_hovered = ImGui::IsItemHovered();
  const bool header_clicked = ImGui::IsItemClicked(ImGuiMouseButton_Left);
  ImGui::SetCursorScreenPos(ImVec2(keys_lo.x, origin.y));
  ImGui::InvisibleButton(
      "##dope_keys",
      ImVec2(std::max(keys_hi.x - keys_lo.x, 1.0f), std::max(end.y - origin.y, 1.0f)),
      ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
          ImGuiButtonFlags_MouseButtonMiddle);
  const bool keys_hovered = ImGui::IsItemHovered();
  keys_hovered_ = keys_hovered;
  s.keys_panel_hovered = s.keys_panel_hovered || header_hovered || keys_hovered;

  if ((header_hovered || keys_hovered) && !io.KeyCtrl && io.MouseWheel != 0.0f) {
    scroll_ -= io.MouseWheel * 3.0f * row_h_;
  }
  scroll_ = std::clamp(scroll_, 0.0f, std::max(content_h - area_h + 4.0f, 0.0f));
  rows_y0_ = keys_lo.y - scroll_;
  if (ZoomPanView(&view_t0_, &view_t1_, axis_, range_t0, range_t1, keys_hovered)) {
    axis_.t0 = view_t0_;
    axis_.t1 = view_t1_;
  }

  if (header_clicked) {
    const int r = RowAt(io.MousePos.y);
    if (r >= 0 && r < static_cast<int>(rows.size())) {
      const DopeRow& row = rows[r];
      const float tri_x = origin.x + 6.0f + row.depth * kIndent;
      if (row.summary() && io.MousePos.x < tri_x + 14.0f) {
        if (!collapsed_.erase(row.id)) collapsed_.insert(row.id);
      } else if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
        // Double-click a row: select all its keys (Shift adds), as Blender.
        std::vector<core::KeyRef> keys;
        for (const RowKey& k : RowKeys(*clip_ptr, row, s.FrameRate())) {
          keys.insert(keys.end(), k.keys.begin(), k.keys.end());
        }
        if (!io.KeyShift) s.selected_keys.clear();
        SelectAdd(s.selected_keys, keys);
      } else if (row.joint >= 0 && character >= 0) {
        s.selection = {character, row.joint};
        last_selection_ = s.selection;  // no scroll: the animator clicked it here
        if (row.dof >= 0) s.curve_dof = row.dof;
      }
    }
  }

  HandleKeyArea(s, *clip_ptr, rows, keys_lo, keys_hi, keys_hovered);
  if (header_hovered || keys_hovered || drag_ != Drag::kNone) HandleShortcuts(s, *clip_ptr);
  DrawContextMenu(s, s.project.clips[s.current_clip]);

  // Drawing (the clip may have changed above: re-read it and its rows).
  const core::Clip& clip = s.project.clips[s.current_clip];
  const int shown_joint = s.selection.character == character ? s.selection.joint : -1;
  rows = BuildDopeRows(clip, skeleton, collapsed_, shown_joint);
  if (only_selected_ && shown_joint >= 0) KeepSelectedJoint(rows, shown_joint);
  DrawBackground(dl, rows.size(), origin, keys_lo, end);
  DrawHeader(s, rows, ImVec2(origin.x, keys_lo.y), ImVec2(keys_lo.x, end.y));
  DrawKeys(s, clip, rows, keys_lo, keys_hi);
  DrawRuler(dl, axis_, ImVec2(keys_lo.x, origin.y), ImVec2(keys_hi.x, keys_lo.y), range_t0,
            range_t1);
  for (int f = 0; f <= s.FrameCount(); f += RulerStep(axis_)) {
    const float x = axis_.ToX(range_t0 + f / s.FrameRate());
    if (x >= keys_lo.x && x <= keys_hi.x) {
      PublishAnchor(s, "dope.ruler:" + std::to_string(f), ImVec2(x, origin.y + 0.5f * ruler_h));
    }
  }
  DrawPlayhead(dl, axis_, s.time, s.Frame(), origin.y, keys_lo.y, end.y);
  dl->AddLine(ImVec2(keys_lo.x - 0.5f, origin.y), ImVec2(keys_lo.x - 0.5f, end.y),
              IM_COL32(20, 20, 23, 255));
  PublishAnchor(s, "dope.area.min", keys_lo);
  PublishAnchor(s, "dope.area.max", keys_hi);

  // The corner above the row header: snapping, and the scale field.
  ImGui::SetCursorScreenPos(ImVec2(origin.x + 2.0f, origin.y));
  ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(4, 2));
  ImGui::Checkbox("Snap", &snap_);
  PublishItemAnchor(s, "dope.snap");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Move keys by whole frames and scale onto frames");
  ImGui::SameLine();
  if (ImGui::Button("Scale...")) ImGui::OpenPopup("##dope_scale");
  PublishItemAnchor(s, "dope.scale");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Scale the selected keys about the playhead (S)");
  ImGui::SameLine();
  ImGui::Checkbox("Sel", &only_selected_);
  PublishItemAnchor(s, "dope.only_selected");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("Only the selected joint's rows (%d keys selected)",
                      static_cast<int>(s.selected_keys.size()));
  }
  ImGui::PopStyleVar();
  if (ImGui::BeginPopup("##dope_scale")) {
    ImGui::TextUnformatted("Scale the selected keys about the playhead");
    ImGui::SetNextItemWidth(120);
    ImGui::InputFloat("Factor", &scale_field_, 0.1f, 0.5f, "%.3f");
    scale_field_ = std::clamp(scale_field_, 0.01f, 100.0f);
    if (ImGui::Button("Apply") || KeyPressed(Key::kEnter, false)) {
      ApplyScale(s, scale_field_);
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

void DopeSheet::DrawBackground(ImDrawList* dl, size_t row_count, ImVec2 origin, ImVec2 keys_lo,
                               ImVec2 end) const {
  // Every row paints an opaque background over the header and the key area, and the ruler
  // its own: the panel's background is only seen in the corner above the header and below
  // the last row, so only those parts are drawn (lavapipe shades every covered pixel, and
  // this rectangle was the timeline's largest). The parts reach 1 px under the rows so no
  // pixel row between them is left out whatever the rounding.
  const ImU32 bg = IM_COL32(36, 37, 40, 255);
  const float rows_top = std::max(keys_lo.y, rows_y0_);
  const float rows_bottom = std::min(end.y, rows_y0_ + row_count * row_h_);
  if (rows_bottom <= rows_top) {
    dl->AddRectFilled(origin, end, bg);
    return;
  }
  dl->AddRectFilled(origin, ImVec2(keys_lo.x, keys_lo.y + 1.0f), bg);
  if (rows_top > keys_lo.y) {
    dl->AddRectFilled(ImVec2(origin.x, keys_lo.y), ImVec2(end.x, rows_top + 1.0f), bg);
  }
  if (rows_bottom < end.y) dl->AddRectFilled(ImVec2(origin.x, rows_bottom - 1.0f), end, bg);
}

int DopeSheet::RowAt(float y) const {
  if (y < rows_y0_ + scroll_) return -1;  // above the first visible row: the ruler
  const int r = static_cast<int>(std::floor((y - rows_y0_) / row_h_));
  return r;
}

// ---- the row header -------------------------------------------------------------------

void DopeSheet::DrawHeader(EditorState& s, const std::vector<DopeRow>& rows, ImVec2 lo, ImVec2 hi) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const int character =
      s.CurrentClip() ? s.project.scene.FindCharacter(s.CurrentClip()->character) : -1;
  const bool mine = s.selection.character == character && character >= 0;
  dl->PushClipRect(lo, hi, true);
  for (size_t r = 0; r < rows.size(); ++r) {
    const DopeRow& row = rows[r];
    const float y = rows_y0_ + r * row_h_;
    if (y + row_h_ < lo.y || y > hi.y) continue;
    const ImVec2 a(lo.x, y), b(hi.x, y + row_h_);
    const bool selected_joint = mine && row.joint == s.selection.joint && row.joint >= 0;
    const ImU32 background = RowBackground(row, static_cast<int>(r));
    dl->AddRectFilled(a, b,
                      selected_joint ? Over(IM_COL32(70, 110, 190, 70), background) : background);
    if (ImGui::IsMouseHoveringRect(a, b) && ImGui::IsWindowHovered()) {
      dl->AddRectFilled(a, b, IM_COL32(255, 255, 255, 14));
    }
    float x = lo.x + 6.0f + row.depth * kIndent;
    const float cy = y + 0.5f * row_h_;
    if (row.summary()) {
      const ImU32 c = IM_COL32(170, 172, 180, 255);
      if (row.collapsed) {
        dl->AddTriangleFilled(ImVec2(x + 2, cy - 4), ImVec2(x + 8, cy), ImVec2(x + 2, cy + 4), c);
      } else {
        dl->AddTriangleFilled(ImVec2(x, cy - 3), ImVec2(x + 8, cy - 3), ImVec2(x + 4, cy + 3), c);
      }
      x += 14.0f;
    } else {
      x += 4.0f;
    }
    ImU32 text = IM_COL32(172, 174, 182, 255);
    if (row.kind == DopeRowKind::kCharacter || row.kind == DopeRowKind::kEnvironment) {
      text = IM_COL32(225, 228, 238, 255);
    } else if (row.kind == DopeRowKind::kJoint) {
      text = selected_joint ? IM_COL32(255, 255, 255, 255) : IM_COL32(208, 210, 218, 255);
    } else if (row.channel < 0) {
      text = IM_COL32(120, 120, 128, 255);  // a DOF of the selected joint with no keys yet
    }
    dl->AddText(ImVec2(x, y + 0.5f * (row_h_ - ImGui::GetTextLineHeight())), text,
                row.label.c_str());
    if (row.kind == DopeRowKind::kDof && row.dof >= 0) {
      // The DOF's axis colour, as the viewport's gizmo draws it.
      const std::string& id = row.id;
      const char axis = id.size() >= 1 ? id.back() : 'x';
      const ImU32 ac = axis == 'x'   ? IM_COL32(220, 80, 80, 255)
                       : axis == 'y' ? IM_COL32(110, 200, 90, 255)
                                     : IM_COL32(80, 130, 235, 255);
      dl->AddRectFilled(ImVec2(hi.x - 8, y + 4), ImVec2(hi.x - 5, y + row_h_ - 4), ac);
    }
    dl->AddLine(ImVec2(lo.x, y + row_h_ - 0.5f), ImVec2(hi.x, y + row_h_ - 0.5f),
                IM_COL32(30, 30, 33, 255));
    PublishAnchor(s, "dope.row:" + row.id, ImVec2(x + 20.0f, cy));
  }
  if (rows.empty()) {
    dl->AddText(ImVec2(lo.x + 8, lo.y + 4), IM_COL32(140, 140, 148, 255), "No channels");
  }
  dl->PopClipRect();
}

// ---- the keys ----------------------------------------------------------------------------

void DopeSheet::DrawKeys(EditorState& s, const core::Clip& clip, const std::vector<DopeRow>& rows,
                         ImVec2 lo, ImVec2 hi) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  ImGuiIO& io = ImGui::GetIO();
  const int character = s.project.scene.FindCharacter(clip.character);
  const bool mine = s.selection.character == character && character >= 0;
  dl->PushClipRect(lo, hi, true);
  for (size_t r = 0; r < rows.size(); ++r) {
    const float y = rows_y0_ + r * row_h_;
    if (y + row_h_ < lo.y || y > hi.y) continue;
    const DopeRow& row = rows[r];
    const ImU32 background = RowBackground(row, static_cast<int>(r));
    dl->AddRectFilled(ImVec2(lo.x, y), ImVec2(hi.x, y + row_h_),
                      mine && row.joint == s.selection.joint && row.joint >= 0
                          ? Over(IM_COL32(70, 110, 190, 34), background)
                          : background);
  }
  const float content_end = std::min(rows_y0_ + rows.size() * row_h_, hi.y);
  DrawFrameGrid(dl, axis_, lo.y, content_end, s.TimeStart(), s.TimeEnd());

  // The key under the mouse lights up and says what it is.
  const int hover_row = keys_hovered_ && drag_ == Drag::kNone ? RowAt(io.MousePos.y) : -1;
  std::vector<core::KeyRef> hover_keys;
  if (hover_row >= 0 && hover_row < static_cast<int>(rows.size())) {
    hover_keys = HitKeys(clip, rows, io.MousePos);
  }
  bool published_empty = false;
  // Only the keys in view are looked at (a margin of a diamond each side), so
  // a long capture costs what the panel shows.
  const float view_t0 = axis_.ToTime(lo.x - 8.0f), view_t1 = axis_.ToTime(hi.x + 8.0f);
  const SelectedSet selected(s.selected_keys);
  for (size_t r = 0; r < rows.size(); ++r) {
    const float y = rows_y0_ + r * row_h_;
    const DopeRow& row = rows[r];
    const float cy = y + 0.5f * row_h_;
    const bool visible = y + row_h_ >= lo.y && y <= hi.y;
    if (!visible) continue;
    if (DrawDenseRow(dl, clip, row, selected, lo, hi, cy, view_t0, view_t1)) continue;
    const std::vector<RowKey> keys = RowKeys(clip, row, s.FrameRate(), view_t0, view_t1);
    if (visible && row.kind == DopeRowKind::kDof && row.channel >= 0) {
      // Holds: a bar between neighbouring keys of equal value, as Blender draws them.
      const core::Curve& curve = clip.channels[row.channel].curve;
      const auto [first, last] = KeysBetween(curve, view_t0, view_t1);
      for (int k = std::max(first - 1, 0); k + 1 < std::min(last + 1, curve.KeyCount()); ++k) {
        if (std::abs(curve.key(k).value - curve.key(k + 1).value) < 1e-5f) {
          dl->AddRectFilled(ImVec2(axis_.ToX(curve.key(k).time), cy - 3),
                            ImVec2(axis_.ToX(curve.key(k + 1).time), cy + 3),
                            IM_COL32(150, 150, 160, 70));
        }
      }
    }
    for (size_t k = 0; k < keys.size(); ++k) {
      const ImVec2 c(std::round(axis_.ToX(keys[k].time)), std::round(cy));
      size_t chosen = 0;
      for (const core::KeyRef& ref : keys[k].keys) chosen += selected.Contains(ref) ? 1 : 0;
      const bool all = chosen > 0 && chosen == keys[k].keys.size();
      const bool any = chosen > 0;
      // A DOF row's anchor names the key index, a summary row's its column.
      const int index = row.summary() ? static_cast<int>(k) : keys[k].keys.front().key;
      if (visible) {
        PublishAnchor(s, "dope.key:" + row.id + ":" + std::to_string(index), c);
        // Empty space after the key (midway to the next, or past the last),
        // where a box selection can start.
        const float gap = k + 1 < keys.size()
                              ? 0.5f * (c.x + std::round(axis_.ToX(keys[k + 1].time)))
                              : c.x + 12.0f;
        PublishAnchor(s, "dope.gap:" + row.id + ":" + std::to_string(index), ImVec2(gap, c.y));
      }
      if (!visible || c.x < lo.x - 8 || c.x > hi.x + 8) continue;
      const bool hot =
          static_cast<int>(r) == hover_row && !hover_keys.empty() && hover_keys == keys[k].keys;
      if (hot) {
        dl->AddCircle(c, row.summary() ? 9.0f : 8.0f, IM_COL32(255, 255, 255, 150), 12, 1.5f);
        const core::Key& key =
            clip.channels[keys[k].keys.front().channel].curve.key(keys[k].keys.front().key);
        const float frame = (key.time - s.TimeStart()) * s.FrameRate();
        char frame_text[32];
        if (std::abs(frame - std::round(frame)) < 1e-3f) {
          std::snprintf(frame_text, sizeof(frame_text), "%d", static_cast<int>(std::round(frame)));
        } else {
          std::snprintf(frame_text, sizeof(frame_text), "%.2f", frame);
        }
        if (row.summary()) {
          ImGui::SetTooltip(
              "%s: %s at frame %s\nclick selects them, drag moves them", row.label.c_str(),
              Plural(static_cast<int>(keys[k].keys.size()), "key").c_str(), frame_text);
        } else {
          const core::Skeleton* sk = s.project.SkeletonFor(clip);
          const bool degrees = sk && row.dof >= 0 && core::IsRotation(sk->dof(row.dof).kind);
          ImGui::SetTooltip("%s key %d: frame %s, %.2f%s", row.id.c_str(), keys[k].keys.front().key,
                            frame_text, degrees ? key.value * kRadToDeg : key.value,
                            degrees ? " deg" : "");
        }
      }
      if (row.summary()) {
        const ImU32 fill = all                               ? kSelectedKey
                           : row.kind == DopeRowKind::kJoint ? IM_COL32(160, 164, 178, 255)
                                                             : IM_COL32(128, 140, 172, 255);
        Diamond(dl, c, 5.5f, fill, any && !all ? kSelectedKey : kKeyOutline);
      } else {
        Diamond(dl, c, 4.5f, all ? kSelectedKey : IM_COL32(222, 222, 228, 255), kKeyOutline);
      }
    }
    if (visible && !published_empty) {
      // A point of empty key area on the first visible row, after its keys.
      float x = keys.empty() ? axis_.ToX(s.TimeStart()) + 20.0f : axis_.ToX(keys.back().time) + 16;
      x = std::min(x, hi.x - 4.0f);
      PublishAnchor(s, "dope.empty", ImVec2(x, cy));
      published_empty = true;
    }
  }
  if (rows.empty() || (rows.size() == 1 && rows[0].channels.empty())) {
    dl->AddText(ImVec2(lo.x + 16, rows_y0_ + row_h_ + 4), IM_COL32(140, 140, 148, 255),
                "No keys yet: select a joint, pose it and press I to insert a key.");
  }

  // The box being dragged.
  if (drag_ == Drag::kBox) {
    const ImVec2 m = io.MousePos;
    const ImVec2 a(std::min(m.x, press_.x), std::min(m.y, press_.y));
    const ImVec2 b(std::max(m.x, press_.x), std::max(m.y, press_.y));
    dl->AddRectFilled(a, b, IM_COL32(90, 140, 250, 40));
    dl->AddRect(a, b, IM_COL32(110, 160, 255, 210));
  }
  // The scroll position, when the rows do not fit.
  const float content_h = rows.size() * row_h_, area_h = hi.y - lo.y;
  if (content_h > area_h) {
    const float bar_h = std::max(area_h * area_h / content_h, 12.0f);
    const float bar_y = lo.y + (area_h - bar_h) * (scroll_ / (content_h - area_h + 4.0f));
    dl->AddRectFilled(ImVec2(hi.x - 6, bar_y), ImVec2(hi.x - 2, bar_y + bar_h),
                      IM_COL32(120, 122, 130, 160), 2.0f);
  }
  dl->PopClipRect();

  if (drag_ == Drag::kMove) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);
  if (drag_ == Drag::kMove || drag_ == Drag::kScale) {
    char buf[64];
    if (drag_ == Drag::kMove) {
      std::snprintf(buf, sizeof(buf), "%+d frames", applied_frames_);
    } else {
      std::snprintf(buf, sizeof(buf), "scale %.2f (click to apply, right-click to cancel)",
                    applied_scale_);
    }
    ImGui::SetTooltip("%s", buf);
  }
}

// A row with more keys in view than half its pixel columns (a capture seen
// whole) is drawn as what a pixel can show: one mark per pixel column that
// holds keys, orange where any of them is selected; no per-key anchors or
// tooltips (zoom in for those). Returns false, drawing nothing, for a row
// sparse enough to draw key by key.
bool DopeSheet::DrawDenseRow(ImDrawList* dl, const core::Clip& clip, const DopeRow& row,
                             const SelectedSet& selected, ImVec2 lo, ImVec2 hi, float cy, float t0,
                             float t1) const {
  const int width = std::max(1, static_cast<int>(hi.x - lo.x) + 17);
  size_t in_view = 0;
  for (int c : row.channels) {
    if (c < 0 || c >= static_cast<int>(clip.channels.size())) continue;
    const auto [first, last] = KeysBetween(clip.channels[c].curve, t0, t1);
    in_view += static_cast<size_t>(last - first);
  }
  if (in_view * 2 <= static_cast<size_t>(width)) return false;
  // column[x]: 1 = keys, 2 = a selected key, over x in [lo.x - 8, hi.x + 8].
  std::vector<uint8_t> column(static_cast<size_t>(width), 0);
  for (int c : row.channels) {
    if (c < 0 || c >= static_cast<int>(clip.channels.size())) continue;
    const core::Curve& curve = clip.channels[c].curve;
    const auto [first, last] = KeysBetween(curve, t0, t1);
    for (int k = first; k < last; ++k) {
      const int x = static_cast<int>(std::round(axis_.ToX(curve.key(k).time) - lo.x)) + 8;
      if (x < 0 || x >= width) continue;
      column[static_cast<size_t>(x)] |= selected.Contains({c, k}) ? 3 : 1;
    }
  }
  // Keys a few pixels apart or closer (a key per frame) read as a band, as
  // the diamonds of one would merge: a bar per run of marked columns (gaps
  // up to 3 px bridged), orange over the selected columns; a lone key keeps
  // its diamond.
  const float r = row.summary() ? 5.5f : 4.5f;
  const ImU32 fill = IM_COL32(222, 222, 228, 255);
  const float y = std::round(cy);
  int x = 0;
  while (x < width) {
    if (column[static_cast<size_t>(x)] == 0) {
      ++x;
      continue;
    }
    int end = x;  // last marked column of the run
    for (int n = x + 1; n < width && n <= end + 3; ++n) {
      if (column[static_cast<size_t>(n)] != 0) end = n;
    }
    const float x0 = lo.x + static_cast<float>(x - 8), x1 = lo.x + static_cast<float>(end - 8);
    if (end == x) {
      Diamond(dl, ImVec2(x0, y), r, (column[static_cast<size_t>(x)] & 2) ? kSelectedKey : fill,
              kKeyOutline);
    } else {
      dl->AddRectFilled(ImVec2(x0 - 1, y - 3), ImVec2(x1 + 1, y + 3), kKeyOutline, 2.0f);
      dl->AddRectFilled(ImVec2(x0, y - 2), ImVec2(x1, y + 2), fill, 1.0f);
      for (int n = x; n <= end; ++n) {
        if (column[static_cast<size_t>(n)] & 2) {
          const float xs = lo.x + static_cast<float>(n - 8);
          dl->AddRectFilled(ImVec2(xs - 0.5f, y - 3), ImVec2(xs + 0.5f, y + 3), kSelectedKey);
        }
      }
    }
    x = end + 1;
  }
  return true;
}

std::vector<core::KeyRef> DopeSheet::HitKeys(const core::Clip& clip,
                                             const std::vector<DopeRow>& rows, ImVec2 p) const {
  const int r = RowAt(p.y);
  if (r < 0 || r >= static_cast<int>(rows.size())) return {};
  std::vector<RowKey> keys =
      RowKeys(clip, rows[r], axis_.rate, axis_.ToTime(p.x - kHitRadius - 1.0f),
              axis_.ToTime(p.x + kHitRadius + 1.0f));
  float best = kHitRadius + 1.0f;
  const RowKey* hit = nullptr;
  for (const RowKey& k : keys) {
    const float d = std::abs(axis_.ToX(k.time) - p.x);
    if (d < best) {
      best = d;
      hit = &k;
    }
  }
  return hit ? hit->keys : std::vector<core::KeyRef>{};
}

// ---- key-area input ------------------------------------------------------------------------

void DopeSheet::HandleKeyArea(EditorState& s, const core::Clip& clip,
                              const std::vector<DopeRow>& rows, ImVec2 lo, ImVec2 hi,
                              bool hovered) {
  ImGuiIO& io = ImGui::GetIO();
  const ImVec2 m = io.MousePos;

  if (drag_ == Drag::kScale) {
    // Modal, as Blender's S: the mouse's distance to the playhead over its
    // distance when S was pressed is the factor.
    const float px = axis_.ToX(scale_pivot_);
    const float d0 = std::max(std::abs(press_.x - px), 12.0f);
    float factor = std::max(std::abs(m.x - px) / d0, 0.01f);
    factor = std::round(factor * 100.0f) / 100.0f;
    if (factor != applied_scale_) {
      live_.Update(s, nullptr);
      KeyEdit e = TransformKeys(s.project.clips[s.current_clip], s.current_clip, drag_keys_,
                                TimeTransform{scale_pivot_, factor, 0.0f, snap_ ? axis_.rate : 0},
                                "Scale keys");
      if (factor != 1.0f && e.command && live_.Update(s, std::move(e.command))) {
        s.selected_keys = e.selection;
      } else {
        s.selected_keys = drag_keys_;
      }
      applied_scale_ = factor;
    }
    s.status = "Scale keys " + std::to_string(factor).substr(0, 4) + " about frame " +
               std::to_string(s.Frame()) + ": click to apply, Esc to cancel";
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) || KeyPressed(Key::kEnter)) {
      live_.Finish(s);
      drag_ = Drag::kNone;
    } else if (ImGui::IsMouseClicked(ImGuiMouseButton_Right) || KeyPressed(Key::kEscape)) {
      live_.Cancel(s);
      s.selected_keys = drag_keys_;
      s.Log("Scale cancelled");
      drag_ = Drag::kNone;
    }
    return;
  }

  const bool in_ruler = m.y < lo.y;
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    press_ = m;
    press_shift_ = io.KeyShift;
    if (in_ruler) {
      drag_ = Drag::kScrub;
    } else {
      press_keys_ = HitKeys(clip, rows, m);
      if (!press_keys_.empty()) {
        if (press_shift_) {
          if (AllSelected(s.selected_keys, press_keys_)) {
            SelectRemove(s.selected_keys, press_keys_);
          } else {
            SelectAdd(s.selected_keys, press_keys_);
          }
        } else if (!AllSelected(s.selected_keys, press_keys_)) {
          s.selected_keys = press_keys_;
        }
        drag_ = Drag::kPendingMove;
      } else {
        drag_ = Drag::kBox;
        box_before_ = press_shift_ ? s.selected_keys : std::vector<core::KeyRef>{};
      }
    }
  }
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Right) && !in_ruler) {
    std::vector<core::KeyRef> hit = HitKeys(clip, rows, m);
    if (!hit.empty() && !AllSelected(s.selected_keys, hit)) s.selected_keys = hit;
    ImGui::OpenPopup("##dope_menu");
  }

  const bool down = ImGui::IsMouseDown(ImGuiMouseButton_Left);
  const float dx = m.x - press_.x, dy = m.y - press_.y;
  switch (drag_) {
    case Drag::kScrub:
      s.ChangeTime(s.SnapTime(std::clamp(axis_.ToTime(m.x), s.TimeStart(), s.TimeEnd())));
      if (!down) drag_ = Drag::kNone;
      break;
    case Drag::kPendingMove:
      if (!down) {
        if (!press_shift_) s.selected_keys = press_keys_;  // a click selects only what it hit
        drag_ = Drag::kNone;
      } else if (std::abs(dx) > kDragThreshold && !s.selected_keys.empty()) {
        drag_ = Drag::kMove;
        drag_keys_ = s.selected_keys;
        applied_frames_ = 0;
      }
      break;
    case Drag::kMove: {
      const float dt = dx / std::max(axis_.PixelsPerFrame(), 1e-4f) / axis_.rate;
      const int frames = static_cast<int>(std::lround(dt * axis_.rate));
      // Without snapping the offset is free; applied_frames_ then counts
      // hundredths of a frame so any change re-applies.
      const int step = snap_ ? frames : static_cast<int>(std::lround(dt * axis_.rate * 100.0f));
      if (step != applied_frames_ || !down) {
        if (step != applied_frames_) {
          live_.Update(s, nullptr);
          s.selected_keys = drag_keys_;
          if (step != 0) {
            const float offset = snap_ ? frames / axis_.rate : dt;
            KeyEdit e = TransformKeys(s.project.clips[s.current_clip], s.current_clip, drag_keys_,
                                      TimeTransform{0.0f, 1.0f, offset, snap_ ? axis_.rate : 0},
                                      "Move keys");
            if (e.command && live_.Update(s, std::move(e.command))) s.selected_keys = e.selection;
          }
          applied_frames_ = step;
        }
      }
      if (!down) {
        live_.Finish(s);
        drag_ = Drag::kNone;
      }
      break;
    }
    case Drag::kBox: {
      if (std::abs(dx) > kDragThreshold || std::abs(dy) > kDragThreshold) {
        const float ya = std::min(press_.y, m.y), yb = std::max(press_.y, m.y);
        const int r0 = static_cast<int>(std::floor((ya - rows_y0_) / row_h_));
        const int r1 = static_cast<int>(std::floor((yb - rows_y0_) / row_h_)) + 1;
        // Keys whose diamonds the box touches: widen the time range by their radius.
        const float pad = 4.0f / std::max(axis_.PixelsPerFrame() * axis_.rate, 1e-4f);
        std::vector<core::KeyRef> keys =
            KeysInBox(clip, rows, r0, r1, axis_.ToTime(std::min(press_.x, m.x)) - pad,
                      axis_.ToTime(std::max(press_.x, m.x)) + pad);
        s.selected_keys = box_before_;
        SelectAdd(s.selected_keys, keys);
      } else if (!down) {
        s.selected_keys = box_before_;  // a click on empty space deselects (Shift keeps)
      }
      if (!down) drag_ = Drag::kNone;
      break;
    }
    default:
      break;
  }
  (void)hi;
}

// ---- shortcuts and the context menu --------------------------------------------------------

void DopeSheet::HandleShortcuts(EditorState& s, const core::Clip& clip) {
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput || ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId)) return;
  if (drag_ == Drag::kMove && KeyPressed(Key::kEscape, false)) {
    live_.Cancel(s);
    s.selected_keys = drag_keys_;
    drag_ = Drag::kNone;
    s.Log("Move cancelled");
    return;
  }
  if (drag_ != Drag::kNone) return;
  const bool ctrl = io.KeyCtrl, alt = io.KeyAlt;
  if (KeyPressed(Key::kA, false) && !ctrl) {
    if (alt) {
      s.selected_keys.clear();
    } else {
      s.selected_keys = AllKeys(clip);
    }
  }
  if (KeyPressed(Key::kDelete, false) || KeyPressed(Key::kX, false)) {
    Delete(s, clip);
  }
  if (ctrl && KeyPressed(Key::kC, false)) Copy(s, clip);
  if (ctrl && KeyPressed(Key::kV, false)) Paste(s);
  if (ctrl && KeyPressed(Key::kD, false)) Duplicate(s, clip);
  if (!ctrl && KeyPressed(Key::kS, false)) {
    if (s.selected_keys.empty()) {
      s.LogError("Scale keys: select keys first (click, Shift-click or drag a box)");
    } else {
      drag_ = Drag::kScale;
      drag_keys_ = s.selected_keys;
      press_ = io.MousePos;
      scale_pivot_ = s.SnapTime(s.time);
      applied_scale_ = 1.0f;
    }
  }
  if (KeyPressed(Key::kHome, false)) {
    view_t0_ = s.TimeStart();
    view_t1_ = std::max(s.TimeEnd(), s.TimeStart() + 1e-2f);
  }
}

void DopeSheet::DrawContextMenu(EditorState& s, const core::Clip& clip) {
  if (!ImGui::BeginPopup("##dope_menu")) return;
  const bool any = !s.selected_keys.empty();
  if (ImGui::MenuItem("Copy", "Ctrl+C", false, any)) Copy(s, clip);
  if (ImGui::MenuItem("Paste at playhead", "Ctrl+V", false, !clipboard_.empty())) Paste(s);
  if (ImGui::MenuItem("Duplicate at playhead", "Ctrl+D", false, any)) Duplicate(s, clip);
  if (ImGui::MenuItem("Delete", "X", false, any)) Delete(s, clip);
  ImGui::Separator();
  if (ImGui::MenuItem("Select all", "A")) s.selected_keys = AllKeys(clip);
  if (ImGui::MenuItem("Select none", "Alt+A", false, any)) s.selected_keys.clear();
  ImGui::Separator();
  if (ImGui::BeginMenu("Scale about playhead", any)) {
    for (float f : {0.5f, 0.75f, 1.25f, 1.5f, 2.0f}) {
      char buf[16];
      std::snprintf(buf, sizeof(buf), "x %.2f", f);
      if (ImGui::MenuItem(buf)) ApplyScale(s, f);
    }
    ImGui::EndMenu();
  }
  ImGui::MenuItem("Snap to frames", nullptr, &snap_);
  ImGui::MenuItem("Only the selected joint", nullptr, &only_selected_);
  ImGui::EndPopup();
}

// ---- edits -----------------------------------------------------------------------------------

void DopeSheet::Copy(EditorState& s, const core::Clip& clip) {
  if (s.selected_keys.empty()) {
    s.LogError("Copy keys: nothing selected");
    return;
  }
  clipboard_ = CopyKeys(clip, s.selected_keys);
  s.Log("Copied " + Plural(clipboard_.KeyCount(), "key") + " from " +
        Plural(static_cast<int>(clipboard_.channels.size()), "channel"));
}

void DopeSheet::Paste(EditorState& s) {
  ApplyKeyEdit(s, PasteKeys(s.project, s.current_clip, clipboard_, s.SnapTime(s.time),
                            snap_ ? s.FrameRate() : 0.0f));
}

void DopeSheet::Delete(EditorState& s, const core::Clip& clip) {
  if (s.selected_keys.empty()) {
    s.DeleteKeysAtFrame();  // nothing selected: as the global Delete
    return;
  }
  KeyEdit e = DeleteKeys(clip, s.current_clip, s.selected_keys);
  if (e.command == nullptr) {
    s.LogError(e.error);
    return;
  }
  if (s.Execute(std::move(e.command))) s.selected_keys.clear();
}

void DopeSheet::Duplicate(EditorState& s, const core::Clip& clip) {
  if (s.selected_keys.empty()) {
    s.LogError("Duplicate keys: nothing selected");
    return;
  }
  KeyClipboard board = CopyKeys(clip, s.selected_keys);
  ApplyKeyEdit(s, PasteKeys(s.project, s.current_clip, board, s.SnapTime(s.time),
                            snap_ ? s.FrameRate() : 0.0f));
}

void DopeSheet::ApplyScale(EditorState& s, float factor) {
  ApplyKeyEdit(s, TransformKeys(
                      s.project.clips[s.current_clip], s.current_clip, s.selected_keys,
                      TimeTransform{s.SnapTime(s.time), factor, 0.0f, snap_ ? s.FrameRate() : 0.0f},
                      "Scale keys"));
}

}  // namespace kinevo::ui
