#pragma once

// Small plots of a shape over [0, 1] (an easing, an interpolation's look), as
// the curve editor's menus and key strip show them beside each choice.

#include <string>
#include <vector>

#include "imgui.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

inline constexpr ImU32 kPlotLine = IM_COL32(120, 180, 255, 255);

// Plots samples of a shape over [0, 1] into the box; the 0 and 1 levels are
// faint lines so overshoot (back, elastic) reads at a glance.
void DrawShape(ImDrawList* dl, ImVec2 lo, ImVec2 hi, const std::vector<float>& y, ImU32 colour,
               float thickness = 1.5f);

// A tooltip with the shape's name, a 150 x 100 plot and an optional note.
void ShapeTooltip(const std::string& name, const std::vector<float>& y, const char* note);

// A menu row: the label, then a small plot of the shape; a larger one on
// hover. Publishes `anchor` for UI scripts. Returns true when clicked.
bool ShapeItem(EditorState& s, const char* label, const std::string& anchor,
               const std::vector<float>& shape, bool selected, const char* note = nullptr);

}  // namespace kinevo::ui
