// A ragdoll fall from any time of a clip: the character goes limp and falls
// under gravity onto a ground plane, and the fall is baked to keys.
//
// The body: one rigid body per joint that can turn (bones as capsules of
// radius `radius`, their contacts spheres along them), joined at the joints,
// each joint limited by its DOFs' limits, falling onto a ground plane with
// friction. The integrator: position-based rigid-body dynamics (XPBD-style)
// at the fixed substep kSubstep = 1/240 s, `iterations` passes of hard
// constraints (ground, joint points, joint limits) per substep, velocities
// from the moves, restitution 0 and Coulomb friction at the contacts, and
// sleep once the kinetic energy stays small (docs/PROCEDURAL.md, "Secondary
// motion"). The pose is read out of the bodies, never written back. The
// fall starts with the animation's own velocity at that time.
#pragma once

#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core::secondary {

struct RagdollSettings {
  float duration = 2.5f;  // seconds of fall baked after the start, in [0.1, 30]
  float radius = 0.04f;   // capsule radius, metres, in [0, 1]
  float friction = 0.8f;  // Coulomb coefficient at the ground contacts, [0, 1]
  float gravity = 9.81f;  // m/s² along −Y, in [0, 100]
  float drag = 0.5f;      // velocity lost per second (1/s), in [0, 100]; settles the fall
  float ground = 0.0f;    // height of the ground plane in model space, metres, in [-100, 100]
  int iterations = 4;     // constraint passes per substep, in [1, 32]

  bool operator==(const RagdollSettings&) const = default;
};

// "" when every setting is within its range, else the first problem
// ("friction 2 is outside [0, 1]").
std::string RagdollProblem(const RagdollSettings& settings);

// The result of a fall, for tests and the metrics row.
struct RagdollFall {
  Clip clip;                    // the input with every DOF keyed from `start` on
  float lowest = 0.0f;          // lowest joint of the baked poses over the fall, metres
  float final_speed = 0.0f;     // fastest sphere centre's speed at the end, m/s
  float contact_height = 0.0f;  // the spheres' centres rest at or above this
  std::vector<float> energy;    // kinetic energy (J) after each substep, [0] at the start
  float rest_time = -1.0f;      // seconds after the start it fell asleep, -1 if never
  float mass = 0.0f;            // the bodies' total mass, kg
};

// The clip with a fall from time `start` (within [0, duration]): keys before
// `start` kept (with linear keys at the frames between the last of them and
// `start`, so the motion up to `start` is what it was at every frame), from
// `start` on linear keys at the start, the clip's frames and the end (reduced within 1e-4), the
// clip's duration start + settings.duration. Modifiers are baked first (the
// fall replaces what they would add). When the pose at `start` already has a
// joint below ground + radius, the contact plane is lowered to that joint
// (no jump at the start). Fails on bad settings, a start outside the clip
// or a clip that does not validate against the skeleton.
Expected<RagdollFall> BakeRagdoll(const Clip& clip, const Skeleton& skeleton, float start,
                                  const RagdollSettings& settings);

}  // namespace kinevo::core::secondary
