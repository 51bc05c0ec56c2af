// Foot locking: plants a retargeted capture's feet while they stand, with the
// two-bone IK (core/skeleton/ik.h), so they stop sliding (issue 17).
//
// Per foot (the chains l_thigh -> l_knee -> l_ankle and r_..., the bundled
// humanoid's names; a skeleton without them is left alone):
//   1. Stance: the frames where the ankle is within `contact_height` of the
//      lowest height it reaches in the clip (Y up) and its horizontal speed
//      (central difference) is at most `contact_speed`; runs of at least
//      `min_stance_frames` such frames are stances.
//   2. Plant: the ankle's mean position over the stance.
//   3. The ankle's target is the plant during the stance and blends linearly
//      from its captured position to the plant over `blend_seconds` before
//      the stance, and back after it (the larger weight wins where two
//      blends meet). SolveTwoBone moves the thigh and knee DOFs to reach it,
//      the captured knee direction as the pole.
// Frames outside every stance and blend keep their DOFs bit for bit: the
// swing phase does not move. Only the chain's rotational DOF channels are
// rewritten (one linear key per frame, as retargeting makes them).
#pragma once

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/skeleton/foot_skate.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

struct FootLockOptions {
  float contact_height = 0.03f;  // metres above the ankle's lowest height
  float contact_speed = 0.5f;    // m/s; faster low frames are the foot rolling off
  int min_stance_frames = 3;
  float blend_seconds = 0.1f;  // in and out of each stance
};

// The skate the retargeted clip had and has, per foot, as
// core::MeasureFootSkate measures it (the CAPTURES.md table), and the mean
// horizontal ankle speed over the detected stance frames (what locking
// drives to ~0).
struct FootLockReport {
  int stances = 0;                // both feet
  int locked_frames = 0;          // frames of stance, both feet
  FootSkate before[2], after[2];  // [0] left, [1] right
  double stance_speed_before[2] = {0.0, 0.0};
  double stance_speed_after[2] = {0.0, 0.0};
};

// Locks the feet of `clip` (animating `skeleton`) in place. A skeleton
// without both leg chains is reported with no stance and left unchanged.
// Fails only when the clip does not bake against the skeleton.
Expected<FootLockReport> LockFeet(Clip& clip, const Skeleton& skeleton,
                                  const FootLockOptions& options = {});

}  // namespace kinevo::core
