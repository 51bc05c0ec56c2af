// glTF export and import of a 60 s, 60 fps humanoid clip, and BVH import of
// the 2,752-frame CMU jump capture (issue 4). Targets: export <= 50 ms and
// BVH import <= 50 ms on one core.
//
//   (a) BM_ExportGlb: BuildGltf + PackGlb in memory (no file system): the
//       skeleton, skin, box figure and one animation whose 50 DOF curves are
//       the humanoid's walk keys (bezier, auto-clamped handles) repeated for
//       60 s, plus an easing key pair (bounce / elastic / back) on every DOF
//       the walk does not key, so every channel is resampled and reduced.
//   (b) BM_ImportGlb: ImportGltfFromMemory of that .glb.
//   (c) BM_ImportBvh: ImportBvhFromText of the CMU capture (the file is read
//       once, outside the timed loop; reading it from the page cache adds
//       about 0.2 ms).
//   (d) BM_AssimpImportBvh (when libassimp-dev is installed): Assimp's BVH
//       importer on the same text, the peer for (c).
//   (e) BM_LoadProject: LoadProject of assets/demo/demo.kinevo (read, parse,
//       schema walk, Validate), the cost of opening the demo in the editor.
//
// Counters: "keys" (glTF keys written), "frames" (resampled frames before
// reduction), "values" (BVH channel values parsed).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "assets/characters/humanoid.h"
#include "assets/motions/motions.h"
#include "core/io/bvh/bvh_import.h"
#include "core/io/gltf/gltf_export.h"
#include "core/io/gltf/gltf_import.h"
#include "core/project/project_io.h"

#ifdef KINEVO_HAVE_ASSIMP
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#endif

namespace {

using namespace kinevo;

constexpr float kSeconds = 60.0f;
constexpr float kRate = 60.0f;

// The walk's keys repeated cycle after cycle up to kSeconds; DOFs the walk
// leaves alone get eased keys (one easing family per DOF, every 1.5 s).
core::Project LongClipProject() {
  core::Project project;
  project.name = "io_bench";
  const core::Skeleton skeleton = assets::MakeHumanoid();
  project.scene.AddCharacter(assets::kHumanoidName, skeleton);
  const core::Clip walk = assets::MakeWalk(skeleton, assets::kHumanoidName, "walk");
  core::Clip clip;
  clip.name = "long_walk";
  clip.character = assets::kHumanoidName;
  clip.duration = kSeconds;
  clip.frame_rate = kRate;
  const float cycle = walk.duration;
  for (const core::Channel& channel : walk.channels) {
    if (channel.kind != core::ChannelKind::kDof) continue;
    std::vector<core::Key> keys;
    for (int c = 0; c * cycle < kSeconds; ++c) {
      for (const core::Key& key : channel.curve.keys()) {
        // The cycle's last key coincides with the next cycle's first.
        if (c > 0 && key.time <= 0.0f) continue;
        core::Key k = key;
        k.time += c * cycle;
        k.left_handle.x += c * cycle;
        k.right_handle.x += c * cycle;
        if (k.time > kSeconds) break;
        keys.push_back(k);
      }
    }
    core::Channel ch;
    ch.target = channel.target;
    ch.curve = core::Curve(std::move(keys));
    clip.channels.push_back(std::move(ch));
  }
  const core::EasingFamily families[] = {core::EasingFamily::kBounce, core::EasingFamily::kElastic,
                                         core::EasingFamily::kBack};
  for (int d = 0; d < skeleton.DofCount(); ++d) {
    const core::Dof& dof = skeleton.dof(d);
    if (clip.FindChannel(dof.name) >= 0) continue;
    const float amplitude = dof.kind == core::DofKind::kTranslateX ||
                                    dof.kind == core::DofKind::kTranslateY ||
                                    dof.kind == core::DofKind::kTranslateZ
                                ? 0.02f
                                : 0.1f;
    std::vector<core::Key> keys;
    for (int k = 0; k * 1.5f <= kSeconds; ++k) {
      const core::Easing easing{families[(d + k) % 3], core::EasingMode::kInOut};
      keys.push_back(
          core::MakeEasedKey(k * 1.5f, dof.default_value + (k % 2 ? amplitude : 0.0f), easing));
    }
    core::Channel ch;
    ch.target = dof.name;
    ch.curve = core::Curve(std::move(keys));
    clip.channels.push_back(std::move(ch));
  }
  project.clips.push_back(std::move(clip));
  return project;
}

std::string Glb(const core::Project& project, core::GltfExportStats* stats) {
  auto doc = core::BuildGltf(project, {}, "", false);
  if (!doc.ok()) {
    std::fprintf(stderr, "io_bench: export failed: %s\n", doc.status().message().c_str());
    std::abort();
  }
  if (stats) *stats = doc->stats;
  return core::PackGlb(*doc);
}

std::string BvhText() {
  const std::string path =
      std::string(KINEVO_SOURCE_DIR) + "/tests/data/bvh/cmu/cgspeed_01_01_forward_jumps.bvh";
  auto text = core::ReadFile(path);
  if (!text.ok()) {
    std::fprintf(stderr, "io_bench: %s\n", text.status().message().c_str());
    std::abort();
  }
  return *text;
}

void BM_ExportGlb(benchmark::State& state) {
  const core::Project project = LongClipProject();
  core::GltfExportStats stats;
  for (auto _ : state) {
    std::string glb = Glb(project, &stats);
    benchmark::DoNotOptimize(glb.data());
  }
  state.counters["keys"] = static_cast<double>(stats.keys);
  state.counters["frames"] = static_cast<double>(stats.frames);
  state.counters["max_rot_err_deg"] = stats.max_rotation_error * 180.0 / 3.14159265358979;
}
BENCHMARK(BM_ExportGlb)->Unit(benchmark::kMillisecond);

void BM_ImportGlb(benchmark::State& state) {
  const std::string glb = Glb(LongClipProject(), nullptr);
  for (auto _ : state) {
    auto result = core::ImportGltfFromMemory(glb, "long_walk.glb");
    if (!result.ok()) {
      state.SkipWithError(result.status().message().c_str());
      return;
    }
    benchmark::DoNotOptimize(result->clips.data());
  }
  state.counters["bytes"] = static_cast<double>(glb.size());
}
BENCHMARK(BM_ImportGlb)->Unit(benchmark::kMillisecond);

void BM_ImportBvh(benchmark::State& state) {
  const std::string text = BvhText();
  long long values = 0;
  for (auto _ : state) {
    auto result = core::ImportBvhFromText(text, "cgspeed_01_01_forward_jumps.bvh");
    if (!result.ok()) {
      state.SkipWithError(result.status().message().c_str());
      return;
    }
    values = 0;
    for (const core::Channel& c : result->clips[0].channels) values += c.curve.KeyCount();
    benchmark::DoNotOptimize(result->clips.data());
  }
  state.counters["values"] = static_cast<double>(values);
}
BENCHMARK(BM_ImportBvh)->Unit(benchmark::kMillisecond);

#ifdef KINEVO_HAVE_ASSIMP
void BM_AssimpImportBvh(benchmark::State& state) {
  const std::string text = BvhText();
  for (auto _ : state) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFileFromMemory(text.data(), text.size(), 0, "bvh");
    if (!scene || scene->mNumAnimations == 0) {
      state.SkipWithError(importer.GetErrorString());
      return;
    }
    benchmark::DoNotOptimize(scene->mAnimations);
  }
}
BENCHMARK(BM_AssimpImportBvh)->Unit(benchmark::kMillisecond);
#endif

void BM_LoadProject(benchmark::State& state) {
  const std::string path = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";
  size_t clips = 0;
  for (auto _ : state) {
    auto project = core::LoadProject(path);
    if (!project.ok()) {
      state.SkipWithError(project.status().message().c_str());
      return;
    }
    clips = project->clips.size();
    benchmark::DoNotOptimize(project->clips.data());
  }
  state.counters["clips"] = static_cast<double>(clips);
}
BENCHMARK(BM_LoadProject)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
