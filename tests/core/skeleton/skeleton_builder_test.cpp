// SkeletonBuilder: Build() refuses every invalid skeleton with a message that
// names the joint or DOF (invalid inputs first), and rebuilding a skeleton
// with edited limits, defaults or rest pose keeps everything else.
#include "core/skeleton/skeleton_builder.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

const glm::quat kNoRotation(1.0f, 0.0f, 0.0f, 0.0f);

// Three links bending about Z, then a tip: joints 0..3, DOFs 0..2.
SkeletonBuilder PlanarArm() {
  SkeletonBuilder b;
  const int shoulder = b.AddJoint("shoulder", -1, {0, 0, 0}, kNoRotation, RotationOrder::kXYZ,
                                  {{DofKind::kRotateZ}});
  const int elbow = b.AddJoint("elbow", shoulder, {1, 0, 0}, kNoRotation, RotationOrder::kXYZ,
                               {{DofKind::kRotateZ}});
  const int wrist = b.AddJoint("wrist", elbow, {1, 0, 0}, kNoRotation, RotationOrder::kXYZ,
                               {{DofKind::kRotateZ}});
  b.AddJoint("tip", wrist, {1, 0, 0}, kNoRotation, RotationOrder::kXYZ, {});
  return b;
}

void ExpectBuildError(const SkeletonBuilder& b, const std::string& message) {
  const Expected<Skeleton> built = b.Build();
  ASSERT_FALSE(built.ok());
  EXPECT_EQ(built.message(), message);
}

TEST(SkeletonBuilder, EmptyBuilder) {
  ExpectBuildError(SkeletonBuilder(), "skeleton has no joints; add at least a root joint");
}

TEST(SkeletonBuilder, DuplicateJointName) {
  SkeletonBuilder b = PlanarArm();
  b.AddJoint("elbow", 3, {1, 0, 0}, kNoRotation, RotationOrder::kXYZ, {});
  ExpectBuildError(b, "joint 4 'elbow': name already used by joint 1");
}

TEST(SkeletonBuilder, EmptyJointName) {
  SkeletonBuilder b = PlanarArm();
  b.SetJointName(2, "");
  ExpectBuildError(b, "joint 2 has an empty name");
}

TEST(SkeletonBuilder, ParentAfterChild) {
  SkeletonBuilder b = PlanarArm();
  b.AddJoint("ahead", 7, {0, 0, 0}, kNoRotation, RotationOrder::kXYZ, {});
  ExpectBuildError(
      b, "joint 4 'ahead': parent 7 must be an earlier joint (0..3); only joint 0 may be a root");
}

TEST(SkeletonBuilder, ParentIsItself) {
  SkeletonBuilder b = PlanarArm();
  b.AddJoint("loop", 4, {0, 0, 0}, kNoRotation, RotationOrder::kXYZ, {});
  ExpectBuildError(
      b, "joint 4 'loop': parent 4 must be an earlier joint (0..3); only joint 0 may be a root");
}

TEST(SkeletonBuilder, SecondRoot) {
  SkeletonBuilder b = PlanarArm();
  b.AddJoint("floating", -1, {0, 0, 0}, kNoRotation, RotationOrder::kXYZ, {});
  ExpectBuildError(b,
                   "joint 4 'floating': parent -1 must be an earlier joint (0..3); only joint 0 "
                   "may be a root");
}

TEST(SkeletonBuilder, FirstJointMustBeRoot) {
  SkeletonBuilder b;
  b.AddJoint("orphan", 0, {0, 0, 0}, kNoRotation, RotationOrder::kXYZ, {});
  ExpectBuildError(b,
                   "joint 0 'orphan': the first joint must be the root (parent -1), got parent 0");
}

TEST(SkeletonBuilder, NonFiniteRestTranslation) {
  SkeletonBuilder b = PlanarArm();
  b.SetRestTransform(1, {1, std::numeric_limits<float>::quiet_NaN(), 0}, kNoRotation);
  ExpectBuildError(b, "joint 1 'elbow': rest translation is not finite");
}

TEST(SkeletonBuilder, NonUnitRestRotation) {
  SkeletonBuilder b;
  b.AddJoint("hips", -1, {0, 0, 0}, glm::quat(2.0f, 0.0f, 0.0f, 0.0f), RotationOrder::kXYZ, {});
  ExpectBuildError(b, "joint 0 'hips': rest rotation is not a unit quaternion (length 2)");
}

TEST(SkeletonBuilder, RepeatedDofKind) {
  SkeletonBuilder b;
  b.AddJoint("neck", -1, {0, 0, 0}, kNoRotation, RotationOrder::kXYZ,
             {{DofKind::kRotateY}, {DofKind::kRotateY}});
  ExpectBuildError(b,
                   "joint 0 'neck' has DOF kind 'ry' twice (DOFs 0 and 1); a joint may have each "
                   "DOF kind at most once");
}

TEST(SkeletonBuilder, DuplicateDofName) {
  SkeletonBuilder b = PlanarArm();
  b.SetDofName(2, "elbow.rz");
  ExpectBuildError(b, "DOF 2 'elbow.rz': name already used by DOF 1");
}

TEST(SkeletonBuilder, MinGreaterThanMax) {
  SkeletonBuilder b;
  b.AddJoint("root", -1, {0, 0, 0}, kNoRotation, RotationOrder::kXYZ, {});
  b.AddJoint("arm", 0, {0, 0, 0}, kNoRotation, RotationOrder::kXYZ,
             {{DofKind::kRotateX}, {DofKind::kRotateZ, 1.0f, -1.0f, 0.0f}});
  ExpectBuildError(b, "DOF 1 'arm.rz': min 1 is greater than max -1");
}

TEST(SkeletonBuilder, NonFiniteLimit) {
  SkeletonBuilder b = PlanarArm();
  b.SetDofLimits(0, -1.0f, std::numeric_limits<float>::infinity());
  ExpectBuildError(b, "DOF 0 'shoulder.rz': limits and default must be finite numbers");
}

TEST(SkeletonBuilder, DefaultOutsideLimits) {
  SkeletonBuilder b;
  b.AddJoint("knee", -1, {0, 0, 0}, kNoRotation, RotationOrder::kXYZ,
             {{DofKind::kRotateX, 0.0f, 2.5f, -0.25f}});
  ExpectBuildError(b, "DOF 0 'knee.rx': default -0.25 lies outside its limits [0, 2.5]");
}

TEST(SkeletonBuilder, EditedLimitsAreChecked) {
  SkeletonBuilder b(PlanarArm().Build().value());
  b.SetDofLimits(2, 0.5f, b.dof(2).max);
  ExpectBuildError(b, "DOF 2 'wrist.rz': default 0 lies outside its limits [0.5, 3.14159]");
}

TEST(SkeletonBuilder, EditedDefaultIsChecked) {
  SkeletonBuilder b = PlanarArm();
  b.SetDofDefault(1, 4.0f);
  ExpectBuildError(b, "DOF 1 'elbow.rz': default 4 lies outside its limits [-3.14159, 3.14159]");
}

TEST(SkeletonBuilder, AFailedBuildLeavesTheBuilderToFix) {
  SkeletonBuilder b = PlanarArm();
  b.SetDofDefault(1, 4.0f);
  ASSERT_FALSE(b.Build().ok());
  b.SetDofDefault(1, 0.25f);
  const Expected<Skeleton> built = b.Build();
  ASSERT_TRUE(built.ok()) << built.message();
  EXPECT_FLOAT_EQ(built->dof(1).default_value, 0.25f);
}

TEST(SkeletonBuilder, BuildsWhatWasAdded) {
  const Expected<Skeleton> built = PlanarArm().Build();
  ASSERT_TRUE(built.ok()) << built.message();
  const Skeleton& s = *built;
  EXPECT_TRUE(s.Validate().ok());
  EXPECT_FALSE(s.empty());
  EXPECT_EQ(s.JointCount(), 4);
  EXPECT_EQ(s.DofCount(), 3);
  EXPECT_EQ(s.joint(3).name, "tip");
  EXPECT_EQ(s.joint(3).parent, 2);
  EXPECT_EQ(s.dof(2).name, "wrist.rz");
  EXPECT_EQ(s.joint(2).rotation_dof, (std::array<int, 3>{-1, -1, 2}));
}

TEST(SkeletonBuilder, RebuildWithChangedLimitsKeepsEverythingElse) {
  SkeletonBuilder first;
  first.AddJoint("hips", -1, {0, 1, 0}, glm::angleAxis(0.3f, glm::vec3(0, 1, 0)),
                 RotationOrder::kZXY,
                 {{DofKind::kTranslateY, -1, 2, 0.5f}, {DofKind::kRotateY, -2, 2, 0.1f}});
  first.AddJoint("knee", 0, {0, -0.5f, 0.1f}, kNoRotation, RotationOrder::kYXZ,
                 {{DofKind::kRotateX, 0.0f, 2.5f, 0.2f}, {DofKind::kRotateZ, -0.3f, 0.3f, 0}});
  const Skeleton original = first.Build().value();

  SkeletonBuilder edit(original);
  edit.SetDofLimits(2, 0.1f, 2.0f);
  edit.SetDofDefault(2, 1.0f);
  const Expected<Skeleton> rebuilt = edit.Build();
  ASSERT_TRUE(rebuilt.ok()) << rebuilt.message();
  const Skeleton& s = *rebuilt;

  EXPECT_FLOAT_EQ(s.dof(2).min, 0.1f);
  EXPECT_FLOAT_EQ(s.dof(2).max, 2.0f);
  EXPECT_FLOAT_EQ(s.dof(2).default_value, 1.0f);
  ASSERT_EQ(s.JointCount(), original.JointCount());
  ASSERT_EQ(s.DofCount(), original.DofCount());
  for (int j = 0; j < s.JointCount(); ++j) {
    const Joint& a = s.joint(j);
    const Joint& b = original.joint(j);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.parent, b.parent);
    EXPECT_EQ(a.rest_translation, b.rest_translation);
    EXPECT_EQ(a.rest_rotation, b.rest_rotation);
    EXPECT_EQ(a.order, b.order);
    EXPECT_EQ(a.rotation_dof, b.rotation_dof);
    EXPECT_EQ(a.translation_dof, b.translation_dof);
  }
  for (int d = 0; d < s.DofCount(); ++d) {
    EXPECT_EQ(s.dof(d).name, original.dof(d).name);
    EXPECT_EQ(s.dof(d).joint, original.dof(d).joint);
    EXPECT_EQ(s.dof(d).kind, original.dof(d).kind);
    if (d == 2) continue;
    EXPECT_EQ(s.dof(d).min, original.dof(d).min);
    EXPECT_EQ(s.dof(d).max, original.dof(d).max);
    EXPECT_EQ(s.dof(d).default_value, original.dof(d).default_value);
  }
  // The original is untouched: a built skeleton never changes.
  EXPECT_FLOAT_EQ(original.dof(2).min, 0.0f);
  EXPECT_FLOAT_EQ(original.dof(2).default_value, 0.2f);
}

TEST(SkeletonBuilder, RebuildWithNewRestPoseMovesForwardKinematics) {
  SkeletonBuilder edit(PlanarArm().Build().value());
  edit.SetRestTransform(1, {2, 0, 0}, kNoRotation);
  edit.SetRotationOrder(1, RotationOrder::kZYX);
  const Skeleton s = edit.Build().value();
  EXPECT_EQ(s.joint(1).order, RotationOrder::kZYX);
  const std::vector<glm::mat4> g = s.Forward(s.DefaultPose());
  EXPECT_FLOAT_EQ(g[3][3].x, 4.0f);  // 2 + 1 + 1 along X
}

}  // namespace
}  // namespace kinevo::core
