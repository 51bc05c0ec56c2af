// The test humanoid shared by the retargeting tests: the bundled one's
// names and proportions, without linking kinevo_assets into core tests.
#pragma once

#include <gtest/gtest.h>

#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core::testing {

// A humanoid with the bundled one's names and proportions (arms hanging, Y
// up, facing +Z, left = +X), three rotations on every joint.
inline Skeleton Humanoid() {
  SkeletonBuilder s_builder;
  const std::vector<DofSpec> rot = {{DofKind::kRotateX}, {DofKind::kRotateY}, {DofKind::kRotateZ}};
  std::vector<DofSpec> root = {{DofKind::kTranslateX, -100, 100, 0},
                               {DofKind::kTranslateY, -100, 100, 0},
                               {DofKind::kTranslateZ, -100, 100, 0}};
  root.insert(root.end(), rot.begin(), rot.end());
  const glm::quat id(1, 0, 0, 0);
  const int hips = s_builder.AddJoint("hips", -1, {0, 0.98f, 0}, id, RotationOrder::kZXY, root);
  const int spine = s_builder.AddJoint("spine", hips, {0, 0.10f, 0}, id, RotationOrder::kZXY, rot);
  const int chest = s_builder.AddJoint("chest", spine, {0, 0.17f, 0}, id, RotationOrder::kZXY, rot);
  const int neck = s_builder.AddJoint("neck", chest, {0, 0.24f, 0}, id, RotationOrder::kZXY, rot);
  const int head =
      s_builder.AddJoint("head", neck, {0, 0.10f, 0.01f}, id, RotationOrder::kZXY, rot);
  s_builder.AddJoint("head_top", head, {0, 0.16f, 0}, id, RotationOrder::kXYZ, {});
  for (float side : {1.0f, -1.0f}) {
    const std::string p = side > 0 ? "l_" : "r_";
    const int sh = s_builder.AddJoint(p + "shoulder", chest, {side * 0.03f, 0.19f, 0}, id,
                                      RotationOrder::kYZX, rot);
    const int ua =
        s_builder.AddJoint(p + "upper_arm", sh, {side * 0.15f, 0, 0}, id, RotationOrder::kYZX, rot);
    const int el =
        s_builder.AddJoint(p + "elbow", ua, {0, -0.31f, 0}, id, RotationOrder::kYZX, rot);
    const int wr =
        s_builder.AddJoint(p + "wrist", el, {0, -0.26f, 0}, id, RotationOrder::kYZX, rot);
    s_builder.AddJoint(p + "hand_tip", wr, {0, -0.19f, 0}, id, RotationOrder::kXYZ, {});
  }
  for (float side : {1.0f, -1.0f}) {
    const std::string p = side > 0 ? "l_" : "r_";
    const int th = s_builder.AddJoint(p + "thigh", hips, {side * 0.09f, -0.03f, 0}, id,
                                      RotationOrder::kYZX, rot);
    const int kn = s_builder.AddJoint(p + "knee", th, {0, -0.44f, 0}, id, RotationOrder::kYZX, rot);
    const int an =
        s_builder.AddJoint(p + "ankle", kn, {0, -0.43f, 0}, id, RotationOrder::kYZX, rot);
    const int toe =
        s_builder.AddJoint(p + "toe", an, {0, -0.06f, 0.13f}, id, RotationOrder::kYZX, rot);
    s_builder.AddJoint(p + "toe_tip", toe, {0, -0.02f, 0.07f}, id, RotationOrder::kXYZ, {});
  }
  Skeleton s = s_builder.Build().value();
  EXPECT_TRUE(s.Validate().ok()) << s.Validate().message();
  return s;
}

}  // namespace kinevo::core::testing
