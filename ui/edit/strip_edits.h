#pragma once

// Clip strips on timeline tracks: what dragging a strip, its edges or its
// blend handles makes of it, as a plain function (tests/editor/edit/strip_edits_test.cpp).
// The track view turns the result into one SetStripCommand per drag.

#include <string>

#include "core/timeline/timeline.h"

namespace kinevo::ui {

// The part of a strip a drag grabbed.
enum class StripPart {
  kBody,      // moves the strip in time
  kTrimIn,    // the left edge: start and offset move together, the end stays
  kTrimOut,   // the right edge: the length changes, the start stays
  kBlendIn,   // the top-left handle: the fade-in length
  kBlendOut,  // the top-right handle: the fade-out length
};

// The strip `original` after dragging `part` by dt timeline seconds.
// With snap_rate > 0 the moved edge (start, end, or blend boundary) lands on
// a frame of that rate. The result is always valid (core::ValidateStrip):
// the length stays at least one frame (1/30 s without snapping), the trim in
// never shows clip time before 0 (offset >= 0), and the blends stay within
// [0, length] with blend_in + blend_out <= length.
core::ClipStrip DragStrip(const core::ClipStrip& original, StripPart part, float dt,
                          float snap_rate);

// A new strip playing `clip` (of duration `clip_duration` seconds) once from
// timeline time `start`.
core::ClipStrip MakeStrip(const std::string& clip, float clip_duration, float start);

}  // namespace kinevo::ui
