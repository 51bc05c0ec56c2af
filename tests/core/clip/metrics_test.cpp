// The thesis's measures: D of every easing family against its closed form,
// Repetition of known signals, Control counts, and the clip summary.
#include "core/clip/metrics.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace kinevo::core
