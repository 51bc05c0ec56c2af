// Secondary motion (core/secondary): the cost of one integrator substep of a
// spring chain (issue 16's target: a 20-link chain step <= 5 us), of one
// 30 fps frame of it (8 substeps at 240 Hz), of a frame driven from the
// bundled humanoid's walk with FK and the write-back into DOFs, of baking
// the tail into the walk, and of one ragdoll substep and a whole fall.
#include <benchmark/benchmark.h>

#include <vector>

#include "assets/characters/humanoid.h"
#include "assets/motions/motions.h"
#include "core/command/command.h"
#include "core/secondary/ragdoll.h"
#include "core/secondary/secondary_commands.h"
#include "core/secondary/spring_chain.h"

namespace {

namespace sec = kinevo::core::secondary;
using kinevo::core::Project;

// The humanoid with an N-link spring tail under its hips.
Project TailedHumanoid(int links) {
  Project p;
  p.scene.AddCharacter(kinevo::assets::kHumanoidName, kinevo::assets::MakeHumanoid());
  sec::SpringTail tail;
  tail.parent = "hips";
  tail.links = links;
  tail.length = 0.05f * links;
  auto add = sec::MakeAddSpringTail(p, tail);
  kinevo::core::UndoStack undo;
  (void)undo.Execute(p, std::move(add).value());
  p.clips.push_back(kinevo::assets::MakeWalk(p.scene.characters[0].skeleton,
                                             kinevo::assets::kHumanoidName, "walk"));
  return p;
}

sec::SpringChain Chain(const Project& p) {
  return std::move(sec::ProjectSecondary(p, "bench")).value().chains[0];
}

void BM_ChainSubstep(benchmark::State& state) {
  const int links = static_cast<int>(state.range(0));
  const Project p = TailedHumanoid(links);
  const auto& skeleton = p.scene.characters[0].skeleton;
  const sec::SpringChain chain = Chain(p);
  sec::ChainRig rig(skeleton, chain, std::move(sec::ResolveChain(chain, skeleton)).value());
  const std::vector<float> q = skeleton.DefaultPose();
  rig.Reset(q, q);
  sec::ChainState s = rig.state();
  const sec::ChainDrive drive = rig.drive();
  s.v.back().x = 1.0f;  // moving, so nothing is trivially at rest
  const std::vector<float> lengths(links, 0.05f);
  for (auto _ : state) {
    sec::StepChain(chain, lengths, drive, sec::kSubstep, s);
    benchmark::DoNotOptimize(s.x.back());
  }
}
BENCHMARK(BM_ChainSubstep)->Arg(5)->Arg(20)->Arg(64);

void BM_ChainFrame30fps(benchmark::State& state) {
  const int links = static_cast<int>(state.range(0));
  const Project p = TailedHumanoid(links);
  const auto& skeleton = p.scene.characters[0].skeleton;
  const sec::SpringChain chain = Chain(p);
  sec::ChainRig rig(skeleton, chain, std::move(sec::ResolveChain(chain, skeleton)).value());
  const std::vector<float> q = skeleton.DefaultPose();
  rig.Reset(q, q);
  sec::ChainState s = rig.state();
  const sec::ChainDrive drive = rig.drive();
  s.v.back().x = 1.0f;
  const std::vector<float> lengths(links, 0.05f);
  for (auto _ : state) {
    for (int i = 0; i < 8; ++i) sec::StepChain(chain, lengths, drive, sec::kSubstep, s);
    benchmark::DoNotOptimize(s.x.back());
  }
}
BENCHMARK(BM_ChainFrame30fps)->Arg(20);

// One 30 fps frame driven by the walk: 8 substeps each with the pose
// sampled and FK of the whole humanoid (the drive), then the write-back.
void BM_ChainFrameDrivenByWalk(benchmark::State& state) {
  const Project p = TailedHumanoid(20);
  const auto& skeleton = p.scene.characters[0].skeleton;
  const auto& walk = p.clips[0];
  const sec::SpringChain chain = Chain(p);
  sec::ChainRig rig(skeleton, chain, std::move(sec::ResolveChain(chain, skeleton)).value());
  const std::vector<int> map = kinevo::core::ResolveDofChannels(walk, skeleton);
  std::vector<float> q(skeleton.DofCount());
  kinevo::core::SamplePose(walk, map, skeleton, 0.0f, q);
  rig.Reset(q, q);
  float t = 0.0f;
  for (auto _ : state) {
    for (int i = 0; i < 8; ++i) {
      t += sec::kSubstep;
      if (t > walk.duration) t = 0.0f;
      kinevo::core::SamplePose(walk, map, skeleton, t, q);
      rig.Step(q);
    }
    rig.WritePose(q);
    benchmark::DoNotOptimize(q.data());
  }
}
BENCHMARK(BM_ChainFrameDrivenByWalk);

void BM_BakeTailIntoWalk(benchmark::State& state) {
  const Project p = TailedHumanoid(20);
  const auto& skeleton = p.scene.characters[0].skeleton;
  const sec::SpringChain chain = Chain(p);
  for (auto _ : state) {
    auto baked = sec::BakeChain(p.clips[0], skeleton, chain);
    benchmark::DoNotOptimize(baked.ok());
  }
  state.counters["clip_s"] = p.clips[0].duration;
}
BENCHMARK(BM_BakeTailIntoWalk)->Unit(benchmark::kMillisecond);

// A ragdoll fall of the humanoid (21 rigid bodies, 4 solver passes) from
// the middle of the walk, the argument its length in tenths of a second:
// 2.5 s (600 substeps, the default, the body at rest for its last tenths)
// and 0.5 s (120 substeps, still falling), and the cost per substep (the
// key bake included; the difference of the two is the stepping alone).
void BM_RagdollFall(benchmark::State& state) {
  Project p;
  p.scene.AddCharacter(kinevo::assets::kHumanoidName, kinevo::assets::MakeHumanoid());
  const auto& skeleton = p.scene.characters[0].skeleton;
  const auto walk = kinevo::assets::MakeWalk(skeleton, kinevo::assets::kHumanoidName, "walk");
  sec::RagdollSettings settings;
  settings.duration = 0.1f * static_cast<float>(state.range(0));
  for (auto _ : state) {
    auto fall = sec::BakeRagdoll(walk, skeleton, 0.5f * walk.duration, settings);
    benchmark::DoNotOptimize(fall.ok());
  }
  state.counters["per_substep"] = benchmark::Counter(
      24.0 * static_cast<double>(state.range(0)),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_RagdollFall)->Arg(25)->Arg(5)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
