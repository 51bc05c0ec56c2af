// Easings against their closed forms, written out here independently of
// easing.cpp (straight from the easings.net equations, no in/out derivation),
// and the deviation D = integral |t - e(t)| dt against hand-derived values.
#include "core/curve/easing.h"

#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double c1 = 1.70158;
constexpr double c2 = c1 * 1.525;
constexpr double c3 = c1 + 1.0;
constexpr double c4 = 2.0 * kPi / 3.0;
constexpr double c5 = 2.0 * kPi / 4.5;

double BounceOutRef(double x) {
  const double n1 = 7.5625, d1 = 2.75;
  if (x < 1.0 / d1) return n1 * x * x;
  if (x < 2.0 / d1) return n1 * (x - 1.5 / d1) * (x - 1.5 / d1) + 0.75;
  if (x < 2.5 / d1) return n1 * (x - 2.25 / d1) * (x - 2.25 / d1) + 0.9375;
  return n1 * (x - 2.625 / d1) * (x - 2.625 / d1) + 0.984375;
}

// The 33 reference equations, indexed like EasingAt (family * 3 + mode).
double Reference(int index, double x) {
  switch (index) {
    case 0:
    case 1:
    case 2:
      return x;
    case 3:
      return 1 - std::cos(x * kPi / 2);
    case 4:
      return std::sin(x * kPi / 2);
    case 5:
      return -(std::cos(kPi * x) - 1) / 2;
    case 6:
      return x * x;
    case 7:
      return 1 - (1 - x) * (1 - x);
    case 8:
      return x < 0.5 ? 2 * x * x : 1 - std::pow(-2 * x + 2, 2) / 2;
    case 9:
      return x * x * x;
    case 10:
      return 1 - std::pow(1 - x, 3);
    case 11:
      return x < 0.5 ? 4 * x * x * x : 1 - std::pow(-2 * x + 2, 3) / 2;
    case 12:
      return x * x * x * x;
    case 13:
      return 1 - std::pow(1 - x, 4);
    case 14:
      return x < 0.5 ? 8 * std::pow(x, 4) : 1 - std::pow(-2 * x + 2, 4) / 2;
    case 15:
      return std::pow(x, 5);
    case 16:
      return 1 - std::pow(1 - x, 5);
    case 17:
      return x < 0.5 ? 16 * std::pow(x, 5) : 1 - std::pow(-2 * x + 2, 5) / 2;
    case 18:
      return x == 0 ? 0 : std::pow(2, 10 * x - 10);
    case 19:
      return x == 1 ? 1 : 1 - std::pow(2, -10 * x);
    case 20:
      return x == 0    ? 0
             : x == 1  ? 1
             : x < 0.5 ? std::pow(2, 20 * x - 10) / 2
                       : (2 - std::pow(2, -20 * x + 10)) / 2;
    case 21:
      return 1 - std::sqrt(1 - x * x);
    case 22:
      return std::sqrt(1 - (x - 1) * (x - 1));
    case 23:
      return x < 0.5 ? (1 - std::sqrt(1 - std::pow(2 * x, 2))) / 2
                     : (std::sqrt(1 - std::pow(-2 * x + 2, 2)) + 1) / 2;
    case 24:
      return c3 * x * x * x - c1 * x * x;
    case 25:
      return 1 + c3 * std::pow(x - 1, 3) + c1 * std::pow(x - 1, 2);
    case 26:
      return x < 0.5 ? (std::pow(2 * x, 2) * ((c2 + 1) * 2 * x - c2)) / 2
                     : (std::pow(2 * x - 2, 2) * ((c2 + 1) * (x * 2 - 2) + c2) + 2) / 2;
    case 27:
      return x == 0 ? 0 : x == 1 ? 1 : -std::pow(2, 10 * x - 10) * std::sin((x * 10 - 10.75) * c4);
    case 28:
      return x == 0 ? 0 : x == 1 ? 1 : std::pow(2, -10 * x) * std::sin((x * 10 - 0.75) * c4) + 1;
    case 29:
      return x == 0    ? 0
             : x == 1  ? 1
             : x < 0.5 ? -(std::pow(2, 20 * x - 10) * std::sin((20 * x - 11.125) * c5)) / 2
                       : (std::pow(2, -20 * x + 10) * std::sin((20 * x - 11.125) * c5)) / 2 + 1;
    case 30:
      return 1 - BounceOutRef(1 - x);
    case 31:
      return BounceOutRef(x);
    case 32:
      return x < 0.5 ? (1 - BounceOutRef(1 - 2 * x)) / 2 : (1 + BounceOutRef(2 * x - 1)) / 2;
  }
  ADD_FAILURE() << "no reference for easing " << index;
  return 0;
}

TEST(Easing, EveryEasingMatchesItsClosedForm) {
  const double ts[] = {0.0, 0.1, 0.25, 0.4, 0.5, 0.6, 0.75, 0.9, 1.0};
  for (int i = 0; i < kEasingCount; ++i) {
    const Easing e = EasingAt(i);
    for (double t : ts) {
      EXPECT_NEAR(Ease(e, static_cast<float>(t)), Reference(i, t), 1e-6)
          << EasingName(e) << " at t=" << t;
      EXPECT_NEAR(EaseExact(e, t), Reference(i, t), 1e-14) << EasingName(e) << " at t=" << t;
    }
  }
}

TEST(Easing, EveryEasingStartsAtZeroAndEndsAtOneExactly) {
  for (int i = 0; i < kEasingCount; ++i) {
    const Easing e = EasingAt(i);
    EXPECT_EQ(Ease(e, 0.0f), 0.0f) << EasingName(e);
    EXPECT_EQ(Ease(e, 1.0f), 1.0f) << EasingName(e);
  }
}

TEST(Easing, HandComputedValues) {
  EXPECT_FLOAT_EQ(Ease({EasingFamily::kQuad, EasingMode::kIn}, 0.5f), 0.25f);
  EXPECT_FLOAT_EQ(Ease({EasingFamily::kCubic, EasingMode::kInOut}, 0.25f), 0.0625f);
  EXPECT_FLOAT_EQ(Ease({EasingFamily::kQuart, EasingMode::kOut}, 0.5f), 0.9375f);
  EXPECT_FLOAT_EQ(Ease({EasingFamily::kBounce, EasingMode::kOut}, 0.5f), 0.765625f);
  EXPECT_FLOAT_EQ(Ease({EasingFamily::kSine, EasingMode::kInOut}, 0.5f), 0.5f);
  EXPECT_FLOAT_EQ(Ease({EasingFamily::kExpo, EasingMode::kIn}, 0.5f), 1.0f / 32.0f);
  // Back dips below 0 (about 10 %) before rising; elastic overshoots 1.
  EXPECT_LT(Ease({EasingFamily::kBack, EasingMode::kIn}, 0.3f), -0.07f);
  EXPECT_GT(Ease({EasingFamily::kElastic, EasingMode::kOut}, 0.1f), 1.2f);
}

TEST(Easing, ClampsTimeOutsideTheUnitInterval) {
  const Easing e{EasingFamily::kBack, EasingMode::kOut};
  EXPECT_EQ(Ease(e, -2.0f), 0.0f);
  EXPECT_EQ(Ease(e, 3.0f), 1.0f);
}

TEST(Easing, NamesRoundTripAndAreUnique) {
  std::set<std::string> names;
  for (int i = 0; i < kEasingCount; ++i) {
    const Easing e = EasingAt(i);
    const std::string name = EasingName(e);
    names.insert(name);
    const auto parsed = ParseEasing(name);
    ASSERT_TRUE(parsed.has_value()) << name;
    EXPECT_EQ(*parsed, e) << name;
  }
  EXPECT_EQ(names.size(), 33u);
  EXPECT_EQ(EasingName({EasingFamily::kQuad, EasingMode::kInOut}), "quad.in_out");
  EXPECT_EQ(EasingFamilyName(EasingFamily::kElastic), "elastic");
  EXPECT_EQ(EasingModeName(EasingMode::kOut), "out");
}

TEST(Easing, ParsesEasingsNetStyleNames) {
  const Easing in_out_quad{EasingFamily::kQuad, EasingMode::kInOut};
  EXPECT_EQ(ParseEasing("ease_in_out_quad"), in_out_quad);
  EXPECT_EQ(ParseEasing("easeInOutQuad"), in_out_quad);
  EXPECT_EQ(ParseEasing("QUAD.IN_OUT"), in_out_quad);
  EXPECT_EQ(ParseEasing("quad"), in_out_quad);
  EXPECT_EQ(ParseEasing("easeOutBounce"), (Easing{EasingFamily::kBounce, EasingMode::kOut}));
  EXPECT_EQ(ParseEasing("ease_in_expo"), (Easing{EasingFamily::kExpo, EasingMode::kIn}));
}

TEST(Easing, RejectsUnknownNames) {
  EXPECT_FALSE(ParseEasing("").has_value());
  EXPECT_FALSE(ParseEasing("quad.sideways").has_value());
  EXPECT_FALSE(ParseEasing("wobble.in").has_value());
  EXPECT_FALSE(ParseEasing("ease_quad").has_value());
  EXPECT_FALSE(ParseEasing("easeInWobble").has_value());
}

// ---------------------------------------------------------------------------
// Deviation.
//
// For an "in" curve below the diagonal, D = 1/2 - integral e. out(t) =
// 1 - in(1 - t) gives t - out(t) = -(s - in(s)) with s = 1 - t, so D_out =
// D_in for every family; an in-out built from in(2t)/2 and (1 + out(2t-1))/2
// has D = D_in / 4 + D_out / 4 = D_in / 2 (sine, the powers, expo, circ,
// bounce). Back's and elastic's in-out forms use other constants.

double Dev(EasingFamily f, EasingMode m) {
  return EasingDeviation({f, m});
}

TEST(EasingDeviation, LinearIsZero) {
  for (EasingMode m : {EasingMode::kIn, EasingMode::kOut, EasingMode::kInOut}) {
    EXPECT_NEAR(Dev(EasingFamily::kLinear, m), 0.0, 1e-15);
  }
}

TEST(EasingDeviation, PowersMatchOneHalfMinusOneOverNPlusOne) {
  const EasingFamily families[] = {EasingFamily::kQuad, EasingFamily::kCubic, EasingFamily::kQuart,
                                   EasingFamily::kQuint};
  const double expected[] = {1.0 / 6.0, 1.0 / 4.0, 3.0 / 10.0, 1.0 / 3.0};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(Dev(families[i], EasingMode::kIn), expected[i], 1e-9);
    EXPECT_NEAR(Dev(families[i], EasingMode::kOut), expected[i], 1e-9);
    EXPECT_NEAR(Dev(families[i], EasingMode::kInOut), expected[i] / 2.0, 1e-9);
  }
}

TEST(EasingDeviation, SineIsTwoOverPiMinusOneHalf) {
  const double d = 2.0 / kPi - 0.5;  // 1/2 - integral of (1 - cos(pi t / 2)) = 1/2 - (1 - 2/pi)
  EXPECT_NEAR(Dev(EasingFamily::kSine, EasingMode::kIn), d, 1e-9);
  EXPECT_NEAR(Dev(EasingFamily::kSine, EasingMode::kOut), d, 1e-9);
  EXPECT_NEAR(Dev(EasingFamily::kSine, EasingMode::kInOut), d / 2.0, 1e-9);
}

TEST(EasingDeviation, CircIsPiOverFourMinusOneHalf) {
  const double d = kPi / 4.0 - 0.5;  // 1/2 - (1 - pi/4)
  EXPECT_NEAR(Dev(EasingFamily::kCirc, EasingMode::kIn), d, 1e-9);
  EXPECT_NEAR(Dev(EasingFamily::kCirc, EasingMode::kOut), d, 1e-9);
  EXPECT_NEAR(Dev(EasingFamily::kCirc, EasingMode::kInOut), d / 2.0, 1e-9);
}

TEST(EasingDeviation, ExpoIncludesTheSliverAboveTheDiagonal) {
  // 2^(10t - 10) starts at 2^-10 > t, so t - e(t) < 0 on (0, r) with
  // r = 2^(10r - 10). Splitting there:
  //   D = 1/2 - (1 - 2^-10) / (10 ln 2) + 2 [(r - 2^-10) / (10 ln 2) - r^2 / 2].
  double r = 1.0 / 1024.0;
  for (int i = 0; i < 50; ++i) {  // Newton on r - 2^(10r - 10)
    const double g = r - std::pow(2.0, 10.0 * r - 10.0);
    const double dg = 1.0 - 10.0 * std::log(2.0) * std::pow(2.0, 10.0 * r - 10.0);
    r -= g / dg;
  }
  const double k = 10.0 * std::log(2.0);
  const double d =
      0.5 - (1.0 - std::pow(2.0, -10.0)) / k + 2.0 * ((r - std::pow(2.0, -10.0)) / k - r * r / 2.0);
  EXPECT_NEAR(d, 0.35587234, 1e-8);  // and the sliver matters at 1e-9:
  EXPECT_GT(std::abs(d - (0.5 - (1.0 - std::pow(2.0, -10.0)) / k)), 1e-7);
  EXPECT_NEAR(Dev(EasingFamily::kExpo, EasingMode::kIn), d, 1e-9);
  EXPECT_NEAR(Dev(EasingFamily::kExpo, EasingMode::kOut), d, 1e-9);
  EXPECT_NEAR(Dev(EasingFamily::kExpo, EasingMode::kInOut), d / 2.0, 1e-9);
}

TEST(EasingDeviation, BackMatchesQuarterPlusConstantOverTwelve) {
  // t - (c3 t^3 - c t^2) = t (1 + c t - (c+1) t^2) = t (1 - t)(1 + (c+1) t) >= 0,
  // so D = 1/2 - ((c+1)/4 - c/3) = 1/4 + c/12.
  EXPECT_NEAR(Dev(EasingFamily::kBack, EasingMode::kIn), 0.25 + c1 / 12.0, 1e-9);
  EXPECT_NEAR(Dev(EasingFamily::kBack, EasingMode::kOut), 0.25 + c1 / 12.0, 1e-9);
  // In-out: each half is the in (out) curve with c2 in place of c1.
  EXPECT_NEAR(Dev(EasingFamily::kBack, EasingMode::kInOut), (0.25 + c2 / 12.0) / 2.0, 1e-9);
}

// Elastic and bounce cross the diagonal many times; compare with a brute-force
// midpoint sum of the reference equations (error well below 1e-9 at this step).
double BruteForceDeviation(int index) {
  constexpr int kSteps = 1 << 21;
  double sum = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    const double t = (i + 0.5) / kSteps;
    sum += std::abs(t - Reference(index, t));
  }
  return sum / kSteps;
}

TEST(EasingDeviation, ElasticAndBounceMatchBruteForce) {
  for (int index : {27, 28, 29, 30, 31, 32}) {
    const Easing e = EasingAt(index);
    EXPECT_NEAR(EasingDeviation(e), BruteForceDeviation(index), 2e-9) << EasingName(e);
  }
}

TEST(EasingDeviation, OutEqualsInForEveryFamily) {
  for (int f = 0; f < kEasingCount / 3; ++f) {
    const Easing in = EasingAt(3 * f);
    const Easing out = EasingAt(3 * f + 1);
    EXPECT_NEAR(EasingDeviation(in), EasingDeviation(out), 1e-9) << EasingName(in);
  }
}

}  // namespace
}  // namespace kinevo::core
