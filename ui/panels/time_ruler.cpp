#include "ui/panels/time_ruler.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kinevo::ui {

int RulerStep(const TimeAxis& axis) {
  const float ppf = std::max(axis.PixelsPerFrame(), 1e-4f);
  for (int step : {1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000}) {
    if (step * ppf >= 46.0f) return step;
  }
  return 10000;
}

namespace {

// The frames [first, last] visible on the axis, counted from `start`.
void VisibleFrames(const TimeAxis& axis, float start, int* first, int* last) {
  *first = static_cast<int>(std::floor((axis.t0 - start) * axis.rate)) - 1;
  *last = static_cast<int>(std::ceil((axis.t1 - start) * axis.rate)) + 1;
}

}  // namespace

void DrawRuler(ImDrawList* dl, const TimeAxis& axis, ImVec2 lo, ImVec2 hi, float start, float end) {
  // The clip's range is lighter; the three parts tile the ruler instead of the range being
  // painted over a full background (less for lavapipe to shade).
  const ImU32 outside = IM_COL32(40, 41, 45, 255);
  const float xs = std::max(axis.ToX(start), lo.x), xe = std::min(axis.ToX(end), hi.x);
  if (xe > xs) {
    if (xs > lo.x) dl->AddRectFilled(lo, ImVec2(xs, hi.y), outside);
    dl->AddRectFilled(ImVec2(xs, lo.y), ImVec2(xe, hi.y), IM_COL32(50, 52, 57, 255));
    if (xe < hi.x) dl->AddRectFilled(ImVec2(xe, lo.y), hi, outside);
  } else {
    dl->AddRectFilled(lo, hi, outside);
  }
  dl->AddLine(ImVec2(lo.x, hi.y - 1), ImVec2(hi.x, hi.y - 1), IM_COL32(22, 22, 25, 255));
  const int step = RulerStep(axis);
  const bool every_frame = axis.PixelsPerFrame() >= 4.0f;
  int first, last;
  VisibleFrames(axis, start, &first, &last);
  dl->PushClipRect(lo, hi, true);
  for (int f = first; f <= last; ++f) {
    const bool major = f % step == 0;
    const bool minor = !major && (every_frame || f % std::max(step / 5, 1) == 0);
    if (!major && !minor) continue;
    const float x = std::round(axis.ToX(start + f / axis.rate)) + 0.5f;
    dl->AddLine(ImVec2(x, major ? hi.y - 9.0f : hi.y - 5.0f), ImVec2(x, hi.y - 1),
                major ? IM_COL32(150, 150, 158, 255) : IM_COL32(95, 96, 104, 255));
    if (major) {
      char buf[16];
      std::snprintf(buf, sizeof(buf), "%d", f);
      const float w = ImGui::CalcTextSize(buf).x;
      dl->AddText(ImVec2(x - 0.5f * w, lo.y + 1), IM_COL32(175, 176, 184, 255), buf);
    }
  }
  dl->PopClipRect();
}

void DrawFrameGrid(ImDrawList* dl, const TimeAxis& axis, float y0, float y1, float start,
                   float end) {
  const int step = RulerStep(axis);
  int first, last;
  VisibleFrames(axis, start, &first, &last);
  for (int f = first - first % step; f <= last; f += step) {
    const float x = std::round(axis.ToX(start + f / axis.rate)) + 0.5f;
    if (x < axis.x0 - 8 || x > axis.x1 + 8) continue;
    dl->AddLine(ImVec2(x, y0), ImVec2(x, y1), IM_COL32(255, 255, 255, 14));
  }
  const float xs = axis.ToX(start), xe = axis.ToX(end);
  if (xs > axis.x0 - 8) {
    dl->AddRectFilled(ImVec2(axis.x0 - 8, y0), ImVec2(xs, y1), IM_COL32(0, 0, 0, 60));
  }
  if (xe < axis.x1 + 8) {
    dl->AddRectFilled(ImVec2(xe, y0), ImVec2(axis.x1 + 8, y1), IM_COL32(0, 0, 0, 60));
  }
}

void DrawPlayhead(ImDrawList* dl, const TimeAxis& axis, float time, int frame, float ruler_y0,
                  float ruler_y1, float y1) {
  const float x = std::round(axis.ToX(time)) + 0.5f;
  if (x < axis.x0 - 8 || x > axis.x1 + 8) return;
  const ImU32 blue = IM_COL32(80, 140, 250, 255);
  dl->AddLine(ImVec2(x, ruler_y1), ImVec2(x, y1), blue, 1.5f);
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%d", frame);
  const ImVec2 ts = ImGui::CalcTextSize(buf);
  const float w = std::max(ts.x + 8.0f, 18.0f);
  dl->AddRectFilled(ImVec2(x - 0.5f * w, ruler_y0 + 1), ImVec2(x + 0.5f * w, ruler_y1 - 1), blue,
                    3.0f);
  dl->AddText(ImVec2(x - 0.5f * ts.x, ruler_y0 + 0.5f * (ruler_y1 - ruler_y0 - ts.y)),
              IM_COL32(255, 255, 255, 255), buf);
}

bool ZoomPanView(float* t0, float* t1, const TimeAxis& axis, float range_start, float range_end,
                 bool hovered) {
  ImGuiIO& io = ImGui::GetIO();
  const float range = std::max(range_end - range_start, 1e-3f);
  bool changed = false;
  if (hovered && io.KeyCtrl && io.MouseWheel != 0.0f) {
    const float pivot = axis.ToTime(io.MousePos.x);
    const float factor = std::pow(0.85f, io.MouseWheel);
    float span = std::clamp((*t1 - *t0) * factor, 4.0f / axis.rate, 20.0f * range);
    const float u = (pivot - *t0) / std::max(*t1 - *t0, 1e-6f);
    *t0 = pivot - u * span;
    *t1 = *t0 + span;
    changed = true;
  }
  if (hovered && ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 0.0f)) {
    const float dt = io.MouseDelta.x / std::max(axis.x1 - axis.x0, 1.0f) * (*t1 - *t0);
    *t0 -= dt;
    *t1 -= dt;
    changed = true;
  }
  return changed;
}

}  // namespace kinevo::ui
