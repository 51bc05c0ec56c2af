#pragma once

// The Metrics tab of the bottom panel: the procedural-animation thesis's
// measures (core/clip/metrics.h; docs/PROCEDURAL.md) of the current clip —
// Deviation, Repetition (period, strength), Control, Performance — for the
// clip and for each animated channel (the selected joint's first), and the
// animator's Feel rating 1..5 (one undo step each). Measured again when the
// clip changes (undo revision or clip), automatically for clips up to
// kAutoMeasureKeys keys and on "Measure" for larger ones, so a long capture
// does not stall a frame on every edit. Anchors: metrics.measure,
// metrics.feel:N (0 clears), metrics.deviation (the clip's D cell).

#include <cstdint>
#include <optional>

#include "core/clip/metrics.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

class MetricsPanel {
 public:
  static constexpr size_t kAutoMeasureKeys = 2000;

  // Draws into the remaining content region of the current window.
  void Draw(EditorState& s);

 private:
  void Measure(const EditorState& s);

  std::optional<core::ClipMetrics> metrics_;
  int clip_ = -1;
  uint64_t revision_ = 0;
  std::string error_;
};

}  // namespace kinevo::ui
