// Skeleton: DOF numbering, queries and forward kinematics against
// hand-computed poses.
#include "core/skeleton/skeleton.h"
#include "core/skeleton/skeleton_builder.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kHalfPi = 0.5f * kPi;
const glm::quat kNoRotation(1.0f, 0.0f, 0.0f, 0.0f);

void ExpectVecNear(const glm::vec3& a, const glm::vec3& b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

glm::vec3 Position(const glm::mat4& m) {
  return glm::vec3(m[3]);
}

// Three unit links in the XY plane, each joint bending about Z.
Skeleton PlanarArm() {
  SkeletonBuilder s_builder;
  const int shoulder = s_builder.AddJoint("shoulder", -1, {0, 0, 0}, kNoRotation,
                                          RotationOrder::kXYZ, {{DofKind::kRotateZ}});
  const int elbow = s_builder.AddJoint("elbow", shoulder, {1, 0, 0}, kNoRotation,
                                       RotationOrder::kXYZ, {{DofKind::kRotateZ}});
  const int wrist = s_builder.AddJoint("wrist", elbow, {1, 0, 0}, kNoRotation, RotationOrder::kXYZ,
                                       {{DofKind::kRotateZ}});
  s_builder.AddJoint("tip", wrist, {1, 0, 0}, kNoRotation, RotationOrder::kXYZ, {});
  Skeleton s = s_builder.Build().value();
  return s;
}

TEST(DofKind, SuffixAxisAndKind) {
  EXPECT_STREQ(DofKindSuffix(DofKind::kRotateX), "rx");
  EXPECT_STREQ(DofKindSuffix(DofKind::kRotateY), "ry");
  EXPECT_STREQ(DofKindSuffix(DofKind::kRotateZ), "rz");
  EXPECT_STREQ(DofKindSuffix(DofKind::kTranslateX), "tx");
  EXPECT_STREQ(DofKindSuffix(DofKind::kTranslateY), "ty");
  EXPECT_STREQ(DofKindSuffix(DofKind::kTranslateZ), "tz");
  EXPECT_TRUE(IsRotation(DofKind::kRotateY));
  EXPECT_FALSE(IsRotation(DofKind::kTranslateY));
  EXPECT_EQ(DofAxis(DofKind::kRotateX), 0);
  EXPECT_EQ(DofAxis(DofKind::kTranslateY), 1);
  EXPECT_EQ(DofAxis(DofKind::kRotateZ), 2);
  EXPECT_EQ(DofAxis(DofKind::kTranslateZ), 2);
}

TEST(Skeleton, AddJointNumbersDofsGlobally) {
  SkeletonBuilder s_builder;
  const int hips = s_builder.AddJoint("hips", -1, {0, 1, 0}, kNoRotation, RotationOrder::kZXY,
                                      {{DofKind::kTranslateX, -5, 5, 0},
                                       {DofKind::kTranslateY, -5, 5, 1},
                                       {DofKind::kTranslateZ, -5, 5, 0},
                                       {DofKind::kRotateZ},
                                       {DofKind::kRotateX},
                                       {DofKind::kRotateY}});
  const int knee = s_builder.AddJoint("knee", hips, {0, -0.5f, 0}, kNoRotation, RotationOrder::kXYZ,
                                      {{DofKind::kRotateX, 0.0f, 2.5f, 0.1f}});
  const int other =
      s_builder.AddJoint("other", hips, {0.2f, 0, 0}, kNoRotation, RotationOrder::kXYZ, {});
  Skeleton s = s_builder.Build().value();
  ASSERT_TRUE(s.Validate().ok()) << s.Validate().message();
  EXPECT_EQ(hips, 0);
  EXPECT_EQ(knee, 1);
  EXPECT_EQ(other, 2);
  EXPECT_EQ(s.JointCount(), 3);
  EXPECT_EQ(s.DofCount(), 7);
  EXPECT_EQ(s.dof(0).name, "hips.tx");
  EXPECT_EQ(s.dof(3).name, "hips.rz");
  EXPECT_EQ(s.dof(6).name, "knee.rx");
  EXPECT_EQ(s.dof(6).joint, 1);
  EXPECT_FLOAT_EQ(s.dof(6).max, 2.5f);
  EXPECT_EQ(s.joint(0).translation_dof, (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(s.joint(0).rotation_dof, (std::array<int, 3>{4, 5, 3}));
  EXPECT_EQ(s.joint(1).rotation_dof, (std::array<int, 3>{6, -1, -1}));
  EXPECT_EQ(s.FindJoint("knee"), 1);
  EXPECT_EQ(s.FindJoint("nope"), -1);
  EXPECT_EQ(s.FindDof("hips.ry"), 5);
  EXPECT_EQ(s.FindDof("knee.ry"), -1);
  EXPECT_EQ(s.Children(0), (std::vector<int>{1, 2}));
  EXPECT_TRUE(s.Children(1).empty());
  EXPECT_EQ(s.DefaultPose(), (std::vector<float>{0, 1, 0, 0, 0, 0, 0.1f}));
}

// Building and its error texts: tests/core/skeleton/skeleton_builder_test.cpp.
TEST(SkeletonValidate, EmptySkeletonIsTheOnlyInvalidOne) {
  const Status st = Skeleton().Validate();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "skeleton has no joints; add at least a root joint");
}

TEST(Forward, PlanarArmAtRestIsAStraightLine) {
  const Skeleton s = PlanarArm();
  const std::vector<glm::mat4> g = s.Forward(s.DefaultPose());
  ASSERT_EQ(g.size(), 4u);
  for (int j = 0; j < 4; ++j) ExpectVecNear(Position(g[j]), {static_cast<float>(j), 0, 0}, 0.0f);
}

TEST(Forward, PlanarArmWithNinetyDegreeBends) {
  const Skeleton s = PlanarArm();
  // Each joint turns +90 deg about Z on top of its parent: the links point
  // +Y, -X, -Y in turn, so the arm walks (0,0) -> (0,1) -> (-1,1) -> (-1,0).
  const std::vector<float> q = {kHalfPi, kHalfPi, kHalfPi};
  std::vector<glm::mat4> g(4);
  s.Forward(q, g);
  ExpectVecNear(Position(g[0]), {0, 0, 0}, 1e-6f);
  ExpectVecNear(Position(g[1]), {0, 1, 0}, 1e-6f);
  ExpectVecNear(Position(g[2]), {-1, 1, 0}, 1e-6f);
  ExpectVecNear(Position(g[3]), {-1, 0, 0}, 1e-6f);
  // The tip's frame has turned 270 deg about Z: its X axis points -Y.
  ExpectVecNear(glm::vec3(g[3][0]), {0, -1, 0}, 1e-6f);
  ExpectVecNear(glm::vec3(g[3][1]), {1, 0, 0}, 1e-6f);
  ExpectVecNear(glm::vec3(g[3][2]), {0, 0, 1}, 1e-6f);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(g[j][0][3], 0.0f);
    EXPECT_EQ(g[j][3][3], 1.0f);
  }
  // Mixed bends: +90, -90, +45: (0,0) -> (0,1) -> (1,1) -> (1 + cos45, 1 + sin45).
  const std::vector<float> q2 = {kHalfPi, -kHalfPi, kPi / 4};
  s.Forward(q2, g);
  ExpectVecNear(Position(g[2]), {1, 1, 0}, 1e-6f);
  ExpectVecNear(Position(g[3]), {1 + std::sqrt(0.5f), 1 + std::sqrt(0.5f), 0}, 1e-6f);
}

TEST(Forward, RootTranslationAndRotation) {
  SkeletonBuilder s_builder;
  s_builder.AddJoint("hips", -1, {0, 1, 0}, kNoRotation, RotationOrder::kXYZ,
                     {{DofKind::kTranslateX, -10, 10, 0},
                      {DofKind::kTranslateY, -10, 10, 0},
                      {DofKind::kTranslateZ, -10, 10, 0},
                      {DofKind::kRotateX},
                      {DofKind::kRotateY},
                      {DofKind::kRotateZ}});
  s_builder.AddJoint("head", 0, {0, 0, 1}, kNoRotation, RotationOrder::kXYZ, {});
  Skeleton s = s_builder.Build().value();
  ASSERT_TRUE(s.Validate().ok());
  // Translation adds to the rest offset: (1, 1 + 2, 3). Rx(90) turns the
  // child's (0,0,1) offset to (0,-1,0).
  std::vector<float> q = {1, 2, 3, kHalfPi, 0, 0};
  std::vector<glm::mat4> g = s.Forward(q);
  ExpectVecNear(Position(g[0]), {1, 3, 3}, 1e-6f);
  ExpectVecNear(Position(g[1]), {1, 2, 3}, 1e-6f);
  // XYZ: X first, then Y. Rx(90) then Ry(90) takes (0,0,1) to (0,-1,0)
  // (X) and Y leaves it; Ry(90) alone would give (1,0,0).
  q = {0, 0, 0, kHalfPi, kHalfPi, 0};
  g = s.Forward(q);
  ExpectVecNear(Position(g[1]) - Position(g[0]), {0, -1, 0}, 1e-6f);
  q = {0, 0, 0, 0, kHalfPi, 0};
  g = s.Forward(q);
  ExpectVecNear(Position(g[1]) - Position(g[0]), {1, 0, 0}, 1e-6f);
  // Y then Z (order XYZ, X = 0): Ry(90) (0,0,1) = (1,0,0); Rz(90) -> (0,1,0).
  q = {0, 0, 0, 0, kHalfPi, kHalfPi};
  g = s.Forward(q);
  ExpectVecNear(Position(g[1]) - Position(g[0]), {0, 1, 0}, 1e-6f);
}

TEST(Forward, DofsApplyOnTopOfTheRestRotation) {
  SkeletonBuilder s_builder;
  // Rest Rz(90), DOF rx: local rotation = Rz(90) * Rx(a).
  s_builder.AddJoint("root", -1, {0, 0, 0}, glm::angleAxis(kHalfPi, glm::vec3(0, 0, 1)),
                     RotationOrder::kXYZ, {{DofKind::kRotateX}});
  s_builder.AddJoint("child", 0, {0, 0, 1}, kNoRotation, RotationOrder::kXYZ, {});
  Skeleton s = s_builder.Build().value();
  ASSERT_TRUE(s.Validate().ok());
  const std::vector<float> q = {kHalfPi};
  const std::vector<glm::mat4> g = s.Forward(q);
  // Rx(90) (0,0,1) = (0,-1,0); Rz(90) (0,-1,0) = (1,0,0). (Rx * Rz would
  // give (0,-1,0).)
  ExpectVecNear(Position(g[1]), {1, 0, 0}, 1e-6f);
}

TEST(Forward, EveryEulerOrderMatchesEulerToQuat) {
  for (RotationOrder order : kAllRotationOrders) {
    SkeletonBuilder s_builder;
    s_builder.AddJoint("ball", -1, {0.5f, 0, 0}, kNoRotation, order,
                       {{DofKind::kRotateX}, {DofKind::kRotateY}, {DofKind::kRotateZ}});
    Skeleton s = s_builder.Build().value();
    const std::vector<float> q = {0.4f, -1.1f, 2.2f};
    const glm::mat4 g = s.Forward(q)[0];
    const glm::mat3 expected = glm::mat3_cast(EulerToQuat(order, {0.4f, -1.1f, 2.2f}));
    for (int c = 0; c < 3; ++c) ExpectVecNear(glm::vec3(g[c]), expected[c], 1e-6f);
    ExpectVecNear(Position(g), {0.5f, 0, 0}, 0.0f);
  }
}

TEST(Forward, AgreesWithComposedLocalTransformsOnARandomTree) {
  // A branching tree with rest rotations, varied orders and partial DOF sets:
  // the fast FK must equal composing LocalTransform matrices.
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  SkeletonBuilder s_builder;
  s_builder.AddJoint("j0", -1, {0, 1, 0}, kNoRotation, RotationOrder::kYXZ,
                     {{DofKind::kTranslateX, -9, 9, 0},
                      {DofKind::kTranslateY, -9, 9, 0},
                      {DofKind::kTranslateZ, -9, 9, 0},
                      {DofKind::kRotateX},
                      {DofKind::kRotateY},
                      {DofKind::kRotateZ}});
  for (int j = 1; j < 20; ++j) {
    std::uniform_int_distribution<int> parent(0, j - 1);
    std::vector<DofSpec> dofs;
    if (j % 2 == 0) dofs.push_back({DofKind::kRotateX});
    if (j % 3 != 0) dofs.push_back({DofKind::kRotateY});
    if (j % 5 != 1) dofs.push_back({DofKind::kRotateZ});
    s_builder.AddJoint("j" + std::to_string(j), parent(rng), {u(rng), u(rng), u(rng)},
                       glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng))),
                       kAllRotationOrders[j % 6], dofs);
  }
  Skeleton s = s_builder.Build().value();
  ASSERT_TRUE(s.Validate().ok()) << s.Validate().message();
  std::vector<float> q(s.DofCount());
  for (float& v : q) v = 3.0f * u(rng);
  std::vector<glm::mat4> fast(s.JointCount());
  s.Forward(q, fast);
  std::vector<glm::mat4> slow(s.JointCount());
  for (int j = 0; j < s.JointCount(); ++j) {
    const glm::mat4 local = s.LocalTransform(j, q).ToMatrix();
    slow[j] = s.joint(j).parent < 0 ? local : slow[s.joint(j).parent] * local;
  }
  for (int j = 0; j < s.JointCount(); ++j)
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) EXPECT_NEAR(fast[j][c][r], slow[j][c][r], 1e-5f) << j;
}

TEST(LocalTransform, AddsTranslationDofsAndComposesRotation) {
  SkeletonBuilder s_builder;
  s_builder.AddJoint("root", -1, {1, 2, 3}, kNoRotation, RotationOrder::kZYX,
                     {{DofKind::kTranslateY, -5, 5, 0}, {DofKind::kRotateZ}, {DofKind::kRotateX}});
  Skeleton s = s_builder.Build().value();
  const std::vector<float> q = {0.5f, 0.3f, -0.7f};
  const Transform t = s.LocalTransform(0, q);
  ExpectVecNear(t.translation, {1, 2.5f, 3}, 0.0f);
  // ZYX: Z first, then (locked) Y, then X: q = qx * qz.
  const glm::quat expected =
      glm::angleAxis(-0.7f, glm::vec3(1, 0, 0)) * glm::angleAxis(0.3f, glm::vec3(0, 0, 1));
  EXPECT_NEAR(std::abs(glm::dot(t.rotation, expected)), 1.0f, 1e-6f);
  ExpectVecNear(t.scale, glm::vec3(1.0f), 0.0f);
}

}  // namespace
}  // namespace kinevo::core
