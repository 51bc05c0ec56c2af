// Curve: editing keeps keys sorted, Blender's handle types, every
// interpolation and extrapolation mode, the bezier solver against de
// Casteljau, and CurveCursor against Evaluate.
#include "core/curve/curve.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

namespace kinevo::core {
namespace {

Key Typed(float t, float v, HandleType type, Interpolation interp = Interpolation::kBezier) {
  Key k = MakeKey(t, v, interp);
  k.left_type = type;
  k.right_type = type;
  return k;
}

Key Free(float t, float v, glm::vec2 left, glm::vec2 right) {
  Key k = Typed(t, v, HandleType::kFree);
  k.left_handle = left;
  k.right_handle = right;
  return k;
}

struct Point {
  double x, y;
};

// Independent of the solver: the point at parameter u by repeated lerps.
Point DeCasteljau(glm::vec2 p0, glm::vec2 p1, glm::vec2 p2, glm::vec2 p3, double u) {
  auto lerp = [u](Point a, Point b) { return Point{a.x + (b.x - a.x) * u, a.y + (b.y - a.y) * u}; };
  const Point a{p0.x, p0.y}, b{p1.x, p1.y}, c{p2.x, p2.y}, d{p3.x, p3.y};
  const Point ab = lerp(a, b), bc = lerp(b, c), cd = lerp(c, d);
  const Point abc = lerp(ab, bc), bcd = lerp(bc, cd);
  return lerp(abc, bcd);
}

// The cross product of the two handle offsets, relative to their lengths.
float Collinearity(const Key& k) {
  const glm::vec2 p(k.time, k.value);
  const glm::vec2 a = k.left_handle - p, b = k.right_handle - p;
  return (a.x * b.y - a.y * b.x) / (glm::length(a) * glm::length(b));
}

// ---------------------------------------------------------------------------
// Editing

TEST(Curve, EmptyEvaluatesToZeroAndOneKeyToItsValue) {
  Curve c;
  EXPECT_EQ(c.Evaluate(1.0f), 0.0f);
  EXPECT_EQ(c.FindSegment(0.0f), -1);
  c.InsertKey(MakeKey(2.0f, 7.5f));
  EXPECT_EQ(c.Evaluate(-5.0f), 7.5f);
  EXPECT_EQ(c.Evaluate(2.0f), 7.5f);
  EXPECT_EQ(c.Evaluate(9.0f), 7.5f);
  EXPECT_EQ(c.FindSegment(0.0f), -1);
}

TEST(Curve, ConstructorSortsAndMergesKeysAtTheSameTime) {
  Curve c(
      {MakeKey(2.0f, 2.0f), MakeKey(0.0f, 0.0f), MakeKey(1.0f, 1.0f), MakeKey(1.0f + 5e-7f, 9.0f)});
  ASSERT_EQ(c.KeyCount(), 3);
  EXPECT_EQ(c.key(0).time, 0.0f);
  EXPECT_EQ(c.key(1).value, 9.0f);  // the later of the two keys at t = 1 wins
  EXPECT_EQ(c.key(2).time, 2.0f);
}

TEST(Curve, InsertKeyKeepsOrderAndReturnsTheIndex) {
  Curve c;
  EXPECT_EQ(c.InsertKey(MakeKey(1.0f, 1.0f)), 0);
  EXPECT_EQ(c.InsertKey(MakeKey(3.0f, 3.0f)), 1);
  EXPECT_EQ(c.InsertKey(MakeKey(2.0f, 2.0f)), 1);
  EXPECT_EQ(c.InsertKey(MakeKey(0.0f, 0.0f)), 0);
  ASSERT_EQ(c.KeyCount(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(c.key(i).time, static_cast<float>(i));
}

TEST(Curve, InsertKeyAtAnExistingTimeReplacesTheKey) {
  Curve c({MakeKey(0.0f, 0.0f), MakeKey(1.0f, 1.0f), MakeKey(2.0f, 2.0f)});
  EXPECT_EQ(c.InsertKey(MakeKey(1.0f + 4e-7f, 5.0f)), 1);
  EXPECT_EQ(c.InsertKey(MakeKey(2.0f - 4e-7f, 6.0f)), 2);
  ASSERT_EQ(c.KeyCount(), 3);
  EXPECT_EQ(c.key(1).value, 5.0f);
  EXPECT_EQ(c.key(2).value, 6.0f);
  // 1e-5 s apart is a different key.
  EXPECT_EQ(c.InsertKey(MakeKey(1.0f + 1e-5f, 7.0f)), 2);
  EXPECT_EQ(c.KeyCount(), 4);
}

TEST(Curve, SetKeyResortsAndReturnsTheNewIndex) {
  Curve c({MakeKey(0.0f, 0.0f), MakeKey(1.0f, 1.0f), MakeKey(2.0f, 2.0f), MakeKey(3.0f, 3.0f)});
  EXPECT_EQ(c.SetKey(0, MakeKey(2.5f, 9.0f)), 2);
  ASSERT_EQ(c.KeyCount(), 4);
  EXPECT_EQ(c.key(0).time, 1.0f);
  EXPECT_EQ(c.key(1).time, 2.0f);
  EXPECT_EQ(c.key(2).time, 2.5f);
  EXPECT_EQ(c.key(2).value, 9.0f);
  EXPECT_EQ(c.key(3).time, 3.0f);
  // Moved onto another key's time: it replaces that key.
  EXPECT_EQ(c.SetKey(3, MakeKey(1.0f, -1.0f)), 0);
  ASSERT_EQ(c.KeyCount(), 3);
  EXPECT_EQ(c.key(0).value, -1.0f);
}

TEST(Curve, RemoveKey) {
  Curve c({MakeKey(0.0f, 0.0f, Interpolation::kLinear), MakeKey(1.0f, 5.0f, Interpolation::kLinear),
           MakeKey(2.0f, 2.0f, Interpolation::kLinear)});
  c.RemoveKey(1);
  ASSERT_EQ(c.KeyCount(), 2);
  EXPECT_FLOAT_EQ(c.Evaluate(1.0f), 1.0f);
}

TEST(Curve, FindSegmentIsClampedToTheKeyRange) {
  Curve c({MakeKey(0.0f, 0.0f), MakeKey(1.0f, 0.0f), MakeKey(2.0f, 0.0f), MakeKey(4.0f, 0.0f)});
  EXPECT_EQ(c.FindSegment(-1.0f), 0);
  EXPECT_EQ(c.FindSegment(0.0f), 0);
  EXPECT_EQ(c.FindSegment(0.99f), 0);
  EXPECT_EQ(c.FindSegment(1.0f), 1);
  EXPECT_EQ(c.FindSegment(3.0f), 2);
  EXPECT_EQ(c.FindSegment(4.0f), 2);
  EXPECT_EQ(c.FindSegment(100.0f), 2);
}

// ---------------------------------------------------------------------------
// Interpolation

TEST(Curve, ConstantHoldsTheValueUntilTheNextKey) {
  Curve c({MakeKey(0.0f, 1.0f, Interpolation::kConstant),
           MakeKey(1.0f, 5.0f, Interpolation::kConstant),
           MakeKey(2.0f, 3.0f, Interpolation::kConstant)});
  EXPECT_EQ(c.Evaluate(0.0f), 1.0f);
  EXPECT_EQ(c.Evaluate(0.999f), 1.0f);
  EXPECT_EQ(c.Evaluate(1.0f), 5.0f);
  EXPECT_EQ(c.Evaluate(1.5f), 5.0f);
  EXPECT_EQ(c.Evaluate(2.0f), 3.0f);
}

TEST(Curve, LinearInterpolates) {
  Curve c({MakeKey(0.0f, 0.0f, Interpolation::kLinear), MakeKey(2.0f, 4.0f, Interpolation::kLinear),
           MakeKey(3.0f, -2.0f, Interpolation::kLinear)});
  EXPECT_FLOAT_EQ(c.Evaluate(0.5f), 1.0f);
  EXPECT_FLOAT_EQ(c.Evaluate(1.5f), 3.0f);
  EXPECT_FLOAT_EQ(c.Evaluate(2.5f), 1.0f);
  EXPECT_FLOAT_EQ(c.Evaluate(3.0f), -2.0f);
}

TEST(Curve, EasingScalesTheEasedFractionBetweenTheKeys) {
  Curve c({MakeEasedKey(1.0f, 3.0f, {EasingFamily::kQuad, EasingMode::kIn}),
           MakeEasedKey(3.0f, 7.0f, {EasingFamily::kBounce, EasingMode::kOut}),
           MakeKey(4.0f, 5.0f)});
  EXPECT_FLOAT_EQ(c.Evaluate(2.0f), 3.0f + 4.0f * 0.25f);      // quad.in(0.5)
  EXPECT_FLOAT_EQ(c.Evaluate(1.5f), 3.0f + 4.0f * 0.0625f);    // quad.in(0.25)
  EXPECT_FLOAT_EQ(c.Evaluate(3.5f), 7.0f - 2.0f * 0.765625f);  // bounce.out(0.5)
  EXPECT_FLOAT_EQ(c.Evaluate(3.0f), 7.0f);
}

TEST(Curve, MixedInterpolationIsPerSegment) {
  Curve c({MakeKey(0.0f, 0.0f, Interpolation::kLinear),
           MakeKey(1.0f, 1.0f, Interpolation::kConstant),
           MakeKey(2.0f, 3.0f, Interpolation::kLinear), MakeKey(3.0f, 4.0f)});
  EXPECT_FLOAT_EQ(c.Evaluate(0.5f), 0.5f);
  EXPECT_FLOAT_EQ(c.Evaluate(1.5f), 1.0f);
  EXPECT_FLOAT_EQ(c.Evaluate(2.5f), 3.5f);
}

TEST(Curve, TwoAutoClampedKeysGiveSmoothstep) {
  // Flat end tangents, handles a third of the span: x(u) = u and
  // y(u) = 3u^2 - 2u^3.
  Curve c({MakeKey(0.0f, 0.0f), MakeKey(1.0f, 1.0f)});
  EXPECT_FLOAT_EQ(c.key(0).right_handle.x, 1.0f / 3.0f);
  EXPECT_FLOAT_EQ(c.key(0).right_handle.y, 0.0f);
  EXPECT_FLOAT_EQ(c.key(1).left_handle.x, 2.0f / 3.0f);
  EXPECT_FLOAT_EQ(c.key(1).left_handle.y, 1.0f);
  for (float u : {0.1f, 0.25f, 0.5f, 0.8f}) {
    EXPECT_NEAR(c.Evaluate(u), 3 * u * u - 2 * u * u * u, 1e-6) << u;
  }
}

TEST(BezierSegment, MatchesDeCasteljauOverTheWholeParameterRange) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int trial = 0; trial < 200; ++trial) {
    const float x0 = unit(rng) * 4.0f - 2.0f;
    const float span = 0.05f + unit(rng) * 3.0f;
    const glm::vec2 p0(x0, unit(rng) * 4 - 2);
    const glm::vec2 p3(x0 + span, unit(rng) * 4 - 2);
    // Handles anywhere inside the segment in time, including crossing ones.
    const glm::vec2 p1(x0 + unit(rng) * span, unit(rng) * 8 - 4);
    const glm::vec2 p2(x0 + unit(rng) * span, unit(rng) * 8 - 4);
    for (int i = 0; i <= 64; ++i) {
      const Point q = DeCasteljau(p0, p1, p2, p3, i / 64.0);
      EXPECT_NEAR(EvaluateBezierSegment(p0, p1, p2, p3, static_cast<float>(q.x)), q.y, 2e-4)
          << "trial " << trial << " u " << i / 64.0;
    }
  }
}

TEST(BezierSegment, ExtremeHandlesWithAFlatSpotInTime) {
  // x1 = x3 and x2 = x0 make x'(u) vanish at u = 1/2: Newton alone would
  // divide by zero there; the bisection fallback still converges.
  const glm::vec2 p0(0, 0), p1(1, 2), p2(0, -1), p3(1, 1);
  for (int i = 0; i <= 100; ++i) {
    const Point q = DeCasteljau(p0, p1, p2, p3, i / 100.0);
    EXPECT_NEAR(EvaluateBezierSegment(p0, p1, p2, p3, static_cast<float>(q.x)), q.y, 1e-3) << i;
  }
  EXPECT_FLOAT_EQ(EvaluateBezierSegment(p0, p1, p2, p3, 0.0f), 0.0f);
  EXPECT_FLOAT_EQ(EvaluateBezierSegment(p0, p1, p2, p3, 1.0f), 1.0f);
}

TEST(BezierSegment, CurveSegmentsUseTheKeysHandles) {
  Curve c({Free(0.0f, 0.0f, {-1, 0}, {0.5f, 2.0f}), Free(2.0f, 1.0f, {1.0f, -1.0f}, {3, 1})});
  for (int i = 0; i <= 32; ++i) {
    const Point q = DeCasteljau({0, 0}, {0.5f, 2.0f}, {1.0f, -1.0f}, {2, 1}, i / 32.0);
    EXPECT_NEAR(c.Evaluate(static_cast<float>(q.x)), q.y, 1e-4);
  }
}

// ---------------------------------------------------------------------------
// Handle types

TEST(Handles, VectorPointsAThirdOfTheWayToTheNeighbour) {
  Curve c({Typed(0, 0, HandleType::kVector), Typed(3, 3, HandleType::kVector),
           Typed(6, 0, HandleType::kVector)});
  EXPECT_FLOAT_EQ(c.key(1).left_handle.x, 2.0f);
  EXPECT_FLOAT_EQ(c.key(1).left_handle.y, 2.0f);
  EXPECT_FLOAT_EQ(c.key(1).right_handle.x, 4.0f);
  EXPECT_FLOAT_EQ(c.key(1).right_handle.y, 2.0f);
  EXPECT_FLOAT_EQ(c.key(0).right_handle.x, 1.0f);
  EXPECT_FLOAT_EQ(c.key(0).right_handle.y, 1.0f);
  // Vector handles on both ends of a segment make it a straight line.
  EXPECT_NEAR(c.Evaluate(1.5f), 1.5f, 1e-6);
  EXPECT_NEAR(c.Evaluate(4.5f), 1.5f, 1e-6);
}

TEST(Handles, AutoTakesTheMeanSlopeAndAThirdOfEachSegment) {
  Curve c({Typed(0, 0, HandleType::kAuto), Typed(1, 1, HandleType::kAuto),
           Typed(3, 5, HandleType::kAuto)});
  // Slopes 1 and 2 around key 1: m = 1.5.
  EXPECT_FLOAT_EQ(c.key(1).left_handle.x, 1.0f - 1.0f / 3.0f);
  EXPECT_FLOAT_EQ(c.key(1).left_handle.y, 1.0f - 0.5f);
  EXPECT_FLOAT_EQ(c.key(1).right_handle.x, 1.0f + 2.0f / 3.0f);
  EXPECT_FLOAT_EQ(c.key(1).right_handle.y, 1.0f + 1.0f);
}

TEST(Handles, AutoEndKeysAreFlatUnderConstantAndSlopedUnderLinearExtrapolation) {
  Curve c({Typed(0, 0, HandleType::kAuto), Typed(1, 1, HandleType::kAuto),
           Typed(3, 5, HandleType::kAuto)});
  EXPECT_FLOAT_EQ(c.key(0).right_handle.y, 0.0f);
  EXPECT_FLOAT_EQ(c.key(2).left_handle.y, 5.0f);
  c.set_extrapolation(Extrapolation::kLinear);
  EXPECT_FLOAT_EQ(c.key(0).right_handle.x, 1.0f / 3.0f);
  EXPECT_FLOAT_EQ(c.key(0).right_handle.y, 1.0f / 3.0f);  // slope 1 of the first segment
  EXPECT_FLOAT_EQ(c.key(2).left_handle.x, 3.0f - 2.0f / 3.0f);
  EXPECT_FLOAT_EQ(c.key(2).left_handle.y, 5.0f - 4.0f / 3.0f);  // slope 2
}

TEST(Handles, AutoClampedIsFlatAtExtremesAndAtEqualNeighbours) {
  Curve automatic({Typed(0, 0, HandleType::kAuto), Typed(1, 2, HandleType::kAuto),
                   Typed(3, 1, HandleType::kAuto)});
  EXPECT_FLOAT_EQ(automatic.key(1).right_handle.y, 2.0f + (2.0f / 3.0f) * 0.75f);
  Curve clamped({MakeKey(0, 0), MakeKey(1, 2), MakeKey(3, 1)});
  EXPECT_FLOAT_EQ(clamped.key(1).left_handle.y, 2.0f);
  EXPECT_FLOAT_EQ(clamped.key(1).right_handle.y, 2.0f);
  Curve plateau({MakeKey(0, 1), MakeKey(1, 1), MakeKey(2, 3)});
  EXPECT_FLOAT_EQ(plateau.key(1).right_handle.y, 1.0f);
}

TEST(Handles, AutoClampedLimitsTheSlopeSoHandlesStayWithinTheNeighbours) {
  // Slopes 0.1 and 1.9: auto's mean slope 1 would put the left handle at
  // 0.1 - 1/3 < 0 (overshooting key 0); clamped gives 3 * 0.1 = 0.3.
  Curve automatic({Typed(0, 0, HandleType::kAuto), Typed(1, 0.1f, HandleType::kAuto),
                   Typed(2, 2, HandleType::kAuto)});
  Curve clamped({MakeKey(0, 0), MakeKey(1, 0.1f), MakeKey(2, 2)});
  EXPECT_LT(automatic.key(1).left_handle.y, -0.2f);
  EXPECT_NEAR(clamped.key(1).left_handle.y, 0.0f, 1e-7);
  EXPECT_NEAR(clamped.key(1).right_handle.y, 0.2f, 1e-6);
  float auto_min = 1.0f, clamped_min = 1.0f;
  for (int i = 0; i <= 100; ++i) {
    auto_min = std::min(auto_min, automatic.Evaluate(i / 100.0f));
    clamped_min = std::min(clamped_min, clamped.Evaluate(i / 100.0f));
  }
  EXPECT_LT(auto_min, -0.01f);   // auto overshoots ...
  EXPECT_GE(clamped_min, 0.0f);  // ... auto-clamped does not
}

// Random keys (seeded): every sample of an auto-clamped curve lies between
// the values of the keys bounding its segment, monotone data or not.
void ExpectNoOvershoot(bool monotone, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dt(0.05f, 2.0f);
  std::uniform_real_distribution<float> dv(monotone ? 0.0f : -3.0f, 3.0f);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<Key> keys;
    float t = 0.0f, v = 0.0f;
    for (int i = 0; i < 12; ++i) {
      keys.push_back(MakeKey(t, v));
      t += dt(rng);
      v += dv(rng);
    }
    Curve c(keys);
    for (int s = 0; s + 1 < c.KeyCount(); ++s) {
      const float lo = std::min(c.key(s).value, c.key(s + 1).value);
      const float hi = std::max(c.key(s).value, c.key(s + 1).value);
      const float span = c.key(s + 1).time - c.key(s).time;
      for (int i = 0; i <= 50; ++i) {
        const float x = c.key(s).time + span * i / 50.0f;
        const float y = c.Evaluate(x);
        EXPECT_GE(y, lo - 1e-5f) << "trial " << trial << " segment " << s;
        EXPECT_LE(y, hi + 1e-5f) << "trial " << trial << " segment " << s;
      }
    }
  }
}

TEST(Handles, AutoClampedNeverOvershootsOnRandomMonotoneData) {
  ExpectNoOvershoot(true, 7);
}
TEST(Handles, AutoClampedNeverOvershootsOnRandomData) {
  ExpectNoOvershoot(false, 8);
}

TEST(Handles, AlignedFollowsTheOppositeHandleKeepingItsLength) {
  Key k = Free(1.0f, 1.0f, {0.5f, 0.0f}, {1.5f, 1.0f});
  k.right_type = HandleType::kAligned;
  // Left offset (-0.5, -1); the right handle (length 0.5) turns to (0.5, 1) / |.| * 0.5.
  Curve c({MakeKey(0.0f, 0.0f), k, MakeKey(2.0f, 2.0f)});
  const Key& r = c.key(1);
  EXPECT_NEAR(Collinearity(r), 0.0f, 1e-6);
  EXPECT_NEAR(glm::length(r.right_handle - glm::vec2(1, 1)), 0.5f, 1e-6);
  EXPECT_NEAR(r.right_handle.x, 1.0f + 0.5f / std::sqrt(5.0f), 1e-6);
  EXPECT_NEAR(r.right_handle.y, 1.0f + 1.0f / std::sqrt(5.0f), 1e-6);
  EXPECT_EQ(r.left_handle, glm::vec2(0.5f, 0.0f));  // the free handle is untouched
}

TEST(Handles, BothAlignedTheLeftFollowsTheRight) {
  Key k = Free(1.0f, 1.0f, {0.0f, 1.0f}, {1.5f, 2.0f});
  k.left_type = k.right_type = HandleType::kAligned;
  Curve c({MakeKey(0.0f, 0.0f), k, MakeKey(2.0f, 2.0f)});
  const Key& r = c.key(1);
  EXPECT_EQ(r.right_handle, glm::vec2(1.5f, 2.0f));
  EXPECT_NEAR(Collinearity(r), 0.0f, 1e-6);
  EXPECT_NEAR(glm::length(r.left_handle - glm::vec2(1, 1)), 1.0f, 1e-6);
  EXPECT_LT(r.left_handle.x, 1.0f);
}

TEST(Handles, MovingAnAutoHandleMakesThePairAlignedAndCollinear) {
  Curve c({MakeKey(0, 0), MakeKey(1, 1), MakeKey(2, 0.5f)});
  const float right_length = glm::length(c.key(1).right_handle - glm::vec2(1, 1));
  c.MoveHandle(1, /*left=*/true, {0.6f, 0.2f});
  const Key& k = c.key(1);
  EXPECT_EQ(k.left_type, HandleType::kAligned);
  EXPECT_EQ(k.right_type, HandleType::kAligned);
  EXPECT_EQ(k.left_handle, glm::vec2(0.6f, 0.2f));
  EXPECT_NEAR(Collinearity(k), 0.0f, 1e-6);
  EXPECT_NEAR(glm::length(k.right_handle - glm::vec2(1, 1)), right_length, 1e-6);
  // The tangent continues the left handle: slope 0.8 / 0.4 = 2.
  EXPECT_NEAR((k.right_handle.y - 1.0f) / (k.right_handle.x - 1.0f), 2.0f, 1e-5);
}

TEST(Handles, MovingAVectorHandleFreesIt) {
  Curve c({Typed(0, 0, HandleType::kVector), Typed(1, 1, HandleType::kVector),
           Typed(2, 0, HandleType::kVector)});
  c.MoveHandle(1, /*left=*/false, {1.2f, 3.0f});
  EXPECT_EQ(c.key(1).right_type, HandleType::kFree);
  EXPECT_EQ(c.key(1).left_type, HandleType::kVector);
  EXPECT_EQ(c.key(1).right_handle, glm::vec2(1.2f, 3.0f));
  EXPECT_FLOAT_EQ(c.key(1).left_handle.x, 2.0f / 3.0f);
}

TEST(Handles, HandleTimesAreClampedIntoTheirSegmentKeepingTheSlope) {
  // The right handle of key 0 reaches past key 1 (t = 1): shrunk along its
  // direction to t = 1, slope 2 kept. A left handle pointing forward in time
  // is pulled onto the key's time.
  Curve c({Free(0.0f, 0.0f, {-1, 0}, {3.0f, 6.0f}), Free(1.0f, 1.0f, {1.5f, 2.0f}, {1.2f, 1.0f})});
  EXPECT_FLOAT_EQ(c.key(0).right_handle.x, 1.0f);
  EXPECT_FLOAT_EQ(c.key(0).right_handle.y, 2.0f);
  EXPECT_FLOAT_EQ(c.key(1).left_handle.x, 1.0f);
  EXPECT_FLOAT_EQ(c.key(1).left_handle.y, 2.0f);
  // The segment stays a function of time: samples increase with x along u.
  for (int i = 0; i <= 20; ++i) {
    const Point q =
        DeCasteljau({0, 0}, c.key(0).right_handle, c.key(1).left_handle, {1, 1}, i / 20.0);
    EXPECT_NEAR(c.Evaluate(static_cast<float>(q.x)), q.y, 1e-4);
  }
}

TEST(Handles, RecalculateIsIdempotent) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const HandleType types[] = {HandleType::kFree, HandleType::kAligned, HandleType::kVector,
                              HandleType::kAuto, HandleType::kAutoClamped};
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Key> keys;
    float t = 0.0f;
    for (int i = 0; i < 8; ++i) {
      Key k = MakeKey(t, unit(rng) * 4.0f - 2.0f);
      k.left_type = types[rng() % 5];
      k.right_type = types[rng() % 5];
      k.left_handle = {t - unit(rng) * 2.0f, unit(rng) * 4.0f - 2.0f};
      k.right_handle = {t + unit(rng) * 2.0f, unit(rng) * 4.0f - 2.0f};
      keys.push_back(k);
      t += 0.1f + unit(rng);
    }
    Curve c(keys);
    Curve again = c;
    again.RecalculateHandles();
    EXPECT_EQ(again, c) << "trial " << trial;
    // And the contract: every handle's time inside its segment.
    for (int i = 0; i < c.KeyCount(); ++i) {
      EXPECT_LE(c.key(i).left_handle.x, c.key(i).time);
      EXPECT_GE(c.key(i).right_handle.x, c.key(i).time);
      if (i > 0) {
        EXPECT_GE(c.key(i).left_handle.x, c.key(i - 1).time);
      }
      if (i + 1 < c.KeyCount()) {
        EXPECT_LE(c.key(i).right_handle.x, c.key(i + 1).time);
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Extrapolation

TEST(Extrapolation, ConstantHoldsTheEndValues) {
  Curve c(
      {MakeKey(1.0f, 2.0f, Interpolation::kLinear), MakeKey(2.0f, 4.0f, Interpolation::kLinear)});
  EXPECT_EQ(c.Evaluate(-3.0f), 2.0f);
  EXPECT_EQ(c.Evaluate(10.0f), 4.0f);
}

TEST(Extrapolation, LinearContinuesTheEndSegments) {
  Curve c({MakeKey(1.0f, 2.0f, Interpolation::kLinear), MakeKey(2.0f, 4.0f, Interpolation::kLinear),
           MakeKey(3.0f, 3.0f, Interpolation::kLinear)});
  c.set_extrapolation(Extrapolation::kLinear);
  EXPECT_FLOAT_EQ(c.Evaluate(0.0f), 0.0f);  // slope 2 back from (1, 2)
  EXPECT_FLOAT_EQ(c.Evaluate(5.0f), 1.0f);  // slope -1 on from (3, 3)
}

TEST(Extrapolation, LinearFollowsTheBezierEndHandles) {
  Curve c({MakeKey(0.0f, 0.0f), MakeKey(1.0f, 1.0f), MakeKey(2.0f, 3.0f)});
  c.set_extrapolation(Extrapolation::kLinear);
  // Auto-clamped end keys under linear extrapolation take the end segments'
  // slopes: 1 before, 2 after.
  EXPECT_NEAR(c.Evaluate(-1.0f), -1.0f, 1e-6);
  EXPECT_NEAR(c.Evaluate(3.0f), 5.0f, 1e-5);
  // A free outer handle sets the slope itself.
  Curve f({Free(0.0f, 0.0f, {-1.0f, 3.0f}, {0.3f, 0.0f}),
           Free(1.0f, 1.0f, {0.7f, 1.0f}, {2.0f, 1.5f})});
  f.set_extrapolation(Extrapolation::kLinear);
  EXPECT_FLOAT_EQ(f.Evaluate(-2.0f), 6.0f);  // slope -3
  EXPECT_FLOAT_EQ(f.Evaluate(3.0f), 2.0f);   // slope 0.5
}

TEST(Extrapolation, LinearAfterAConstantSegmentIsFlat) {
  Curve c({MakeKey(0.0f, 0.0f, Interpolation::kConstant),
           MakeKey(1.0f, 1.0f, Interpolation::kConstant)});
  c.set_extrapolation(Extrapolation::kLinear);
  EXPECT_EQ(c.Evaluate(-1.0f), 0.0f);
  EXPECT_EQ(c.Evaluate(2.0f), 1.0f);
}

TEST(Extrapolation, CycleRepeatsTheKeyRange) {
  Curve c({MakeKey(1.0f, 0.0f), MakeKey(1.5f, 2.0f, Interpolation::kLinear), MakeKey(2.0f, 1.0f),
           MakeKey(3.0f, 0.0f)});
  c.set_extrapolation(Extrapolation::kCycle);
  for (float t : {1.0f, 1.2f, 1.5f, 1.75f, 2.5f, 2.9f}) {
    for (int k : {-3, -1, 1, 2, 5}) {
      EXPECT_NEAR(c.Evaluate(t + 2.0f * k), c.Evaluate(t), 1e-5) << t << " + " << 2 * k;
    }
  }
  EXPECT_NEAR(c.Evaluate(1.75f + 2.0f), 1.5f, 1e-5);  // on the linear segment
}

TEST(Extrapolation, CycleMakesTheLoopSeamSmooth) {
  // With equal first and last values the end keys' auto handles see the
  // wrapped neighbours, so the slope is continuous across the seam.
  Curve c({MakeKey(0.0f, 0.0f), MakeKey(1.0f, 1.0f), MakeKey(2.0f, 0.0f), MakeKey(3.0f, -1.0f),
           MakeKey(4.0f, 0.0f)});
  c.set_extrapolation(Extrapolation::kCycle);
  const float h = 1e-2f;
  const float before = (c.Evaluate(4.0f) - c.Evaluate(4.0f - h)) / h;
  const float after = (c.Evaluate(0.0f + h) - c.Evaluate(0.0f)) / h;
  EXPECT_NEAR(before, after, 0.05f);
  EXPECT_GT(after, 0.5f);  // not flat: the cycle continues the rise
}

// ---------------------------------------------------------------------------
// CurveCursor

Curve MixedCurve(unsigned seed, Extrapolation e) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<Key> keys;
  float t = 0.0f;
  for (int i = 0; i < 40; ++i) {
    Key k;
    switch (rng() % 4) {
      case 0:
        k = MakeKey(t, unit(rng), Interpolation::kConstant);
        break;
      case 1:
        k = MakeKey(t, unit(rng), Interpolation::kLinear);
        break;
      case 2:
        k = MakeKey(t, unit(rng));
        break;
      default:
        k = MakeEasedKey(t, unit(rng), EasingAt(static_cast<int>(rng() % kEasingCount)));
    }
    keys.push_back(k);
    t += 0.01f + unit(rng) * 0.3f;
  }
  Curve c(keys);
  c.set_extrapolation(e);
  return c;
}

TEST(CurveCursor, MatchesEvaluateForwardBackwardAndRandom) {
  for (Extrapolation e :
       {Extrapolation::kConstant, Extrapolation::kLinear, Extrapolation::kCycle}) {
    const Curve c = MixedCurve(5, e);
    const float lo = c.StartTime() - 1.0f, hi = c.EndTime() + 1.0f;
    CurveCursor forward(c), backward(c), random(c);
    for (int i = 0; i <= 2000; ++i) {
      const float t = lo + (hi - lo) * i / 2000.0f;
      ASSERT_EQ(forward.Evaluate(t), c.Evaluate(t)) << "forward t=" << t;
      const float tb = hi - (hi - lo) * i / 2000.0f;
      ASSERT_EQ(backward.Evaluate(tb), c.Evaluate(tb)) << "backward t=" << tb;
    }
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> pick(lo, hi);
    for (int i = 0; i < 2000; ++i) {
      const float t = pick(rng);
      ASSERT_EQ(random.Evaluate(t), c.Evaluate(t)) << "random t=" << t;
    }
    // Exactly on every key time, both directions.
    CurveCursor on_keys(c);
    for (int i = 0; i < c.KeyCount(); ++i) {
      ASSERT_EQ(on_keys.Evaluate(c.key(i).time), c.Evaluate(c.key(i).time));
    }
    for (int i = c.KeyCount() - 1; i >= 0; --i) {
      ASSERT_EQ(on_keys.Evaluate(c.key(i).time), c.Evaluate(c.key(i).time));
    }
  }
}

TEST(CurveCursor, HandlesEmptyAndSingleKeyCurves) {
  Curve empty;
  CurveCursor a(empty);
  EXPECT_EQ(a.Evaluate(1.0f), 0.0f);
  Curve one({MakeKey(1.0f, 4.0f)});
  CurveCursor b(one);
  EXPECT_EQ(b.Evaluate(-1.0f), 4.0f);
  EXPECT_EQ(b.Evaluate(3.0f), 4.0f);
}

// ---------------------------------------------------------------------------
// Storage: shared copy on write, and the sampled form of captures

// A capture's channel as the BVH importer makes it: a linear key per frame.
Curve CaptureCurve(float start, float rate, int frames) {
  std::vector<Key> keys;
  for (int f = 0; f < frames; ++f) {
    const float t = Curve::SampleTime(start, rate, static_cast<size_t>(f));
    keys.push_back(
        MakeKey(t, std::sin(3.0f * t) + 0.2f * std::cos(17.0f * t), Interpolation::kLinear));
  }
  return Curve(std::move(keys));
}

// The same keys in the ordinary keyed form: any edit expands a sampled
// curve, and replacing a key by itself changes nothing else.
Curve Keyed(const Curve& c) {
  Curve k = c;
  k.SetKey(0, c.key(0));
  return k;
}

TEST(CurveStorage, ACopyIsUnchangedByEditsMadeAfterIt) {
  Curve c({MakeKey(0.0f, 0.0f), MakeKey(1.0f, 1.0f), MakeKey(2.0f, 0.0f)});
  const Curve snapshot = c;
  const std::vector<Key> before = snapshot.keys();
  c.InsertKey(MakeKey(1.5f, 4.0f));
  c.SetKey(0, MakeKey(0.25f, -1.0f));
  c.MoveHandle(1, false, {1.2f, 3.0f});
  c.set_extrapolation(Extrapolation::kLinear);
  EXPECT_EQ(snapshot.keys(), before);
  EXPECT_EQ(snapshot.extrapolation(), Extrapolation::kConstant);
  EXPECT_EQ(snapshot.Evaluate(1.5f), Curve(before).Evaluate(1.5f));
  EXPECT_EQ(c.KeyCount(), 4);
  // The other way round: editing the copy leaves the original alone.
  Curve copy = c;
  copy.RemoveKey(0);
  EXPECT_EQ(c.KeyCount(), 4);
  EXPECT_EQ(copy.KeyCount(), 3);
}

TEST(CurveStorage, APerFrameLinearCaptureIsHeldSampled) {
  const Curve c = CaptureCurve(0.0f, 120.0f, 1000);
  ASSERT_TRUE(c.IsSampled());
  EXPECT_EQ(c.SampleRate(), 120.0f);
  EXPECT_EQ(c.SampleStart(), 0.0f);
  EXPECT_EQ(c.KeyBytes(), 4000u);  // 4 bytes a key
  EXPECT_EQ(Keyed(c).KeyBytes(), 1000u * sizeof(Key));
  EXPECT_TRUE(CaptureCurve(2.5f, 29.97f, 100).IsSampled());
  EXPECT_EQ(CaptureCurve(2.5f, 29.97f, 100).SampleRate(), 29.97f);
  // Too few keys, a gap, a bezier key: ordinary keys.
  EXPECT_FALSE(CaptureCurve(0.0f, 120.0f, Curve::kMinSampledKeys - 1).IsSampled());
  Curve gap = Keyed(CaptureCurve(0.0f, 120.0f, 40));
  gap.RemoveKey(20);
  EXPECT_FALSE(Curve(gap.keys()).IsSampled());
  std::vector<Key> keys = CaptureCurve(0.0f, 120.0f, 40).keys();
  keys[7].interpolation = Interpolation::kBezier;
  EXPECT_FALSE(Curve(keys).IsSampled());
}

TEST(CurveStorage, SampledFormEvaluatesAsTheKeysItReplaced) {
  for (const Extrapolation e :
       {Extrapolation::kConstant, Extrapolation::kLinear, Extrapolation::kCycle}) {
    Curve sampled = CaptureCurve(0.75f, 120.0f, 500);
    sampled.set_extrapolation(e);
    ASSERT_TRUE(sampled.IsSampled());
    const Curve keyed = Keyed(sampled);
    ASSERT_FALSE(keyed.IsSampled());
    ASSERT_EQ(keyed.KeyCount(), sampled.KeyCount());
    // Every key, handles included, without building the key vector first.
    for (int i = 0; i < sampled.KeyCount(); ++i) ASSERT_EQ(sampled.key(i), keyed.key(i)) << i;
    EXPECT_TRUE(sampled == keyed);
    EXPECT_EQ(sampled.keys(), keyed.keys());
    // Before, inside (on and between keys) and after the keys.
    CurveCursor cs(sampled), ck(keyed);
    for (float t = -1.0f; t < 7.0f; t += 0.0013f) {
      ASSERT_NEAR(sampled.Evaluate(t), keyed.Evaluate(t), 1e-6f) << t;
      ASSERT_EQ(sampled.FindSegment(t), keyed.FindSegment(t)) << t;
      ASSERT_NEAR(cs.Evaluate(t), ck.Evaluate(t), 1e-6f) << t;
    }
    for (int i = 0; i < sampled.KeyCount(); ++i) {
      ASSERT_EQ(sampled.Evaluate(sampled.KeyTime(i)), keyed.key(i).value);
    }
  }
}

TEST(CurveStorage, EditingASampledCurveTurnsItIntoKeys) {
  Curve c = CaptureCurve(0.0f, 60.0f, 100);
  const Curve before = c;
  c.SetKey(10, MakeKey(c.KeyTime(10), 5.0f, Interpolation::kLinear));
  EXPECT_FALSE(c.IsSampled());
  EXPECT_EQ(c.KeyCount(), 100);
  EXPECT_EQ(c.KeyValue(10), 5.0f);
  EXPECT_EQ(c.key(50), before.key(50));  // far from the edit: same key, same handles
  // The copy taken before the edit is still the sampled capture.
  EXPECT_TRUE(before.IsSampled());
  EXPECT_NE(before.KeyValue(10), 5.0f);
}

}  // namespace
}  // namespace kinevo::core
