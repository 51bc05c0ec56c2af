#include "core/runtime/runtime_skeleton.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core {
namespace {

// A chain root -> a -> b plus a branch root -> c (joints 0..3).
Skeleton Branchy() {
  const glm::quat id(1, 0, 0, 0);
  SkeletonBuilder b;
  const int root = b.AddJoint("root", -1, {0, 1, 0}, id, RotationOrder::kXYZ,
                              {{DofKind::kTranslateX}, {DofKind::kRotateY}});
  const int a = b.AddJoint("a", root, {0, 0.5f, 0}, id, RotationOrder::kXYZ, {{DofKind::kRotateX}});
  b.AddJoint("b", a, {0, 0.5f, 0}, id, RotationOrder::kXYZ, {{DofKind::kRotateZ}});
  b.AddJoint("c", root, {0.3f, 0, 0}, id, RotationOrder::kXYZ, {});
  return b.Build().value();
}

TEST(RuntimeSkeletonBuilderTest, RefusesTheEmptySkeleton) {
  const Expected<RuntimeSkeleton> s = RuntimeSkeletonBuilder::Build(Skeleton());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "runtime skeleton: the skeleton has no joints");
}

TEST(RuntimeSkeletonBuilderTest, RefusesMoreJointsThanTheLimit) {
  SkeletonBuilder b;
  const int n = RuntimeSkeletonBuilder::kMaxJoints + 1;
  for (int j = 0; j < n; ++j) {
    b.AddJoint("j" + std::to_string(j), j - 1, {0, 0.01f, 0}, glm::quat(1, 0, 0, 0),
               RotationOrder::kXYZ, {});
  }
  const Skeleton skeleton = b.Build().value();
  const Expected<RuntimeSkeleton> s = RuntimeSkeletonBuilder::Build(skeleton);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "runtime skeleton: 4097 joints; at most 4096 are supported");
}

TEST(RuntimeSkeletonBuilderTest, KeepsParentsAndRestPose) {
  const Skeleton skeleton = Branchy();
  const Expected<RuntimeSkeleton> s = RuntimeSkeletonBuilder::Build(skeleton);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(s->JointCount(), 4);
  EXPECT_EQ(s->GroupCount(), 1);
  EXPECT_EQ(s->Parents()[0], -1);
  EXPECT_EQ(s->Parents()[2], 1);
  EXPECT_EQ(s->Parents()[3], 0);
  EXPECT_EQ(s->JointName(3), "c");
  EXPECT_FLOAT_EQ(s->RestPose()[0].tx[3], 0.3f);
  EXPECT_FLOAT_EQ(s->RestPose()[0].qw[2], 1.0f);
}

TEST(JointSubsetTest, RefusesAJointOutsideTheSkeleton) {
  const RuntimeSkeleton s = RuntimeSkeletonBuilder::Build(Branchy()).value();
  const std::vector<int> joints = {2, 7};
  const Expected<JointSubset> subset = JointSubset::Of(s, joints);
  ASSERT_FALSE(subset.ok());
  EXPECT_EQ(subset.message(),
            "joint subset: joint index 7 is not a joint of the skeleton (it has 4 joints)");
}

TEST(JointSubsetTest, ClosesOverAncestors) {
  const RuntimeSkeleton s = RuntimeSkeletonBuilder::Build(Branchy()).value();
  const std::vector<int> joints = {2};
  const JointSubset subset = JointSubset::Of(s, joints).value();
  EXPECT_EQ(std::vector<int>(subset.joints().begin(), subset.joints().end()),
            (std::vector<int>{0, 1, 2}));
  EXPECT_FALSE(subset.Contains(3));
  EXPECT_EQ(subset.GroupLanes()[0], 0b0111);
}

TEST(JointSubsetTest, AllHoldsEveryJoint) {
  const RuntimeSkeleton s = RuntimeSkeletonBuilder::Build(Branchy()).value();
  const JointSubset all = JointSubset::All(s);
  EXPECT_EQ(all.joints().size(), 4u);
  EXPECT_EQ(all.GroupLanes()[0], 0b1111);
}

}  // namespace
}  // namespace kinevo::core
