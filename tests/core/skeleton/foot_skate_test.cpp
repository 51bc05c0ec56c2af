#include "core/skeleton/foot_skate.h"

#include <gtest/gtest.h>

#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core {
namespace {

// A root that translates, with a foot 0.9 m below it.
Skeleton Leg() {
  SkeletonBuilder b;
  b.AddJoint("hips", -1, {0, 0.9f, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ,
             {{DofKind::kTranslateX, -10, 10, 0}, {DofKind::kTranslateY, -10, 10, 0}});
  b.AddJoint("foot", 0, {0, -0.9f, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ, {});
  return b.Build().value();
}

// Frames of (tx, ty) at 10 fps.
BakedClip Frames(const std::vector<std::pair<float, float>>& xy) {
  std::vector<float> v;
  for (auto [x, y] : xy) v.insert(v.end(), {x, y});
  return BakedClip::FromFrames(10.0f, 2, {}, v).value();
}

TEST(FootSkate, RefusesAMissingJointAndShortClips) {
  EXPECT_EQ(MeasureFootSkate(Leg(), Frames({{0, 0}, {0, 0}}), "toe").message(),
            "foot skate: no joint 'toe'");
  EXPECT_EQ(MeasureFootSkate(Leg(), Frames({{0, 0}}), "foot").message(),
            "foot skate: the clip has fewer than 2 frames");
}

TEST(FootSkate, APlantedFootDoesNotSkate) {
  auto s =
      MeasureFootSkate(Leg(), Frames({{0, 0}, {0, 0}, {0, 0.5f}, {0.3f, 0.5f}, {0.3f, 0}}), "foot");
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_DOUBLE_EQ(s->speed, 0.0);
  EXPECT_DOUBLE_EQ(s->contact_fraction, 0.25);  // 1 pair of 4 on the floor
}

TEST(FootSkate, ASlidingFootSkatesAtItsSpeed) {
  // 1 cm per frame along X at 10 fps on the floor: 0.1 m/s; the lifted
  // frames' 0.3 m move does not count.
  auto s = MeasureFootSkate(
      Leg(), Frames({{0, 0}, {0.01f, 0}, {0.02f, 0}, {0.02f, 0.4f}, {0.32f, 0.4f}}), "foot");
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_NEAR(s->speed, 0.1, 1e-5);
  EXPECT_DOUBLE_EQ(s->contact_fraction, 0.5);
}

}  // namespace
}  // namespace kinevo::core
