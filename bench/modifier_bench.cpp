// Curve modifiers on the bundled humanoid's walk (50 DOFs): the cost of one
// channel sample with no modifier (plain key evaluation), with one modifier of
// each kind, and with a 5-modifier stack (cycles, noise, envelope, stepped,
// generator), and a whole-pose SamplePose with the stack on every channel.
// Issue 16's target: <= 10 ns per channel sample.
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

std::vector<Modifier> Stack(int kinds) {
  std::vector<Modifier> all = {{kinevo::core::CyclesModifier{}},
                               {kinevo::core::NoiseModifier{0.05f, 0.25f, 0.0f, 3}},
                               kinevo::core::MakeModifier(2),
                               {kinevo::core::SteppedModifier{}},
                               {kinevo::core::GeneratorModifier{{0.0f, 0.0f, 0.01f}, true}}};
  if (kinds >= 0 && kinds < 5) return {all[kinds]};
  return all;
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
  state.SetLabel(kind == -2  ? "keys only"
                 : kind == 5 ? "5-modifier stack"
                             : std::string(kinevo::core::ModifierKindName(kind)));
}
BENCHMARK(BM_ChannelSample)->Arg(-2)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(5);

// A whole pose of the 50-DOF humanoid (SamplePose) per iteration.
void BM_PoseSample(benchmark::State& state) {
  const auto skeleton = kinevo::assets::MakeHumanoid();
  const Clip clip = Walk(skeleton, state.range(0) ? Stack(5) : std::vector<Modifier>{});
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
  state.SetLabel(state.range(0) ? "5-modifier stack" : "keys only");
}
BENCHMARK(BM_PoseSample)->Arg(0)->Arg(1);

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
  state.SetLabel(kind == -2  ? "cursor, keys only"
                 : kind == 5 ? "cursor, 5-modifier stack"
                             : "cursor, " + std::string(kinevo::core::ModifierKindName(kind)));
}
BENCHMARK(BM_CursorPose)->Arg(-2)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(5);

}  // namespace

BENCHMARK_MAIN();
