#include "ui/panels/shape_plot.h"

#include <algorithm>

#include "ui/panels/panel.h"

namespace kinevo::ui {

void DrawShape(ImDrawList* dl, ImVec2 lo, ImVec2 hi, const std::vector<float>& y, ImU32 colour,
               float thickness) {
  float ymin = 0.0f, ymax = 1.0f;
  for (float v : y) {
    ymin = std::min(ymin, v);
    ymax = std::max(ymax, v);
  }
  const float pad = 2.0f;
  auto at = [&](float u, float v) {
    return ImVec2(lo.x + pad + u * (hi.x - lo.x - 2 * pad),
                  hi.y - pad - (v - ymin) / (ymax - ymin) * (hi.y - lo.y - 2 * pad));
  };
  dl->AddRectFilled(lo, hi, IM_COL32(22, 23, 26, 255), 2.0f);
  dl->AddLine(at(0, 0), at(1, 0), IM_COL32(60, 62, 70, 255));
  dl->AddLine(at(0, 1), at(1, 1), IM_COL32(60, 62, 70, 255));
  std::vector<ImVec2> pts;
  for (size_t i = 0; i < y.size(); ++i) pts.push_back(at(i / float(y.size() - 1), y[i]));
  dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), colour, 0, thickness);
}

void ShapeTooltip(const std::string& name, const std::vector<float>& y, const char* note) {
  ImGui::BeginTooltip();
  ImGui::TextUnformatted(name.c_str());
  const ImVec2 p = ImGui::GetCursorScreenPos();
  ImGui::Dummy(ImVec2(150, 100));
  DrawShape(ImGui::GetWindowDrawList(), p, ImVec2(p.x + 150, p.y + 100), y, kPlotLine, 2.0f);
  if (note != nullptr) ImGui::TextDisabled("%s", note);
  ImGui::EndTooltip();
}

bool ShapeItem(EditorState& s, const char* label, const std::string& anchor,
               const std::vector<float>& shape, bool selected, const char* note) {
  const float h = ImGui::GetTextLineHeight() + 4.0f;
  bool clicked = ImGui::Selectable(label, selected, 0, ImVec2(150, h));
  PublishItemAnchor(s, anchor);
  const bool hovered = ImGui::IsItemHovered();
  const ImVec2 hi = ImGui::GetItemRectMax();
  DrawShape(ImGui::GetWindowDrawList(), ImVec2(hi.x - 44, hi.y - h + 1), ImVec2(hi.x - 2, hi.y - 1),
            shape, kPlotLine, 1.2f);
  if (hovered) ShapeTooltip(label, shape, note);
  return clicked;
}

}  // namespace kinevo::ui
