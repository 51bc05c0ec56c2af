// Placing feet while keying: an animator poses a planted foot where it must be
// (heel on the ground at the strike, flat in mid-stance, rolling on the ball at
// push-off) and lets leg IK find the hip, knee and ankle angles. This is that
// IK, in closed form, for the bundled bipeds: a leg is a thigh and a shin
// bending in the pelvis's sagittal (Y-Z) plane, a foot and optionally a toe.
//
// Coordinates are the character's model space: metres, Y up, ground at y = 0,
// facing +Z. Pitch angles follow the DOF convention (rx > 0 tips a bone's end
// backward / toes down).
#pragma once

#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "assets/motions/clip_builder.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::assets {

// Where a foot is. The contact point's sole rests on the ground (y = 0).
struct FootTarget {
  enum class Contact { kHeel, kBall, kAir };
  Contact contact = Contact::kHeel;
  // kHeel: the heel's z. kBall: the z the heel would have with the foot flat
  // (so a foot rolling from flat onto its ball keeps the ball where it was).
  // kAir: the ankle's z.
  float z = 0.0f;
  float y = 0.0f;      // kAir only: the ankle's height
  float pitch = 0.0f;  // the foot's pitch in the world: < 0 toes up, > 0 heel up
  float toe = 0.0f;    // kHeel / kAir: toe bend (rx). kBall keeps the toes flat.
  float dx = 0.0f;     // sideways offset of the ankle from under the hip, +X
  // kAir only: `pitch` is the ankle DOF itself (the foot relative to the
  // shin), for a swinging leg whose foot just follows it.
  bool pitch_is_ankle = false;

  // Heel on the ground at z, toes raised by -pitch (a heel strike).
  static FootTarget Heel(float z, float pitch = 0.0f) { return {Contact::kHeel, z, 0.0f, pitch}; }
  // Flat on the ground, heel at z.
  static FootTarget Flat(float z) { return {Contact::kHeel, z, 0.0f, 0.0f}; }
  // Rolled onto the ball, heel raised by `pitch`: the foot turns about the
  // toe joint (a rigid foot: about its toe tip), which stays where it was with
  // the foot flat and the heel at `heel_z`; the toes stay flat on the ground.
  static FootTarget Ball(float heel_z, float pitch) {
    return {Contact::kBall, heel_z, 0.0f, pitch};
  }
  // In the air: ankle at (y, z), foot pitch and toe bend as given.
  static FootTarget Air(float z, float y, float pitch, float toe = 0.0f) {
    return {Contact::kAir, z, y, pitch, toe};
  }
  // In the air with the ankle DOF at `ankle_rx`.
  static FootTarget Swing(float z, float y, float ankle_rx) {
    FootTarget t{Contact::kAir, z, y, ankle_rx};
    t.pitch_is_ankle = true;
    return t;
  }
  FootTarget Shifted(float x) const {
    FootTarget t = *this;
    t.dx = x;
    return t;
  }
};

// One leg's geometry and DOF names, read from a skeleton's rest pose.
struct LegRig {
  std::string thigh, knee, ankle, toe;  // joint names; toe empty for a rigid foot
  bool thigh_abduction = false;         // thigh has rz: used to keep the foot under the hip
  glm::vec3 hip_offset{0.0f};           // hip joint in the root's frame
  float thigh_length = 0.0f;
  float shin_length = 0.0f;
  glm::vec2 heel{0.0f};  // (z, y) of the heel's sole point in the ankle's frame
  // (z, y) in the ankle's frame of the point a foot rolls about when the heel
  // lifts: the toe joint (ball of the foot), or the toe tip of a rigid foot.
  glm::vec2 ball{0.0f};
  float toe_min = 0.0f, toe_max = 0.0f;  // the toe DOF's limits
};

// The root and both legs of a biped skeleton with joints "hips", "<p>thigh",
// "<p>knee", "<p>ankle", "<p>heel", and "<p>toe" + "<p>toe_tip" or just
// "<p>toe_tip" (p = "l_" / "r_").
struct BipedRig {
  glm::vec3 root_rest{0.0f};
  core::RotationOrder root_order = core::RotationOrder::kXYZ;
  bool root_rotates = false;  // the hips have rx/ry/rz
  bool root_sways = false;    // the hips have tx
  LegRig left, right;
};
BipedRig MakeBipedRig(const core::Skeleton& skeleton);

// The root's DOF values (offsets from its rest position; radians).
struct RootPose {
  float tx = 0.0f, ty = 0.0f, tz = 0.0f;
  float rx = 0.0f, ry = 0.0f, rz = 0.0f;
};

// The leg DOF values that put a foot on its target.
struct LegAngles {
  float thigh_rx = 0.0f, thigh_rz = 0.0f, knee_rx = 0.0f, ankle_rx = 0.0f, toe_rx = 0.0f;
  bool reached = true;  // false when the target was out of reach (the leg is stretched toward it)
};

// The ankle position (model space) and the foot's world pitch for a target,
// with the foot's lateral position `x`.
glm::vec3 AnkleFor(const LegRig& leg, const FootTarget& foot, float x);

LegAngles SolveLeg(const BipedRig& rig, const LegRig& leg, const RootPose& root,
                   const FootTarget& foot);

// Keys the root (only the DOFs the skeleton has) at `time`.
void KeyRoot(ClipBuilder& clip, const BipedRig& rig, float time, const RootPose& root,
             Segment segment = {});
// Solves and keys one leg's DOFs at `time` (not the root).
LegAngles KeyLeg(ClipBuilder& clip, const BipedRig& rig, const LegRig& leg, float time,
                 const RootPose& root, const FootTarget& foot, Segment segment = {});
// Keys the root and both legs.
void KeyLowerBody(ClipBuilder& clip, const BipedRig& rig, float time, const RootPose& root,
                  const FootTarget& left, const FootTarget& right, Segment segment = {});

// The root as the clip keyed so far moves it at `time`.
RootPose RootAt(const ClipBuilder& clip, const BipedRig& rig, float time);

// Keeps a foot on the ground between two key poses, as baking IK to keys
// does: keys the leg by IK every `step` seconds strictly inside (t0, t1),
// against the root as the clip's curves move it (so key the root first).
// The target goes from `from` to `to` (same contact kind; z and pitch
// interpolate) with the progress of `segment`'s easing (smoothstep for
// bezier), e.g. a foot rolling from flat onto its ball during a push.
void PinFoot(ClipBuilder& clip, const BipedRig& rig, const LegRig& leg, float t0, float t1,
             const FootTarget& from, const FootTarget& to, Segment segment = {},
             float step = 0.06f);

}  // namespace kinevo::assets
