#include "core/runtime/sampling_job.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/runtime/dof_pose.h"
#include "core/runtime/local_to_model_job.h"
#include "support/runtime_motions.h"
#include "support/test_humanoid.h"

namespace kinevo::core {
namespace {

Clip Swing() {
  Clip clip;
  clip.name = "swing";
  clip.character = "humanoid";
  clip.duration = 1.0f;
  clip.frame_rate = 10.0f;
  clip.GetOrAddChannel("l_shoulder.rz").curve = Curve({MakeKey(0, 0), MakeKey(1, 1.5f)});
  clip.GetOrAddChannel("hips.tx").curve =
      Curve({MakeKey(0, 0, Interpolation::kLinear), MakeKey(1, 1.0f, Interpolation::kLinear)});
  return clip;
}

TEST(SamplingJobTest, ValidateRefusesMissingClipAndShortOutput) {
  const Skeleton skeleton = testing::Humanoid();
  const RuntimeClip clip = RuntimeClipBuilder::Build(Swing(), skeleton).value();
  std::vector<SoaTransform> out(static_cast<size_t>(clip.GroupCount()));
  EXPECT_FALSE((SamplingJob{nullptr, nullptr, 0.0f, out}.Validate()));
  EXPECT_FALSE((SamplingJob{&clip, nullptr, 0.0f, std::span(out).first(1)}.Run()));
  EXPECT_FALSE((SamplingJob{&clip, nullptr, std::nanf(""), out}.Validate()));
  EXPECT_TRUE((SamplingJob{&clip, nullptr, 0.0f, out}.Validate()));
}

TEST(SamplingJobTest, AQuantizedClipNeedsAContext) {
  const Skeleton skeleton = testing::Humanoid();
  const RuntimeClip clip = RuntimeClipBuilder::Build(Swing(), skeleton, {.quantize = true}).value();
  std::vector<SoaTransform> out(static_cast<size_t>(clip.GroupCount()));
  EXPECT_FALSE((SamplingJob{&clip, nullptr, 0.0f, out}.Validate()));
  SamplingContext context;
  EXPECT_TRUE((SamplingJob{&clip, &context, 0.0f, out}.Run()));
}

TEST(SamplingJobTest, InterpolatesBetweenKeysAndClampsTime) {
  const Skeleton skeleton = testing::Humanoid();
  const RuntimeClip clip = RuntimeClipBuilder::Build(Swing(), skeleton).value();
  std::vector<SoaTransform> out(static_cast<size_t>(clip.GroupCount()));
  // hips.tx is linear, so its lerp between keys is exact.
  ASSERT_TRUE((SamplingJob{&clip, nullptr, 0.25f, out}.Run()));
  EXPECT_NEAR(out[0].tx[0], 0.25f, 1e-6f);
  ASSERT_TRUE((SamplingJob{&clip, nullptr, 7.0f, out}.Run()));
  EXPECT_NEAR(out[0].tx[0], 1.0f, 1e-6f);
  ASSERT_TRUE((SamplingJob{&clip, nullptr, -1.0f, out}.Run()));
  EXPECT_NEAR(out[0].tx[0], 0.0f, 1e-6f);
}

TEST(SamplingJobTest, PlayingForwardDecodesEachQuantizedKeyOnce) {
  const Skeleton skeleton = testing::Humanoid();
  const RuntimeClip clip = RuntimeClipBuilder::Build(Swing(), skeleton, {.quantize = true}).value();
  std::vector<SoaTransform> out(static_cast<size_t>(clip.GroupCount()));
  SamplingContext context;
  // 60 Hz display over a 10 fps clip: 61 samples touch the 11 keys.
  for (int i = 0; i <= 60; ++i) {
    ASSERT_TRUE((SamplingJob{&clip, &context, static_cast<float>(i) / 60.0f, out}.Run()));
  }
  EXPECT_EQ(context.decoded_frames(), clip.FrameCount());
}

// The proof of issue 14: on every bundled clip and capture, sampling the
// runtime clip at each frame and running LocalToModelJob equals baking the
// editable clip and running Skeleton::Forward, within 1e-5 rad / 1e-5 m;
// with a key per frame and with adaptive keys (frames keep their keys).
TEST(SamplingJobTest, FastPathEqualsEditablePathOnEveryBundledClipAndCapture) {
  const std::vector<testing::RuntimeTestMotion> motions = testing::LoadRuntimeTestMotions();
  ASSERT_GE(motions.size(), 8u);
  int cmu = 0;
  for (const testing::RuntimeTestMotion& m : motions) {
    SCOPED_TRACE(m.source + " clip '" + m.clip.name + "'");
    if (m.source.find("/cmu/") != std::string::npos) ++cmu;
    const RuntimeSkeleton rs = RuntimeSkeletonBuilder::Build(m.skeleton).value();
    for (const float adaptive : {0.0f, 1e-3f}) {
      SCOPED_TRACE(adaptive > 0.0f ? "adaptive keys" : "a key per frame");
      const Expected<RuntimeClip> rc =
          RuntimeClipBuilder::Build(m.clip, m.skeleton, {.max_error_between_keys = adaptive});
      ASSERT_TRUE(rc.ok()) << rc.message();
      const BakedClip baked = Bake(m.clip, m.skeleton).value();
      ASSERT_EQ(rc->FrameCount(), baked.frame_count());
      std::vector<SoaTransform> locals(static_cast<size_t>(rs.GroupCount()));
      std::vector<glm::mat4> fast(static_cast<size_t>(rs.JointCount()));
      std::vector<glm::mat4> slow(fast.size());
      std::vector<glm::mat4> from_dofs(fast.size());
      SamplingContext context;
      // The DOF-pose consumers' path (MoGen, the viewport): the baked pose
      // through DofPoseFk.
      DofPoseFk dof_fk = DofPoseFk::Build(m.skeleton).value();
      for (int f = 0; f < baked.frame_count(); ++f) {
        ASSERT_TRUE((SamplingJob{&*rc, &context, rc->FrameTime(f), locals}.Run()));
        ASSERT_TRUE((LocalToModelJob{&rs, locals, nullptr, fast}.Run()));
        m.skeleton.Forward(baked.Pose(f), slow);
        ASSERT_TRUE(dof_fk.Run(baked.Pose(f), from_dofs));
        for (size_t j = 0; j < fast.size(); ++j) {
          for (int c = 0; c < 3; ++c) {
            ASSERT_LE(glm::length(glm::vec3(fast[j][c] - slow[j][c])), 1e-5f)
                << "frame " << f << " joint " << j << " axis " << c;
            ASSERT_LE(glm::length(glm::vec3(from_dofs[j][c] - slow[j][c])), 1e-5f)
                << "DofPoseFk frame " << f << " joint " << j << " axis " << c;
          }
          ASSERT_LE(glm::length(glm::vec3(fast[j][3] - slow[j][3])), 1e-5f)
              << "frame " << f << " joint " << j << " position";
          ASSERT_LE(glm::length(glm::vec3(from_dofs[j][3] - slow[j][3])), 1e-5f)
              << "DofPoseFk frame " << f << " joint " << j << " position";
        }
      }
    }
  }
  EXPECT_EQ(cmu, 3);
}

}  // namespace
}  // namespace kinevo::core
