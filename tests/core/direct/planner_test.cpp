#include "core/direct/planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "core/base/random.h"

namespace kinevo::core::direct {
namespace {

DirectedCharacter Walker(const char* name, glm::vec2 from, glm::vec2 to, Avoidance avoidance,
                         int priority, float speed = 1.1f) {
  DirectedCharacter c;
  c.character = name;
  c.clip = "walk";
  c.path = {{from, -1.0f}, {to, -1.0f}};
  c.avoidance = avoidance;
  c.priority = priority;
  c.speed = speed;
  return c;
}

float ClosestRoots(const Plan& plan, int a, int b) {
  float best = 1e30f;
  for (int f = 0; f < plan.frame_count; ++f)
    best = std::min(
        best, glm::distance(plan.Root(a, plan.states[a][f]), plan.Root(b, plan.states[b][f])));
  return best;
}

TEST(PlanScene, RefusesBadOptions) {
  DirectScene scene;
  scene.characters.push_back(Walker("a", {0, 0}, {1, 0}, Avoidance::kTurn, 0));
  PlanOptions o;
  o.frame_rate = 0.0f;
  EXPECT_EQ(PlanScene(scene, o).message(), "direct plan: frame rate must be in (0, 240]");
  o = {};
  o.heights = {1.7f, 1.8f};
  EXPECT_EQ(PlanScene(scene, o).message(), "direct plan: expected 1 heights, got 2");
}

TEST(PlanScene, WalksTheWholePathAtItsSpeed) {
  DirectScene scene;
  scene.characters.push_back(Walker("a", {0, 0}, {5.5f, 0}, Avoidance::kTurn, 0));
  auto plan = PlanScene(scene, {});
  ASSERT_TRUE(plan.ok()) << plan.message();
  EXPECT_NEAR(plan->arrival[0], 5.0f, 0.05f);  // 5.5 m at 1.1 m/s
  EXPECT_TRUE(plan->collisions.empty());
  EXPECT_EQ(plan->states[0][30].mode, Mode::kWalk);
  EXPECT_EQ(plan->states[0].back().mode, Mode::kWait);
}

// Two characters meeting head on along one line: B (lower priority) yields.
void ExpectHeadOnResolved(Avoidance strategy, glm::vec2 b_from, glm::vec2 b_to,
                          Avoidance expected_used) {
  DirectScene scene;
  scene.characters.push_back(Walker("a", {-6, 0}, {6, 0}, Avoidance::kBoth, 1));
  scene.characters.push_back(Walker("b", b_from, b_to, strategy, 0));
  auto plan = PlanScene(scene, {});
  ASSERT_TRUE(plan.ok()) << plan.message();
  ASSERT_GE(plan->collisions.size(), 1u);
  const CollisionEvent& e = plan->collisions[0];
  EXPECT_EQ(e.yielder, 1);
  EXPECT_EQ(e.requested, strategy);
  EXPECT_EQ(e.strategy, expected_used);
  EXPECT_LT(e.predicted - e.time, 3.01f);  // seen within the horizon
  // Nobody came within d_max = half of 1.75 m (a 5 cm lag allowed for the
  // sidestep's finite speed), and both got where they were going.
  EXPECT_GT(ClosestRoots(*plan, 0, 1), 0.875f - 0.05f);
  EXPECT_GT(plan->arrival[0], 0.0f);
  EXPECT_GT(plan->arrival[1], 0.0f);
  // Without avoidance they would have met: the same pair on a straight line
  // passes through each other.
}

TEST(Avoidance, TurnResolvesAHeadOnMeetingBySteppingAside) {
  ExpectHeadOnResolved(Avoidance::kTurn, {6, 0}, {-6, 0}, Avoidance::kTurn);
}

TEST(Avoidance, BothResolvesAHeadOnMeetingSlowerAndAside) {
  ExpectHeadOnResolved(Avoidance::kBoth, {6, 0}, {-6, 0}, Avoidance::kBoth);
}

TEST(Avoidance, SpeedResolvesAHeadOnMeetingAtACrossingByWaiting) {
  // B comes at A from 30 degrees off head-on; slowing lets A cross first.
  ExpectHeadOnResolved(Avoidance::kSpeed, {6.0f, 3.46f}, {-6.0f, -3.46f}, Avoidance::kSpeed);
}

TEST(Avoidance, SpeedAloneCannotPassOnOneLineSoItWaitsThenStepsAside) {
  // Waiting first (A is still far), then, as A keeps coming, a sidestep that
  // the report tells apart from B's own strategy.
  ExpectHeadOnResolved(Avoidance::kSpeed, {6, 0}, {-6, 0}, Avoidance::kSpeed);
  DirectScene scene;
  scene.characters.push_back(Walker("a", {-6, 0}, {6, 0}, Avoidance::kBoth, 1));
  scene.characters.push_back(Walker("b", {6, 0}, {-6, 0}, Avoidance::kSpeed, 0));
  auto plan = PlanScene(scene, {});
  ASSERT_TRUE(plan.ok());
  float aside = 0.0f;
  for (const AgentState& s : plan->states[1]) aside = std::max(aside, std::abs(s.lateral));
  EXPECT_GT(aside, 0.5f);
  EXPECT_GT(plan->arrival[1], 12.0f / 1.1f + 0.5f);  // it also lost time waiting
}

TEST(Avoidance, KeepingSpeedKeepsTheArrivalTimeAndWaitingDelaysIt) {
  DirectScene scene;
  scene.characters.push_back(Walker("a", {-6, 0}, {6, 0}, Avoidance::kBoth, 1));
  scene.characters.push_back(Walker("b", {6.0f, 3.46f}, {-6.0f, -3.46f}, Avoidance::kSpeed, 0));
  auto waited = PlanScene(scene, {});
  scene.characters[1].avoidance = Avoidance::kTurn;
  auto turned = PlanScene(scene, {});
  ASSERT_TRUE(waited.ok() && turned.ok());
  const float alone = 13.86f / 1.1f;  // B's path length at its speed
  EXPECT_GT(waited->arrival[1], alone + 0.5f);
  EXPECT_LT(turned->arrival[1], alone + 0.5f);
  EXPECT_NEAR(waited->arrival[0], 12.0f / 1.1f, 0.1f);  // A never changed
}

// A bridge (exclusive resource) 4 m long on the X axis, 1.2 m wide.
DirectProp Bridge() {
  return {"bridge", PropKind::kBridge, {0.0f, 0.0f}, std::numbers::pi_v<float> / 2, 1.2f, 4.0f,
          0.0f};
}

TEST(ExclusiveResource, TheHigherPriorityCrossesFirstTheOtherAfter) {
  DirectScene scene;
  scene.props.push_back(Bridge());
  scene.characters.push_back(Walker("a", {-5, 0}, {5, 0}, Avoidance::kTurn, 0));
  scene.characters.push_back(Walker("b", {5, 0.1f}, {-5, 0.1f}, Avoidance::kTurn, 2));
  auto plan = PlanScene(scene, {});
  ASSERT_TRUE(plan.ok());
  ASSERT_EQ(plan->resources.size(), 2u);
  EXPECT_EQ(plan->resources[0].character, 1);
  EXPECT_EQ(plan->resources[1].character, 0);
  EXPECT_GE(plan->resources[1].granted, plan->resources[0].released);
  EXPECT_GT(plan->arrival[0], 0.0f);
  EXPECT_GT(plan->arrival[1], 0.0f);
}

TEST(ExclusiveResource, RacingForOneBridgeBothCrossOneAfterTheOtherInRandomTrials) {
  const DirectProp bridge = Bridge();
  int first_by_priority = 0, contested = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    Rng rng = Rng::Stream(15, trial);
    DirectScene scene;
    scene.props.push_back(bridge);
    const float za = static_cast<float>(rng.Uniform(-0.3, 0.3));
    const float zb = static_cast<float>(rng.Uniform(-0.3, 0.3));
    const float ax = static_cast<float>(rng.Uniform(3.0, 8.0));
    const float bx = static_cast<float>(rng.Uniform(3.0, 8.0));
    const Avoidance s[] = {Avoidance::kTurn, Avoidance::kSpeed, Avoidance::kBoth};
    scene.characters.push_back(Walker("a", {-ax, za}, {ax, za}, s[rng.Below(3)],
                                      rng.UniformInt(0, 2), float(rng.Uniform(0.6, 1.8))));
    scene.characters.push_back(Walker("b", {bx, zb}, {-bx, zb}, s[rng.Below(3)],
                                      rng.UniformInt(0, 2), float(rng.Uniform(0.6, 1.8))));
    PlanOptions options;
    options.time_limit = 120.0f;
    options.frame_rate = 10.0f;
    auto plan = PlanScene(scene, options);
    ASSERT_TRUE(plan.ok()) << trial;
    ASSERT_GT(plan->arrival[0], 0.0f) << "trial " << trial << ": a never arrived";
    ASSERT_GT(plan->arrival[1], 0.0f) << "trial " << trial << ": b never arrived";
    ASSERT_EQ(plan->resources.size(), 2u) << trial;
    const ResourceUse& first = plan->resources[0];
    const ResourceUse& second = plan->resources[1];
    ASSERT_NE(first.character, second.character);
    ASSERT_GE(first.released, 0.0f);
    ASSERT_GE(second.granted, first.released) << trial;
    for (int f = 0; f < plan->frame_count; ++f)
      ASSERT_FALSE(bridge.Contains(plan->Root(0, plan->states[0][f])) &&
                   bridge.Contains(plan->Root(1, plan->states[1][f])))
          << "trial " << trial << " frame " << f << ": both on the bridge";
    // When both were asking when it was granted, the higher priority went first.
    if (second.requested < first.granted &&
        scene.characters[0].priority != scene.characters[1].priority) {
      ++contested;
      const int high = scene.characters[0].priority > scene.characters[1].priority ? 0 : 1;
      first_by_priority += first.character == high;
    }
  }
  EXPECT_GT(contested, 0);
  EXPECT_EQ(first_by_priority, contested);
}

TEST(ExclusiveResource, WaitingRaisesPrioritySoTheLowOneIsNotStarved) {
  // Three high-priority characters come one after another; the low-priority
  // one, waiting since first, gets the bridge before the last of them.
  DirectScene scene;
  scene.props.push_back(Bridge());
  scene.characters.push_back(Walker("low", {-3.5f, 0}, {5, 0}, Avoidance::kTurn, 0));
  for (int k = 0; k < 3; ++k) {
    const float x = 3.5f + 3.0f * k;
    scene.characters.push_back(Walker(k == 0   ? "h0"
                                      : k == 1 ? "h1"
                                               : "h2",
                                      {x, 0.5f * k - 0.5f}, {-6.0f - x, 0.5f * k - 0.5f},
                                      Avoidance::kTurn, 3));
  }
  PlanOptions o;
  o.aging = 1.0f;
  auto plan = PlanScene(scene, o);
  ASSERT_TRUE(plan.ok());
  int low_turn = -1;
  for (size_t k = 0; k < plan->resources.size(); ++k)
    if (plan->resources[k].character == 0) low_turn = static_cast<int>(k);
  ASSERT_GE(low_turn, 0);
  EXPECT_LT(low_turn, 3);  // not last of the four
  for (int i = 0; i < 4; ++i) EXPECT_GT(plan->arrival[i], 0.0f) << i;
}

}  // namespace
}  // namespace kinevo::core::direct
