#pragma once

// Curve editor (Blender's Graph Editor): every DOF curve of the selected
// joint in the current clip, each in its own colour, with a channel list on
// the left (show / hide, pick the active one) and the active key's properties
// on the right. Click, Shift-click and box-select keys (s.selected_keys, shared
// with the dope sheet); drag them (time snapped to frames, value free) and drag
// the bezier handles of selected keys — each drag is one undo step, executed on
// release while the curves show the result live. Interpolation and easing per
// key from the right-click menu, T, Ctrl+E or the key strip, each choice with a
// plot of its shape; handle types from the right-click menu or V. Home /
// "Frame all" fits the visible curves; the wheel zooms time (Ctrl+wheel:
// values), middle-drag pans.
//
// The geometry (view transform, fitting, hit tests, edits as keys) is in plain
// functions below so tests/ui/curve_editor_test.cpp can check it without a
// window.

#include <memory>
#include <set>
#include <span>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "core/curve/curve.h"
#include "imgui.h"
#include "ui/editor_state.h"

namespace kinevo::ui {

// ---- geometry -------------------------------------------------------------------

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

// Key `key` of `curve` after dragging its left or right handle to `position`
// (stored units), as core::Curve::MoveHandle does it: an auto / auto-clamped
// pair turns aligned, the partner of an aligned handle turns to stay collinear.
core::Key DragHandle(const core::Curve& curve, int key, bool left, glm::vec2 position);
// The curve with keys `indices` shifted by (dt, dv) stored units, exactly as
// core::MoveKeysCommand computes it (what a drag shows before release).
core::Curve MovedCurve(const core::Curve& curve, const std::vector<int>& indices, float dt,
                       float dv);
// Where key `key` of the curve is after MovedCurve (keys may re-sort, and a
// moved key landing on an unmoved key replaces it); -1 if it vanished.
int MovedKeyIndex(const core::Curve& moved, float original_time, float dt);

// One undo step setting the interpolation (and, for kEasing, the easing) of
// every listed key; nullptr when `keys` is empty or nothing would change.
std::unique_ptr<core::Command> SetInterpolationCommand(const core::Clip& clip, int clip_index,
                                                       std::span<const core::KeyRef> keys,
                                                       core::Interpolation interpolation,
                                                       core::Easing easing);

// Samples of a shape in [0, 1] for the menu plots: an easing, or the look of
// an interpolation (constant: a step; linear: a line; bezier: smooth).
std::vector<float> EasingSamples(core::Easing easing, int n);
std::vector<float> InterpolationSamples(core::Interpolation interpolation, int n);

// "constant", "linear", "bezier", "easing" (core/curve/curve_names.h).
const char* InterpolationName(core::Interpolation interpolation);

// ---- the panel -------------------------------------------------------------------

class CurveEditor {
 public:
  // Draws into the remaining content region of the current window.
  void Draw(EditorState& s);

 private:
  struct Channel {
    int dof = -1;
    std::string name;
    ShownCurve shown;  // shown.curve is null when the DOF has no channel yet
    ImU32 colour = 0;
    bool visible = true;
  };
  enum class Drag { kNone, kPendingKeys, kKeys, kHandle, kBox, kPan };

  std::vector<Channel> Channels(const EditorState& s) const;
  void DrawChannelList(EditorState& s, std::vector<Channel>& channels, ImVec2 pos, ImVec2 size);
  void DrawKeyStrip(EditorState& s, const std::vector<Channel>& channels, ImVec2 pos, ImVec2 size);
  void DrawGraph(EditorState& s, const std::vector<Channel>& channels, ImVec2 pos, ImVec2 size);
  void DrawRulers(EditorState& s, ImDrawList* dl) const;
  void HandleGraphInput(EditorState& s, const std::vector<Channel>& channels,
                        std::span<const ShownCurve> shown, bool hovered);
  void FinishDrag(EditorState& s, const std::vector<Channel>& channels);
  // The drag's offset beside the cursor, or a tooltip for the key under it.
  void DrawFeedback(EditorState& s, const std::vector<Channel>& channels, const CurveHit& hover,
                    bool hovered);
  // The popups: T (interpolation), Ctrl+E (easing), V (handle type), right click (all three).
  void DrawPopups(EditorState& s);
  void ApplyInterpolation(EditorState& s, core::Interpolation interpolation, core::Easing easing);
  // Both handles of every selected key (V), one undo step.
  void ApplyHandleType(EditorState& s, core::HandleType type);
  void FrameAll(EditorState& s, std::span<const ShownCurve> shown);
  // Deletes the selected keys (one undo step).
  void DeleteSelected(EditorState& s);
  // The selected keys a drag moves: those on the visible curves shown here.
  std::vector<core::KeyRef> Movable(const EditorState& s,
                                    const std::vector<Channel>& channels) const;
  // The key a drag shows live: the curve of `channel` with the drag applied.
  const core::Curve* Preview(int channel) const;

  CurveView view_;
  bool fitted_ = false;
  std::string fit_for_;  // clip + joint the view was fitted for
  size_t fit_keys_ = 0;  // visible key count when fitted
  bool user_view_ = false;
  std::set<std::string> hidden_;  // DOF names hidden in the channel list
  core::KeyRef active_{-1, -1};   // the key the strip shows

  Drag drag_ = Drag::kNone;
  ImVec2 press_{0, 0};
  ImVec2 last_{0, 0};
  bool extend_ = false;
  CurveHit grabbed_;
  std::vector<std::pair<int, core::Curve>> preview_;  // (channel, curve) while dragging
  core::KeyRef hover_ref_{-1, -1};                    // the key under the pointer, and since when
  double hover_since_ = 0.0;
  bool open_interp_ = false, open_easing_ = false, open_handles_ = false, open_context_ = false;
};

}  // namespace kinevo::ui
