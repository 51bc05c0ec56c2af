// Forward kinematics of the bundled humanoid (28 joints, 50 DOFs), alone and
// together with sampling its walk clip. Target: <= 40 ns per joint per pose on
// one core, sampling included (the Animation Compression Library decompresses
// about 34 ns per bone).
//
// Counters: "per_joint_pose" is seconds per (joint x pose) (Google Benchmark
// prints it with an SI prefix: "25n" = 25 ns); "per_pose" is seconds per pose.
#include <benchmark/benchmark.h>

#include <vector>

#include "assets/characters/humanoid.h"
#include "assets/motions/motions.h"
#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace {

using kinevo::core::BakedClip;
using kinevo::core::Clip;
using kinevo::core::Skeleton;

void SetCounters(benchmark::State& state, const Skeleton& skeleton, double poses_per_iteration) {
  state.counters["per_pose"] =
      benchmark::Counter(poses_per_iteration, benchmark::Counter::kIsIterationInvariantRate |
                                                  benchmark::Counter::kInvert);
  state.counters["per_joint_pose"] = benchmark::Counter(
      poses_per_iteration * skeleton.JointCount(),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// The humanoid's walk cycle, stretched to 1,000 frames at 30 fps (about 33 s)
// by letting its cyclic curves repeat.
Clip LongWalk(const Skeleton& skeleton) {
  Clip clip = kinevo::assets::MakeWalk(skeleton, kinevo::assets::kHumanoidName, "walk");
  clip.duration = 999.0f / clip.frame_rate;
  return clip;
}

// (a) FK of one pose (a mid-stride walk pose).
void BM_ForwardOnePose(benchmark::State& state) {
  const Skeleton skeleton = kinevo::assets::MakeHumanoid();
  const Clip clip = LongWalk(skeleton);
  const std::vector<int> dof_channel = kinevo::core::ResolveDofChannels(clip, skeleton);
  std::vector<float> q(skeleton.DofCount());
  kinevo::core::SamplePose(clip, dof_channel, skeleton, 0.37f, q);
  std::vector<glm::mat4> global(skeleton.JointCount());
  for (auto _ : state) {
    skeleton.Forward(q, global);
    benchmark::DoNotOptimize(global.data());
    benchmark::ClobberMemory();
  }
  SetCounters(state, skeleton, 1.0);
}
BENCHMARK(BM_ForwardOnePose);

// (b) Sample one pose from the editable clip (SamplePose: every DOF curve
// evaluated by binary search) and run FK on it; the playhead advances one
// frame per iteration, as in playback.
void BM_SampleAndForwardOnePose(benchmark::State& state) {
  const Skeleton skeleton = kinevo::assets::MakeHumanoid();
  const Clip clip = LongWalk(skeleton);
  const std::vector<int> dof_channel = kinevo::core::ResolveDofChannels(clip, skeleton);
  std::vector<float> q(skeleton.DofCount());
  std::vector<glm::mat4> global(skeleton.JointCount());
  const int frames = clip.FrameCount();
  int frame = 0;
  for (auto _ : state) {
    kinevo::core::SamplePose(clip, dof_channel, skeleton,
                             static_cast<float>(frame) / clip.frame_rate, q);
    skeleton.Forward(q, global);
    benchmark::DoNotOptimize(global.data());
    benchmark::ClobberMemory();
    if (++frame == frames) frame = 0;
  }
  SetCounters(state, skeleton, 1.0);
}
BENCHMARK(BM_SampleAndForwardOnePose);

// (c) Bake the 1,000-frame clip (sequential cursors) and run FK on every frame.
void BM_BakeAndForwardClip(benchmark::State& state) {
  const Skeleton skeleton = kinevo::assets::MakeHumanoid();
  const Clip clip = LongWalk(skeleton);
  std::vector<glm::mat4> global(skeleton.JointCount());
  int frames = 0;
  for (auto _ : state) {
    auto baked = kinevo::core::Bake(clip, skeleton);
    if (!baked.ok()) {
      state.SkipWithError(baked.message().c_str());
      return;
    }
    frames = baked->frame_count();
    for (int f = 0; f < frames; ++f) {
      skeleton.Forward(baked->Pose(f), global);
      benchmark::DoNotOptimize(global.data());
    }
    benchmark::ClobberMemory();
  }
  SetCounters(state, skeleton, frames);
}
BENCHMARK(BM_BakeAndForwardClip)->Unit(benchmark::kMicrosecond);

// (d) FK alone over an already baked 1,000-frame clip (the evolution and
// feature paths read baked clips).
void BM_ForwardBakedClip(benchmark::State& state) {
  const Skeleton skeleton = kinevo::assets::MakeHumanoid();
  const Clip clip = LongWalk(skeleton);
  const auto baked = kinevo::core::Bake(clip, skeleton);
  if (!baked.ok()) {
    state.SkipWithError(baked.message().c_str());
    return;
  }
  std::vector<glm::mat4> global(skeleton.JointCount());
  for (auto _ : state) {
    for (int f = 0; f < baked->frame_count(); ++f) {
      skeleton.Forward(baked->Pose(f), global);
      benchmark::DoNotOptimize(global.data());
    }
    benchmark::ClobberMemory();
  }
  SetCounters(state, skeleton, baked->frame_count());
}
BENCHMARK(BM_ForwardBakedClip)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
