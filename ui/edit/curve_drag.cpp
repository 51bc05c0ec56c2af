#include "ui/edit/curve_drag.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/curve/key_move.h"

namespace kinevo::ui {

const core::Curve* CurveDrag::Preview(int channel) const {
  for (const auto& [ch, curve] : preview) {
    if (ch == channel) return &curve;
  }
  return nullptr;
}

float ScaleOf(std::span<const ShownCurve> curves, int channel) {
  for (const ShownCurve& c : curves) {
    if (c.channel == channel) return c.scale;
  }
  return 1.0f;
}

bool PastClickSlop(glm::vec2 press, glm::vec2 mouse) {
  return Distance2(mouse, press) > 9.0f;
}

glm::vec2 KeyDragOffset(const CurveView& view, glm::vec2 press, glm::vec2 mouse, float fps) {
  const float dt = std::round((mouse.x - press.x) / view.PixelsPerSecond() * fps) / fps;
  const float dv = -(mouse.y - press.y) / view.PixelsPerValue();
  return {dt, dv};
}

core::Key DragHandle(const core::Curve& curve, int key, bool left, glm::vec2 position) {
  core::Curve copy = curve;
  copy.MoveHandle(key, left, position);
  return copy.key(key);
}

core::Curve MovedCurve(const core::Curve& curve, const std::vector<int>& indices, float dt,
                       float dv) {
  // A drag never lists a key twice or out of range; a non-finite offset (a
  // degenerate view) shows the curve unmoved.
  core::Expected<core::Curve> moved = core::MoveKeys(curve, indices, dt, dv);
  return moved.ok() ? std::move(moved).value() : curve;
}

int MovedKeyIndex(const core::Curve& moved, float original_time, float dt) {
  const float t = original_time + dt;
  int best = -1;
  float best_d = 1e-4f;
  for (int i = 0; i < moved.KeyCount(); ++i) {
    const float d = std::abs(moved.key(i).time - t);
    if (d <= best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

void UpdateDragPreview(CurveDrag& drag, const core::Clip& clip,
                       std::span<const core::KeyRef> movable, std::span<const ShownCurve> scales,
                       const CurveView& view, glm::vec2 mouse, float fps) {
  drag.preview.clear();
  if (drag.kind == CurveDrag::Kind::kKeys) {
    const glm::vec2 d = KeyDragOffset(view, drag.press, mouse, fps);
    std::map<int, std::vector<int>> by_channel;
    for (const core::KeyRef& r : movable) by_channel[r.channel].push_back(r.key);
    for (const auto& [ch, indices] : by_channel) {
      drag.preview.emplace_back(
          ch, MovedCurve(clip.channels[ch].curve, indices, d.x, d.y / ScaleOf(scales, ch)));
    }
  } else if (drag.kind == CurveDrag::Kind::kHandle) {
    const glm::vec2 tv = view.FromScreen(mouse);
    const int ch = drag.grabbed.ref.channel;
    core::Curve c = clip.channels[ch].curve;
    c.SetKey(drag.grabbed.ref.key,
             DragHandle(c, drag.grabbed.ref.key, drag.grabbed.part == CurvePart::kLeftHandle,
                        {tv.x, tv.y / ScaleOf(scales, ch)}));
    drag.preview.emplace_back(ch, std::move(c));
  }
}

KeyDrop DropKeys(const core::Clip& clip, int clip_index, std::span<const core::KeyRef> movable,
                 std::span<const ShownCurve> scales, glm::vec2 offset) {
  KeyDrop drop;
  const float dt = offset.x, dv = offset.y;
  drop.dt = dt;
  if (dt == 0.0f && dv == 0.0f) return drop;
  std::map<float, std::vector<core::KeyRef>> by_scale;
  for (const core::KeyRef& r : movable) {
    by_scale[ScaleOf(scales, r.channel)].push_back(r);
    drop.times.emplace_back(r, clip.channels[r.channel].curve.key(r.key).time);
  }
  std::vector<std::unique_ptr<core::Command>> commands;
  for (auto& [scale, refs] : by_scale) {
    commands.push_back(core::MoveKeysCommand(clip_index, refs, dt, dv / scale));
  }
  drop.command = commands.size() == 1 ? std::move(commands.front())
                                      : core::MacroCommand("Move Keys", std::move(commands));
  return drop;
}

std::vector<core::KeyRef> FollowDroppedKeys(const core::Clip& after,
                                            std::span<const core::KeyRef> selected,
                                            const KeyDrop& drop, core::KeyRef& active) {
  std::vector<core::KeyRef> moved;
  for (const core::KeyRef& r : selected) {
    if (std::find_if(drop.times.begin(), drop.times.end(),
                     [&](const auto& m) { return m.first == r; }) == drop.times.end()) {
      moved.push_back(r);  // selected elsewhere (a hidden curve): untouched
    }
  }
  for (const auto& [r, t] : drop.times) {
    const int k = MovedKeyIndex(after.channels[r.channel].curve, t, drop.dt);
    if (k < 0) continue;
    if (r == active) active = {r.channel, k};
    moved.push_back({r.channel, k});
  }
  return moved;
}

std::unique_ptr<core::Command> DropHandle(const CurveDrag& drag, const core::Clip& clip,
                                          int clip_index, std::span<const ShownCurve> scales,
                                          const CurveView& view, glm::vec2 mouse) {
  const glm::vec2 tv = view.FromScreen(mouse);
  const int ch = drag.grabbed.ref.channel;
  if (Distance2(mouse, drag.press) < 1.0f) return nullptr;
  const core::Curve& c = clip.channels[ch].curve;
  return core::SetKeyCommand(
      clip_index, ch, drag.grabbed.ref.key,
      DragHandle(c, drag.grabbed.ref.key, drag.grabbed.part == CurvePart::kLeftHandle,
                 {tv.x, tv.y / ScaleOf(scales, ch)}));
}

}  // namespace kinevo::ui
