// The curve editor's geometry, headless: the view transform between (time,
// value) and screen pixels, framing curves, ruler steps and hit tests. The
// panel (ui/panels/curve_editor.h) draws with it; tests check it without a
// window.
#pragma once

#include <span>
#include <vector>

#include <glm/vec2.hpp>

#include "core/command/command.h"
#include "core/curve/curve.h"

namespace kinevo::ui {

// Maps (time in seconds, value in display units) to screen pixels inside the
// graph rectangle [lo, hi] (y grows downwards, values upwards).
struct CurveView {
  glm::vec2 lo{0, 0}, hi{1, 1};
  float t0 = 0.0f, t1 = 1.0f;  // time at lo.x and hi.x
  float v0 = 0.0f, v1 = 1.0f;  // value at hi.y and lo.y

  glm::vec2 ToScreen(float t, float v) const;
  // Inverse of ToScreen: (time, value).
  glm::vec2 FromScreen(glm::vec2 p) const;
  float PixelsPerSecond() const { return (hi.x - lo.x) / (t1 - t0); }
  float PixelsPerValue() const { return (hi.y - lo.y) / (v1 - v0); }
  // Zooms about a screen coordinate, which keeps its time (value); factor > 1
  // zooms in.
  void ZoomTime(float factor, float about_x);
  void ZoomValue(float factor, float about_y);
  // Moves the content by `pixels` (a middle-drag).
  void Pan(glm::vec2 pixels);
};

// One curve as the editor shows it: `scale` turns stored values into display
// units (degrees for rotations, 1 for metres).
struct ShownCurve {
  const core::Curve* curve = nullptr;
  int channel = -1;  // in the current clip
  float scale = 1.0f;
};

struct CurveRange {
  float t0 = 0.0f, t1 = 1.0f, v0 = -1.0f, v1 = 1.0f;
};

// The range that frames every key of the curves and the curves between them
// (bezier overshoot and easings included), padded by 8% (Blender's Home).
// Without keys, or keys at a single time, the time range is [t0, t1]; a flat
// set of values gets +-1 display unit around them (around `value` without keys).
CurveRange FitCurves(std::span<const ShownCurve> curves, float t0, float t1, float value);

// 1, 2 or 5 times a power of ten: the smallest such step >= min_step (> 0).
double NiceStep(double min_step);

// A handle matters (and is drawn) when its segment is a bezier one: the left
// handle shapes the segment arriving from the previous key.
bool HandleShown(const core::Curve& c, int k, bool left);

// True when `r` is listed in `refs`.
bool ContainsKey(std::span<const core::KeyRef> refs, core::KeyRef r);
// The squared distance between two screen points, in pixels squared.
float Distance2(glm::vec2 a, glm::vec2 b);

enum class CurvePart { kNone, kKey, kLeftHandle, kRightHandle };
struct CurveHit {
  CurvePart part = CurvePart::kNone;
  core::KeyRef ref;
};

// The key or handle nearest to p within `radius` pixels. Handles count only
// for bezier keys listed in `with_handles` (the editor draws handles of
// selected keys); on a tie a handle wins, so a handle over its key stays
// grabbable.
CurveHit HitTest(const CurveView& view, std::span<const ShownCurve> curves,
                 std::span<const core::KeyRef> with_handles, glm::vec2 p, float radius);
// The keys whose points lie in the screen box spanned by a and b.
std::vector<core::KeyRef> KeysInBox(const CurveView& view, std::span<const ShownCurve> curves,
                                    glm::vec2 a, glm::vec2 b);

}  // namespace kinevo::ui
