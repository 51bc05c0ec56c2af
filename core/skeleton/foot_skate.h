// Foot skate: how far a foot slides while it should be planted, the usual
// check of a retargeted capture (docs/CAPTURES.md's table).
//
// A foot is in contact on the frames where its joint is within
// `contact_height` of the lowest height that joint reaches in the clip
// (Y up); skate is its mean horizontal speed (X-Z) between consecutive
// contact frames. A planted foot scores 0; a walk whose feet slide 2 cm per
// step at 1 step/s scores about 0.02 m/s.
#pragma once

#include <string_view>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

struct FootSkate {
  double speed = 0.0;             // m/s, mean horizontal speed while in contact
  double contact_fraction = 0.0;  // of the frame pairs, in [0, 1]
};

// `clip` animates `skeleton` (its first DofCount() channels are the DOFs).
// Fails naming the joint when it is absent, or when the clip has fewer than
// two frames.
Expected<FootSkate> MeasureFootSkate(const Skeleton& skeleton, const BakedClip& clip,
                                     std::string_view foot_joint, float contact_height = 0.03f);

}  // namespace kinevo::core
