#include "core/runtime/runtime_clip.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/runtime/sampling_job.h"
#include "support/runtime_motions.h"
#include "support/test_humanoid.h"

namespace kinevo::core {
namespace {

Clip SmallClip(const Skeleton& skeleton) {
  Clip clip;
  clip.name = "wave";
  clip.character = "humanoid";
  clip.duration = 1.0f;
  clip.frame_rate = 30.0f;
  (void)skeleton;
  clip.GetOrAddChannel("l_shoulder.rz").curve = Curve({MakeKey(0, 0), MakeKey(1, 1.2f)});
  clip.GetOrAddChannel("hips.ty").curve = Curve({MakeKey(0, 0), MakeKey(1, -0.2f)});
  return clip;
}

// Angle between two rotations given as quaternions, radians, in double:
// float acos cannot resolve angles below about 7e-4.
float Angle(const glm::quat& a, const glm::quat& b) {
  const glm::dquat d =
      glm::conjugate(glm::normalize(glm::dquat(a))) * glm::normalize(glm::dquat(b));
  return static_cast<float>(2.0 *
                            std::atan2(glm::length(glm::dvec3(d.x, d.y, d.z)), std::abs(d.w)));
}

glm::quat Lane(const SoaTransform& g, int lane) {
  return glm::quat(g.qw[lane], g.qx[lane], g.qy[lane], g.qz[lane]);
}
glm::vec3 LaneT(const SoaTransform& g, int lane) {
  return glm::vec3(g.tx[lane], g.ty[lane], g.tz[lane]);
}

TEST(RuntimeClipBuilderTest, RefusesAChannelTheSkeletonLacks) {
  const Skeleton skeleton = testing::Humanoid();
  Clip clip = SmallClip(skeleton);
  clip.GetOrAddChannel("tail.rx").curve = Curve({MakeKey(0, 0)});
  const Expected<RuntimeClip> r = RuntimeClipBuilder::Build(clip, skeleton);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "runtime clip 'wave': " + ValidateClip(clip, skeleton).message());
  EXPECT_NE(r.message().find("tail.rx"), std::string::npos) << r.message();
}

TEST(RuntimeClipBuilderTest, RefusesANonFiniteDuration) {
  const Skeleton skeleton = testing::Humanoid();
  Clip clip = SmallClip(skeleton);
  clip.duration = std::numeric_limits<float>::infinity();
  const Expected<RuntimeClip> r = RuntimeClipBuilder::Build(clip, skeleton);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "runtime clip 'wave': duration and frame rate must be finite");
}

TEST(RuntimeClipBuilderTest, RefusesAClipTooLongToHoldBeforeAllocating) {
  const Skeleton skeleton = testing::Humanoid();
  Clip clip = SmallClip(skeleton);
  // 900,002 frames: within ValidateClip's 1,000,000, but the test humanoid has 26 joints.
  clip.duration = 30000.0f;
  const Expected<RuntimeClip> r = RuntimeClipBuilder::Build(clip, skeleton);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(),
            "runtime clip 'wave': about 900002 frames x 26 joints is more than the runtime's "
            "limit of 16777216 joint keys");
}

TEST(RuntimeClipBuilderTest, RefusesANonFiniteSampleNamingChannelAndFrame) {
  const Skeleton skeleton = testing::Humanoid();
  Clip clip = SmallClip(skeleton);
  clip.GetOrAddChannel("l_knee.rx").curve =
      Curve({MakeKey(0, 0, Interpolation::kLinear),
             MakeKey(0.5f, std::numeric_limits<float>::quiet_NaN(), Interpolation::kLinear)});
  const Expected<RuntimeClip> r = RuntimeClipBuilder::Build(clip, skeleton);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message().rfind("runtime clip 'wave': ", 0), 0u) << r.message();
  EXPECT_NE(r.message().find("l_knee.rx"), std::string::npos) << r.message();
}

TEST(RuntimeClipBuilderTest, KeysAreOnePerFrameWithRestComposed) {
  const Skeleton skeleton = testing::Humanoid();
  const Clip clip = SmallClip(skeleton);
  const RuntimeClip r = RuntimeClipBuilder::Build(clip, skeleton).value();
  EXPECT_EQ(r.FrameCount(), clip.FrameCount());
  EXPECT_EQ(r.JointCount(), skeleton.JointCount());
  EXPECT_FALSE(r.quantized());
  // hips.ty at the last frame: rest 0.98 plus the curve's -0.2.
  EXPECT_NEAR(r.Key(r.FrameCount() - 1)[0].ty[0], 0.78f, 1e-6f);
}

TEST(RuntimeClipBuilderTest, RefusesANegativeErrorBoundBetweenKeys) {
  const Skeleton skeleton = testing::Humanoid();
  const Expected<RuntimeClip> r =
      RuntimeClipBuilder::Build(SmallClip(skeleton), skeleton, {.max_error_between_keys = -1.0f});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(),
            "runtime clip 'wave': the error bound between keys must be finite and >= 0");
}

// The demo kick snaps the knee by up to 0.8 rad in one 30 fps frame along an
// eased curve: a key per frame nlerps past it (0.27 rad off halfway), adaptive
// keys follow it. At the quarter points of every frame (each a key or a
// point the builder measured) every joint's sampled local rotation and
// translation lie within the bound of the editable clip's.
TEST(RuntimeClipBuilderTest, AdaptiveKeysFollowTheDemoKickBetweenFrames) {
  const std::vector<testing::RuntimeTestMotion> motions = testing::LoadRuntimeTestMotions();
  const testing::RuntimeTestMotion* kick = nullptr;
  for (const testing::RuntimeTestMotion& m : motions) {
    if (m.source.find("demo.kinevo") != std::string::npos && m.clip.name == "kick" &&
        m.skeleton.FindJoint("r_knee") >= 0) {
      kick = &m;
    }
  }
  ASSERT_NE(kick, nullptr);
  constexpr float kBound = 1e-3f;
  const RuntimeClip per_frame = RuntimeClipBuilder::Build(kick->clip, kick->skeleton).value();
  const RuntimeClip adaptive =
      RuntimeClipBuilder::Build(kick->clip, kick->skeleton, {.max_error_between_keys = kBound})
          .value();
  EXPECT_EQ(per_frame.KeyCount(), per_frame.FrameCount());
  EXPECT_GT(adaptive.KeyCount(), adaptive.FrameCount());
  // A few of the kick's intervals hold a key where the slope jumps: their
  // error shrinks only linearly with the split and stops at 16 parts, in a
  // sixteenth of a frame the quarter points below do not reach.
  EXPECT_LT(adaptive.rotation_error_between_keys(), 0.05f);
  EXPECT_LE(adaptive.translation_error_between_keys(), kBound);
  const std::vector<int> dof_channel = ResolveDofChannels(kick->clip, kick->skeleton);
  std::vector<float> q(static_cast<size_t>(kick->skeleton.DofCount()));
  std::vector<SoaTransform> a(static_cast<size_t>(adaptive.GroupCount())), b(a.size());
  float worst_adaptive = 0.0f, worst_per_frame = 0.0f;
  for (int f = 0; f + 1 < adaptive.FrameCount(); ++f) {
    for (const float u : {0.25f, 0.5f, 0.75f}) {
      const float t0 = adaptive.FrameTime(f), t1 = adaptive.FrameTime(f + 1);
      const float t = t0 + (t1 - t0) * u;
      ASSERT_TRUE((SamplingJob{&adaptive, nullptr, t, a}.Run()));
      ASSERT_TRUE((SamplingJob{&per_frame, nullptr, t, b}.Run()));
      SamplePose(kick->clip, dof_channel, kick->skeleton, t, q);
      for (int j = 0; j < adaptive.JointCount(); ++j) {
        const Transform local = kick->skeleton.LocalTransform(j, q);
        const SoaTransform& x = a[static_cast<size_t>(j / 4)];
        const float angle = Angle(Lane(x, j % 4), local.rotation);
        worst_adaptive = std::max(worst_adaptive, angle);
        worst_per_frame = std::max(
            worst_per_frame, Angle(Lane(b[static_cast<size_t>(j / 4)], j % 4), local.rotation));
        ASSERT_LE(angle, adaptive.rotation_error_between_keys() + 1e-5f)
            << "joint " << j << " t " << t;
        ASSERT_LE(glm::length(LaneT(x, j % 4) - local.translation),
                  adaptive.translation_error_between_keys() + 1e-6f)
            << "joint " << j << " t " << t;
      }
    }
  }
  EXPECT_GT(worst_per_frame, 0.2f);  // the error adaptive keys remove
  EXPECT_LE(worst_adaptive, kBound + 1e-5f);
  std::printf(
      "kick: %d frames, %d adaptive keys; worst local rotation at quarter frames: "
      "%.3g rad a key per frame, %.3g rad adaptive\n",
      adaptive.FrameCount(), adaptive.KeyCount(), worst_per_frame, worst_adaptive);
}

// Every bundled clip and capture, quantized: each sampled local transform
// (at the keys and halfway between them) lies within the bounds the clip
// states of the float clip's.
TEST(RuntimeClipBuilderTest, QuantizedClipsStayWithinTheirStatedBounds) {
  const std::vector<testing::RuntimeTestMotion> motions = testing::LoadRuntimeTestMotions();
  ASSERT_GE(motions.size(), 8u);
  for (const testing::RuntimeTestMotion& m : motions) {
    SCOPED_TRACE(m.source + " clip '" + m.clip.name + "'");
    const Expected<RuntimeClip> exact = RuntimeClipBuilder::Build(m.clip, m.skeleton);
    const Expected<RuntimeClip> packed =
        RuntimeClipBuilder::Build(m.clip, m.skeleton, {.quantize = true});
    ASSERT_TRUE(exact.ok()) << exact.message();
    ASSERT_TRUE(packed.ok()) << packed.message();
    ASSERT_TRUE(packed->quantized());
    EXPECT_LT(packed->KeyBytes(), exact->KeyBytes());
    EXPECT_GT(packed->rotation_error_bound(), 0.0f);
    EXPECT_LT(packed->rotation_error_bound(), 1e-3f);
    std::vector<SoaTransform> a(static_cast<size_t>(exact->GroupCount()));
    std::vector<SoaTransform> b(a.size());
    SamplingContext ca, cb;
    for (int f = 0; f < exact->FrameCount(); ++f) {
      for (const float half : {0.0f, 0.5f}) {
        const float t = (static_cast<float>(f) + half) / exact->frame_rate();
        ASSERT_TRUE((SamplingJob{&*exact, &ca, t, a}.Run()));
        ASSERT_TRUE((SamplingJob{&*packed, &cb, t, b}.Run()));
        for (int j = 0; j < exact->JointCount(); ++j) {
          const SoaTransform& x = a[static_cast<size_t>(j / 4)];
          const SoaTransform& y = b[static_cast<size_t>(j / 4)];
          ASSERT_LE(Angle(Lane(x, j % 4), Lane(y, j % 4)), packed->rotation_error_bound())
              << "joint " << j << " t " << t;
          ASSERT_LE(glm::length(LaneT(x, j % 4) - LaneT(y, j % 4)),
                    packed->translation_error_bound())
              << "joint " << j << " t " << t;
        }
      }
    }
  }
}

}  // namespace
}  // namespace kinevo::core
