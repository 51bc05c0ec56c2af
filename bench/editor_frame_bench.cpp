// The editor's frame time with the demo project open and playing, at
// 1280x720, beside Dear ImGui's own example_glfw_vulkan (compiled from the
// Debian package's examples/, not copied: see bench/CMakeLists.txt) in the same
// window size. Both run in a real window, so run this under Xvfb
// (scripts/bench.sh does). Rounds alternate kinevo / example so that a change
// of machine load hits both alike.
//
// Counters: median_ms, p95_ms, median_fps over every frame of the run (the
// first frame, which includes start-up, excluded). KINEVO_BENCH_FRAMES sets
// the frames per run (default 600).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "app/editor/run_editor.h"

// The example's main(), renamed by -Dmain=ImGuiExampleMain.
int ImGuiExampleMain(int, char**);

namespace {

using Clock = std::chrono::steady_clock;

int FramesPerRun() {
  const char* v = std::getenv("KINEVO_BENCH_FRAMES");
  return v != nullptr && std::atoi(v) > 10 ? std::atoi(v) : 600;
}

// The example's loop calls glfwWindowShouldClose once per frame; the bench
// build redirects that call here (-DglfwWindowShouldClose=...), which records
// the wall time between calls and ends the loop after the wanted frames.
struct ExampleShim {
  int target = 0;
  int calls = 0;
  Clock::time_point last;
  std::vector<float> frame_ms;
} g_shim;

struct Stats {
  float median = 0, p95 = 0;
};

Stats Summarise(std::vector<float> ms) {
  Stats s;
  if (ms.empty()) return s;
  std::sort(ms.begin(), ms.end());
  s.median = ms[ms.size() / 2];
  s.p95 = ms[std::min(ms.size() - 1, static_cast<size_t>(0.95 * static_cast<double>(ms.size())))];
  return s;
}

std::vector<float> g_kinevo_all, g_kinevo_swapchain_all, g_kinevo_onion_all, g_example_all;

void Report(benchmark::State& state, const std::vector<float>& ms) {
  const Stats s = Summarise(ms);
  state.counters["median_ms"] = s.median;
  state.counters["p95_ms"] = s.p95;
  state.counters["median_fps"] = s.median > 0 ? 1000.0 / s.median : 0.0;
  state.counters["frames"] = static_cast<double>(ms.size());
}

// Runs the editor in this process with `args` (after argv[0]) plus
// --frame-stats, and returns the frame times it wrote; nullopt after
// telling `state` why (`what` names the run in the message).
std::optional<std::vector<float>> EditorFrameTimes(benchmark::State& state,
                                                   std::vector<std::string> args,
                                                   const char* what) {
  const std::string stats = (std::filesystem::temp_directory_path() /
                             ("kinevo_frame_stats_" + std::to_string(getpid()) + ".json"))
                                .string();
  args.insert(args.begin(), "kinevo");
  args.push_back("--frame-stats");
  args.push_back(stats);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  if (kinevo::app::RunEditor(static_cast<int>(args.size()), argv.data()) != 0) {
    state.SkipWithError(
        (std::string(what) + " failed (is there a display? run under xvfb-run)").c_str());
    return std::nullopt;
  }
  std::ifstream in(stats);
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  in.close();
  std::filesystem::remove(stats);
  if (j.is_discarded() || !j.contains("frame_ms")) {
    state.SkipWithError("the editor wrote no --frame-stats JSON");
    return std::nullopt;
  }
  return j["frame_ms"].get<std::vector<float>>();
}

std::string DemoProject() {
  return std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";
}

// One editor run per iteration. `present` ("" or "swapchain") is passed as
// KINEVO_PRESENT: the default on lavapipe presents through X11 shared memory,
// "swapchain" through Vulkan's swapchain as ImGui's example does.
void RunKinevo(benchmark::State& state, const char* present, std::vector<float>* all) {
  if (*present != 0) {
    setenv("KINEVO_PRESENT", present, 1);
  } else {
    unsetenv("KINEVO_PRESENT");
  }
  const std::string frames = std::to_string(FramesPerRun() + 1);
  std::vector<float> ms;
  for (auto _ : state) {
    auto run =
        EditorFrameTimes(state, {DemoProject(), "--play", "--size", "1280x720", "--frames", frames},
                         "kinevo::app::RunEditor");
    if (!run) return;
    ms = std::move(*run);
    if (!ms.empty()) ms.erase(ms.begin());  // start-up
  }
  unsetenv("KINEVO_PRESENT");
  all->insert(all->end(), ms.begin(), ms.end());
  Report(state, ms);
}

void BM_KinevoEditor(benchmark::State& state) {
  RunKinevo(state, "", &g_kinevo_all);
}

// "onion skin 5+5": the same playback with View > Onion Skin on, 5 ghosts
// before and 5 after the playhead every 3 frames for each of the demo's two
// characters (20 ghosts, each one FK and a body's triangles), read from a
// preferences file the run names.
void BM_KinevoEditorOnionSkin(benchmark::State& state) {
  unsetenv("KINEVO_PRESENT");
  const std::string prefs = (std::filesystem::temp_directory_path() /
                             ("kinevo_onion_prefs_" + std::to_string(getpid()) + ".json"))
                                .string();
  std::ofstream(prefs) << R"({"version": 1, "view": {"onion": {"enabled": true, "before": 5,)"
                          R"( "after": 5, "step": 3}}})";
  const std::string frames = std::to_string(FramesPerRun() + 1);
  std::vector<float> ms;
  for (auto _ : state) {
    auto run = EditorFrameTimes(
        state,
        {DemoProject(), "--play", "--size", "1280x720", "--frames", frames, "--preferences", prefs},
        "kinevo with onion skin");
    if (!run) break;
    ms = std::move(*run);
    if (!ms.empty()) ms.erase(ms.begin());  // start-up
  }
  std::filesystem::remove(prefs);
  std::filesystem::remove(prefs + ".bak");
  g_kinevo_onion_all.insert(g_kinevo_onion_all.end(), ms.begin(), ms.end());
  Report(state, ms);
}

void BM_KinevoEditorSwapchain(benchmark::State& state) {
  RunKinevo(state, "swapchain", &g_kinevo_swapchain_all);
}

// The Evolve workspace: bench/evolve_grid.script sets up the kick experiment
// (population 100, 12 tiles), runs 20 generations off the UI thread, then
// lets the 12-tile grid play for 300 frames. The script's two `sleep 0.5`
// mark the run: median_ms / p95_ms are over the frames after the second
// mark (the grid playing), job_longest_ms is the longest frame between the
// marks (the UI while the generations run).
void BM_KinevoEvolveGrid(benchmark::State& state) {
  unsetenv("KINEVO_PRESENT");
  const std::string script = std::string(KINEVO_SOURCE_DIR) + "/bench/evolve_grid.script";
  std::vector<float> grid, job;
  for (auto _ : state) {
    const auto run = EditorFrameTimes(
        state, {DemoProject(), "--size", "1280x720", "--script", script, "--frames", "1000000"},
        "the Evolve script");
    if (!run) return;
    const std::vector<float>& ms = *run;
    std::vector<size_t> marks;
    for (size_t i = 0; i < ms.size(); ++i) {
      if (ms[i] > 400.0f) marks.push_back(i);
    }
    if (marks.size() != 2) {
      state.SkipWithError("expected the script's two 0.5 s marks in the frame times");
      return;
    }
    job.assign(ms.begin() + static_cast<long>(marks[0]) + 1,
               ms.begin() + static_cast<long>(marks[1]));
    grid.assign(ms.begin() + static_cast<long>(marks[1]) + 1, ms.end());
  }
  Report(state, grid);
  state.counters["job_longest_ms"] = job.empty() ? 0.0 : *std::max_element(job.begin(), job.end());
  state.counters["job_frames"] = static_cast<double>(job.size());
}

// The MoGen workspace in supervise mode: bench/mogen_supervise.script learns
// the walk, then supervises with the hips driven by the playing walk (the
// generator steps at 30 Hz on the UI thread, Predict(30) for the ghosts on a
// background job). median_ms / p95_ms are over the frames after the
// script's `sleep 0.5` mark.
// Runs the editor on the demo with bench/SCRIPT and reports the frames after
// the script's `sleep 0.5` mark (the last frame over 400 ms).
void ReportFramesAfterMark(benchmark::State& state, const char* script_file, const char* what) {
  unsetenv("KINEVO_PRESENT");
  const std::string script = std::string(KINEVO_SOURCE_DIR) + "/bench/" + script_file;
  std::vector<float> after;
  for (auto _ : state) {
    const auto run = EditorFrameTimes(
        state, {DemoProject(), "--size", "1280x720", "--script", script, "--frames", "1000000"},
        what);
    if (!run) return;
    const std::vector<float>& ms = *run;
    size_t mark = ms.size();
    for (size_t i = 0; i < ms.size(); ++i) {
      if (ms[i] > 400.0f) mark = i;
    }
    if (mark == ms.size()) {
      state.SkipWithError("expected the script's 0.5 s mark in the frame times");
      return;
    }
    after.assign(ms.begin() + static_cast<long>(mark) + 1, ms.end());
  }
  Report(state, after);
}

void BM_KinevoMogenSupervise(benchmark::State& state) {
  ReportFramesAfterMark(state, "mogen_supervise.script", "the MoGen script");
}

// A crowd of 1,000 agents walking in the layout: bench/crowd_frames.script
// makes the default crowd and plays it (boids at 30 Hz, every agent posed
// and drawn instanced every frame). median_ms / p95_ms are over the frames
// after the script's `sleep 0.5` mark.
void BM_KinevoCrowd(benchmark::State& state) {
  ReportFramesAfterMark(state, "crowd_frames.script", "the crowd script");
}

void BM_ImGuiExampleGlfwVulkan(benchmark::State& state) {
  for (auto _ : state) {
    g_shim = ExampleShim{};
    g_shim.target = FramesPerRun() + 1;
    char name[] = "example_glfw_vulkan";
    char* argv[] = {name, nullptr};
    // The example saves imgui.ini in the working directory: keep it out of
    // the source tree.
    const std::filesystem::path cwd = std::filesystem::current_path();
    const std::filesystem::path scratch =
        std::filesystem::temp_directory_path() / ("kinevo_example_" + std::to_string(getpid()));
    std::filesystem::create_directories(scratch);
    std::filesystem::current_path(scratch);
    const int rc = ImGuiExampleMain(1, argv);
    std::filesystem::current_path(cwd);
    std::filesystem::remove_all(scratch);
    if (rc != 0) {
      state.SkipWithError("example_glfw_vulkan failed (is there a display? run under xvfb-run)");
      return;
    }
  }
  std::vector<float> ms = g_shim.frame_ms;
  if (!ms.empty()) ms.erase(ms.begin());
  g_example_all.insert(g_example_all.end(), ms.begin(), ms.end());
  Report(state, ms);
}

}  // namespace

extern "C" int KinevoExampleWindowShouldClose(GLFWwindow* window) {
  const Clock::time_point now = Clock::now();
  if (g_shim.calls > 0) {
    g_shim.frame_ms.push_back(std::chrono::duration<float, std::milli>(now - g_shim.last).count());
  }
  g_shim.last = now;
  ++g_shim.calls;
  return g_shim.calls > g_shim.target || glfwWindowShouldClose(window);
}

int main(int argc, char** argv) {
  for (int round = 0; round < 3; ++round) {
    benchmark::RegisterBenchmark("BM_KinevoEditor", BM_KinevoEditor)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark("BM_KinevoEditorOnionSkin", BM_KinevoEditorOnionSkin)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark("BM_KinevoEditorSwapchain", BM_KinevoEditorSwapchain)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark("BM_KinevoEvolveGrid", BM_KinevoEvolveGrid)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark("BM_KinevoMogenSupervise", BM_KinevoMogenSupervise)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark("BM_KinevoCrowd", BM_KinevoCrowd)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark("BM_ImGuiExampleGlfwVulkan", BM_ImGuiExampleGlfwVulkan)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const Stats k = Summarise(g_kinevo_all), ks = Summarise(g_kinevo_swapchain_all),
              ko = Summarise(g_kinevo_onion_all), e = Summarise(g_example_all);
  auto line = [&e](const char* name, const Stats& s) {
    if (s.median <= 0 || e.median <= 0) return;
    std::printf(
        "all rounds: %s median %.2f ms (%.1f FPS), p95 %.2f ms; ratio to the example %.2f\n", name,
        s.median, 1000.0 / s.median, s.p95, s.median / e.median);
  };
  line("kinevo (default presentation)", k);
  line("kinevo (KINEVO_PRESENT=swapchain)", ks);
  line("kinevo (onion skin 5+5)", ko);
  line("example_glfw_vulkan", e);
  return 0;
}
