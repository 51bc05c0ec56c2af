// The curve editor's drags, headless: what a press starts, what the curves
// show while the pointer moves, and what the release executes. The panel
// (ui/panels/curve_editor.cpp) reads the pointer and buttons and feeds them
// here; tests drive the same functions without a window.
//
// A key drag shows, while it lasts, the curves moved by the one key-move rule
// (core/curve/key_move.h) and executes, on release, MoveKeysCommand with the
// same offset, so the preview is exactly the result.
#pragma once

#include <memory>
#include <span>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>

#include "core/clip/clip.h"
#include "core/command/command.h"
#include "core/curve/curve.h"
#include "ui/edit/curve_geometry.h"

namespace kinevo::ui {

// The state of a drag in the graph. kPendingKeys: the button went down on a
// selected key but the pointer has not moved past the click slop yet.
struct CurveDrag {
  enum class Kind { kNone, kPendingKeys, kKeys, kHandle, kBox, kPan };
  Kind kind = Kind::kNone;
  glm::vec2 press{0, 0};  // screen position where the button went down
  glm::vec2 last{0, 0};   // the pointer's previous position (a pan moves by the difference)
  bool extend = false;    // Shift held at the press: add to / toggle the selection
  CurveHit grabbed;       // what the press hit
  std::vector<std::pair<int, core::Curve>> preview;  // (channel, curve) shown while dragging

  // Curve `channel` as the drag shows it; null when the drag does not change it.
  const core::Curve* Preview(int channel) const;
  // Ends the drag and drops its preview.
  void Reset() {
    kind = Kind::kNone;
    preview.clear();
  }
};

// The display scale of `channel` among `curves` (1 when it is not listed).
float ScaleOf(std::span<const ShownCurve> curves, int channel);

// True once the pointer is more than 3 px from the press, when a pending key
// drag becomes a move (so a click on a selected key never moves it).
bool PastClickSlop(glm::vec2 press, glm::vec2 mouse);

// The offset of a key drag from `press` to `mouse`: x = dt in seconds,
// snapped to whole frames of `fps` (> 0); y = dv in display units (up is +).
glm::vec2 KeyDragOffset(const CurveView& view, glm::vec2 press, glm::vec2 mouse, float fps);

// Key `key` of `curve` after dragging its left or right handle to `position`
// (stored units), as core::Curve::MoveHandle does it: an auto / auto-clamped
// pair turns aligned, the partner of an aligned handle turns to stay collinear.
core::Key DragHandle(const core::Curve& curve, int key, bool left, glm::vec2 position);
// The curve with keys `indices` shifted by (dt, dv) stored units by the one
// key-move rule (core::MoveKeys), exactly as core::MoveKeysCommand computes
// it (what a drag shows before release). The curve unmoved when the offset is
// not finite.
core::Curve MovedCurve(const core::Curve& curve, const std::vector<int>& indices, float dt,
                       float dv);
// Where key `key` of the curve is after MovedCurve (keys may re-sort, and a
// moved key landing on an unmoved key replaces it); -1 if it vanished.
int MovedKeyIndex(const core::Curve& moved, float original_time, float dt);

// Fills drag.preview for a kKeys or kHandle drag with the pointer at `mouse`
// (clears it for the other kinds): the `movable` keys moved by KeyDragOffset,
// each channel by its own scale, or the grabbed handle dragged to the pointer.
void UpdateDragPreview(CurveDrag& drag, const core::Clip& clip,
                       std::span<const core::KeyRef> movable, std::span<const ShownCurve> scales,
                       const CurveView& view, glm::vec2 mouse, float fps);

// What releasing a key drag executes: one MoveKeysCommand per display scale
// (rotations in degrees and translations in metres move by different stored
// amounts) as one undo step, and each moved key's time before the move so the
// selection can follow the keys. `command` is null for a zero offset.
struct KeyDrop {
  std::unique_ptr<core::Command> command;
  std::vector<std::pair<core::KeyRef, float>> times;
  float dt = 0.0f;
};
KeyDrop DropKeys(const core::Clip& clip, int clip_index, std::span<const core::KeyRef> movable,
                 std::span<const ShownCurve> scales, glm::vec2 offset);

// The selection after `drop` was executed (`after` is the clip then): keys
// selected elsewhere stay, moved keys are found at their new indices (a key
// that vanished under another is dropped). `active` follows its key.
std::vector<core::KeyRef> FollowDroppedKeys(const core::Clip& after,
                                            std::span<const core::KeyRef> selected,
                                            const KeyDrop& drop, core::KeyRef& active);

// What releasing a handle drag executes (SetKeyCommand with the dragged
// handle); null when the pointer moved less than a pixel.
std::unique_ptr<core::Command> DropHandle(const CurveDrag& drag, const core::Clip& clip,
                                          int clip_index, std::span<const ShownCurve> scales,
                                          const CurveView& view, glm::vec2 mouse);

}  // namespace kinevo::ui
