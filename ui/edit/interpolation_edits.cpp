#include "ui/edit/interpolation_edits.h"

#include <string>
#include <utility>

#include "core/curve/curve_names.h"

namespace kinevo::ui {

std::unique_ptr<core::Command> SetInterpolationCommand(const core::Clip& clip, int clip_index,
                                                       std::span<const core::KeyRef> keys,
                                                       core::Interpolation interpolation,
                                                       core::Easing easing) {
  std::vector<std::unique_ptr<core::Command>> commands;
  for (const core::KeyRef& r : keys) {
    if (r.channel < 0 || r.channel >= static_cast<int>(clip.channels.size())) continue;
    const core::Curve& c = clip.channels[r.channel].curve;
    if (r.key < 0 || r.key >= c.KeyCount()) continue;
    core::Key k = c.key(r.key);
    const bool same = k.interpolation == interpolation &&
                      (interpolation != core::Interpolation::kEasing || k.easing == easing);
    if (same) continue;
    k.interpolation = interpolation;
    if (interpolation == core::Interpolation::kEasing) k.easing = easing;
    commands.push_back(core::SetKeyCommand(clip_index, r.channel, r.key, k));
  }
  if (commands.empty()) return nullptr;
  std::string label =
      interpolation == core::Interpolation::kEasing
          ? "Set easing " + core::EasingName(easing)
          : std::string("Set interpolation ") + ui::InterpolationName(interpolation);
  return core::MacroCommand(std::move(label), std::move(commands));
}

std::vector<float> EasingSamples(core::Easing easing, int n) {
  std::vector<float> out(n);
  for (int i = 0; i < n; ++i) out[i] = core::Ease(easing, i / static_cast<float>(n - 1));
  return out;
}

std::vector<float> InterpolationSamples(core::Interpolation interpolation, int n) {
  std::vector<float> out(n);
  for (int i = 0; i < n; ++i) {
    const float u = i / static_cast<float>(n - 1);
    switch (interpolation) {
      case core::Interpolation::kConstant:
        out[i] = u < 1.0f ? 0.0f : 1.0f;
        break;
      case core::Interpolation::kLinear:
        out[i] = u;
        break;
      case core::Interpolation::kBezier:
      case core::Interpolation::kEasing:
        out[i] = u * u * (3.0f - 2.0f * u);  // what auto-clamped handles give between two keys
        break;
    }
  }
  return out;
}

const char* InterpolationName(core::Interpolation interpolation) {
  return core::InterpolationName(interpolation).data();  // a literal: NUL-terminated
}

}  // namespace kinevo::ui
