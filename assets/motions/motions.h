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

// "walk", "run", "kick", "punch", "jump" for the character named kHumanoidName.
std::vector<core::Clip> HumanoidClips();
// "walker_walk", "walker_run", "walker_kick", "walker_punch", "walker_jump"
// for the character named kWalkerName.
std::vector<core::Clip> WalkerClips();

}  // namespace kinevo::assets
