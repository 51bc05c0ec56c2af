// Baking a channel's modifier stack into keys: what Bake in the curve
// editor, glTF export and anything that needs plain keys use.
#pragma once

#include "core/clip/clip.h"

namespace kinevo::core {

// The default tolerance of BakeModifiers, in the channel's unit (radians or
// metres): 1e-4 rad is 0.006 degrees.
inline constexpr float kModifierBakeTolerance = 1e-4f;

// Linear keys that reproduce the channel (keys then modifiers) at every frame
// time of the clip, t_f = min(f / frame_rate, duration) as Bake samples: the
// value at each frame differs from EvaluateChannel by at most `tolerance`.
// Samples where the line between the kept neighbours already passes within
// the tolerance are dropped, so a linear stretch needs only its ends.
// Between frames the keys interpolate linearly (a stepped or noisy stack is
// only matched at the frames). Extrapolation is constant.
Curve BakeModifiers(const Channel& channel, float frame_rate, float duration,
                    float tolerance = kModifierBakeTolerance);

// True when any channel of the clip has a modifier.
bool HasModifiers(const Clip& clip);
// The clip with every modified channel baked to keys and its stack removed.
Clip WithModifiersBaked(const Clip& clip, float tolerance = kModifierBakeTolerance);

}  // namespace kinevo::core
