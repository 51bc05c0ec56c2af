// The thesis's measures: D of every easing family against its closed form,
// Repetition of known signals, Control counts, and the clip summary.
#include "core/clip/metrics.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "core/crowd/boids.h"
#include "core/skeleton/ik.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core {
namespace {

constexpr double kPi = std::numbers::pi;

Channel Eased(Easing e, float a = 0.0f, float b = 1.0f, float t1 = 1.0f) {
  Channel ch;
  ch.target = "x";
  ch.curve = Curve({MakeEasedKey(0.0f, a, e), MakeKey(t1, b, Interpolation::kLinear)});
  return ch;
}

double D(Easing e) {
  return ChannelDeviation(Eased(e), 30.0f, 1.0f);
}

TEST(Deviation, EasingFamiliesMatchTheirClosedForms) {
  using F = EasingFamily;
  using M = EasingMode;
  // D = integral_0^1 |s - e(s)| ds, worked by hand for each form.
  EXPECT_NEAR(D({F::kLinear, M::kIn}), 0.0, 1e-6);
  EXPECT_NEAR(D({F::kQuad, M::kIn}), 1.0 / 6.0, 1e-5);      // 1/2 - 1/3
  EXPECT_NEAR(D({F::kQuad, M::kOut}), 1.0 / 6.0, 1e-5);     // out mirrors in
  EXPECT_NEAR(D({F::kQuad, M::kInOut}), 1.0 / 12.0, 1e-5);  // 2 (1/8 - 1/12)
  EXPECT_NEAR(D({F::kCubic, M::kIn}), 1.0 / 4.0, 1e-5);     // 1/2 - 1/4
  EXPECT_NEAR(D({F::kCubic, M::kInOut}), 1.0 / 8.0, 1e-5);  // 2 (1/8 - 1/16)
  EXPECT_NEAR(D({F::kQuart, M::kIn}), 3.0 / 10.0, 1e-5);    // 1/2 - 1/5
  EXPECT_NEAR(D({F::kQuint, M::kIn}), 1.0 / 3.0, 1e-5);     // 1/2 - 1/6
  EXPECT_NEAR(D({F::kSine, M::kIn}), 2.0 / kPi - 0.5, 1e-5);
  EXPECT_NEAR(D({F::kSine, M::kInOut}), 1.0 / kPi - 0.25, 1e-5);
  EXPECT_NEAR(D({F::kCirc, M::kIn}), kPi / 4.0 - 0.5, 1e-4);  // sqrt's slope at 1
  // expo.in: 2^(10 s - 10) stays below s except on s < ~0.001 (area ~5e-7).
  EXPECT_NEAR(D({F::kExpo, M::kIn}), 0.5 - (1.0 - std::exp2(-10.0)) / (10.0 * std::log(2.0)), 1e-5);
}

TEST(Deviation, EveryEasingAgreesWithTheAdaptiveIntegral) {
  for (int i = 0; i < kEasingCount; ++i) {
    const Easing e = EasingAt(i);
    EXPECT_NEAR(D(e), EasingDeviation(e), 2e-4) << EasingName(e);
  }
}

TEST(Deviation, IsScaledByTheSegmentsRiseAndDuration) {
  const Easing quad{EasingFamily::kQuad, EasingMode::kIn};
  EXPECT_NEAR(ChannelDeviation(Eased(quad, 2.0f, -3.0f, 4.0f), 30.0f, 4.0f), 1.0 / 6.0, 1e-5);
}

TEST(Deviation, NoiseOnALinearRampIsItsMeanAbsoluteValue) {
  Channel ch = Eased({EasingFamily::kLinear, EasingMode::kIn});
  ch.modifiers = {{NoiseModifier{0.1f, 0.05f, 0.0f, 9}}};
  double mean = 0.0;
  for (int i = 0; i < 256; ++i) mean += std::fabs(0.1 * ValueNoise(9, (i + 0.5) / 256.0 / 0.05));
  EXPECT_NEAR(ChannelDeviation(ch, 30.0f, 1.0f), mean / 256.0, 1e-6);
  EXPECT_GT(mean / 256.0, 0.01);
}

// Modifiers on the linear ramp 0 -> 1 over 1 s, against their closed forms.
TEST(Deviation, ModifiersOnARampMatchTheirClosedForms) {
  const auto on_ramp = [](Modifier m) {
    Channel ch = Eased({EasingFamily::kLinear, EasingMode::kIn});
    ch.modifiers = {std::move(m)};
    return ChannelDeviation(ch, 30.0f, 1.0f);
  };
  // Generator + 0.2 t^2: integral of 0.2 t^2 = 1/15.
  EXPECT_NEAR(on_ramp({GeneratorModifier{{0.0f, 0.0f, 0.2f}, true}}), 1.0 / 15.0, 1e-5);
  // Envelope 1 -> 0.5 around 0: t (1 - t / 2), off by t^2 / 2: 1/6.
  EXPECT_NEAR(on_ramp({EnvelopeModifier{0.0f, {{0.0f, 1.0f}, {1.0f, 0.5f}}}}), 1.0 / 6.0, 1e-5);
  // Stepped by h seconds: a sawtooth from 0 to h, mean h / 2 (h = 2 / 30).
  EXPECT_NEAR(on_ramp({SteppedModifier{2.0f, 0.0f}}), 1.0 / 30.0, 5e-4);
  // h = 4 / 30: 7 whole steps, then half a step cut by the clip's end at 1 s:
  // (7 h^2 / 2 + (h / 2)^2 / 2) / 1 s.
  const double h = 4.0 / 30.0;
  EXPECT_NEAR(on_ramp({SteppedModifier{4.0f, 0.0f}}), 7.0 * h * h / 2.0 + h * h / 8.0, 5e-4);
}

TEST(Repetition, ASineRepeatsAtItsPeriod) {
  // A wave of auto-clamped bezier keys at the extremes of a 0.5 s cycle,
  // over 4 s.
  std::vector<Key> keys;
  for (int i = 0; i <= 16; ++i) keys.push_back(MakeKey(i * 0.25f, i % 2 == 0 ? 1.0f : -1.0f));
  Channel wave;
  wave.curve = Curve(keys);
  const Repetition r = ChannelRepetition(wave, 30.0f, 4.0f);
  EXPECT_NEAR(r.period, 0.5, 1.0 / 30.0);
  EXPECT_GT(r.strength, 0.95);
}

// A wave 0.6 s long in a 1 s clip: one period and two thirds of the next,
// too few for lags up to half the clip, found by the partial-period search.
// A single rise in the same clip still repeats at no period.
TEST(Repetition, OnePeriodAndAPartialOneGiveThePeriod) {
  std::vector<Key> keys;
  for (int i = 0; i <= 4; ++i) keys.push_back(MakeKey(i * 0.3f, i % 2 == 0 ? 1.0f : -1.0f));
  Channel wave;
  wave.curve = Curve(keys);
  const Repetition r = ChannelRepetition(wave, 30.0f, 1.0f);
  EXPECT_NEAR(r.period, 0.6, 1.0 / 30.0);
  EXPECT_GT(r.strength, 0.8);
  Channel rise;
  rise.curve = Curve({MakeKey(0.0f, 0.0f), MakeKey(1.0f, 1.0f)});
  const Repetition none = ChannelRepetition(rise, 30.0f, 1.0f);
  EXPECT_EQ(none.period, 0.0);
  EXPECT_EQ(none.strength, 0.0);
}

TEST(Repetition, AConstantRepeatsTrivially) {
  Channel ch;
  ch.curve = Curve({MakeKey(0.0f, 3.0f)});
  const Repetition r = ChannelRepetition(ch, 30.0f, 2.0f);
  EXPECT_EQ(r.period, 0.0);
  EXPECT_EQ(r.strength, 1.0);
}

TEST(Repetition, NoiseRepeatsWeakly) {
  Channel ch;
  ch.curve = Curve({MakeKey(0.0f, 0.0f)});
  ch.modifiers = {{NoiseModifier{1.0f, 0.05f, 0.0f, 4}}};
  EXPECT_LT(ChannelRepetition(ch, 30.0f, 10.0f).strength, 0.5);
}

TEST(Control, CountsKeysEasingsHandlesAndModifierParameters) {
  Channel ch = Eased({EasingFamily::kQuad, EasingMode::kIn});
  EXPECT_EQ(ChannelControl(ch), 2 + 1 + 2);  // eased key, linear key
  Key free = MakeKey(2.0f, 0.0f);
  free.left_type = HandleType::kFree;
  ch.curve.InsertKey(free);  // auto-clamped right handle: computed
  EXPECT_EQ(ChannelControl(ch), 5 + 2 + 2);
  ch.modifiers = {{NoiseModifier{}}, {GeneratorModifier{{1.0f, 2.0f, 3.0f}, true}}};
  EXPECT_EQ(ChannelControl(ch), 9 + 4 + 4);
  ch.modifiers[0].muted = true;
  EXPECT_EQ(ChannelControl(ch), 9 + 4);
}

TEST(MeasureClip, RefusesABadClipWithItsName) {
  Clip clip;
  clip.name = "walk";
  clip.duration = 0.0f;
  const Expected<ClipMetrics> m = MeasureClip(clip);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.message(), "clip 'walk': duration and frame rate must be > 0");
}

TEST(MeasureClip, SummarisesTheAnimatedChannels) {
  Clip clip;
  clip.name = "c";
  clip.feel = 4;
  clip.channels = {Eased({EasingFamily::kQuad, EasingMode::kIn}),
                   Eased({EasingFamily::kLinear, EasingMode::kIn}), Channel{}};
  clip.channels[1].target = "y";
  const Expected<ClipMetrics> m = MeasureClip(clip, false);
  ASSERT_TRUE(m.ok()) << m.message();
  ASSERT_EQ(m->channels.size(), 2u);  // the empty channel is not animated
  EXPECT_NEAR(m->deviation, (1.0 / 6.0 + 0.0) / 2.0, 1e-5);
  EXPECT_EQ(m->control, 5 + 5);  // two eased keys + two linear ones
  EXPECT_EQ(m->feel, 4);
  EXPECT_EQ(m->ns_per_frame, 0.0);
  const Expected<ClipMetrics> timed = MeasureClip(clip, true);
  ASSERT_TRUE(timed.ok());
  EXPECT_GT(timed->ns_per_frame, 0.0);
}

// The table's rows for techniques that bake to dense linear keys (one key a
// frame), as PROCEDURAL.md prints them: D is 0 by construction (the keys are
// the motion), C counts the baked keys, R and P are measured.
void PrintRow(const char* technique, const ClipMetrics& m) {
  std::printf("| %s | %.4f | %.3f, %.2f | %d | %.0f |\n", technique, m.deviation,
              m.repetition.period, m.repetition.strength, m.control, m.ns_per_frame);
}

// Two-bone IK: a 2-joint arm whose hand reaches out to a point and back once
// a second (the target eased along a line between two points within reach),
// solved at every frame of a 2 s clip at 30 fps and keyed on the 4 rotation
// DOFs.
TEST(MeasureClip, ATwoBoneIkReachBakedRepeatsAtItsCycle) {
  SkeletonBuilder builder;
  const glm::quat identity(1.0f, 0.0f, 0.0f, 0.0f);
  builder.AddJoint("shoulder", -1, {0.0f, 0.0f, 0.0f}, identity, RotationOrder::kXYZ,
                   {{DofKind::kRotateX, -3, 3, 0.0f},
                    {DofKind::kRotateY, -3, 3, 0.0f},
                    {DofKind::kRotateZ, -3, 3, 0.0f}});
  builder.AddJoint("elbow", 0, {0.0f, -0.3f, 0.0f}, identity, RotationOrder::kXYZ,
                   {{DofKind::kRotateX, -3, 3, 0.0f}});
  builder.AddJoint("hand", 1, {0.0f, -0.3f, 0.0f}, identity, RotationOrder::kXYZ, {});
  const Skeleton arm = builder.Build().value();
  const std::vector<int> chain = IkChain(arm, 0, 2).value();
  Clip clip;
  clip.name = "ik reach";
  clip.duration = 2.0f;
  const int frames = clip.FrameCount();
  for (int d = 0; d < arm.DofCount(); ++d) clip.GetOrAddChannel(arm.dof(d).name);
  std::vector<float> q = arm.DefaultPose();
  const glm::vec3 a(0.1f, -0.45f, 0.1f), b(0.35f, -0.1f, 0.3f);
  for (int f = 0; f < frames; ++f) {
    const float t = static_cast<float>(f) / clip.frame_rate;
    const float s = 0.5f - 0.5f * std::cos(2.0f * static_cast<float>(kPi) * t);
    const IkResult solved = SolveTwoBone(arm, chain, a + (b - a) * s, {0.0f, 0.0f, 1.0f}, q);
    ASSERT_LT(solved.error, 1e-3f) << "frame " << f;
    for (int d = 0; d < arm.DofCount(); ++d) {
      clip.channels[d].curve.InsertKey(MakeKey(t, q[d], Interpolation::kLinear));
    }
  }
  const Expected<ClipMetrics> m = MeasureClip(clip);
  ASSERT_TRUE(m.ok()) << m.message();
  PrintRow("two-bone IK reach, baked (out and back once a second, 2 s, 4 DOFs)", *m);
  EXPECT_LT(m->deviation, 1e-6);
  EXPECT_EQ(m->control, 2 * arm.DofCount() * frames);
  EXPECT_NEAR(m->repetition.period, 1.0, 1.0 / 30.0);
  EXPECT_GT(m->repetition.strength, 0.9);
}

// Boids: 12 agents spawned around the origin head for a goal 8 m away;
// agent 0's ground track (x, z) over 6 s at 30 fps keyed at every frame, as
// a crowd agent's baked root track.
TEST(MeasureClip, ABoidsAgentsTrackBakedDoesNotRepeat) {
  crowd::BoidTarget target;
  target.kind = crowd::BoidTarget::Kind::kGoal;
  target.goal = {0.0f, 8.0f};
  crowd::Flock flock(crowd::BoidParams{}, target, {});
  flock.Spawn(12, 7, {0.0f, 0.0f}, {1.5f, 1.5f});
  Clip clip;
  clip.name = "boid";
  clip.duration = 6.0f;
  const int frames = clip.FrameCount();
  clip.GetOrAddChannel("agent0.x", ChannelKind::kEnvironment);
  clip.GetOrAddChannel("agent0.z", ChannelKind::kEnvironment);
  const glm::vec2 start = flock.state().position[0];
  for (int f = 0; f < frames; ++f) {
    if (f > 0) flock.Step(1.0f / clip.frame_rate);
    const glm::vec2 p = flock.state().position[0];
    const float t = static_cast<float>(f) / clip.frame_rate;
    clip.channels[0].curve.InsertKey(MakeKey(t, p.x, Interpolation::kLinear));
    clip.channels[1].curve.InsertKey(MakeKey(t, p.y, Interpolation::kLinear));
  }
  EXPECT_GT(flock.state().position[0].y - start.y, 4.0f);  // it walked toward the goal
  const Expected<ClipMetrics> m = MeasureClip(clip);
  ASSERT_TRUE(m.ok()) << m.message();
  PrintRow("boids agent's ground track, baked (12 agents to a goal 8 m away, 6 s)", *m);
  // Not 0: where the agent has nearly stopped, a segment's rise is a few
  // micrometres and float rounding of the keys (metres from the origin)
  // is a visible share of it.
  EXPECT_LT(m->deviation, 1e-3);
  EXPECT_EQ(m->control, 2 * 2 * frames);
  EXPECT_LT(m->repetition.strength, 0.5);  // a walk to a goal does not cycle
}

}  // namespace
}  // namespace kinevo::core
