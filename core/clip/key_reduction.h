// Key reduction of sampled clips (captures: one linear key per frame), as an
// import option: drops the keys that linear interpolation between the kept
// ones reproduces within a tolerance, so a capture's curves become editable
// and small where the motion is smooth or still.
#pragma once

#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

// Tolerances of ReduceClipKeys, each > 0 to reduce that kind of channel (0
// leaves it as it is).
struct KeyReductionTolerance {
  float rotation = 0.0f;     // radians, for rotation DOFs
  float translation = 0.0f;  // metres, for translation DOFs and environment channels
};

// Reduces every channel of `clip` whose keys are all linear: the first and
// last keys stay, and the curve then differs from the original by at most
// the tolerance at every time (at the removed keys' times, where the
// difference of two piecewise-linear curves peaks, the reduction checks it;
// in between it is linear). Channels with other interpolations are left
// alone. DOF channels take the tolerance of their DOF's kind, looked up in
// `skeleton` (a channel naming no DOF of it is left alone). Returns the
// number of keys removed.
size_t ReduceClipKeys(Clip& clip, const Skeleton& skeleton, KeyReductionTolerance tolerance);

}  // namespace kinevo::core
