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
