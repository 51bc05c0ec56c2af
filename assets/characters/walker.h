// The 10-DOF "walker" of the evolution paper (Zakaria, after Winston and
// Agarwal's Walker system). The paper says only "a simple 10 DOF articulated
// model"; we read it as a planar (sagittal) biped that can still perform all
// five example motions:
//   hips.ty, hips.tz                 the root's height and forward travel (2)
//   l/r_upper_arm.rx                 a straight arm swinging at the shoulder (2)
//   l/r_thigh.rx, l/r_knee.rx,
//   l/r_ankle.rx                     hip, knee and ankle hinges of each leg (6)
// The torso stays upright (no root pitch): arms are what make a punch, and the
// ankles are what let a foot plant flat and roll onto its toes. Same units and
// axes as the humanoid (metres, Y up, facing +Z, left = +X) and the same DOF
// sign conventions (thigh flexion rx < 0, knee flexion rx > 0, ankle plantar
// flexion rx > 0); joint names match the humanoid's where the parts match.
// End joints without DOFs: head_top (y = 1.75 at rest), l/r_hand_tip (the end
// of the straight arm), l/r_heel and l/r_toe_tip (on the sole, y = 0 at rest).
#pragma once

#include <vector>

#include "assets/characters/section.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::assets {

inline constexpr const char* kWalkerName = "walker";
inline constexpr int kWalkerDofCount = 10;
inline constexpr float kWalkerHeight = 1.75f;
inline constexpr float kWalkerAnkleHeight = 0.08f;

core::Skeleton MakeWalker();

// left_leg (l_thigh, l_knee, l_ankle), right_leg, left_arm (l_upper_arm),
// right_arm, spine_head (hips: the root translation).
std::vector<Section> WalkerSections();

}  // namespace kinevo::assets
