#include "core/runtime/dof_pose.h"

#include <gtest/gtest.h>

#include "core/base/random.h"
#include "support/test_humanoid.h"

namespace kinevo::core {
namespace {

// Random poses over the full DOF ranges: every joint's converted lane is
// Skeleton::LocalTransform's rotation and translation, bit for bit.
TEST(DofPoseConverterTest, EqualsLocalTransformExactly) {
  const Skeleton skeleton = testing::Humanoid();
  const DofPoseConverter converter(skeleton);
  ASSERT_EQ(converter.JointCount(), skeleton.JointCount());
  std::vector<SoaTransform> locals(static_cast<size_t>(SoaGroupCount(skeleton.JointCount())));
  Rng rng(7);
  std::vector<float> q(static_cast<size_t>(skeleton.DofCount()));
  for (int trial = 0; trial < 50; ++trial) {
    for (int d = 0; d < skeleton.DofCount(); ++d) {
      q[static_cast<size_t>(d)] = static_cast<float>(rng.Uniform(-3.0, 3.0));
    }
    for (int j = 0; j < skeleton.JointCount(); ++j) {
      converter.ConvertJoint(j, q.data(), locals.data());
      const Transform t = skeleton.LocalTransform(j, q);
      const SoaTransform& g = locals[static_cast<size_t>(j / 4)];
      const int lane = j % 4;
      EXPECT_EQ(g.qx[lane], t.rotation.x) << "joint " << j;
      EXPECT_EQ(g.qy[lane], t.rotation.y) << "joint " << j;
      EXPECT_EQ(g.qz[lane], t.rotation.z) << "joint " << j;
      EXPECT_EQ(g.qw[lane], t.rotation.w) << "joint " << j;
      EXPECT_EQ(g.tx[lane], t.translation.x) << "joint " << j;
      EXPECT_EQ(g.ty[lane], t.translation.y) << "joint " << j;
      EXPECT_EQ(g.tz[lane], t.translation.z) << "joint " << j;
    }
  }
}

}  // namespace
}  // namespace kinevo::core

namespace kinevo::core {
namespace {

// Four frames at a time (SIMD sin / cos) against the scalar conversion, on
// frame counts with and without a tail.
TEST(DofPoseConverterTest, FramesAtOnceEqualConvertJointWithinRounding) {
  const Skeleton skeleton = testing::Humanoid();
  const DofPoseConverter converter(skeleton);
  const size_t groups = static_cast<size_t>(SoaGroupCount(skeleton.JointCount()));
  const size_t dofs = static_cast<size_t>(skeleton.DofCount());
  Rng rng(11);
  for (const int frames : {1, 4, 7, 13}) {
    std::vector<float> q(dofs * static_cast<size_t>(frames));
    for (float& v : q) v = static_cast<float>(rng.Uniform(-6.5, 6.5));
    std::vector<SoaTransform> fast(groups * static_cast<size_t>(frames));
    std::vector<SoaTransform> slow(fast.size());
    for (int j = 0; j < skeleton.JointCount(); ++j) {
      converter.ConvertJointFrames(j, q.data(), dofs, frames, fast.data(), groups);
      for (int f = 0; f < frames; ++f) {
        converter.ConvertJoint(j, q.data() + static_cast<size_t>(f) * dofs,
                               slow.data() + static_cast<size_t>(f) * groups);
      }
    }
    for (int f = 0; f < frames; ++f) {
      for (int j = 0; j < skeleton.JointCount(); ++j) {
        const SoaTransform& a = fast[static_cast<size_t>(f) * groups + static_cast<size_t>(j / 4)];
        const SoaTransform& b = slow[static_cast<size_t>(f) * groups + static_cast<size_t>(j / 4)];
        const int l = j % 4;
        EXPECT_NEAR(a.qw[l], b.qw[l], 5e-7f) << "frames " << frames << " f " << f << " j " << j;
        EXPECT_NEAR(a.qx[l], b.qx[l], 5e-7f) << "frames " << frames << " f " << f << " j " << j;
        EXPECT_NEAR(a.qy[l], b.qy[l], 5e-7f) << "frames " << frames << " f " << f << " j " << j;
        EXPECT_NEAR(a.qz[l], b.qz[l], 5e-7f) << "frames " << frames << " f " << f << " j " << j;
        EXPECT_EQ(a.tx[l], b.tx[l]);
        EXPECT_EQ(a.ty[l], b.ty[l]);
        EXPECT_EQ(a.tz[l], b.tz[l]);
      }
    }
  }
}

// DofPoseFk refuses what it cannot run and writes nothing then; with a
// subset it writes the subset's joints only, as LocalToModelJob does.
TEST(DofPoseFkTest, RefusesShortBuffersAndHonoursASubset) {
  DofPoseFk empty;
  std::vector<glm::mat4> out(4, glm::mat4(2.0f));
  EXPECT_FALSE(empty.Run(std::vector<float>{}, out));
  EXPECT_FALSE(DofPoseFk::Build(Skeleton{}).ok());

  const Skeleton skeleton = testing::Humanoid();
  DofPoseFk fk = DofPoseFk::Build(skeleton).value();
  ASSERT_EQ(fk.JointCount(), skeleton.JointCount());
  ASSERT_EQ(fk.DofCount(), skeleton.DofCount());
  const std::vector<float> q = skeleton.DefaultPose();
  std::vector<glm::mat4> model(static_cast<size_t>(skeleton.JointCount()), glm::mat4(2.0f));
  EXPECT_FALSE(fk.Run(std::span<const float>(q).first(q.size() - 1), model));
  EXPECT_FALSE(fk.Run(q, std::span<glm::mat4>(model).first(model.size() - 1)));
  EXPECT_EQ(model[0], glm::mat4(2.0f));

  const int foot = skeleton.JointCount() - 1;
  const JointSubset subset = JointSubset::Of(fk.skeleton(), std::vector<int>{foot}).value();
  ASSERT_TRUE(fk.Run(q, model, &subset));
  const std::vector<glm::mat4> full = skeleton.Forward(q);
  for (int j = 0; j < skeleton.JointCount(); ++j) {
    if (subset.Contains(j)) {
      EXPECT_LE(glm::length(glm::vec3(model[j][3] - full[j][3])), 1e-5f) << "joint " << j;
    } else {
      EXPECT_EQ(model[j], glm::mat4(2.0f)) << "joint " << j;
    }
  }
}

}  // namespace
}  // namespace kinevo::core
