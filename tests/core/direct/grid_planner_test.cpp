#include "core/direct/grid_planner.h"

#include <gtest/gtest.h>

#include <cmath>

namespace kinevo::core::direct {
namespace {

DirectProp Wall(float x, float z, float width, float depth, const char* name = "wall") {
  DirectProp p;
  p.name = name;
  p.kind = PropKind::kBarrier;
  p.xz = {x, z};
  p.width = width;
  p.depth = depth;
  p.height = 1.0f;
  return p;
}

bool Clear(const std::vector<DirectProp>& props, glm::vec2 a, glm::vec2 b, float radius) {
  for (int k = 0; k <= 400; ++k)
    for (const DirectProp& p : props)
      if (p.Contains(a + (b - a) * (k / 400.0f), radius - 1e-3f)) return false;
  return true;
}

TEST(PlanGridPath, RefusesBadOptions) {
  GridPlanOptions o;
  o.cell = 0.01f;
  EXPECT_EQ(PlanGridPath({}, {0, 0}, {5, 0}, o).message(),
            "plan path: the cell size must be in [0.05, 2] m");
  o = {};
  o.radius = -1.0f;
  EXPECT_EQ(PlanGridPath({}, {0, 0}, {5, 0}, o).message(),
            "plan path: the character's radius must be in [0, 2] m");
  o = {};
  o.max_cells = 1000;
  EXPECT_EQ(PlanGridPath({}, {0, 0}, {500, 0}, o).message(),
            "plan path: the area is 2524 x 24 cells of 0.20 m, over the limit of 1000");
  EXPECT_EQ(PlanGridPath({}, {0, 0}, {0.1f, 0}).message(),
            "plan path: the goal (0.10, 0.00) is within one cell of the start");
}

TEST(PlanGridPath, OpenGroundIsOneStraightSegment) {
  auto plan = PlanGridPath({}, {-3, 1}, {4, -2});
  ASSERT_TRUE(plan.ok()) << plan.message();
  ASSERT_EQ(plan->points.size(), 2u);
  EXPECT_EQ(plan->points.front(), glm::vec2(-3, 1));
  EXPECT_EQ(plan->points.back(), glm::vec2(4, -2));
  EXPECT_NEAR(plan->length, std::hypot(7.0f, 3.0f), 1e-4f);
}

TEST(PlanGridPath, GoesAroundAWallByTheShortestWay) {
  // A wall 4 m wide across the straight line; grown by the radius it is the
  // box |x| <= 2.3, |z| <= 0.4. The shortest way round touches two of its
  // corners: start -> (2.3, -0.4) -> (2.3, 0.4) -> goal (or the mirror).
  const std::vector<DirectProp> props = {Wall(0, 0, 4.0f, 0.2f)};
  GridPlanOptions o;
  o.radius = 0.3f;
  auto plan = PlanGridPath(props, {0, -3}, {0, 3}, o);
  ASSERT_TRUE(plan.ok()) << plan.message();
  const float shortest = 2.0f * std::hypot(2.3f, 2.6f) + 0.8f;
  EXPECT_GE(plan->length, shortest - 1e-3f);
  EXPECT_LE(plan->length, shortest + o.cell);  // within one cell of the optimum
  EXPECT_LT(plan->length, plan->grid_length);  // smoothing shortened the cell path
  EXPECT_GE(plan->points.size(), 3u);
  EXPECT_LE(plan->points.size(), 5u);  // a few points, not one per cell
  for (size_t k = 1; k < plan->points.size(); ++k)
    EXPECT_TRUE(Clear(props, plan->points[k - 1], plan->points[k], o.radius)) << k;
  for (size_t k = 1; k + 1 < plan->points.size(); ++k)  // the corners lie off the wall's end
    EXPECT_GE(std::abs(plan->points[k].x), 2.3f - 1e-3f) << k;
}

TEST(PlanGridPath, RefusesABlockedGoal) {
  const std::vector<DirectProp> props = {Wall(0, 0, 4.0f, 0.2f)};
  EXPECT_EQ(PlanGridPath(props, {0, -3}, {1.0f, 0.3f}).message(),
            "plan path: the goal (1.00, 0.30) is inside barrier 'wall' grown by the character's "
            "radius; pick a free spot");
}

TEST(PlanGridPath, RefusesAGoalClosedOff) {
  // Four walls round the goal: a pen of 2 x 2 m with no gap.
  const std::vector<DirectProp> props = {Wall(0, 1, 2.4f, 0.2f, "n"), Wall(0, -1, 2.4f, 0.2f, "s"),
                                         Wall(1, 0, 0.2f, 2.4f, "e"), Wall(-1, 0, 0.2f, 2.4f, "w")};
  EXPECT_EQ(PlanGridPath(props, {-4, 0}, {0, 0}).message(),
            "plan path: no path from (-4.00, 0.00) to (0.00, 0.00): the props close it off (a "
            "character needs 60 cm of room)");
}

TEST(PlanGridPath, DoorsAreOpeningsUnlessAskedToBlock) {
  DirectProp door = Wall(0, 0, 1.0f, 0.2f, "door");
  door.kind = PropKind::kDoor;
  auto through = PlanGridPath(std::vector<DirectProp>{door}, {0, -3}, {0, 3});
  ASSERT_TRUE(through.ok());
  EXPECT_NEAR(through->length, 6.0f, 1e-4f);
  GridPlanOptions o;
  o.block_door = true;
  auto around = PlanGridPath(std::vector<DirectProp>{door}, {0, -3}, {0, 3}, o);
  ASSERT_TRUE(around.ok());
  EXPECT_GT(around->length, 6.2f);
}

TEST(PlanGridPath, IsDeterministic) {
  const std::vector<DirectProp> props = {Wall(0, 0, 4.0f, 0.2f), Wall(2, 2, 0.3f, 3.0f, "b")};
  auto a = PlanGridPath(props, {-1, -3}, {3, 4});
  auto b = PlanGridPath(props, {-1, -3}, {3, 4});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->points, b->points);
  EXPECT_EQ(a->expanded, b->expanded);
}

}  // namespace
}  // namespace kinevo::core::direct
