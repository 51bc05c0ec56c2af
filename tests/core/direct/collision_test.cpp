#include "core/direct/collision.h"

#include <gtest/gtest.h>

#include <cmath>

namespace kinevo::core::direct {
namespace {

TEST(SegmentDistance, KnownGeometries) {
  // Crossing at right angles, 0.3 apart in Y.
  EXPECT_NEAR(SegmentDistance({-1, 0, 0}, {1, 0, 0}, {0, 0.3f, -1}, {0, 0.3f, 1}), 0.3f, 1e-6f);
  // Parallel, overlapping.
  EXPECT_NEAR(SegmentDistance({0, 0, 0}, {2, 0, 0}, {1, 0.5f, 0}, {3, 0.5f, 0}), 0.5f, 1e-6f);
  // Collinear, end to end with a 0.25 gap.
  EXPECT_NEAR(SegmentDistance({0, 0, 0}, {1, 0, 0}, {1.25f, 0, 0}, {2, 0, 0}), 0.25f, 1e-6f);
  // A point (degenerate segment) beside a segment's end.
  EXPECT_NEAR(SegmentDistance({0, 0, 0}, {0, 0, 0}, {3, 4, 0}, {3, 9, 0}), 5.0f, 1e-6f);
}

// A stick figure standing at x: root at hip height, trunk to the head, one
// arm from the root to a hand at (x + reach, 1.3).
BodyPose Figure(float x, float reach) {
  return {{{x, 1.0f, 0.0f}, {x, 1.75f, 0.0f}, {x + reach, 1.3f, 0.0f}}};
}
BodyShape FigureShape() {
  BodyShape s;
  s.child = {1, 2};
  s.parent_of = {0, 0};
  s.radius = {0.12f, 0.045f};
  s.root = 0;
  return s;
}

TEST(TestContact, ArmsReachingIntoEachOtherHit) {
  const BodyShape shape = FigureShape();
  const ContactTest c = TestContact(shape, Figure(0.0f, 0.6f), shape, Figure(0.8f, -0.55f), 0.875f);
  EXPECT_TRUE(c.roots_close);
  EXPECT_TRUE(c.touching);
  EXPECT_LT(c.gap, 0.0f);
}

TEST(TestContact, AHandJustShortOfTheTrunkIsANearMiss) {
  const BodyShape shape = FigureShape();
  // A's hand at x = 0.6 against B's trunk at x = 0.8: 0.2 between the axes,
  // 0.165 of radii, so 35 mm of air.
  const ContactTest c = TestContact(shape, Figure(0.0f, 0.6f), shape, Figure(0.8f, 0.5f), 0.875f);
  EXPECT_TRUE(c.roots_close);
  EXPECT_FALSE(c.touching);
  EXPECT_NEAR(c.gap, 0.035f, 1e-5f);
}

TEST(TestContact, RootsFartherThanDmaxAreNotTested) {
  const BodyShape shape = FigureShape();
  // The arms would overlap, but the roots are 0.9 m apart (> d_max).
  const ContactTest c = TestContact(shape, Figure(0.0f, 0.6f), shape, Figure(0.9f, -0.6f), 0.875f);
  EXPECT_FALSE(c.roots_close);
  EXPECT_FALSE(c.touching);
  EXPECT_TRUE(std::isinf(c.gap));
}

}  // namespace
}  // namespace kinevo::core::direct
