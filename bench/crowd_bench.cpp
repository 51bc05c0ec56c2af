// Crowds (core/crowd): a boids step on the uniform grid beside the naive
// O(n^2) step with the same rules (the ratio), and posing agents through the
// runtime path (SamplingJob + LocalToModelJob of one shared gait cycle).
// Issue 15's target: a step at 10,000 agents <= 2 ms on one core.
#include <benchmark/benchmark.h>

#include <vector>

#include "assets/demo/demo_project.h"
#include "core/base/thread_pool.h"
#include "core/crowd/boids.h"
#include "core/crowd/crowd_animation.h"

namespace kinevo {
namespace {

using core::crowd::BoidTarget;
using core::crowd::Flock;

// n agents at about one per square metre walking a 150 m path past two
// props, settled for 60 steps (a dense spawn's first steps are atypical).
Flock MakeFlock(int n) {
  BoidTarget target;
  target.kind = BoidTarget::Kind::kPath;
  const core::direct::PathPoint pts[] = {{{0, -60}}, {{0, 40}}, {{50, 90}}};
  target.path = core::direct::GroundPath(pts);
  std::vector<core::direct::DirectProp> props(2);
  props[0].xz = {-5.0f, -20.0f};
  props[0].width = 6.0f;
  props[1].xz = {8.0f, 0.0f};
  props[1].width = 4.0f;
  props[1].depth = 2.0f;
  Flock flock({}, target, props);
  const float half = 0.5f * std::sqrt(static_cast<float>(n));
  flock.Spawn(n, 1, {0.0f, -60.0f}, {half, half});
  for (int i = 0; i < 60; ++i) flock.Step(1.0f / 30.0f);
  return flock;
}

void BM_BoidsStepGrid(benchmark::State& state) {
  Flock flock = MakeFlock(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    flock.Step(1.0f / 30.0f);
    benchmark::DoNotOptimize(flock.state().position.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_BoidsStepGrid)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_BoidsStepGrid2Threads(benchmark::State& state) {
  core::ThreadPool pool(2);
  Flock flock = MakeFlock(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    flock.Step(1.0f / 30.0f, &pool);
    benchmark::DoNotOptimize(flock.state().position.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_BoidsStepGrid2Threads)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BoidsStepNaive(benchmark::State& state) {
  Flock flock = MakeFlock(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    flock.StepNaive(1.0f / 30.0f);
    benchmark::DoNotOptimize(flock.state().position.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_BoidsStepNaive)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->Iterations(3);

// Posing: the demo humanoid's walk as the shared cycle; each agent sampled
// at its own phase, FK of every joint, placed on the ground.
void BM_PoseAgents(benchmark::State& state) {
  const core::Project project = assets::MakeDemoProject();
  const core::Clip* walk = nullptr;
  for (const core::Clip& c : project.clips)
    if (c.name == "walk") walk = &c;
  const core::Character& humanoid = project.scene.characters[0];
  auto body = core::crowd::CrowdBody::Build(humanoid.skeleton, *walk, humanoid.name);
  if (!body.ok()) {
    state.SkipWithError(body.message().c_str());
    return;
  }
  Flock flock = MakeFlock(static_cast<int>(state.range(0)));
  core::crowd::CrowdAnimation anim(&*body);
  anim.Reset(flock.state());
  std::vector<glm::vec3> joints;
  for (auto _ : state) {
    anim.Advance(flock.state(), 1.0f / 60.0f);
    anim.Pose(flock.state(), &joints);
    benchmark::DoNotOptimize(joints.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["joints"] = body->JointCount();
}
BENCHMARK(BM_PoseAgents)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace kinevo

BENCHMARK_MAIN();
