#pragma once

// The time axis the dope sheet and the track view share: seconds <-> screen
// x over a zoomable view range, the frame ruler with its numbers, the frame
// grid behind rows and the playhead.

#include "imgui.h"

namespace kinevo::ui {

struct TimeAxis {
  float x0 = 0.0f, x1 = 1.0f;  // screen x of the view's first and last time
  float t0 = 0.0f, t1 = 1.0f;  // view range, seconds
  float rate = 30.0f;          // frames per second, > 0
  float ToX(float t) const { return x0 + (t - t0) / (t1 - t0) * (x1 - x0); }
  float ToTime(float x) const { return t0 + (x - x0) / (x1 - x0) * (t1 - t0); }
  float PixelsPerFrame() const { return (x1 - x0) / ((t1 - t0) * rate); }
};

// The frame step between labelled ticks so labels stay ~50 px apart.
int RulerStep(const TimeAxis& axis);

// Draws the ruler band [lo.x, hi.x] x [lo.y, hi.y]: ticks every frame when
// there is room, frame numbers every RulerStep() frames (counted from
// `start`, the range's first time), and the range [start, end] brighter.
void DrawRuler(ImDrawList* dl, const TimeAxis& axis, ImVec2 lo, ImVec2 hi, float start, float end);
// Vertical grid lines at the labelled frames, and the out-of-range parts
// (before start, after end) shaded.
void DrawFrameGrid(ImDrawList* dl, const TimeAxis& axis, float y0, float y1, float start,
                   float end);
// The playhead: a line over [y0, y1] and a frame-number flag in the ruler.
void DrawPlayhead(ImDrawList* dl, const TimeAxis& axis, float time, int frame, float ruler_y0,
                  float ruler_y1, float y1);

// Ctrl + wheel zooms the view about the mouse; middle-drag pans it. The
// view is clamped to a few frames .. 20x the range. Returns true if it changed.
bool ZoomPanView(float* t0, float* t1, const TimeAxis& axis, float range_start, float range_end,
                 bool hovered);

}  // namespace kinevo::ui
