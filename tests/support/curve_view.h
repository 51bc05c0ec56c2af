#pragma once

// The curve editor view the ui tests measure in: a 400 x 200 px graph at
// (100, 50) showing t in [0, 2] s (200 px per second) and values in
// [-10, 10] (10 px per unit).

#include "ui/edit/curve_geometry.h"

namespace kinevo::testing {

inline ui::CurveView TestCurveView() {
  ui::CurveView v;
  v.lo = {100, 50};
  v.hi = {500, 250};
  v.t0 = 0.0f;
  v.t1 = 2.0f;
  v.v0 = -10.0f;
  v.v1 = 10.0f;
  return v;
}

}  // namespace kinevo::testing
