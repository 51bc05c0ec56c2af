// The bundled humanoid: 28 joints, 50 DOFs, 1.75 m tall, in metres, Y up,
// facing +Z (so its left is +X, as in glTF). docs/ASSETS.md lists every joint
// and DOF with its limits.
//
// Rest pose: standing straight, arms hanging at the sides, feet flat and
// parallel with the soles at y = 0. Every rest rotation is the identity, so a
// DOF's angle is measured from this pose about the parent's axes:
//   rx > 0 swings a bone's tip backward (-Z) when it hangs down, forward (+Z)
//          when it points up: thigh flexion (leg forward) is rx < 0, knee
//          flexion rx > 0, elbow flexion rx < 0, spine flexion (bend forward)
//          rx > 0, ankle plantar flexion (toes down) rx > 0.
//   rz > 0 moves a hanging bone's tip toward +X: abduction on the left side,
//          adduction on the right (right-side limits are mirrored).
//   ry is twist about the bone (or, at the hips, the heading).
// The hips (root) carry tx, ty, tz added to their rest position (0, 0.98, 0).
//
// End joints without DOFs mark points the tools need: head_top (the top of the
// skull, y = 1.75 at rest), l/r_hand_tip (fingertips), l/r_heel and
// l/r_toe_tip (on the sole, y = 0 at rest). The toe joint (ball of the foot)
// sits kHumanoidSoleBelowToe above the sole.
#pragma once

#include <vector>

#include "assets/characters/section.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::assets {

inline constexpr const char* kHumanoidName = "humanoid";
inline constexpr int kHumanoidDofCount = 50;
inline constexpr int kHumanoidJointCount = 28;
inline constexpr float kHumanoidHeight = 1.75f;        // head_top y at rest, metres
inline constexpr float kHumanoidAnkleHeight = 0.08f;   // ankle joint y at rest
inline constexpr float kHumanoidSoleBelowToe = 0.02f;  // toe (ball) joint height above the sole

core::Skeleton MakeHumanoid();

// left_leg (l_thigh, l_knee, l_ankle, l_toe), right_leg, left_arm (l_shoulder,
// l_upper_arm, l_elbow, l_wrist), right_arm, spine_head (hips, spine, chest,
// neck, head). The hips' six DOFs belong to spine_head: a jump or a crouch
// reads there.
std::vector<Section> HumanoidSections();

}  // namespace kinevo::assets
