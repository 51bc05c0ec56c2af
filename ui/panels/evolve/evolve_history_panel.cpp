// The Evolve history (EvolvePanel, ui/panels/evolve/evolve_panel.h), where
// the timeline is in the Layout workspace: best and mean fitness per
// generation and the classifier's score, every record of the session drawn
// from its parent so branches show as forks; a click on a generation goes
// back to it (undoable), and stepping from there branches.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "imgui.h"
#include "ui/panels/evolve/evolve_panel.h"
#include "ui/panels/panel.h"

namespace kinevo::ui {
namespace {

const ImU32 kBranchColors[] = {IM_COL32(110, 170, 255, 255), IM_COL32(255, 170, 90, 255),
                               IM_COL32(200, 130, 240, 255), IM_COL32(120, 220, 200, 255),
                               IM_COL32(240, 120, 150, 255)};
const ImU32 kClassColor = IM_COL32(130, 220, 110, 255);
constexpr float kPickPixels = 10.0f;

ImU32 BranchColor(int branch, int alpha = 255) {
  const ImU32 c = kBranchColors[std::abs(branch) % (sizeof(kBranchColors) / sizeof(ImU32))];
  return (c & ~IM_COL32_A_MASK) | (static_cast<ImU32>(alpha) << IM_COL32_A_SHIFT);
}

}  // namespace

void EvolvePanel::DrawHistory(EditorState& s) {
  ImGuiIO& io = ImGui::GetIO();
  const EditorLayout& l = s.layout;
  BeginPanel("Evolution history", {l.left_w, io.DisplaySize.y - l.timeline_h - l.status_h},
             {std::max(io.DisplaySize.x - l.left_w - setup_w_, 1.0f), l.timeline_h},
             ImGuiWindowFlags_NoScrollbar);
  const std::vector<EvolveHistoryPoint> history = ws_->History();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  ImGui::TextDisabled("Best");
  ImGui::SameLine();
  ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(BranchColor(0)), "—");
  ImGui::SameLine(0, 16);
  ImGui::TextDisabled("mean");
  ImGui::SameLine();
  ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(BranchColor(0, 110)), "—");
  ImGui::SameLine(0, 16);
  ImGui::TextDisabled("classifier score (0-1, right axis)");
  ImGui::SameLine();
  ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(kClassColor), "—");
  ImGui::SameLine(0, 16);
  ImGui::TextDisabled("click a generation to go back to it; a step from there branches");

  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  PlotAxes axes;
  axes.x0 = origin.x + 48;
  axes.x1 = origin.x + std::max(avail.x - 40, 60.0f);
  axes.y0 = origin.y + 6;
  axes.y1 = origin.y + std::max(avail.y - 18, 30.0f);
  std::vector<float> best, mean;
  for (const EvolveHistoryPoint& p : history) {
    axes.last_generation = std::max(axes.last_generation, p.generation);
    best.push_back(static_cast<float>(p.best));
    mean.push_back(static_cast<float>(p.mean));
  }
  axes.range = PlotRangeOf(best, mean);
  dl->AddRectFilled(ImVec2(axes.x0, axes.y0), ImVec2(axes.x1, axes.y1), IM_COL32(30, 31, 35, 255));
  dl->AddRect(ImVec2(axes.x0, axes.y0), ImVec2(axes.x1, axes.y1), IM_COL32(70, 74, 82, 255));
  char text[64];
  std::snprintf(text, sizeof(text), "%.3g", axes.range.hi);
  dl->AddText(ImVec2(origin.x, axes.y0), IM_COL32(150, 150, 160, 255), text);
  std::snprintf(text, sizeof(text), "%.3g", axes.range.lo);
  dl->AddText(ImVec2(origin.x, axes.y1 - ImGui::GetTextLineHeight()), IM_COL32(150, 150, 160, 255),
              text);
  dl->AddText(ImVec2(axes.x1 + 4, axes.y0), kClassColor, "1");
  dl->AddText(ImVec2(axes.x1 + 4, axes.y1 - ImGui::GetTextLineHeight()), kClassColor, "0");
  // Generation ticks, about every 60 px.
  const int step = std::max(1, static_cast<int>(std::ceil(axes.last_generation * 60.0f /
                                                          std::max(axes.x1 - axes.x0, 1.0f))));
  for (int g = 0; g <= axes.last_generation; g += step) {
    std::snprintf(text, sizeof(text), "%d", g);
    dl->AddText(ImVec2(axes.X(g) - 3, axes.y1 + 2), IM_COL32(150, 150, 160, 255), text);
  }
  if (history.empty()) {
    dl->AddText(ImVec2(axes.x0 + 12, axes.y0 + 12), IM_COL32(150, 150, 160, 255),
                "No generations yet");
  }
  auto class_y = [&](double v) {
    return axes.y1 - (axes.y1 - axes.y0) * static_cast<float>(std::clamp(v, 0.0, 1.0));
  };
  // Each record from its parent: a fork where a branch starts.
  for (const EvolveHistoryPoint& p : history) {
    if (p.parent < 0 || p.parent >= static_cast<int>(history.size())) continue;
    const EvolveHistoryPoint& q = history[p.parent];
    const ImVec2 a(axes.X(q.generation), 0), b(axes.X(p.generation), 0);
    if (std::isfinite(p.mean) && std::isfinite(q.mean)) {
      dl->AddLine(ImVec2(a.x, axes.Y(static_cast<float>(q.mean))),
                  ImVec2(b.x, axes.Y(static_cast<float>(p.mean))), BranchColor(p.branch, 110),
                  1.5f);
    }
    if (std::isfinite(p.best) && std::isfinite(q.best)) {
      dl->AddLine(ImVec2(a.x, axes.Y(static_cast<float>(q.best))),
                  ImVec2(b.x, axes.Y(static_cast<float>(p.best))), BranchColor(p.branch), 2.0f);
    }
    if (std::isfinite(p.class_score) && std::isfinite(q.class_score)) {
      dl->AddLine(ImVec2(a.x, class_y(q.class_score)), ImVec2(b.x, class_y(p.class_score)),
                  kClassColor, 1.5f);
    }
  }
  // Points; the current one ringed; hover and click.
  const ImVec2 mouse = io.MousePos;
  int nearest = -1;
  float nearest_d = kPickPixels;
  for (const EvolveHistoryPoint& p : history) {
    const float v = std::isfinite(p.best) ? static_cast<float>(p.best) : axes.range.lo;
    const ImVec2 at(axes.X(p.generation), axes.Y(v));
    dl->AddCircleFilled(at, 3.0f, BranchColor(p.branch));
    if (p.current) dl->AddCircle(at, 7.0f, IM_COL32(255, 255, 255, 255), 0, 2.0f);
    PublishAnchor(s, "evolve.history:" + std::to_string(p.record), at);
    const float d = std::hypot(mouse.x - at.x, mouse.y - at.y);
    if (d < nearest_d) {
      nearest_d = d;
      nearest = p.record;
    }
  }
  ImGui::InvisibleButton("##history_plot",
                         ImVec2(std::max(avail.x, 1.0f), std::max(avail.y, 1.0f)));
  if (nearest >= 0 && nearest < static_cast<int>(history.size()) && ImGui::IsItemHovered()) {
    const EvolveHistoryPoint& p = history[nearest];
    ImGui::SetTooltip("Generation %d (branch %d)\nbest %.4g   mean %.4g%s%s", p.generation,
                      p.branch, p.best, p.mean, std::isfinite(p.class_score) ? "\nclassifier " : "",
                      std::isfinite(p.class_score) ? std::to_string(p.class_score).c_str() : "");
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left) && !p.current) ws_->GoTo(s, p.record);
  }
  ImGui::End();
}

}  // namespace kinevo::ui
