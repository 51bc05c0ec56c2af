// Gait cycles (walk, run) keyed the way the Animator's Survival Kit teaches:
// a few key poses per step — contact, down, passing, up (a run adds a push-off
// and a flight pose) — mirrored for the second step, so a cycle is two steps
// and the body bobs twice. The feet are placed with IK (foot_placement.h) and
// the arms swing in opposition to the legs.
//
// Cycles are in place, as on a treadmill: the root does not travel; a planted
// foot moves backward at the gait's speed, so adding root motion at that speed
// (the timeline, motion fusion) makes the feet stick to the ground.
#pragma once

#include <string>
#include <vector>

#include "assets/motions/foot_placement.h"
#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::assets {

// One key pose of a step. The first step (poses at phase in [0, 1) of the
// step) leads with the left foot: it contacts at phase 0 of the cycle. The
// second step repeats the poses with left and right exchanged and the
// sideways quantities (sway, yaw, roll) negated.
struct GaitPose {
  float phase = 0.0f;            // fraction of the step, [0, 1)
  FootTarget lead;               // the foot that contacted at this step's phase 0
  FootTarget trail;              // the other foot
  RootPose root;                 // for the left-leading step: tx > 0 sways over the left foot
  float arm_swing = 0.0f;        // the lead-side upper_arm.rx (> 0: swung back)
  float arm_swing_other = 0.0f;  // the trail-side upper_arm.rx
  float elbow = 0.0f;            // the lead-side elbow.rx
  float elbow_other = 0.0f;      // the trail-side elbow.rx
};

struct GaitSpec {
  std::string name;
  float cycle = 1.0f;  // seconds for two steps
  std::vector<GaitPose> poses;
  float arm_abduction = 0.1f;  // upper_arm.rz away from the body
  float spine_lean = 0.0f;     // spine.rx
  float chest_lean = 0.0f;     // chest.rx
  float head_pitch = 0.0f;     // neck.rx, to keep the eyes level
  float counter_twist = 1.6f;  // spine + chest yaw against the pelvis's, as a multiple of it
};

// A looping clip for `character` (its skeleton given), keyed from the gait.
// DOFs the skeleton lacks (the walker's spine, elbows...) are left out.
core::Clip MakeGaitClip(const GaitSpec& gait, const core::Skeleton& skeleton,
                        const std::string& character);

}  // namespace kinevo::assets
