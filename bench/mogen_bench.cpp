// The MoGen step (learn/mogen/generator.h) at N = 50 channels after an hour
// of input, beside the nearest-neighbour baseline on the same history
// (issue 12: a step must cost <= 1 ms on one core).
//
// The input is a synthetic gait: 50 channels, each a mix of harmonics of a
// cycle whose period wanders between 0.9 and 1.1 s, with a little
// deterministic noise, so that ALL(t) keeps meeting new patterns for the
// whole hour and the memory fills to its limits (several hundred segments
// per channel). Supervise mode: the first 6 channels (the hips) are driven.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "learn/mogen/baselines.h"
#include "learn/mogen/generator.h"

namespace {

using kinevo::learn::mogen::Completer;
using kinevo::learn::mogen::DimChannel;
using kinevo::learn::mogen::Generator;
using kinevo::learn::mogen::GeneratorSettings;
using kinevo::learn::mogen::NearestCompleter;

constexpr int kChannels = 50;
constexpr double kRate = 30.0;  // the pose pipeline's step

struct Gait {
  double phase = 0.0;
  uint32_t noise = 12345;
  std::vector<float> Next(int64_t t) {
    const double period = 1.0 + 0.1 * std::sin(t / (kRate * 37.0));
    phase += 2.0 * 3.14159265358979 / (period * kRate);
    std::vector<float> f(kChannels);
    for (int c = 0; c < kChannels; ++c) {
      noise = noise * 1664525u + 1013904223u;
      f[static_cast<size_t>(c)] = static_cast<float>(
          0.6 * std::sin(phase + 0.7 * c) + 0.25 * std::sin(2.0 * phase + 1.3 * c) +
          0.1 * std::cos(3.0 * phase + 0.4 * c) + 0.01 * ((noise >> 8) / double(1 << 24) - 0.5));
    }
    return f;
  }
};

std::vector<DimChannel> Channels() {
  std::vector<DimChannel> channels;
  for (int c = 0; c < kChannels; ++c) channels.push_back({"c" + std::to_string(c), 0.01f});
  return channels;
}

// One history per completer kind, built once: an hour at kRate.
template <typename Make>
Completer& WithHour(std::unique_ptr<Completer>& slot, Make make, Gait& gait, int64_t& t) {
  if (!slot) {
    slot = make();
    const std::vector<uint8_t> all(kChannels, 1);
    for (t = 0; t < static_cast<int64_t>(3600 * kRate); ++t) {
      slot->Observe(gait.Next(t), all);
      slot->Step();
    }
  }
  return *slot;
}

std::unique_ptr<Completer> g_generator, g_nearest;
Gait g_generator_gait, g_nearest_gait;
int64_t g_generator_t = 0, g_nearest_t = 0;

std::vector<uint8_t> HipsDriven() {
  std::vector<uint8_t> d(kChannels, 0);
  for (int c = 0; c < 6; ++c) d[static_cast<size_t>(c)] = 1;
  return d;
}

void BM_MogenStep_N50_OneHour(benchmark::State& state) {
  Completer& g = WithHour(
      g_generator, [] { return std::make_unique<Generator>(Channels(), GeneratorSettings{}); },
      g_generator_gait, g_generator_t);
  const std::vector<uint8_t> driven = HipsDriven();
  for (auto _ : state) {
    g.Observe(g_generator_gait.Next(g_generator_t++), driven);
    benchmark::DoNotOptimize(g.Step().data());
  }
  const auto& gen = static_cast<const Generator&>(g);
  int segments = 0;
  for (int c = 0; c < kChannels; ++c) segments += gen.memory(c).stored_segments();
  state.counters["segments_per_channel"] = static_cast<double>(segments) / kChannels;
  state.counters["memory_MiB"] = static_cast<double>(gen.MemoryBytes()) / (1 << 20);
}
BENCHMARK(BM_MogenStep_N50_OneHour)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

// The ghost: the next second (30 steps) imagined without committing.
void BM_MogenPredictOneSecond_N50_OneHour(benchmark::State& state) {
  Completer& g = WithHour(
      g_generator, [] { return std::make_unique<Generator>(Channels(), GeneratorSettings{}); },
      g_generator_gait, g_generator_t);
  // In supervise mode, as the editor's ghost runs: the replay places set.
  const std::vector<uint8_t> driven = HipsDriven();
  g.Observe(g_generator_gait.Next(g_generator_t++), driven);
  g.Step();
  for (auto _ : state) benchmark::DoNotOptimize(g.Predict(30).data());
}
BENCHMARK(BM_MogenPredictOneSecond_N50_OneHour)->Unit(benchmark::kMillisecond);

// The full imagery loop (ST re-run on every imagined frame), the earlier
// Predict: what the replay saves.
void BM_MogenPredictSimulatingOneSecond_N50_OneHour(benchmark::State& state) {
  Completer& g = WithHour(
      g_generator, [] { return std::make_unique<Generator>(Channels(), GeneratorSettings{}); },
      g_generator_gait, g_generator_t);
  const auto& gen = static_cast<const Generator&>(g);
  for (auto _ : state) benchmark::DoNotOptimize(gen.PredictSimulating(30).data());
}
BENCHMARK(BM_MogenPredictSimulatingOneSecond_N50_OneHour)->Unit(benchmark::kMillisecond);

// The peer: nearest-neighbour matching over its (20 minute) window of the
// same hour.
void BM_NearestStep_N50_OneHour(benchmark::State& state) {
  Completer& g = WithHour(
      g_nearest, [] { return std::make_unique<NearestCompleter>(kChannels); }, g_nearest_gait,
      g_nearest_t);
  const std::vector<uint8_t> driven = HipsDriven();
  for (auto _ : state) {
    g.Observe(g_nearest_gait.Next(g_nearest_t++), driven);
    benchmark::DoNotOptimize(g.Step().data());
  }
}
BENCHMARK(BM_NearestStep_N50_OneHour)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
