// The one key-move rule (core/curve/key_move.h): invalid inputs first, then
// shifting, keys crossing each other, collisions, handle clamping, and a
// seeded property: the generic form with a shift equals the (dt, dv) form.
#include "core/curve/key_move.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

Curve ThreeKeys() {
  return Curve({MakeKey(0.0f, 0.0f), MakeKey(1.0f, 2.0f), MakeKey(2.0f, 1.0f)});
}

TEST(MoveKeys, AnEmptyListFails) {
  const Expected<Curve> r = MoveKeys(ThreeKeys(), std::vector<int>{}, 0.5f, 0.0f);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "no keys selected");
}

TEST(MoveKeys, AnIndexOutOfRangeFails) {
  const Expected<Curve> high = MoveKeys(ThreeKeys(), std::vector<int>{3}, 0.5f, 0.0f);
  ASSERT_FALSE(high.ok());
  EXPECT_EQ(high.message(), "key 3 does not exist (the curve has 3 keys)");
  const Expected<Curve> negative = MoveKeys(ThreeKeys(), std::vector<int>{-1}, 0.5f, 0.0f);
  ASSERT_FALSE(negative.ok());
  EXPECT_EQ(negative.message(), "key -1 does not exist (the curve has 3 keys)");
  const Expected<Curve> empty = MoveKeys(Curve(), std::vector<int>{0}, 0.5f, 0.0f);
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.message(), "key 0 does not exist (the curve has 0 keys)");
}

TEST(MoveKeys, AnIndexListedTwiceFails) {
  const Expected<Curve> r = MoveKeys(ThreeKeys(), std::vector<int>{1, 0, 1}, 0.5f, 0.0f);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "key 1 is listed twice");
}

TEST(MoveKeys, ANonFiniteOffsetFails) {
  const Expected<Curve> t = MoveKeys(ThreeKeys(), std::vector<int>{0}, NAN, 0.0f);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.message(), "the offset is not finite");
  const Expected<Curve> v = MoveKeys(ThreeKeys(), std::vector<int>{0}, 0.0f, INFINITY);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.message(), "the offset is not finite");
}

TEST(MoveKeys, ShiftsKeysWithTheirHandlesAndKeepsTheRest) {
  Curve c = ThreeKeys();
  c.set_extrapolation(Extrapolation::kLinear);
  const Expected<Curve> r = MoveKeys(c, std::vector<int>{1}, 0.25f, 0.5f);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->KeyCount(), 3);
  EXPECT_EQ(r->key(0).time, 0.0f);
  EXPECT_EQ(r->key(1).time, 1.25f);
  EXPECT_EQ(r->key(1).value, 2.5f);
  EXPECT_EQ(r->key(2).time, 2.0f);
  EXPECT_EQ(r->extrapolation(), Extrapolation::kLinear);
  // A free key keeps its handle offsets exactly: they travel with the key.
  Key free = MakeKey(1.0f, 2.0f);
  free.left_type = free.right_type = HandleType::kFree;
  free.left_handle = {0.8f, 1.5f};
  free.right_handle = {1.2f, 2.5f};
  const Curve f({MakeKey(0.0f, 0.0f), free, MakeKey(2.0f, 1.0f)});
  const Expected<Curve> moved = MoveKeys(f, std::vector<int>{1}, 0.25f, 0.5f);
  ASSERT_TRUE(moved.ok());
  EXPECT_FLOAT_EQ(moved->key(1).left_handle.x, 1.05f);
  EXPECT_FLOAT_EQ(moved->key(1).left_handle.y, 2.0f);
  EXPECT_FLOAT_EQ(moved->key(1).right_handle.x, 1.45f);
  EXPECT_FLOAT_EQ(moved->key(1).right_handle.y, 3.0f);
}

TEST(MoveKeys, KeysCrossingTheirNeighboursResort) {
  // Key 0 jumps past both others; keys 1 and 2 swap order.
  const Expected<Curve> r = MoveKeys(ThreeKeys(), std::vector<int>{0}, 2.5f, 0.0f);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->KeyCount(), 3);
  EXPECT_EQ(r->key(0).time, 1.0f);
  EXPECT_EQ(r->key(1).time, 2.0f);
  EXPECT_EQ(r->key(2).time, 2.5f);
  EXPECT_EQ(r->key(2).value, 0.0f);
  // Two moved keys crossing each other keep their own values.
  const Expected<Curve> both = MoveKeys(ThreeKeys(), std::vector<int>{2, 0}, 0.5f, 0.0f);
  ASSERT_TRUE(both.ok());
  ASSERT_EQ(both->KeyCount(), 3);
  EXPECT_EQ(both->key(0).time, 0.5f);
  EXPECT_EQ(both->key(0).value, 0.0f);
  EXPECT_EQ(both->key(1).time, 1.0f);
  EXPECT_EQ(both->key(2).time, 2.5f);
}

TEST(MoveKeys, AMovedKeyLandingOnAStillKeyReplacesIt) {
  const Expected<Curve> r = MoveKeys(ThreeKeys(), std::vector<int>{0}, 1.0f, 0.0f);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->KeyCount(), 2);
  EXPECT_EQ(r->key(0).time, 1.0f);
  EXPECT_EQ(r->key(0).value, 0.0f);  // the moved key's value, not 2
}

TEST(MoveKeys, WhereMovedKeysMeetTheHigherIndexWins) {
  // Keys 0 and 1 both land at t = 2 (0 by +2, 1 by +1): the generic form
  // lets each key move differently.
  const Expected<Curve> r = MoveKeys(ThreeKeys(), std::vector<int>{1, 0}, [](const Key& key) {
    Key k = key;
    k.time = 2.0f;
    return k;
  });
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->KeyCount(), 1);
  EXPECT_EQ(r->key(0).value, 2.0f);  // key 1's value: inserted last
}

TEST(MoveKeys, HandlesAreClampedIntoTheirSegment) {
  // A free key with long handles moved next to a neighbour: its right handle
  // may not reach past the neighbour (the segment stays a function of time).
  Key wide = MakeKey(0.5f, 1.0f);
  wide.left_type = wide.right_type = HandleType::kFree;
  wide.left_handle = {0.1f, 1.0f};
  wide.right_handle = {0.9f, 1.0f};
  const Curve c({MakeKey(0.0f, 0.0f), wide, MakeKey(2.0f, 0.0f)});
  const Expected<Curve> r = MoveKeys(c, std::vector<int>{1}, 1.3f, 0.0f);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->KeyCount(), 3);
  EXPECT_FLOAT_EQ(r->key(1).time, 1.8f);
  EXPECT_LE(r->key(1).right_handle.x, 2.0f);
  EXPECT_GE(r->key(1).left_handle.x, 0.0f);
  EXPECT_LT(r->key(1).right_handle.x, 1.8f + 0.4f);  // clamped, not 2.2
}

TEST(MoveKeys, AutoClampedNeighboursFollowTheMove) {
  const Curve c = ThreeKeys();
  const Expected<Curve> r = MoveKeys(c, std::vector<int>{2}, 0.0f, 3.0f);
  ASSERT_TRUE(r.ok());
  // Key 1 was an extreme (2 between 0 and 1): flat. With key 2 at 4 it no
  // longer is, so its auto-clamped handles tilt upwards.
  EXPECT_FLOAT_EQ(c.key(1).right_handle.y, 2.0f);
  EXPECT_GT(r->key(1).right_handle.y, 2.0f);
}

TEST(MoveKeysRandom, TheShiftEqualsTheGenericFormWithAShift) {
  std::mt19937 rng(20261220);
  std::uniform_real_distribution<float> offset(-1.5f, 1.5f);
  std::uniform_int_distribution<int> count(1, 8);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<Key> keys;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) keys.push_back(MakeKey(0.25f * i, offset(rng)));
    const Curve c(keys);
    std::vector<int> indices;
    for (int i = 0; i < n; ++i) {
      if (rng() % 2) indices.push_back(i);
    }
    if (indices.empty()) indices.push_back(n - 1);
    std::shuffle(indices.begin(), indices.end(), rng);
    // Multiples of a frame so collisions happen often.
    const float dt = std::round(offset(rng) * 8.0f) / 8.0f;
    const float dv = offset(rng);
    const Expected<Curve> a = MoveKeys(c, indices, dt, dv);
    const Expected<Curve> b = MoveKeys(c, indices, [&](const Key& key) {
      Key k = key;
      k.time += dt;
      k.value += dv;
      k.left_handle += glm::vec2(dt, dv);
      k.right_handle += glm::vec2(dt, dv);
      return k;
    });
    ASSERT_TRUE(a.ok());
    ASSERT_TRUE(b.ok());
    ASSERT_EQ(*a, *b) << "trial " << trial;
    for (int i = 1; i < a->KeyCount(); ++i) ASSERT_LT(a->key(i - 1).time, a->key(i).time);
  }
}

}  // namespace
}  // namespace kinevo::core
