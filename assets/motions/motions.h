// The example motions of both bundled characters: walk, run, kick, punch and
// jump, keyed pose by pose (docs/ASSETS.md describes every key pose).
//
// Each Make* function keys whichever of the motion's DOFs the skeleton has, so
// one description serves the 50-DOF humanoid and the 10-DOF walker; pass the
// character's skeleton (MakeHumanoid() / MakeWalker()), the character's name
// in the scene, and the clip's name.
//
// Walk and run are in-place cycles (clip.loop = true; the stance foot moves
// back at the gait's speed, kWalkSpeed / kRunSpeed); kick, punch and jump
// start and end in the standing pose.
#pragma once

#include <string>
#include <vector>

#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::assets {

inline constexpr float kWalkCycle = 1.1f;  // seconds, two steps
inline constexpr float kWalkSpeed = 1.1f;  // m/s the planted foot moves back
inline constexpr float kRunCycle = 0.7f;
inline constexpr float kRunSpeed = 3.0f;
inline constexpr float kKickDuration = 1.2f;
inline constexpr float kPunchDuration = 0.8f;
inline constexpr float kJumpDuration = 1.3f;

core::Clip MakeWalk(const core::Skeleton& skeleton, const std::string& character,
                    const std::string& clip_name);
core::Clip MakeRun(const core::Skeleton& skeleton, const std::string& character,
                   const std::string& clip_name);
// A front kick with the right leg.
core::Clip MakeKick(const core::Skeleton& skeleton, const std::string& character,
                    const std::string& clip_name);
// A straight punch (a cross) with the right arm from a guard.
core::Clip MakePunch(const core::Skeleton& skeleton, const std::string& character,
                     const std::string& clip_name);
// A standing vertical jump with both feet.
core::Clip MakeJump(const core::Skeleton& skeleton, const std::string& character,
                    const std::string& clip_name);

// Variants of the example motions: the same key poses with different
// parameters. The default-constructed variant gives exactly
// the clip of the Make* function above; the variants are the held-out test
// motions of the classifier (docs/LEARNING.md §7), never part of the demo.
struct GaitVariant {
  float cycle_scale = 1.0f;   // the cycle's duration, as a multiple of the gait's
  float stride_scale = 1.0f;  // the step length (and the feet's reach), as a multiple
  float arm_scale = 1.0f;     // the arms' swing, as a multiple
};
struct KickVariant {
  float height = 0.0f;   // radians added to the thigh's raise at the strike (< 0: lower)
  float chamber = 1.0f;  // the knee's fold in the chamber, as a multiple
  bool left = false;     // kick with the left leg (the whole motion mirrored)
};
enum class PunchKind {
  kCross,  // the straight right of MakePunch: hips, spine and chest whip round
  kJab,    // straight and short: the arm alone, little body turn, the heel stays down
  kHook,   // the upper arm raised sideways to shoulder height, the elbow at 90 degrees,
           // the body turning further
};
struct PunchVariant {
  PunchKind kind = PunchKind::kCross;
  bool left = false;  // punch with the left arm (the whole motion mirrored)
};
struct JumpVariant {
  float height_scale = 1.0f;  // the crouch's depth (so the take-off speed and the apex)
  float tuck = 1.0f;          // the legs' fold at the apex, as a multiple
  float arm_scale = 1.0f;     // the arms' swing back and up, as a multiple
};

core::Clip MakeWalk(const core::Skeleton& skeleton, const std::string& character,
                    const std::string& clip_name, const GaitVariant& variant);
core::Clip MakeRun(const core::Skeleton& skeleton, const std::string& character,
                   const std::string& clip_name, const GaitVariant& variant);
core::Clip MakeKick(const core::Skeleton& skeleton, const std::string& character,
                    const std::string& clip_name, const KickVariant& variant);
core::Clip MakePunch(const core::Skeleton& skeleton, const std::string& character,
                     const std::string& clip_name, const PunchVariant& variant);
core::Clip MakeJump(const core::Skeleton& skeleton, const std::string& character,
                    const std::string& clip_name, const JumpVariant& variant);

// The clip's mirror image through the character's sagittal plane: l_ and r_
// DOFs exchange curves, and the sideways quantities (.ry, .rz, .tx) change
// sign.
core::Clip MirrorClip(const core::Clip& clip);

// "walk", "run", "kick", "punch", "jump" for the character named kHumanoidName.
std::vector<core::Clip> HumanoidClips();
// "walker_walk", "walker_run", "walker_kick", "walker_punch", "walker_jump"
// for the character named kWalkerName.
std::vector<core::Clip> WalkerClips();
// The humanoid's variants (kHumanoidName), each named by its base motion:
// walk_long_stride, walk_short_quick, run_jog, run_sprint, kick_low,
// kick_high, kick_left, punch_jab_left, punch_hook, punch_hook_left, jump_hop,
// jump_tuck.
std::vector<core::Clip> HumanoidVariantClips();

}  // namespace kinevo::assets
