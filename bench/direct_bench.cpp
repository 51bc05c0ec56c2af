// Solving directed scenes (core/direct, docs/DIRECTING.md): the figure 6
// scenario as committed (four characters, ~15 s), and the same four walking
// their paths back and forth for 60 s (the target: <= 1 s).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "assets/direct/figure6.h"
#include "core/direct/solver.h"

namespace {

using namespace kinevo;

core::Project Figure6(float seconds) {
  core::Project p = assets::MakeFigure6Project();
  if (seconds <= 0.0f) return p;
  auto scene = core::direct::ReadDirectScene(p.extensions.at("direct"), "figure6");
  if (!scene.ok()) std::abort();
  // Back and forth along each path until it is long enough to walk for
  // `seconds` at the character's speed.
  for (core::direct::DirectedCharacter& c : scene->characters) {
    const std::vector<core::direct::PathPoint> leg = c.path;
    auto length = [&] {
      float l = 0.0f;
      for (size_t i = 1; i < c.path.size(); ++i) l += glm::distance(c.path[i - 1].xz, c.path[i].xz);
      return l;
    };
    bool back = true;
    while (length() < c.speed * seconds) {
      std::vector<core::direct::PathPoint> next = leg;
      if (back) std::reverse(next.begin(), next.end());
      c.path.insert(c.path.end(), next.begin() + 1, next.end());
      back = !back;
    }
  }
  p.extensions["direct"] = core::direct::WriteDirectScene(*scene);
  return p;
}

void Solve(benchmark::State& state, float seconds, bool rectify = true) {
  const core::Project p = Figure6(seconds);
  core::direct::SolveOptions options;
  options.spacetime = rectify;
  options.filter_limbs = rectify;
  float solved = 0.0f, slide = 0.0f;
  int interpenetrating = 0, unreached = 0;
  for (auto _ : state) {
    auto r = core::direct::SolveProject(p, options);
    if (!r.ok()) {
      state.SkipWithError(r.message().c_str());
      return;
    }
    solved = r->report.duration;
    interpenetrating = r->report.interpenetrating_frames;
    slide = 0.0f;
    unreached = 0;
    for (const auto& c : r->report.characters)
      slide = std::max(slide, c.foot_slide_max), unreached += c.ik_unreached;
    benchmark::DoNotOptimize(r->clips.data());
  }
  state.counters["motion_s"] = solved;
  state.counters["interpenetrating_frames"] = interpenetrating;
  state.counters["foot_slide_max_mm"] = slide * 1000.0f;
  state.counters["unreached_foot_frames"] = unreached;
}

void BM_SolveFigure6(benchmark::State& state) {
  Solve(state, 0.0f);
}
void BM_SolveFourCharacters60s(benchmark::State& state) {
  Solve(state, 60.0f);
}

// Solving again after one path moved (dan's end, after the handshake): a
// SolveCache fits dan only. Alternates between the two documents, so every
// iteration is a re-solve with one character changed (fitted = 1).
void BM_ResolveFigure6OnePathMoved(benchmark::State& state) {
  const core::Project a = Figure6(0.0f);
  core::Project b = a;
  auto scene = core::direct::ReadDirectScene(b.extensions.at("direct"), "figure6");
  if (!scene.ok()) std::abort();
  scene->characters[3].path.back().xz = {1.5f, -8.0f};
  b.extensions["direct"] = core::direct::WriteDirectScene(*scene);
  core::direct::SolveCache cache;
  if (!core::direct::SolveProject(a, {}, "figure6", &cache).ok()) std::abort();
  bool flip = false;
  int fitted = 0;
  for (auto _ : state) {
    flip = !flip;
    auto r = core::direct::SolveProject(flip ? b : a, {}, "figure6", &cache);
    if (!r.ok()) {
      state.SkipWithError(r.message().c_str());
      return;
    }
    fitted = r->fitted;
    benchmark::DoNotOptimize(r->clips.data());
  }
  state.counters["fitted"] = fitted;
}
// Without the space-time pass and the limb filter (the fit and the IK only):
// the "before" of docs/DIRECTING.md's figures.
void BM_SolveFourCharacters60sFitOnly(benchmark::State& state) {
  Solve(state, 60.0f, false);
}

BENCHMARK(BM_SolveFigure6)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ResolveFigure6OnePathMoved)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SolveFourCharacters60s)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SolveFourCharacters60sFitOnly)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
