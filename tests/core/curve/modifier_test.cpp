// Each modifier against its closed form, the stack order, and validation.
#include "core/curve/modifier.h"
#include "core/curve/modifier_cursor.h"

#include <cmath>

#include "core/base/random.h"

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

// Keys 0 -> 1 over [0, 1] s, linear: f(t) = t inside the range.
Curve Ramp() {
  return Curve(
      {MakeKey(0.0f, 0.0f, Interpolation::kLinear), MakeKey(1.0f, 1.0f, Interpolation::kLinear)});
}

float Eval(const Curve& c, std::vector<Modifier> stack, float t, float rate = 30.0f) {
  return EvaluateModified(c, stack, rate, t);
}

TEST(ModifierProblem, RefusesBadParameters) {
  EXPECT_EQ(ModifierProblem({NoiseModifier{0.1f, 0.0f, 0.0f, 1}}), "scale must be > 0 seconds");
  EXPECT_EQ(ModifierProblem({NoiseModifier{-1.0f, 1.0f, 0.0f, 1}}), "amplitude must be >= 0");
  EXPECT_EQ(ModifierProblem({SteppedModifier{0.5f, 0.0f}}), "step must be >= 1 frame");
  EXPECT_EQ(ModifierProblem({EnvelopeModifier{0.0f, {{1.0f, 1.0f}, {1.0f, 2.0f}}}}),
            "control point 1 is not after the previous one; times must increase");
  EXPECT_EQ(ModifierProblem({GeneratorModifier{{}, true}}),
            "a generator needs at least one coefficient");
  EXPECT_EQ(ModifierProblem({GeneratorModifier{std::vector<float>(10, 1.0f), true}}),
            "10 coefficients exceed the limit of 9");
  EXPECT_EQ(ModifierProblem({GeneratorModifier{{NAN}, true}}),
            "coefficients must be finite numbers");
  for (int k = 0; k < kModifierKindCount; ++k) EXPECT_EQ(ModifierProblem(MakeModifier(k)), "");
}

TEST(ModifierStack, EmptyStackIsTheKeys) {
  const Curve c = Ramp();
  for (float t : {-0.5f, 0.0f, 0.3f, 1.0f, 2.0f}) EXPECT_EQ(Eval(c, {}, t), c.Evaluate(t));
}

TEST(ValueNoise, HitsTheLatticeAndSmoothstepsBetween) {
  for (long long k = -3; k <= 3; ++k) {
    EXPECT_FLOAT_EQ(ValueNoise(7, static_cast<double>(k)), LatticeNoise(7, k));
    const double a = LatticeNoise(7, k), b = LatticeNoise(7, k + 1);
    // smoothstep(0.25) = 0.15625, smoothstep(0.5) = 0.5.
    EXPECT_NEAR(ValueNoise(7, k + 0.25), a + (b - a) * 0.15625, 1e-6);
    EXPECT_NEAR(ValueNoise(7, k + 0.5), 0.5 * (a + b), 1e-6);
  }
}

TEST(ValueNoise, SeedsDifferAndStayInRange) {
  int differ = 0;
  double lo = 1.0, hi = -1.0;
  for (long long k = 0; k < 1000; ++k) {
    const float a = LatticeNoise(1, k);
    differ += a != LatticeNoise(2, k);
    lo = std::min<double>(lo, a);
    hi = std::max<double>(hi, a);
  }
  EXPECT_GT(differ, 990);
  EXPECT_GE(lo, -1.0);
  EXPECT_LE(hi, 1.0);
  EXPECT_LT(lo, -0.9);  // the hash covers the range
  EXPECT_GT(hi, 0.9);
}

TEST(NoiseModifier, AddsAmplitudeTimesNoiseAtScaledPhasedTime) {
  const Curve c = Ramp();
  const NoiseModifier n{0.5f, 0.25f, 0.75f, 42};
  for (float t : {0.0f, 0.1f, 0.5f, 0.9f}) {
    const double expected = t + 0.5 * ValueNoise(42, t / 0.25 + 0.75);
    EXPECT_NEAR(Eval(c, {{n}}, t), expected, 1e-6);
  }
  // At t = 0.25 (lattice 1 + phase 0.75 = 1.75) deterministic and stateless:
  EXPECT_EQ(Eval(c, {{n}}, 0.25f), Eval(c, {{n}}, 0.25f));
}

TEST(CyclesModifier, RepeatWrapsTimeAroundTheKeys) {
  const Curve c = Ramp();
  const CyclesModifier cy{CycleMode::kRepeat, CycleMode::kRepeat};
  EXPECT_NEAR(Eval(c, {{cy}}, 1.25f), 0.25f, 1e-6);
  EXPECT_NEAR(Eval(c, {{cy}}, 3.5f), 0.5f, 1e-6);
  EXPECT_NEAR(Eval(c, {{cy}}, -0.25f), 0.75f, 1e-6);
}

TEST(CyclesModifier, RepeatWithOffsetAddsTheRiseOfEachCycle) {
  const Curve c = Ramp();
  const CyclesModifier cy{CycleMode::kRepeatOffset, CycleMode::kRepeatOffset};
  EXPECT_NEAR(Eval(c, {{cy}}, 1.25f), 1.25f, 1e-6);  // a ramp continues as a ramp
  EXPECT_NEAR(Eval(c, {{cy}}, 3.5f), 3.5f, 1e-5);
  EXPECT_NEAR(Eval(c, {{cy}}, -0.25f), -0.25f, 1e-6);
}

TEST(CyclesModifier, MirrorRunsOddCyclesBackwards) {
  const Curve c = Ramp();
  const CyclesModifier cy{CycleMode::kMirror, CycleMode::kMirror};
  EXPECT_NEAR(Eval(c, {{cy}}, 1.25f), 0.75f, 1e-6);
  EXPECT_NEAR(Eval(c, {{cy}}, 2.25f), 0.25f, 1e-6);
  EXPECT_NEAR(Eval(c, {{cy}}, -0.25f), 0.25f, 1e-6);
}

TEST(CyclesModifier, NoneLeavesTheSideAlone) {
  const Curve c = Ramp();
  const CyclesModifier cy{CycleMode::kNone, CycleMode::kRepeat};
  EXPECT_EQ(Eval(c, {{cy}}, -0.5f), c.Evaluate(-0.5f));
  EXPECT_NEAR(Eval(c, {{cy}}, 1.5f), 0.5f, 1e-6);
}

TEST(EnvelopeModifier, ScalesAroundTheReference) {
  const Curve flat({MakeKey(0.0f, 2.0f, Interpolation::kLinear)});
  // s(t): 1 at t=0, 3 at t=1, held beyond; reference 1: out = 1 + (2 - 1) s.
  const EnvelopeModifier e{1.0f, {{0.0f, 1.0f}, {1.0f, 3.0f}}};
  EXPECT_NEAR(Eval(flat, {{e}}, -1.0f), 2.0f, 1e-6);
  EXPECT_NEAR(Eval(flat, {{e}}, 0.5f), 3.0f, 1e-6);
  EXPECT_NEAR(Eval(flat, {{e}}, 0.25f), 2.5f, 1e-6);
  EXPECT_NEAR(Eval(flat, {{e}}, 5.0f), 4.0f, 1e-6);
}

TEST(SteppedModifier, HoldsForStepFrames) {
  const Curve c = Ramp();
  const SteppedModifier s{2.0f, 0.0f};  // on twos at 30 fps: holds 1/15 s
  for (int f = 0; f < 30; ++f) {
    const float t = f / 30.0f;
    EXPECT_NEAR(Eval(c, {{s}}, t), (f / 2 * 2) / 30.0f, 1e-6) << "frame " << f;
  }
  // An offset of one frame shifts the held frames to the odd ones.
  const SteppedModifier odd{2.0f, 1.0f};
  EXPECT_NEAR(Eval(c, {{odd}}, 2.0f / 30.0f), 1.0f / 30.0f, 1e-6);
  EXPECT_NEAR(Eval(c, {{odd}}, 3.0f / 30.0f), 3.0f / 30.0f, 1e-6);
}

TEST(GeneratorModifier, AddsOrReplacesWithThePolynomial) {
  const Curve c = Ramp();
  const GeneratorModifier add{{1.0f, 0.0f, 2.0f}, true};  // 1 + 2 t^2
  const GeneratorModifier replace{{1.0f, 0.0f, 2.0f}, false};
  EXPECT_NEAR(Eval(c, {{add}}, 0.5f), 0.5f + 1.5f, 1e-6);
  EXPECT_NEAR(Eval(c, {{replace}}, 0.5f), 1.5f, 1e-6);
  EXPECT_NEAR(Eval(c, {{replace}}, -2.0f), 9.0f, 1e-6);
}

TEST(ModifierStack, AppliesInOrderAndSkipsMuted) {
  const Curve c = Ramp();
  const Modifier plus_one{GeneratorModifier{{1.0f}, true}};
  const Modifier times_two{EnvelopeModifier{0.0f, {{0.0f, 2.0f}}}};
  EXPECT_NEAR(Eval(c, {plus_one, times_two}, 0.5f), 3.0f, 1e-6);  // (0.5 + 1) * 2
  EXPECT_NEAR(Eval(c, {times_two, plus_one}, 0.5f), 2.0f, 1e-6);  // 0.5 * 2 + 1
  Modifier muted = times_two;
  muted.muted = true;
  EXPECT_NEAR(Eval(c, {plus_one, muted}, 0.5f), 1.5f, 1e-6);
}

TEST(ModifierStack, SteppedAboveNoiseHoldsTheNoisyValue) {
  const Curve c = Ramp();
  const Modifier noise{NoiseModifier{0.3f, 0.1f, 0.0f, 5}};
  const Modifier stepped{SteppedModifier{3.0f, 0.0f}};
  // Frames 3, 4 and 5 show frame 3's noisy value.
  const float held = Eval(c, {noise}, 3.0f / 30.0f);
  for (int f = 3; f <= 5; ++f) EXPECT_FLOAT_EQ(Eval(c, {noise, stepped}, f / 30.0f), held);
}

// The cursor agrees with the recursive evaluation within 1e-6 for random
// stacks of every kind (muted ones among them) over bezier keys that hold or
// cycle beyond their range, sampled
// forwards past both ends of the keys, then backwards, then at random times.
TEST(ModifierCursor, AgreesWithEvaluateModifiedOnRandomStacks) {
  Curve cycling({MakeKey(0.2f, 0.0f), MakeKey(0.5f, 0.8f), MakeKey(0.9f, -0.3f),
                 MakeKey(1.3f, 0.4f, Interpolation::kLinear), MakeKey(1.6f, 1.0f)});
  Curve keys = cycling;
  cycling.set_extrapolation(Extrapolation::kCycle);  // the cursor wraps these itself
  Rng rng = Rng::Stream(16, 1);
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Modifier> stack;
    const int size = 1 + static_cast<int>(rng.Below(6));
    for (int k = 0; k < size; ++k) {
      Modifier m = MakeModifier(static_cast<int>(rng.Below(kModifierKindCount)));
      if (auto* c = std::get_if<CyclesModifier>(&m.params)) {
        c->before = static_cast<CycleMode>(rng.Below(4));
        c->after = static_cast<CycleMode>(rng.Below(4));
      }
      if (auto* n = std::get_if<NoiseModifier>(&m.params)) n->seed = static_cast<int>(trial);
      if (auto* st = std::get_if<SteppedModifier>(&m.params)) st->step = 1.0f + trial % 4;
      m.muted = rng.Below(5) == 0;
      stack.push_back(m);
    }
    const Curve& curve = trial % 2 == 0 ? keys : cycling;
    if (trial % 8 == 7) stack.clear();  // the keys alone
    ModifierCursor cursor(curve, stack, 30.0f);
    auto check = [&](float t) {
      ASSERT_NEAR(cursor.Evaluate(t), EvaluateModified(curve, stack, 30.0f, t), 1e-6)
          << "trial " << trial << " t " << t;
      ++compared;
    };
    for (int f = -40; f <= 120; ++f) check(static_cast<float>(f) / 30.0f);
    for (int f = 120; f >= -40; --f) check(static_cast<float>(f) / 30.0f);
    for (int j = 0; j < 50; ++j) check(static_cast<float>(rng.Uniform() * 6.0 - 2.0));
  }
  EXPECT_EQ(compared, 40 * (161 * 2 + 50));
}

// A random stack of 1..6 modifiers of every kind and mode (some muted).
std::vector<Modifier> RandomStack(Rng& rng, int trial) {
  std::vector<Modifier> stack;
  const int size = 1 + static_cast<int>(rng.Below(6));
  for (int k = 0; k < size; ++k) {
    Modifier m = MakeModifier(static_cast<int>(rng.Below(kModifierKindCount)));
    if (auto* c = std::get_if<CyclesModifier>(&m.params)) {
      c->before = static_cast<CycleMode>(rng.Below(4));
      c->after = static_cast<CycleMode>(rng.Below(4));
    }
    if (auto* n = std::get_if<NoiseModifier>(&m.params)) {
      n->seed = trial;
      n->scale = 0.05f + static_cast<float>(rng.Uniform()) * 0.5f;
      n->phase = static_cast<float>(rng.Uniform() * 3.0);
    }
    if (auto* st = std::get_if<SteppedModifier>(&m.params)) {
      st->step = 1.0f + static_cast<float>(trial % 4);
      st->offset = static_cast<float>(trial % 3);
    }
    m.muted = rng.Below(5) == 0;
    stack.push_back(m);
  }
  return stack;
}

// The unrolled EvaluateModified, a cursor sample by sample and a cursor's
// batch all give the recursion's floats exactly, on random stacks over holding and cycling bezier
// keys: frames forwards past both ends (more than one batch block), backwards, and random times.
TEST(ModifierBatch, AgreesWithTheRecursionOnRandomStacks) {
  Curve keys({MakeKey(0.2f, 0.0f), MakeKey(0.5f, 0.8f), MakeKey(0.9f, -0.3f),
              MakeKey(1.3f, 0.4f, Interpolation::kLinear), MakeKey(1.6f, 1.0f)});
  Curve cycling = keys;
  cycling.set_extrapolation(Extrapolation::kCycle);
  Rng rng = Rng::Stream(16, 2);
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<Modifier> stack = RandomStack(rng, trial);
    if (trial % 10 == 9) stack.clear();
    const Curve& curve = trial % 2 == 0 ? keys : cycling;
    std::vector<float> times;
    for (int f = -60; f <= 300; ++f) times.push_back(static_cast<float>(f) / 30.0f);
    for (int f = 300; f >= -60; --f) times.push_back(static_cast<float>(f) / 24.0f);
    for (int j = 0; j < 100; ++j) times.push_back(static_cast<float>(rng.Uniform() * 8.0 - 2.0));
    ModifierCursor batch(curve, stack, 30.0f);
    ModifierCursor single(curve, stack, 30.0f);
    std::vector<float> out(times.size());
    batch.Evaluate(times, out);
    for (size_t j = 0; j < times.size(); ++j) {
      const float t = times[j];
      const float reference = EvaluateModifiedRecursive(curve, stack, 30.0f, t);
      ASSERT_EQ(EvaluateModified(curve, stack, 30.0f, t), reference)
          << "trial " << trial << " t " << t;
      ASSERT_EQ(out[j], single.Evaluate(t)) << "trial " << trial << " t " << t;
      ASSERT_EQ(out[j], reference) << "trial " << trial << " t " << t;
    }
  }
}

// A batch continues where the last one stopped (the noise cell and the
// envelope segment carried over), and splitting a run of frames into calls of
// any length gives the same values as one call.
TEST(ModifierBatch, SplitCallsMatchOneCall) {
  const Curve c = Ramp();
  const std::vector<Modifier> stack = {
      {CyclesModifier{CycleMode::kRepeatOffset, CycleMode::kMirror}},
      {NoiseModifier{0.2f, 0.1f, 0.5f, 9}},
      MakeModifier(2),
      {SteppedModifier{3.0f, 1.0f}},
      {GeneratorModifier{{0.1f, -0.2f, 0.05f}, false}}};
  std::vector<float> times(700);
  for (size_t f = 0; f < times.size(); ++f) times[f] = static_cast<float>(f) / 30.0f - 3.0f;
  ModifierCursor whole(c, stack, 30.0f);
  std::vector<float> expected(times.size());
  whole.Evaluate(times, expected);
  ModifierCursor parts(c, stack, 30.0f);
  std::vector<float> got(times.size());
  size_t begin = 0;
  for (size_t length : {1u, 7u, 256u, 300u, 136u}) {
    parts.Evaluate(std::span<const float>(times).subspan(begin, length),
                   std::span<float>(got).subspan(begin, length));
    begin += length;
  }
  ASSERT_EQ(begin, times.size());
  for (size_t f = 0; f < times.size(); ++f) {
    ASSERT_EQ(got[f], expected[f]) << "frame " << f;
    ASSERT_EQ(got[f], EvaluateModifiedRecursive(c, stack, 30.0f, times[f])) << "frame " << f;
  }
}

}  // namespace
}  // namespace kinevo::core
