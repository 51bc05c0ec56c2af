#include "core/crowd/boids.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/base/random.h"
#include "core/base/thread_pool.h"

namespace kinevo::core::crowd {
namespace {

float MinPairDistance(const std::vector<glm::vec2>& p) {
  float best = 1e30f;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) best = std::min(best, glm::distance(p[i], p[j]));
  return best;
}

// |mean of the unit velocities|: 1 when every agent heads the same way.
float Polarisation(const AgentState& s) {
  glm::vec2 sum(0.0f);
  for (const glm::vec2& v : s.velocity) {
    const float l = glm::length(v);
    if (l > 1e-6f) sum += v / l;
  }
  return glm::length(sum) / static_cast<float>(s.size());
}

TEST(UniformGrid, QueryReturnsExactlyTheNaiveNeighbourSet) {
  Rng rng(7);
  std::vector<glm::vec2> p;
  // A dense cluster, a sparse field and a few far outliers (which make the
  // box large and cells sparse).
  for (int i = 0; i < 1500; ++i)
    p.emplace_back(static_cast<float>(rng.Normal() * 2.0), static_cast<float>(rng.Normal() * 2.0));
  for (int i = 0; i < 1500; ++i)
    p.emplace_back(static_cast<float>(rng.Uniform(-40, 40)),
                   static_cast<float>(rng.Uniform(-40, 40)));
  p.emplace_back(500.0f, -300.0f);
  p.emplace_back(-250.0f, 800.0f);
  p.push_back(p[10]);  // two agents on one spot
  UniformGrid grid;
  grid.Build(p, 2.0f);
  EXPECT_FLOAT_EQ(grid.cell(), 2.0f);
  size_t total = 0;
  for (int q = 0; q < 300; ++q) {
    const glm::vec2 c = q < 100 ? p[static_cast<size_t>(q) * 17]
                                : glm::vec2(rng.Uniform(-45, 45), rng.Uniform(-45, 45));
    const float r = static_cast<float>(rng.Uniform(0.1, 2.0));
    std::vector<int> got, want;
    grid.ForEachWithin(p, c, r, [&](int j) { got.push_back(j); });
    for (int j = 0; j < static_cast<int>(p.size()); ++j) {
      const glm::vec2 d = p[static_cast<size_t>(j)] - c;
      if (d.x * d.x + d.y * d.y <= r * r) want.push_back(j);
    }
    std::vector<int> sorted = got;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "visited twice";
    ASSERT_EQ(sorted, want) << "query " << q;
    total += want.size();
  }
  EXPECT_GT(total, 3000u);  // the queries did find neighbours
}

TEST(UniformGrid, CellGrowsToBoundMemoryAndStaysExact) {
  std::vector<glm::vec2> p = {{-9000.0f, -9000.0f}, {9000.0f, 9000.0f}, {9000.1f, 9000.0f}};
  UniformGrid grid;
  grid.Build(p, 0.01f);
  EXPECT_LE(static_cast<double>(grid.columns()) * grid.rows(), UniformGrid::kMaxCells);
  EXPECT_GT(grid.cell(), 0.01f);
  std::vector<int> got;
  grid.ForEachWithin(p, {9000.0f, 9000.0f}, 0.2f, [&](int j) { got.push_back(j); });
  EXPECT_EQ(got, (std::vector<int>{1, 2}));
}

TEST(Flock, SpawnClampsTheCountAndIsSeeded) {
  Flock a, b, c;
  a.Spawn(kMaxAgents + 5, 3, {0, 0}, {50, 50});
  EXPECT_EQ(a.size(), kMaxAgents);
  a.Spawn(100, 3, {0, 0}, {5, 5});
  b.Spawn(100, 3, {0, 0}, {5, 5});
  c.Spawn(100, 4, {0, 0}, {5, 5});
  EXPECT_EQ(a.state().position, b.state().position);
  EXPECT_NE(a.state().position, c.state().position);
  for (const glm::vec2& q : a.state().position) {
    EXPECT_LE(std::abs(q.x), 5.0f);
    EXPECT_LE(std::abs(q.y), 5.0f);
  }
}

TEST(Flock, SeparationKeepsAgentsApartFromADenseStart) {
  BoidParams params;
  params.body_radius = 0.3f;
  params.weights.alignment = 0.0f;
  params.weights.cohesion = 0.0f;
  params.weights.goal = 0.0f;
  Flock flock(params, {}, {});
  // 400 agents in 4 m x 4 m: 25 a square metre, 0.2 m apart where bodies
  // need 0.6 m.
  flock.Spawn(400, 11, {0, 0}, {2, 2});
  const float start = MinPairDistance(flock.state().position);
  EXPECT_LT(start, 0.2f);
  for (int step = 0; step < 150; ++step) flock.Step(1.0f / 30.0f);
  const float end = MinPairDistance(flock.state().position);
  EXPECT_GE(end, 0.95f * 2.0f * params.body_radius) << "from " << start;
}

TEST(Flock, AlignmentConvergesHeadings) {
  BoidParams params;
  params.neighbour_radius = 4.0f;
  params.weights = {
      .separation = 0.5f, .alignment = 2.0f, .cohesion = 0.2f, .goal = 0.5f, .obstacles = 0.0f};
  Flock flock(params, {}, {});
  flock.Spawn(300, 5, {0, 0}, {6, 6});
  AgentState s = flock.state();
  for (int i = 0; i < s.size(); ++i) {
    Rng rng = Rng::Stream(99, static_cast<uint64_t>(i));
    const float a = static_cast<float>(rng.Uniform(0.0, 6.2831853));
    s.velocity[static_cast<size_t>(i)] = glm::vec2(std::sin(a), std::cos(a)) * params.speed;
  }
  flock.SetState(s);
  const float before = Polarisation(flock.state());
  for (int step = 0; step < 300; ++step) flock.Step(1.0f / 30.0f);
  const float after = Polarisation(flock.state());
  EXPECT_LT(before, 0.2f);
  EXPECT_GT(after, 0.95f) << "from " << before;
}

Flock PathFlock() {
  BoidTarget target;
  target.kind = BoidTarget::Kind::kPath;
  const direct::PathPoint pts[] = {{{0, -10}}, {{0, 10}}, {{12, 18}}};
  target.path = direct::GroundPath(pts);
  direct::DirectProp pillar;
  pillar.xz = {0.5f, 0.0f};
  pillar.width = 2.0f;
  pillar.depth = 1.0f;
  pillar.yaw = 0.3f;
  Flock flock({}, target, {pillar});
  flock.Spawn(300, 21, {0, -13}, {5, 2});
  return flock;
}

TEST(Flock, SameSeedSameStateAfter100StepsOnAnyThreadCount) {
  Flock serial = PathFlock();
  for (int step = 0; step < 100; ++step) serial.Step(1.0f / 30.0f);
  for (int threads : {1, 2, 3, 4}) {
    ThreadPool pool(threads);
    Flock f = PathFlock();
    for (int step = 0; step < 100; ++step) f.Step(1.0f / 30.0f, &pool);
    ASSERT_EQ(f.size(), serial.size());
    EXPECT_EQ(0, std::memcmp(f.state().position.data(), serial.state().position.data(),
                             sizeof(glm::vec2) * f.state().position.size()))
        << threads << " threads";
    EXPECT_EQ(0, std::memcmp(f.state().velocity.data(), serial.state().velocity.data(),
                             sizeof(glm::vec2) * f.state().velocity.size()))
        << threads << " threads";
  }
  // And the state did change: agents walked up the path.
  float mean_z = 0.0f;
  for (const glm::vec2& p : serial.state().position) mean_z += p.y;
  EXPECT_GT(mean_z / serial.size(), -10.0f);
}

TEST(Flock, GridStepEqualsNaiveStep) {
  BoidParams params;
  params.max_neighbours = 1000;  // no cap: both see every flockmate
  Flock grid(params, {}, {}), naive(params, {}, {});
  grid.Spawn(600, 8, {0, 0}, {10, 10}, {1, 0});
  naive.Spawn(600, 8, {0, 0}, {10, 10}, {1, 0});
  for (int step = 0; step < 5; ++step) {
    grid.Step(1.0f / 30.0f);
    naive.StepNaive(1.0f / 30.0f);
  }
  float worst = 0.0f;
  for (int i = 0; i < grid.size(); ++i)
    worst = std::max(worst, glm::distance(grid.state().position[static_cast<size_t>(i)],
                                          naive.state().position[static_cast<size_t>(i)]));
  EXPECT_LT(worst, 1e-4f);
}

TEST(Flock, PathFollowersWalkItsLengthAroundTheObstacle) {
  Flock flock = PathFlock();
  const direct::DirectProp pillar = [] {
    direct::DirectProp p;
    p.xz = {0.5f, 0.0f};
    p.width = 2.0f;
    p.depth = 1.0f;
    p.yaw = 0.3f;
    return p;
  }();
  int inside = 0;
  for (int step = 0; step < 900; ++step) {
    flock.Step(1.0f / 30.0f);
    for (const glm::vec2& p : flock.state().position) inside += pillar.Contains(p);
  }
  EXPECT_EQ(inside, 0);
  // After 30 s at 1.3 m/s most agents are past the bend at (0, 10).
  int past = 0;
  for (const glm::vec2& p : flock.state().position) past += p.x > 3.0f && p.y > 11.0f;
  EXPECT_GT(past, flock.size() / 2) << past;
}

TEST(Flock, GoalSeekersGatherAtTheGoal) {
  BoidTarget target;
  target.kind = BoidTarget::Kind::kGoal;
  target.goal = {20.0f, 0.0f};
  Flock flock({}, target, {});
  flock.Spawn(200, 2, {0, 0}, {3, 3});
  for (int step = 0; step < 900; ++step) flock.Step(1.0f / 30.0f);
  int near = 0;
  for (const glm::vec2& p : flock.state().position) near += glm::distance(p, target.goal) < 6.0f;
  EXPECT_GT(near, 180);
}

}  // namespace
}  // namespace kinevo::core::crowd
