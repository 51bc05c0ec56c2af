// Captures at scale (issue 17): the demo project with the 2,752-frame CMU
// jump imported as a new character (96 channels at 120 Hz), and an hour of
// 120 Hz capture synthesised on the humanoid's 50 DOFs (432,001 frames):
// load and save of each, the file size, the keys' bytes in memory (key_mb),
// and the project copy the autosave makes on the UI thread. Memory: the process's peak RSS after the hour's
// load is reported as a counter (max_rss_mb), since a bench of an hour's
// load is also one of its memory.
//
// The machine is shared: report the minimum of repetitions
// (--benchmark_repetitions=5 --benchmark_report_aggregates_only=false).
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "core/io/bvh/bvh_import.h"
#include "core/project/project_io.h"

namespace {

namespace core = kinevo::core;
namespace fs = std::filesystem;

std::string TempPath(const std::string& name) {
  return (fs::temp_directory_path() /
          ("kinevo_capture_bench_" + std::to_string(getpid()) + "_" + name + ".kinevo"))
      .string();
}

core::Project Demo() {
  auto demo = core::LoadProject(std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo");
  return demo.ok() ? std::move(demo).value() : core::Project{};
}

// The demo plus the jump as a new character, as `kinevo-cli import
// cgspeed_01_01_forward_jumps.bvh --into demo.kinevo` makes it.
const core::Project& JumpProject() {
  static const core::Project p = [] {
    core::Project demo = Demo();
    auto jump = core::ImportBvh(std::string(KINEVO_SOURCE_DIR) +
                                "/tests/data/bvh/cmu/cgspeed_01_01_forward_jumps.bvh");
    if (!jump.ok() || demo.clips.empty()) return core::Project{};
    demo.scene.AddCharacter(jump->characters[0].name, jump->characters[0].skeleton);
    demo.clips.push_back(jump->clips[0]);
    return demo;
  }();
  return p;
}

// An hour at 120 Hz on the humanoid: one linear key per frame on each of its
// DOFs, smooth motion plus a little noise, as a capture retargeted onto it.
const core::Project& HourProject() {
  static const core::Project p = [] {
    core::Project demo = Demo();
    const int humanoid = demo.scene.FindCharacter("humanoid");
    if (humanoid < 0) return core::Project{};
    const core::Skeleton& sk = demo.scene.characters[humanoid].skeleton;
    core::Clip clip;
    clip.name = "hour";
    clip.character = "humanoid";
    clip.frame_rate = 120.0f;
    const int frames = 3600 * 120 + 1;
    clip.duration = static_cast<float>(frames - 1) / clip.frame_rate;
    unsigned noise = 12345;
    for (int d = 0; d < sk.DofCount(); ++d) {
      std::vector<core::Key> keys(static_cast<size_t>(frames),
                                  core::MakeKey(0.0f, 0.0f, core::Interpolation::kLinear));
      for (int f = 0; f < frames; ++f) {
        noise = noise * 1664525u + 1013904223u;
        keys[f].time = static_cast<float>(static_cast<double>(f) / clip.frame_rate);
        keys[f].value = 0.3f * std::sin(0.01f * f + d) + 1e-4f * static_cast<float>(noise >> 16);
      }
      core::Channel ch;
      ch.target = sk.dof(d).name;
      ch.curve = core::Curve(std::move(keys));
      clip.channels.push_back(std::move(ch));
    }
    demo.clips.push_back(std::move(clip));
    return demo;
  }();
  return p;
}

double MaxRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

void Save(benchmark::State& state, const core::Project& p, const std::string& name) {
  if (p.clips.empty()) {
    state.SkipWithError("could not build the project");
    return;
  }
  const std::string path = TempPath(name);
  for (auto _ : state) {
    if (core::Status s = core::SaveProject(p, path); !s.ok()) {
      state.SkipWithError(s.message().c_str());
      break;
    }
  }
  state.counters["file_mb"] = static_cast<double>(fs::file_size(path)) / 1e6;
  fs::remove(path);
  fs::remove(core::BackupPathFor(path));
}

void Load(benchmark::State& state, const core::Project& p, const std::string& name) {
  if (p.clips.empty()) {
    state.SkipWithError("could not build the project");
    return;
  }
  const std::string path = TempPath(name);
  if (core::Status s = core::SaveProject(p, path); !s.ok()) {
    state.SkipWithError(s.message().c_str());
    return;
  }
  for (auto _ : state) {
    auto loaded = core::LoadProject(path);
    if (!loaded.ok()) {
      state.SkipWithError(loaded.message().c_str());
      break;
    }
    benchmark::DoNotOptimize(loaded->clips.data());
    size_t key_bytes = 0;
    for (const core::Clip& c : loaded->clips) {
      for (const core::Channel& ch : c.channels) key_bytes += ch.curve.KeyBytes();
    }
    state.counters["key_mb"] = static_cast<double>(key_bytes) / 1e6;
  }
  state.counters["file_mb"] = static_cast<double>(fs::file_size(path)) / 1e6;
  state.counters["max_rss_mb"] = MaxRssMb();
  fs::remove(path);
}

// The copy Autosave::Tick makes on the UI thread before the worker writes:
// with keys shared copy-on-write it is one reference count per channel.
void Copy(benchmark::State& state, const core::Project& p) {
  for (auto _ : state) {
    core::Project copy = p;
    benchmark::DoNotOptimize(copy.clips.data());
  }
}

void BM_SaveJumpProject(benchmark::State& state) {
  Save(state, JumpProject(), "jump_save");
}
void BM_LoadJumpProject(benchmark::State& state) {
  Load(state, JumpProject(), "jump_load");
}
void BM_CopyJumpProject(benchmark::State& state) {
  Copy(state, JumpProject());
}
void BM_SaveHourCapture(benchmark::State& state) {
  Save(state, HourProject(), "hour_save");
}
void BM_LoadHourCapture(benchmark::State& state) {
  Load(state, HourProject(), "hour_load");
}
void BM_CopyHourCapture(benchmark::State& state) {
  Copy(state, HourProject());
}

BENCHMARK(BM_SaveJumpProject)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadJumpProject)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CopyJumpProject)->Unit(benchmark::kMillisecond);
// The hour runs last (its peak RSS then includes the jump's, which is small
// beside it) and once per repetition: each load takes seconds.
BENCHMARK(BM_SaveHourCapture)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_LoadHourCapture)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_CopyHourCapture)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
