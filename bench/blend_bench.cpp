// Blend spaces (core/blend) on the 50-DOF humanoid's walk and run: the live
// mix's cost per frame (what the editor's preview pays each frame), a move
// of the parameter (MixAt, which measures the mixed stride once), and a
// Bake. Run: build/release/bench/blend_bench
#include <benchmark/benchmark.h>

#include <vector>

#include "assets/characters/humanoid.h"
#include "assets/motions/motions.h"
#include "core/blend/blend_space.h"
#include "core/project/project.h"

namespace {

using namespace kinevo;

struct Fixture {
  core::Project project;
  std::unique_ptr<core::blend::BlendEvaluator> evaluator;
  Fixture() {
    const core::Skeleton skeleton = assets::MakeHumanoid();
    project.scene.AddCharacter(assets::kHumanoidName, skeleton);
    project.clips.push_back(assets::MakeWalk(skeleton, assets::kHumanoidName, "walk"));
    project.clips.push_back(assets::MakeRun(skeleton, assets::kHumanoidName, "run"));
    const std::vector<std::string> clips = {"walk", "run"};
    auto space = core::blend::MakeSpeedSpace(project, "locomotion", clips);
    auto e = core::blend::BlendEvaluator::Build(project, *space);
    evaluator = std::make_unique<core::blend::BlendEvaluator>(std::move(*e));
  }
};

const Fixture& Get() {
  static const Fixture f;
  return f;
}

void BM_BlendPoseAt(benchmark::State& state) {
  const auto& e = *Get().evaluator;
  const core::blend::BlendMix mix = e.MixAt({1.8f, 0.0f});
  std::vector<float> q(e.skeleton().DofCount());
  float u = 0.0f;
  for (auto _ : state) {
    e.PoseAt(mix, u, q);
    benchmark::DoNotOptimize(q.data());
    u += 1.0f / 30.0f;
    if (u >= 1.0f) u -= 1.0f;
  }
}
BENCHMARK(BM_BlendPoseAt);

void BM_BlendMixAt(benchmark::State& state) {
  const auto& e = *Get().evaluator;
  float v = 1.2f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(e.MixAt({v, 0.0f}));
    v = v > 2.4f ? 1.2f : v + 0.01f;
  }
}
BENCHMARK(BM_BlendMixAt)->Unit(benchmark::kMicrosecond);

void BM_BlendBake(benchmark::State& state) {
  const auto& e = *Get().evaluator;
  for (auto _ : state) benchmark::DoNotOptimize(e.Bake({1.8f, 0.0f}, "mix"));
}
BENCHMARK(BM_BlendBake)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
