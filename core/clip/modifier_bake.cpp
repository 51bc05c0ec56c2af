#include "core/clip/modifier_bake.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/curve/modifier_cursor.h"

namespace kinevo::core {

Curve BakeModifiers(const Channel& channel, float frame_rate, float duration, float tolerance) {
  Clip frames;  // only for its frame count rule
  frames.duration = duration;
  frames.frame_rate = frame_rate;
  const int n = std::max(1, frames.FrameCount());
  std::vector<float> times(static_cast<size_t>(n));
  std::vector<float> values(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f) {
    times[f] = std::min(static_cast<float>(f / static_cast<double>(frame_rate)), duration);
  }
  // All frames in one batch (within 1e-6 of EvaluateChannel).
  ModifierCursor(channel.curve, channel.modifiers, frame_rate).Evaluate(times, values);
  // Greedy: from each kept sample a, reach as far as the line a..j passes
  // within the tolerance of every sample between; keep the last j that did.
  auto fits = [&](int a, int j) {
    const double ta = times[a], va = values[a];
    const double slope = (values[j] - va) / (static_cast<double>(times[j]) - ta);
    for (int i = a + 1; i < j; ++i) {
      if (std::fabs(va + slope * (times[i] - ta) - values[i]) > tolerance) return false;
    }
    return true;
  };
  std::vector<Key> keys;
  int a = 0;
  keys.push_back(MakeKey(times[0], values[0], Interpolation::kLinear));
  while (a < n - 1) {
    int j = a + 1;
    while (j + 1 < n && times[j + 1] > times[j] && fits(a, j + 1)) ++j;
    // Equal times (the float tie Bake guards at the very end) add no key.
    if (times[j] > times[a]) keys.push_back(MakeKey(times[j], values[j], Interpolation::kLinear));
    a = j;
  }
  return Curve(std::move(keys));
}

bool HasModifiers(const Clip& clip) {
  for (const Channel& ch : clip.channels) {
    if (!ch.modifiers.empty()) return true;
  }
  return false;
}

Clip WithModifiersBaked(const Clip& clip, float tolerance) {
  Clip out = clip;
  for (Channel& ch : out.channels) {
    if (ch.modifiers.empty()) continue;
    ch.curve = BakeModifiers(ch, clip.frame_rate, clip.duration, tolerance);
    ch.modifiers.clear();
  }
  return out;
}

}  // namespace kinevo::core
