#include "assets/motions/foot_placement.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "core/curve/easing.h"
#include "core/math/euler.h"

namespace kinevo::assets {
namespace {

constexpr float kPi = 3.14159265f;

// (z, y) of point (z, y) rotated by pitch about X (rx convention).
glm::vec2 Pitch(glm::vec2 zy, float pitch) {
  const float c = std::cos(pitch), s = std::sin(pitch);
  // About X: y' = y c - z s, z' = y s + z c.
  return {zy.y * s + zy.x * c, zy.y * c - zy.x * s};
}

glm::vec2 ZY(const glm::vec3& v) {
  return {v.z, v.y};
}

LegRig ReadLeg(const core::Skeleton& s, const std::string& p) {
  LegRig leg;
  leg.thigh = p + "thigh";
  leg.knee = p + "knee";
  leg.ankle = p + "ankle";
  const int thigh = s.FindJoint(leg.thigh), knee = s.FindJoint(leg.knee);
  const int ankle = s.FindJoint(leg.ankle), heel = s.FindJoint(p + "heel");
  const int toe = s.FindJoint(p + "toe"), toe_tip = s.FindJoint(p + "toe_tip");
  assert(thigh >= 0 && knee >= 0 && ankle >= 0 && heel >= 0 && toe_tip >= 0);
  leg.thigh_abduction = s.joint(thigh).rotation_dof[2] >= 0;
  leg.hip_offset = s.joint(thigh).rest_translation;
  leg.thigh_length = glm::length(s.joint(knee).rest_translation);
  leg.shin_length = glm::length(s.joint(ankle).rest_translation);
  leg.heel = ZY(s.joint(heel).rest_translation);
  if (toe >= 0) {
    leg.toe = p + "toe";
    leg.ball = ZY(s.joint(toe).rest_translation);
    const core::Dof& dof = s.dof(s.joint(toe).rotation_dof[0]);
    leg.toe_min = dof.min;
    leg.toe_max = dof.max;
  } else {
    leg.ball = ZY(s.joint(toe_tip).rest_translation);
  }
  return leg;
}

}  // namespace

BipedRig MakeBipedRig(const core::Skeleton& skeleton) {
  BipedRig rig;
  const int hips = skeleton.FindJoint("hips");
  assert(hips == 0);
  const core::Joint& root = skeleton.joint(hips);
  rig.root_rest = root.rest_translation;
  rig.root_order = root.order;
  rig.root_rotates = root.rotation_dof[0] >= 0;
  rig.root_sways = root.translation_dof[0] >= 0;
  rig.left = ReadLeg(skeleton, "l_");
  rig.right = ReadLeg(skeleton, "r_");
  return rig;
}

glm::vec3 AnkleFor(const LegRig& leg, const FootTarget& foot, float x) {
  glm::vec2 ankle{0.0f};  // (z, y)
  switch (foot.contact) {
    case FootTarget::Contact::kHeel: {
      const glm::vec2 heel = Pitch(leg.heel, foot.pitch);
      ankle = glm::vec2{foot.z, 0.0f} - heel;
      break;
    }
    case FootTarget::Contact::kBall: {
      // The pivot stays where it is with the foot flat (heel at foot.z).
      const glm::vec2 pivot{foot.z + (leg.ball.x - leg.heel.x), leg.ball.y - leg.heel.y};
      ankle = pivot - Pitch(leg.ball, foot.pitch);
      break;
    }
    case FootTarget::Contact::kAir:
      ankle = {foot.z, foot.y};
      break;
  }
  return {x, ankle.y, ankle.x};
}

LegAngles SolveLeg(const BipedRig& rig, const LegRig& leg, const RootPose& root,
                   const FootTarget& foot) {
  const glm::quat root_rotation =
      rig.root_rotates ? core::EulerToQuat(rig.root_order, {root.rx, root.ry, root.rz})
                       : glm::quat{1.0f, 0.0f, 0.0f, 0.0f};
  // A root without tx (the walker) ignores a sway it cannot key.
  const float tx = rig.root_sways ? root.tx : 0.0f;
  const glm::vec3 root_position = rig.root_rest + glm::vec3{tx, root.ty, root.tz};
  const glm::vec3 hip = root_position + root_rotation * leg.hip_offset;
  // Feet stay under the rest hips (plus dx), whatever the pelvis sways.
  const glm::vec3 ankle = AnkleFor(leg, foot, leg.hip_offset.x + foot.dx);
  // The hip-to-ankle vector in the pelvis frame, where the thigh's rx acts.
  const glm::vec3 d = glm::inverse(root_rotation) * (ankle - hip);

  const float l1 = leg.thigh_length, l2 = leg.shin_length;
  LegAngles out;
  float reach = std::sqrt(d.y * d.y + d.z * d.z);
  const float max_reach = (l1 + l2) * 0.9999f;
  const float min_reach = std::abs(l1 - l2) + 1e-4f;
  if (reach > max_reach || reach < min_reach) {
    out.reached = false;
    reach = std::clamp(reach, min_reach, max_reach);
  }
  // Law of cosines: the knee's interior angle, and the thigh's angle off the
  // hip-ankle line (the knee bends forward of that line).
  const float knee_interior =
      std::acos(std::clamp((l1 * l1 + l2 * l2 - reach * reach) / (2.0f * l1 * l2), -1.0f, 1.0f));
  const float off_line =
      std::acos(std::clamp((l1 * l1 + reach * reach - l2 * l2) / (2.0f * l1 * reach), -1.0f, 1.0f));
  // Forward swing of the hip-ankle line from straight down.
  const float line = std::atan2(d.z, -d.y);
  const float thigh_forward = line + off_line;
  out.thigh_rx = -thigh_forward;
  out.knee_rx = kPi - knee_interior;
  const float shin_pitch = out.thigh_rx + out.knee_rx;  // in the pelvis frame
  // The pelvis's own pitch (rx) turns the whole leg; the foot's world pitch is
  // what the animator asked for.
  const float pelvis_pitch = rig.root_rotates ? root.rx : 0.0f;
  out.ankle_rx = foot.pitch_is_ankle ? foot.pitch : (foot.pitch - pelvis_pitch) - shin_pitch;
  if (leg.thigh_abduction) {
    // Small sideways offsets (hip sway, pelvic list) taken up by abduction: the
    // leg's sideways extent is thigh + shin * cos(knee).
    const float extent = l1 + l2 * std::cos(out.knee_rx);
    out.thigh_rz = std::asin(std::clamp(d.x / extent, -1.0f, 1.0f));
  }
  if (!leg.toe.empty()) {
    const float toe = foot.contact == FootTarget::Contact::kBall ? -foot.pitch : foot.toe;
    out.toe_rx = std::clamp(toe, leg.toe_min, leg.toe_max);
  }
  return out;
}

void KeyRoot(ClipBuilder& clip, const BipedRig& rig, float time, const RootPose& root,
             Segment segment) {
  clip.KeyIfPresent("hips.tx", time, root.tx, segment);
  clip.KeyIfPresent("hips.ty", time, root.ty, segment);
  clip.KeyIfPresent("hips.tz", time, root.tz, segment);
  if (rig.root_rotates) {
    clip.Key("hips.rx", time, root.rx, segment);
    clip.Key("hips.ry", time, root.ry, segment);
    clip.Key("hips.rz", time, root.rz, segment);
  }
}

LegAngles KeyLeg(ClipBuilder& clip, const BipedRig& rig, const LegRig& leg, float time,
                 const RootPose& root, const FootTarget& foot, Segment segment) {
  const LegAngles a = SolveLeg(rig, leg, root, foot);
  clip.Key(leg.thigh + ".rx", time, a.thigh_rx, segment);
  if (leg.thigh_abduction) clip.Key(leg.thigh + ".rz", time, a.thigh_rz, segment);
  clip.Key(leg.knee + ".rx", time, a.knee_rx, segment);
  clip.Key(leg.ankle + ".rx", time, a.ankle_rx, segment);
  if (!leg.toe.empty()) clip.Key(leg.toe + ".rx", time, a.toe_rx, segment);
  return a;
}

void KeyLowerBody(ClipBuilder& clip, const BipedRig& rig, float time, const RootPose& root,
                  const FootTarget& left, const FootTarget& right, Segment segment) {
  KeyRoot(clip, rig, time, root, segment);
  KeyLeg(clip, rig, rig.left, time, root, left, segment);
  KeyLeg(clip, rig, rig.right, time, root, right, segment);
}

RootPose RootAt(const ClipBuilder& clip, const BipedRig& rig, float time) {
  RootPose r;
  r.tx = rig.root_sways ? clip.Evaluate("hips.tx", time) : 0.0f;
  r.ty = clip.Evaluate("hips.ty", time);
  r.tz = clip.Evaluate("hips.tz", time);
  if (rig.root_rotates) {
    r.rx = clip.Evaluate("hips.rx", time);
    r.ry = clip.Evaluate("hips.ry", time);
    r.rz = clip.Evaluate("hips.rz", time);
  }
  return r;
}

void PinFoot(ClipBuilder& clip, const BipedRig& rig, const LegRig& leg, float t0, float t1,
             const FootTarget& from, const FootTarget& to, Segment segment, float step) {
  assert(from.contact == to.contact && t1 > t0 && step > 0.0f);
  const int steps = static_cast<int>(std::ceil((t1 - t0) / step - 1e-4f));
  for (int i = 1; i < steps; ++i) {
    const float t = t0 + (t1 - t0) * static_cast<float>(i) / static_cast<float>(steps);
    const float u = (t - t0) / (t1 - t0);
    float w = u * u * (3.0f - 2.0f * u);
    if (segment.interpolation == core::Interpolation::kEasing) w = core::Ease(segment.easing, u);
    if (segment.interpolation == core::Interpolation::kLinear) w = u;
    FootTarget target = from;
    target.z = from.z + (to.z - from.z) * w;
    target.pitch = from.pitch + (to.pitch - from.pitch) * w;
    target.y = from.y + (to.y - from.y) * w;
    target.dx = from.dx + (to.dx - from.dx) * w;
    KeyLeg(clip, rig, leg, t, RootAt(clip, rig, t), target);
  }
}

}  // namespace kinevo::assets
