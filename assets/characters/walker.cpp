#include "assets/characters/walker.h"

#include <string>

#include "core/skeleton/skeleton_builder.h"

namespace kinevo::assets {
namespace {

using core::DofKind;
using core::DofSpec;
using core::RotationOrder;

const glm::quat kNoRotation{1.0f, 0.0f, 0.0f, 0.0f};

DofSpec Hinge(float min, float max) {
  return DofSpec{DofKind::kRotateX, min, max, 0.0f};
}

void AddLeg(core::SkeletonBuilder& s, int hips, const std::string& p, float side) {
  const int thigh = s.AddJoint(p + "thigh", hips, {side * 0.10f, 0.0f, 0.0f}, kNoRotation,
                               RotationOrder::kXYZ, {Hinge(-2.1f, 0.5f)});
  const int knee = s.AddJoint(p + "knee", thigh, {0.0f, -0.44f, 0.0f}, kNoRotation,
                              RotationOrder::kXYZ, {Hinge(0.0f, 2.5f)});
  const int ankle = s.AddJoint(p + "ankle", knee, {0.0f, -0.43f, 0.0f}, kNoRotation,
                               RotationOrder::kXYZ, {Hinge(-0.7f, 0.9f)});
  s.AddJoint(p + "heel", ankle, {0.0f, -0.08f, -0.05f}, kNoRotation, RotationOrder::kXYZ, {});
  s.AddJoint(p + "toe_tip", ankle, {0.0f, -0.08f, 0.17f}, kNoRotation, RotationOrder::kXYZ, {});
}

}  // namespace

core::Skeleton MakeWalker() {
  core::SkeletonBuilder s;
  const int hips = s.AddJoint("hips", -1, {0.0f, 0.95f, 0.0f}, kNoRotation, RotationOrder::kXYZ,
                              {DofSpec{DofKind::kTranslateY, -0.95f, 3.0f, 0.0f},
                               DofSpec{DofKind::kTranslateZ, -20.0f, 20.0f, 0.0f}});
  const int chest =
      s.AddJoint("chest", hips, {0.0f, 0.50f, 0.0f}, kNoRotation, RotationOrder::kXYZ, {});
  s.AddJoint("head_top", chest, {0.0f, 0.30f, 0.0f}, kNoRotation, RotationOrder::kXYZ, {});
  for (const auto& [p, side] : {std::pair<std::string, float>{"l_", 1.0f}, {"r_", -1.0f}}) {
    // A straight arm from the shoulder: flexion forward (rx < 0) to overhead,
    // 60 degrees of extension behind the body.
    const int arm = s.AddJoint(p + "upper_arm", chest, {side * 0.20f, -0.05f, 0.0f}, kNoRotation,
                               RotationOrder::kXYZ, {Hinge(-3.0f, 1.0f)});
    s.AddJoint(p + "hand_tip", arm, {0.0f, -0.62f, 0.0f}, kNoRotation, RotationOrder::kXYZ, {});
  }
  AddLeg(s, hips, "l_", 1.0f);
  AddLeg(s, hips, "r_", -1.0f);
  return s.Build().value();  // a fixed, tested skeleton: valid by construction
}

std::vector<Section> WalkerSections() {
  return {
      {"left_leg", {"l_thigh", "l_knee", "l_ankle"}},
      {"right_leg", {"r_thigh", "r_knee", "r_ankle"}},
      {"left_arm", {"l_upper_arm"}},
      {"right_arm", {"r_upper_arm"}},
      {"spine_head", {"hips"}},
  };
}

}  // namespace kinevo::assets
