// Curve modifiers on the bundled humanoid's walk (50 DOFs): the cost of one
// channel sample with no modifier (plain key evaluation), with one modifier of
// each kind, with a 5-modifier stack (cycles, noise, envelope, stepped,
// generator) and with the typical pair (cycles + noise), three ways: stateless
// (EvaluateChannel / SamplePose, what playback calls per frame), a
// ModifierCursor per channel sampled frame by frame, and a cursor's batch over
// a channel's frames (what Bake uses). Issue 16's target: <= 10 ns per
// channel sample.
//
// Counter "per_sample" is seconds per channel sample ("8.1n" = 8.1 ns).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "assets/characters/humanoid.h"
#include "assets/motions/motions.h"
#include "core/clip/clip.h"
#include "core/curve/modifier_cursor.h"

namespace {

using kinevo::core::Clip;
using kinevo::core::Modifier;

// kinds 0..4: one modifier of that kind; 5: all five in that order; 6: the
// typical pair an animator puts on a cycle, cycles then noise.
std::vector<Modifier> Stack(int kinds) {
  std::vector<Modifier> all = {{kinevo::core::CyclesModifier{}},
                               {kinevo::core::NoiseModifier{0.05f, 0.25f, 0.0f, 3}},
                               kinevo::core::MakeModifier(2),
                               {kinevo::core::SteppedModifier{}},
                               {kinevo::core::GeneratorModifier{{0.0f, 0.0f, 0.01f}, true}}};
  if (kinds >= 0 && kinds < 5) return {all[kinds]};
  if (kinds == 6) return {all[0], all[1]};
  return all;
}

std::string StackLabel(int kind) {
  if (kind == -2) return "keys only";
  if (kind == 5) return "5-modifier stack";
  if (kind == 6) return "cycles + noise";
  return std::string(kinevo::core::ModifierKindName(kind));
}

// The walk with `stack` on every channel (an empty stack: plain keys).
Clip Walk(const kinevo::core::Skeleton& skeleton, const std::vector<Modifier>& stack) {
  Clip clip = kinevo::assets::MakeWalk(skeleton, kinevo::assets::kHumanoidName, "walk");
  for (auto& ch : clip.channels) ch.modifiers = stack;
  return clip;
}

void SetPerSample(benchmark::State& state, double samples_per_iteration) {
  state.counters["per_sample"] =
      benchmark::Counter(samples_per_iteration, benchmark::Counter::kIsIterationInvariantRate |
                                                    benchmark::Counter::kInvert);
}

// One channel sample per iteration, the playhead moving one frame each time
// (cycling over all channels of the walk). range(0): -2 = no modifiers,
// 0..4 = one modifier of that kind, 5 = the 5-modifier stack.
void BM_ChannelSample(benchmark::State& state) {
  const auto skeleton = kinevo::assets::MakeHumanoid();
  const int kind = static_cast<int>(state.range(0));
  const Clip clip = Walk(skeleton, kind == -2 ? std::vector<Modifier>{} : Stack(kind));
  const int frames = clip.FrameCount() * 4;  // cycles: past the keys too
  const size_t channels = clip.channels.size();
  int frame = 0;
  size_t c = 0;
  for (auto _ : state) {
    const float t = static_cast<float>(frame) / clip.frame_rate;
    benchmark::DoNotOptimize(kinevo::core::EvaluateChannel(clip.channels[c], clip.frame_rate, t));
    if (++c == channels) {
      c = 0;
      if (++frame == frames) frame = 0;
    }
  }
  SetPerSample(state, 1.0);
  state.SetLabel("stateless, " + StackLabel(kind));
}
BENCHMARK(BM_ChannelSample)->Arg(-2)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(5)->Arg(6);

// The recursive definition (EvaluateModifiedRecursive) the stateless path
// unrolls, for the same samples as BM_ChannelSample: the 5-stack and the pair.
void BM_ChannelSampleRecursive(benchmark::State& state) {
  const auto skeleton = kinevo::assets::MakeHumanoid();
  const int kind = static_cast<int>(state.range(0));
  const Clip clip = Walk(skeleton, Stack(kind));
  const int frames = clip.FrameCount() * 4;
  const size_t channels = clip.channels.size();
  int frame = 0;
  size_t c = 0;
  for (auto _ : state) {
    const float t = static_cast<float>(frame) / clip.frame_rate;
    const auto& ch = clip.channels[c];
    benchmark::DoNotOptimize(
        kinevo::core::EvaluateModifiedRecursive(ch.curve, ch.modifiers, clip.frame_rate, t));
    if (++c == channels) {
      c = 0;
      if (++frame == frames) frame = 0;
    }
  }
  SetPerSample(state, 1.0);
  state.SetLabel("recursive, " + StackLabel(kind));
}
BENCHMARK(BM_ChannelSampleRecursive)->Arg(5)->Arg(6);

// A whole pose of the 50-DOF humanoid (SamplePose, stateless: the editor's
// playback path) per iteration. range(0) as BM_ChannelSample.
void BM_PoseSample(benchmark::State& state) {
  const auto skeleton = kinevo::assets::MakeHumanoid();
  const int kind = static_cast<int>(state.range(0));
  const Clip clip = Walk(skeleton, kind == -2 ? std::vector<Modifier>{} : Stack(kind));
  const std::vector<int> dof_channel = kinevo::core::ResolveDofChannels(clip, skeleton);
  std::vector<float> q(skeleton.DofCount());
  const int frames = clip.FrameCount();
  int frame = 0;
  for (auto _ : state) {
    kinevo::core::SamplePose(clip, dof_channel, skeleton,
                             static_cast<float>(frame) / clip.frame_rate, q);
    benchmark::DoNotOptimize(q.data());
    if (++frame == frames) frame = 0;
  }
  SetPerSample(state, static_cast<double>(clip.channels.size()));
  state.SetLabel("SamplePose, " + StackLabel(kind));
}
BENCHMARK(BM_PoseSample)->Arg(-2)->Arg(5)->Arg(6);

// Issue 16's line: every channel of the 50-DOF humanoid's walk sampled
// frame by frame through a ModifierCursor per channel (built once, as a
// player or Bake would), over 4x the clip so the cycles modifier wraps.
// range(0): -2 = no modifiers (a cursor over the keys alone), 0..4 = one
// modifier of that kind, 5 = the 5-modifier stack. Per channel sample.
void BM_CursorPose(benchmark::State& state) {
  const auto skeleton = kinevo::assets::MakeHumanoid();
  const int kind = static_cast<int>(state.range(0));
  const Clip clip = Walk(skeleton, kind == -2 ? std::vector<Modifier>{} : Stack(kind));
  std::vector<kinevo::core::ModifierCursor> cursors;
  for (const auto& ch : clip.channels)
    cursors.emplace_back(ch.curve, ch.modifiers, clip.frame_rate);
  std::vector<float> row(cursors.size());
  const int frames = clip.FrameCount() * 4;
  int frame = 0;
  for (auto _ : state) {
    const float t = static_cast<float>(frame) / clip.frame_rate;
    for (size_t c = 0; c < cursors.size(); ++c) row[c] = cursors[c].Evaluate(t);
    benchmark::DoNotOptimize(row.data());
    if (++frame == frames) frame = 0;
  }
  SetPerSample(state, static_cast<double>(cursors.size()));
  state.SetLabel("cursor, " + StackLabel(kind));
}
BENCHMARK(BM_CursorPose)->Arg(-2)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(5)->Arg(6);

// Issue 16's line, batched: every channel of the walk evaluated over all its
// frames (4x the clip, 124 frames, so the cycles modifier wraps) in one
// ModifierCursor batch call per channel, as Bake does. The cursors are built
// once (as a player or Bake builds them per clip). Per channel sample.
void BM_BatchChannels(benchmark::State& state) {
  const auto skeleton = kinevo::assets::MakeHumanoid();
  const int kind = static_cast<int>(state.range(0));
  const Clip clip = Walk(skeleton, kind == -2 ? std::vector<Modifier>{} : Stack(kind));
  std::vector<kinevo::core::ModifierCursor> cursors;
  for (const auto& ch : clip.channels)
    cursors.emplace_back(ch.curve, ch.modifiers, clip.frame_rate);
  const int frames = clip.FrameCount() * 4;
  std::vector<float> times(frames), column(frames);
  for (int f = 0; f < frames; ++f) times[f] = static_cast<float>(f) / clip.frame_rate;
  for (auto _ : state) {
    for (auto& cursor : cursors) {
      cursor.Evaluate(times, column);
      benchmark::DoNotOptimize(column.data());
    }
  }
  SetPerSample(state, static_cast<double>(cursors.size()) * frames);
  state.SetLabel("batch, " + StackLabel(kind));
}
BENCHMARK(BM_BatchChannels)->Arg(-2)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(5)->Arg(6);

// Bake of the walk (31 frames x 50 DOFs) with the stack on every channel:
// what FK, the GA, export and the runtime clip builder sample through.
void BM_BakeClip(benchmark::State& state) {
  const auto skeleton = kinevo::assets::MakeHumanoid();
  const int kind = static_cast<int>(state.range(0));
  const Clip clip = Walk(skeleton, kind == -2 ? std::vector<Modifier>{} : Stack(kind));
  for (auto _ : state) {
    auto baked = kinevo::core::Bake(clip, skeleton);
    benchmark::DoNotOptimize(baked);
  }
  SetPerSample(state, static_cast<double>(clip.channels.size()) * clip.FrameCount());
  state.SetLabel("Bake, " + StackLabel(kind));
}
BENCHMARK(BM_BakeClip)->Arg(-2)->Arg(5)->Arg(6);

}  // namespace

BENCHMARK_MAIN();
