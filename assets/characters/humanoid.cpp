#include "assets/characters/humanoid.h"

#include <string>

#include "core/skeleton/skeleton_builder.h"

namespace kinevo::assets {
namespace {

using core::DofKind;
using core::DofSpec;
using core::RotationOrder;

constexpr float kPi = 3.14159265f;
const glm::quat kNoRotation{1.0f, 0.0f, 0.0f, 0.0f};

DofSpec Dof(DofKind kind, float min, float max) {
  return DofSpec{kind, min, max, 0.0f};
}

// One arm. `side` is +1 for the left (+X), -1 for the right; limits of the
// DOFs whose positive direction flips with the side (rz, and ry at the
// clavicle) are mirrored.
void AddArm(core::SkeletonBuilder& s, int chest, const std::string& p, float side) {
  auto mirrored = [side](DofKind kind, float min_left, float max_left) {
    return side > 0 ? Dof(kind, min_left, max_left) : Dof(kind, -max_left, -min_left);
  };
  // Clavicle: ry protracts (< 0 on the left: the shoulder moves forward) and
  // retracts; rz elevates (> 0 on the left) and depresses.
  const int shoulder = s.AddJoint(
      p + "shoulder", chest, {side * 0.03f, 0.19f, 0.0f}, kNoRotation, RotationOrder::kZYX,
      {mirrored(DofKind::kRotateY, -0.35f, 0.30f), mirrored(DofKind::kRotateZ, -0.20f, 0.50f)});
  // Shoulder (gleno-humeral): twist first, then abduction, then flexion, so
  // that flexion (the walk's swing, the punch) is a clean rotation about X.
  const int upper_arm = s.AddJoint(
      p + "upper_arm", shoulder, {side * 0.15f, 0.0f, 0.0f}, kNoRotation, RotationOrder::kYZX,
      {Dof(DofKind::kRotateX, -3.0f, 1.0f), Dof(DofKind::kRotateY, -1.4f, 1.4f),
       mirrored(DofKind::kRotateZ, -0.6f, 2.8f)});
  // Elbow: flexion only one way (rx <= 0, forearm forward), plus forearm
  // pronation / supination applied first, about the forearm's own axis.
  const int elbow =
      s.AddJoint(p + "elbow", upper_arm, {0.0f, -0.31f, 0.0f}, kNoRotation, RotationOrder::kYXZ,
                 {Dof(DofKind::kRotateX, -2.6f, 0.0f), Dof(DofKind::kRotateY, -1.4f, 1.4f)});
  const int wrist =
      s.AddJoint(p + "wrist", elbow, {0.0f, -0.26f, 0.0f}, kNoRotation, RotationOrder::kZXY,
                 {Dof(DofKind::kRotateX, -1.2f, 1.2f), mirrored(DofKind::kRotateZ, -0.5f, 0.4f)});
  s.AddJoint(p + "hand_tip", wrist, {0.0f, -0.19f, 0.0f}, kNoRotation, RotationOrder::kXYZ, {});
}

void AddLeg(core::SkeletonBuilder& s, int hips, const std::string& p, float side) {
  auto mirrored = [side](DofKind kind, float min_left, float max_left) {
    return side > 0 ? Dof(kind, min_left, max_left) : Dof(kind, -max_left, -min_left);
  };
  // Hip: 120 degrees of flexion (rx < 0), 30 of extension, abduction 45,
  // adduction 30, twist 40 each way.
  const int thigh =
      s.AddJoint(p + "thigh", hips, {side * 0.09f, -0.03f, 0.0f}, kNoRotation, RotationOrder::kYZX,
                 {Dof(DofKind::kRotateX, -2.1f, 0.5f), Dof(DofKind::kRotateY, -0.7f, 0.7f),
                  mirrored(DofKind::kRotateZ, -0.5f, 0.8f)});
  // Knee: a hinge that flexes backward only (0 = straight, about 145 degrees).
  const int knee = s.AddJoint(p + "knee", thigh, {0.0f, -0.44f, 0.0f}, kNoRotation,
                              RotationOrder::kXYZ, {Dof(DofKind::kRotateX, 0.0f, 2.5f)});
  // Ankle: 40 degrees of dorsiflexion (weight-bearing, knee bent), 50 of
  // plantar flexion; 20 of inversion / eversion.
  const int ankle =
      s.AddJoint(p + "ankle", knee, {0.0f, -0.43f, 0.0f}, kNoRotation, RotationOrder::kZXY,
                 {Dof(DofKind::kRotateX, -0.7f, 0.9f), mirrored(DofKind::kRotateZ, -0.35f, 0.35f)});
  s.AddJoint(p + "heel", ankle, {0.0f, -0.08f, -0.05f}, kNoRotation, RotationOrder::kXYZ, {});
  // Toes bend up (rx < 0) at the ball of the foot, as in a push-off.
  const int toe = s.AddJoint(p + "toe", ankle, {0.0f, -0.06f, 0.13f}, kNoRotation,
                             RotationOrder::kXYZ, {Dof(DofKind::kRotateX, -1.1f, 0.6f)});
  s.AddJoint(p + "toe_tip", toe, {0.0f, -0.02f, 0.07f}, kNoRotation, RotationOrder::kXYZ, {});
}

}  // namespace

core::Skeleton MakeHumanoid() {
  core::SkeletonBuilder s;
  // The root's heading (ry) applies last so that a turn never tilts the body.
  const int hips =
      s.AddJoint("hips", -1, {0.0f, 0.98f, 0.0f}, kNoRotation, RotationOrder::kZXY,
                 {Dof(DofKind::kTranslateX, -20.0f, 20.0f), Dof(DofKind::kTranslateY, -0.98f, 3.0f),
                  Dof(DofKind::kTranslateZ, -20.0f, 20.0f), Dof(DofKind::kRotateX, -kPi, kPi),
                  Dof(DofKind::kRotateY, -kPi, kPi), Dof(DofKind::kRotateZ, -kPi, kPi)});
  const int spine =
      s.AddJoint("spine", hips, {0.0f, 0.10f, 0.0f}, kNoRotation, RotationOrder::kZXY,
                 {Dof(DofKind::kRotateX, -0.35f, 0.7f), Dof(DofKind::kRotateY, -0.5f, 0.5f),
                  Dof(DofKind::kRotateZ, -0.35f, 0.35f)});
  const int chest =
      s.AddJoint("chest", spine, {0.0f, 0.17f, 0.0f}, kNoRotation, RotationOrder::kZXY,
                 {Dof(DofKind::kRotateX, -0.35f, 0.6f), Dof(DofKind::kRotateY, -0.5f, 0.5f),
                  Dof(DofKind::kRotateZ, -0.35f, 0.35f)});
  const int neck =
      s.AddJoint("neck", chest, {0.0f, 0.24f, 0.0f}, kNoRotation, RotationOrder::kZXY,
                 {Dof(DofKind::kRotateX, -0.6f, 0.7f), Dof(DofKind::kRotateY, -0.8f, 0.8f),
                  Dof(DofKind::kRotateZ, -0.5f, 0.5f)});
  const int head =
      s.AddJoint("head", neck, {0.0f, 0.10f, 0.01f}, kNoRotation, RotationOrder::kZXY,
                 {Dof(DofKind::kRotateX, -0.5f, 0.5f), Dof(DofKind::kRotateY, -0.6f, 0.6f),
                  Dof(DofKind::kRotateZ, -0.4f, 0.4f)});
  s.AddJoint("head_top", head, {0.0f, 0.16f, 0.0f}, kNoRotation, RotationOrder::kXYZ, {});
  AddArm(s, chest, "l_", 1.0f);
  AddArm(s, chest, "r_", -1.0f);
  AddLeg(s, hips, "l_", 1.0f);
  AddLeg(s, hips, "r_", -1.0f);
  return s.Build().value();  // a fixed, tested skeleton: valid by construction
}

std::vector<Section> HumanoidSections() {
  return {
      {"left_leg", {"l_thigh", "l_knee", "l_ankle", "l_toe"}},
      {"right_leg", {"r_thigh", "r_knee", "r_ankle", "r_toe"}},
      {"left_arm", {"l_shoulder", "l_upper_arm", "l_elbow", "l_wrist"}},
      {"right_arm", {"r_shoulder", "r_upper_arm", "r_elbow", "r_wrist"}},
      {"spine_head", {"hips", "spine", "chest", "neck", "head"}},
  };
}

}  // namespace kinevo::assets
