// The runtime animation path (core/runtime/, issue 14) on the bundled
// humanoid (28 joints, 50 DOFs) and its walk stretched to 1,000 frames,
// beside bench/fk_bench's editable path. Targets from the issue, against
// ozz-animation 0.16 on the same machine class: FK <= 7 ns per joint (ozz
// 6.2), sample + FK <= 10 ns per joint on the walk (ozz 8.8 sparse keys -
// 22.3 a key per frame, quantized), FK over stored poses (ozz 6.3).
//
//   BM_RuntimeFkOnePose              LocalToModelJob on one sampled pose
//   BM_RuntimeFkSubset               the same, only the right foot's chain
//   BM_RuntimeSampleAndFk/quantized  SamplingJob + LocalToModelJob, the
//                                    playhead one frame further per iteration
//   BM_RuntimeSampleAndFkBetween     the same at 60 Hz over the 30 fps clip
//                                    (every other sample between keys)
//   BM_RuntimeFkStoredPoses          FK over the 1,000 stored key poses
//   BM_RuntimeBuildClip              building the runtime clip (per frame)
//
// Counter "per_joint_pose" is seconds per (joint x pose) ("6n" = 6 ns).
#include <benchmark/benchmark.h>

#include <vector>

#include "assets/characters/humanoid.h"
#include "assets/motions/motions.h"
#include "core/runtime/local_to_model_job.h"
#include "core/runtime/runtime_clip.h"
#include "core/runtime/runtime_skeleton.h"
#include "core/runtime/sampling_job.h"

namespace {

using namespace kinevo::core;  // NOLINT: a benchmark file

struct Walk {
  Skeleton skeleton;
  RuntimeSkeleton runtime_skeleton;
  Clip clip;
  RuntimeClip keys;
  RuntimeClip quantized;
  RuntimeClip adaptive;  // max_error_between_keys = 1e-3 (docs/RUNTIME.md)
};

const Walk& SharedWalk() {
  static const Walk walk = [] {
    Walk w;
    w.skeleton = kinevo::assets::MakeHumanoid();
    w.runtime_skeleton = RuntimeSkeletonBuilder::Build(w.skeleton).value();
    w.clip = kinevo::assets::MakeWalk(w.skeleton, kinevo::assets::kHumanoidName, "walk");
    w.clip.duration = 999.0f / w.clip.frame_rate;  // 1,000 frames, as fk_bench
    w.keys = RuntimeClipBuilder::Build(w.clip, w.skeleton).value();
    w.quantized = RuntimeClipBuilder::Build(w.clip, w.skeleton, {.quantize = true}).value();
    w.adaptive =
        RuntimeClipBuilder::Build(w.clip, w.skeleton, {.max_error_between_keys = 1e-3f}).value();
    return w;
  }();
  return walk;
}

void SetCounters(benchmark::State& state, int joints, double poses_per_iteration) {
  state.counters["per_pose"] =
      benchmark::Counter(poses_per_iteration, benchmark::Counter::kIsIterationInvariantRate |
                                                  benchmark::Counter::kInvert);
  state.counters["per_joint_pose"] = benchmark::Counter(
      poses_per_iteration * joints,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_RuntimeFkOnePose(benchmark::State& state) {
  const Walk& w = SharedWalk();
  std::vector<SoaTransform> locals(static_cast<size_t>(w.runtime_skeleton.GroupCount()));
  SamplingJob{&w.keys, nullptr, 0.37f, locals}.Run();
  std::vector<glm::mat4> models(static_cast<size_t>(w.runtime_skeleton.JointCount()));
  const LocalToModelJob job{&w.runtime_skeleton, locals, nullptr, models};
  for (auto _ : state) {
    job.Run();
    benchmark::DoNotOptimize(models.data());
    benchmark::ClobberMemory();
  }
  SetCounters(state, w.runtime_skeleton.JointCount(), 1.0);
}
BENCHMARK(BM_RuntimeFkOnePose);

// Counter per_joint_pose divides by all 28 joints, so it compares with
// BM_RuntimeFkOnePose as the saving a caller that reads one foot sees.
void BM_RuntimeFkSubset(benchmark::State& state) {
  const Walk& w = SharedWalk();
  std::vector<SoaTransform> locals(static_cast<size_t>(w.runtime_skeleton.GroupCount()));
  SamplingJob{&w.keys, nullptr, 0.37f, locals}.Run();
  std::vector<glm::mat4> models(static_cast<size_t>(w.runtime_skeleton.JointCount()));
  const std::vector<int> read = {w.skeleton.FindJoint("r_toe_tip")};
  const JointSubset subset = JointSubset::Of(w.runtime_skeleton, read).value();
  const LocalToModelJob job{&w.runtime_skeleton, locals, &subset, models};
  for (auto _ : state) {
    job.Run();
    benchmark::DoNotOptimize(models.data());
    benchmark::ClobberMemory();
  }
  SetCounters(state, w.runtime_skeleton.JointCount(), 1.0);
  state.counters["joints_computed"] = static_cast<double>(subset.joints().size());
}
BENCHMARK(BM_RuntimeFkSubset);

void SampleAndFk(benchmark::State& state, float step_frames) {
  const Walk& w = SharedWalk();
  // Arg 0: float keys, 1: quantized, 2: adaptive float keys.
  const RuntimeClip& clip =
      state.range(0) == 2 ? w.adaptive : (state.range(0) != 0 ? w.quantized : w.keys);
  state.counters["keys"] = clip.KeyCount();
  std::vector<SoaTransform> locals(static_cast<size_t>(w.runtime_skeleton.GroupCount()));
  std::vector<glm::mat4> models(static_cast<size_t>(w.runtime_skeleton.JointCount()));
  SamplingContext context;
  const float step = step_frames / clip.frame_rate();
  float t = 0.0f;
  for (auto _ : state) {
    SamplingJob{&clip, &context, t, locals}.Run();
    LocalToModelJob{&w.runtime_skeleton, locals, nullptr, models}.Run();
    benchmark::DoNotOptimize(models.data());
    benchmark::ClobberMemory();
    t += step;
    if (t > clip.duration()) t = 0.0f;
  }
  SetCounters(state, w.runtime_skeleton.JointCount(), 1.0);
}

void BM_RuntimeSampleAndFk(benchmark::State& state) {
  SampleAndFk(state, 1.0f);
}
BENCHMARK(BM_RuntimeSampleAndFk)->ArgName("quantized")->Arg(0)->Arg(1);

void BM_RuntimeSampleAndFkBetween(benchmark::State& state) {
  SampleAndFk(state, 0.5f);
}
BENCHMARK(BM_RuntimeSampleAndFkBetween)->ArgName("quantized")->Arg(0)->Arg(1)->Arg(2);

void BM_RuntimeFkStoredPoses(benchmark::State& state) {
  const Walk& w = SharedWalk();
  std::vector<glm::mat4> models(static_cast<size_t>(w.runtime_skeleton.JointCount()));
  const int frames = w.keys.FrameCount();
  for (auto _ : state) {
    for (int f = 0; f < frames; ++f) {
      LocalToModelJob{&w.runtime_skeleton, w.keys.Key(f), nullptr, models}.Run();
      benchmark::DoNotOptimize(models.data());
    }
    benchmark::ClobberMemory();
  }
  SetCounters(state, w.runtime_skeleton.JointCount(), frames);
}
BENCHMARK(BM_RuntimeFkStoredPoses)->Unit(benchmark::kMicrosecond);

void BM_RuntimeBuildClip(benchmark::State& state) {
  const Walk& w = SharedWalk();
  for (auto _ : state) {
    benchmark::DoNotOptimize(RuntimeClipBuilder::Build(w.clip, w.skeleton).value().FrameCount());
  }
  SetCounters(state, w.runtime_skeleton.JointCount(), w.keys.FrameCount());
}
BENCHMARK(BM_RuntimeBuildClip)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
