// Baking a modifier stack to keys, and cycles-with-offset on a captured walk.
#include "core/clip/modifier_bake.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/io/bvh/bvh_import.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core {
namespace {

Channel NoisyRamp() {
  Channel ch;
  ch.target = "x";
  ch.curve = Curve({MakeKey(0.0f, 0.0f), MakeKey(0.5f, 1.0f), MakeKey(1.0f, 0.25f)});
  ch.modifiers = {{NoiseModifier{0.2f, 0.1f, 0.0f, 3}},
                  {CyclesModifier{}},
                  {EnvelopeModifier{0.0f, {{0.0f, 1.0f}, {2.0f, 0.5f}}}},
                  {SteppedModifier{2.0f, 0.0f}},
                  {GeneratorModifier{{0.0f, 0.1f}, true}}};
  return ch;
}

TEST(BakeModifiers, MatchesTheStackAtEveryFrameWithinTheTolerance) {
  const Channel ch = NoisyRamp();
  const float rate = 24.0f, duration = 2.0f;
  const Curve baked = BakeModifiers(ch, rate, duration, 1e-4f);
  for (int f = 0; f <= 48; ++f) {
    const float t = f / rate;
    EXPECT_NEAR(baked.Evaluate(t), EvaluateChannel(ch, rate, t), 1e-4f) << "frame " << f;
  }
  EXPECT_EQ(baked.extrapolation(), Extrapolation::kConstant);
  EXPECT_LE(baked.KeyCount(), 49);
}

// Bake (the BakedClip FK, the GA and export read) samples a modified channel
// through the batch: every frame within 1e-6 of the stateless evaluation.
TEST(BakeClip, ModifiedChannelsMatchEvaluateChannelAtEveryFrame) {
  SkeletonBuilder builder;
  builder.AddJoint("hips", -1, {0.0f, 0.9f, 0.0f}, glm::quat(1.0f, 0.0f, 0.0f, 0.0f),
                   RotationOrder::kXYZ,
                   {{DofKind::kTranslateX, -10, 10, 0.0f}, {DofKind::kTranslateY, -10, 10, 0.9f}});
  const Skeleton skeleton = builder.Build().value();
  Clip clip;
  clip.duration = 3.0f;
  clip.frame_rate = 24.0f;
  Channel ch = NoisyRamp();
  ch.target = skeleton.dof(0).name;
  clip.channels.push_back(ch);
  auto baked = Bake(clip, skeleton);
  ASSERT_TRUE(baked.ok()) << baked.status().message();
  ASSERT_EQ(baked->frame_count(), 73);
  for (int f = 0; f < 73; ++f) {
    EXPECT_NEAR(baked->at(f, 0), EvaluateChannel(ch, 24.0f, f / 24.0f), 1e-6) << "frame " << f;
    EXPECT_EQ(baked->at(f, 1), 0.9f);  // unanimated: the default
  }
}

TEST(BakeModifiers, ALinearStretchKeepsOnlyItsEnds) {
  Channel ch;
  ch.curve = Curve({MakeKey(0.0f, 0.0f, Interpolation::kLinear)});
  ch.modifiers = {{GeneratorModifier{{1.0f, 2.0f}, true}}};  // 1 + 2 t + 0
  const Curve baked = BakeModifiers(ch, 30.0f, 1.0f);
  ASSERT_EQ(baked.KeyCount(), 2);
  EXPECT_FLOAT_EQ(baked.key(0).value, 1.0f);
  EXPECT_FLOAT_EQ(baked.key(1).value, 3.0f);
  EXPECT_FLOAT_EQ(baked.key(1).time, 1.0f);
}

TEST(WithModifiersBaked, BakesOnlyModifiedChannelsAndClearsTheirStacks) {
  Clip clip;
  clip.duration = 1.0f;
  Channel plain;
  plain.target = "a";
  plain.curve = Curve({MakeKey(0.0f, 1.0f), MakeKey(1.0f, 2.0f)});
  clip.channels = {plain, NoisyRamp()};
  EXPECT_TRUE(HasModifiers(clip));
  const Clip baked = WithModifiersBaked(clip);
  EXPECT_FALSE(HasModifiers(baked));
  EXPECT_EQ(baked.channels[0], plain);
  EXPECT_NEAR(baked.channels[1].curve.Evaluate(0.5f),
              EvaluateChannel(clip.channels[1], 30.0f, 0.5f), 1e-4f);
}

// The CMU walk (subject 2, trial 1) travels along its root's z. Cycling it
// with an offset continues the root from where the capture ends: the first
// frame after the end is the last value plus the first frame's step, so the
// root moves on by one ordinary frame step, not a jump back to the start.
TEST(CyclesModifier, RepeatWithOffsetContinuesTheCmuWalksRootWithoutAJump) {
  Expected<ImportResult> r =
      ImportBvh(std::string(KINEVO_TEST_DATA_DIR) + "/bvh/cmu/cmu_02_01_walk.bvh");
  ASSERT_TRUE(r.ok()) << r.message();
  const Clip& clip = r->clips[0];
  const int c = clip.FindChannel("Hips.tz");
  ASSERT_GE(c, 0);
  Channel ch = clip.channels[c];
  const float t0 = ch.curve.StartTime(), t1 = ch.curve.EndTime();
  const float v0 = ch.curve.Evaluate(t0), v1 = ch.curve.Evaluate(t1);
  ASSERT_GT(std::fabs(v1 - v0), 0.5f);  // it walks somewhere
  const float dt = 1.0f / clip.frame_rate;
  double max_step = 0.0;
  for (float t = t0; t + dt <= t1; t += dt) {
    max_step =
        std::max<double>(max_step, std::fabs(ch.curve.Evaluate(t + dt) - ch.curve.Evaluate(t)));
  }

  ch.modifiers = {{CyclesModifier{CycleMode::kRepeatOffset, CycleMode::kRepeatOffset}}};
  const float after = EvaluateChannel(ch, clip.frame_rate, t1 + dt);
  EXPECT_NEAR(after, v1 + (ch.curve.Evaluate(t0 + dt) - v0), 1e-4f);
  EXPECT_LE(std::fabs(after - v1), 2.0 * max_step);
  // Two cycles on: twice the travel.
  EXPECT_NEAR(EvaluateChannel(ch, clip.frame_rate, t1 + (t1 - t0)), v0 + 2.0f * (v1 - v0), 1e-3f);

  // Plain repeat jumps back to the start: the jump is the whole travel.
  ch.modifiers = {{CyclesModifier{CycleMode::kRepeat, CycleMode::kRepeat}}};
  EXPECT_GT(std::fabs(EvaluateChannel(ch, clip.frame_rate, t1 + dt) - v1),
            0.9 * std::fabs(v1 - v0));
}

}  // namespace
}  // namespace kinevo::core
