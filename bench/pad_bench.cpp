// The draw-ahead pad's cost per display frame (ui/pad/draw_ahead_pad.h): one
// fixed step (the completer observes the pen, or draws on its own in
// autopilot) plus the prediction of the next second (Predict(30) at 30 Hz),
// which the pad runs on the UI thread once per tick. Each completer after 10
// seconds and after 2 minutes of drawing a circle (the generator's memory
// is bounded; nearest-neighbour matching searches every frame it kept).
#include <cmath>

#include <benchmark/benchmark.h>

#include "ui/pad/draw_ahead_pad.h"

namespace {

using kinevo::ui::DrawAheadPad;
using kinevo::ui::PenSample;

glm::vec2 Circle(double t) {
  const double a = 2.0 * 3.14159265358979 * t / 1.85;
  return glm::vec2(0.5f + 0.3f * static_cast<float>(std::cos(a)),
                   0.5f + 0.3f * static_cast<float>(std::sin(a)));
}

DrawAheadPad Trained(int completer, double seconds) {
  DrawAheadPad pad;
  pad.SetCompleter(DrawAheadPad::CompleterNames()[static_cast<size_t>(completer)]);
  const int frames = static_cast<int>(seconds * 30.0);
  for (int i = 0; i < frames; ++i) {
    pad.Tick(1.0 / 30.0, PenSample{true, true, Circle(pad.clock() + 1.0 / 30.0)});
  }
  return pad;
}

// args: completer index (mogen, nearest, linear, hold), seconds drawn before.
void BM_PadDrawingTick(benchmark::State& state) {
  DrawAheadPad pad = Trained(static_cast<int>(state.range(0)), static_cast<double>(state.range(1)));
  for (auto _ : state) {
    pad.Tick(1.0 / 30.0, PenSample{true, true, Circle(pad.clock() + 1.0 / 30.0)});
    benchmark::DoNotOptimize(pad.prediction().data());
  }
  state.SetLabel(pad.completer_name());
}

void BM_PadAutopilotTick(benchmark::State& state) {
  DrawAheadPad pad = Trained(static_cast<int>(state.range(0)), static_cast<double>(state.range(1)));
  pad.set_autopilot(true);
  for (auto _ : state) {
    pad.Tick(1.0 / 30.0, PenSample{});
    benchmark::DoNotOptimize(pad.prediction().data());
  }
  state.SetLabel(pad.completer_name());
}

void Args(benchmark::internal::Benchmark* b) {
  for (int seconds : {10, 120}) {
    for (int c = 0; c < 4; ++c) b->Args({c, seconds});
  }
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_PadDrawingTick)->Apply(Args);
BENCHMARK(BM_PadAutopilotTick)->Apply(Args);

}  // namespace

BENCHMARK_MAIN();
