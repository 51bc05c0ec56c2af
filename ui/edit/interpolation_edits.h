// Interpolation and easing of keys, headless: the one-step command that sets
// them, and the shape samples the curve editor's menus plot beside each choice.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "core/clip/clip.h"
#include "core/command/command.h"
#include "core/curve/curve.h"

namespace kinevo::ui {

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

}  // namespace kinevo::ui
