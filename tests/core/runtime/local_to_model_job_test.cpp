#include "core/runtime/local_to_model_job.h"

#include <gtest/gtest.h>

#include "core/base/random.h"
#include "core/runtime/dof_pose.h"
#include "core/runtime/runtime_clip.h"
#include "core/runtime/sampling_job.h"
#include "support/test_humanoid.h"

namespace kinevo::core {
namespace {

TEST(LocalToModelJobTest, ValidateRefusesMissingSkeletonAndShortBuffers) {
  const RuntimeSkeleton s = RuntimeSkeletonBuilder::Build(testing::Humanoid()).value();
  std::vector<glm::mat4> out(static_cast<size_t>(s.JointCount()));
  EXPECT_FALSE((LocalToModelJob{nullptr, s.RestPose(), nullptr, out}.Validate()));
  EXPECT_FALSE((LocalToModelJob{&s, s.RestPose().first(1), nullptr, out}.Validate()));
  EXPECT_FALSE((LocalToModelJob{&s, s.RestPose(), nullptr, std::span(out).first(3)}.Run()));
  EXPECT_TRUE((LocalToModelJob{&s, s.RestPose(), nullptr, out}.Validate()));
}

TEST(LocalToModelJobTest, RefusesASubsetOfAnotherSkeleton) {
  const RuntimeSkeleton s = RuntimeSkeletonBuilder::Build(testing::Humanoid()).value();
  SkeletonBuilder b;
  b.AddJoint("root", -1, {0, 0, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ, {});
  const RuntimeSkeleton other = RuntimeSkeletonBuilder::Build(b.Build().value()).value();
  const JointSubset subset = JointSubset::All(other);
  std::vector<glm::mat4> out(static_cast<size_t>(s.JointCount()));
  EXPECT_FALSE((LocalToModelJob{&s, s.RestPose(), &subset, out}.Validate()));
}

TEST(LocalToModelJobTest, RestPoseEqualsSkeletonForward) {
  const Skeleton skeleton = testing::Humanoid();
  const RuntimeSkeleton s = RuntimeSkeletonBuilder::Build(skeleton).value();
  std::vector<glm::mat4> out(static_cast<size_t>(s.JointCount()));
  ASSERT_TRUE((LocalToModelJob{&s, s.RestPose(), nullptr, out}.Run()));
  const std::vector<glm::mat4> expected = skeleton.Forward(skeleton.DefaultPose());
  for (size_t j = 0; j < out.size(); ++j) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_LE(glm::length(out[j][c] - expected[j][c]), 1e-6f) << "joint " << j;
    }
  }
}

// FK of a foot chain alone gives the same matrices as full FK on the chain
// and leaves every other joint's entry untouched.
TEST(LocalToModelJobTest, PartialFkEqualsFullFkOnTheJointsRead) {
  const Skeleton skeleton = testing::Humanoid();
  const RuntimeSkeleton s = RuntimeSkeletonBuilder::Build(skeleton).value();
  Clip clip;
  clip.name = "kick";
  clip.character = "humanoid";
  clip.GetOrAddChannel("r_thigh.rx").curve = Curve({MakeKey(0, 0), MakeKey(1, -1.2f)});
  clip.GetOrAddChannel("r_knee.rx").curve = Curve({MakeKey(0, 0), MakeKey(1, 0.8f)});
  clip.GetOrAddChannel("spine.ry").curve = Curve({MakeKey(0, 0), MakeKey(1, 0.3f)});
  const Expected<RuntimeClip> built = RuntimeClipBuilder::Build(clip, skeleton);
  ASSERT_TRUE(built.ok()) << built.message();
  const RuntimeClip& rc = *built;
  std::vector<SoaTransform> locals(static_cast<size_t>(s.GroupCount()));
  ASSERT_TRUE((SamplingJob{&rc, nullptr, 0.6f, locals}.Run()));
  std::vector<glm::mat4> full(static_cast<size_t>(s.JointCount()));
  ASSERT_TRUE((LocalToModelJob{&s, locals, nullptr, full}.Run()));

  const int toe = skeleton.FindJoint("r_toe_tip");
  ASSERT_GE(toe, 0);
  const std::vector<int> read = {toe};
  const JointSubset subset = JointSubset::Of(s, read).value();
  const glm::mat4 untouched(7.0f);
  std::vector<glm::mat4> partial(full.size(), untouched);
  ASSERT_TRUE((LocalToModelJob{&s, locals, &subset, partial}.Run()));
  int computed = 0;
  for (int j = 0; j < s.JointCount(); ++j) {
    if (subset.Contains(j)) {
      ++computed;
      EXPECT_EQ(partial[static_cast<size_t>(j)], full[static_cast<size_t>(j)]) << "joint " << j;
    } else {
      EXPECT_EQ(partial[static_cast<size_t>(j)], untouched) << "joint " << j;
    }
  }
  EXPECT_LT(computed, s.JointCount() / 2);
  EXPECT_GE(computed, 4);  // hips, r_thigh, r_knee, r_ankle ... r_toe_tip
}

// Seven poses in one job (four through the frame lanes, three one at a
// time) give every matrix the one-pose job gives, bit for bit up to the
// sign of a zero (EXPECT_EQ compares -0 and 0 equal), with and without a
// subset; a short buffer for that many frames is refused.
TEST(LocalToModelJobTest, ManyFramesInOneJobEqualOneFrameAtATime) {
  const Skeleton skeleton = testing::Humanoid();
  const RuntimeSkeleton s = RuntimeSkeletonBuilder::Build(skeleton).value();
  const DofPoseConverter converter(skeleton);
  constexpr int kFrames = 7;
  const size_t groups = static_cast<size_t>(s.GroupCount());
  const size_t joints = static_cast<size_t>(s.JointCount());
  std::vector<SoaTransform> locals(kFrames * groups);
  Rng rng(11);
  std::vector<float> q(static_cast<size_t>(skeleton.DofCount()));
  for (int f = 0; f < kFrames; ++f) {
    for (float& v : q) v = static_cast<float>(rng.Uniform(-2.0, 2.0));
    std::copy(s.RestPose().begin(), s.RestPose().end(), locals.begin() + f * groups);
    for (int j = 0; j < s.JointCount(); ++j) {
      converter.ConvertJoint(j, q.data(), locals.data() + f * groups);
    }
  }
  const std::vector<int> read = {skeleton.FindJoint("r_toe_tip"), skeleton.FindJoint("l_hand_tip")};
  ASSERT_GE(read[0], 0);
  ASSERT_GE(read[1], 0);
  const JointSubset subset = JointSubset::Of(s, read).value();
  for (const JointSubset* which : {static_cast<const JointSubset*>(nullptr), &subset}) {
    SCOPED_TRACE(which != nullptr ? "a subset" : "every joint");
    const glm::mat4 untouched(7.0f);
    std::vector<glm::mat4> together(kFrames * joints, untouched);
    ASSERT_TRUE((LocalToModelJob{&s, locals, which, together, kFrames}.Run()));
    EXPECT_FALSE(
        (LocalToModelJob{&s, locals, which, std::span(together).first(together.size() - 1), kFrames}
             .Validate()));
    EXPECT_FALSE((LocalToModelJob{&s, locals, which, together, 0}.Validate()));
    for (int f = 0; f < kFrames; ++f) {
      std::vector<glm::mat4> alone(joints, untouched);
      ASSERT_TRUE(
          (LocalToModelJob{&s, std::span(locals).subspan(f * groups, groups), which, alone}.Run()));
      for (size_t j = 0; j < joints; ++j) {
        ASSERT_EQ(together[f * joints + j], alone[j]) << "frame " << f << " joint " << j;
      }
    }
  }
}

}  // namespace
}  // namespace kinevo::core
