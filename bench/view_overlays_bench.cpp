// The CPU cost the View menu's overlays add to one editor frame on the demo
// project, independent of the GPU and of the machine's load on the window
// side (editor_frame_bench measures whole frames): the onion skin's ghost
// poses (stage 1 + nothing else per ghost), AppendOverlays' geometry for
// them (FK + tubes per ghost), and a motion path's recomputation after an
// edit versus its per-frame re-colouring; and the live spring chains
// (ui/pose/live_springs.h) one 60 fps frame of playback adds; and the pose
// pipeline's playing frame with the FK after it (issue 14).
#include <benchmark/benchmark.h>

#include <cmath>

#include "assets/demo/demo_project.h"
#include "core/runtime/dof_pose.h"
#include "core/secondary/secondary_commands.h"
#include "ui/pose/live_springs.h"
#include "ui/pose/pose_pipeline.h"
#include "ui/scene_mesh.h"
#include "ui/view/motion_path.h"
#include "ui/view/onion_skin.h"

namespace {

using namespace kinevo;

struct Demo {
  core::Project project = assets::MakeDemoProject();
  ui::ViewRange range{project.timeline.start, project.timeline.end, project.timeline.frame_rate};
};

ui::OnionSkinOptions FivePlusFive() {
  ui::OnionSkinOptions o;
  o.enabled = true;
  o.before = 5;
  o.after = 5;
  o.step = 3;
  return o;
}

// Ghost poses for both characters on the timeline: 20 ghosts.
void BM_OnionSkinPoses5Plus5(benchmark::State& state) {
  Demo d;
  ui::ViewportOverlays overlays;
  for (auto _ : state) {
    overlays.Clear();
    ui::AddOnionSkin(d.project, nullptr, d.range, 2.0f, -1, FivePlusFive(), &overlays);
    benchmark::DoNotOptimize(overlays.ghosts.data());
  }
  state.counters["ghosts"] = static_cast<double>(overlays.ghosts.size());
}

// The same 20 ghosts turned into triangles (what the frame adds to the
// scene's geometry).
void BM_OnionSkinGeometry5Plus5(benchmark::State& state) {
  Demo d;
  ui::ViewportOverlays overlays;
  ui::AddOnionSkin(d.project, nullptr, d.range, 2.0f, -1, FivePlusFive(), &overlays);
  std::vector<std::vector<float>> poses;
  for (const core::Character& c : d.project.scene.characters)
    poses.push_back(c.skeleton.DefaultPose());
  ui::SceneGeometry base;
  ui::BuildSceneGeometry(d.project, poses, {}, &base);
  ui::SceneGeometry g;
  for (auto _ : state) {
    g = base;
    ui::AppendOverlays(d.project, overlays, &g);
    benchmark::DoNotOptimize(g.triangles.data());
  }
  state.counters["added_vertices"] =
      static_cast<double>(g.triangles.size() - base.triangles.size());
}

// A motion path recomputed (every frame of the 7 s timeline, after an edit).
void BM_MotionPathRecompute(benchmark::State& state) {
  Demo d;
  ui::MotionPathCache cache;
  ui::MotionPathKey key;
  key.joint = {0, d.project.scene.characters[0].skeleton.FindJoint("l_ankle")};
  key.range = d.range;
  for (auto _ : state) {
    ++key.revision;
    cache.Update(d.project, key);
    benchmark::DoNotOptimize(cache.points().data());
  }
  state.counters["frames"] = static_cast<double>(cache.points().size());
}

// The per-frame cost with nothing changed: the key compares equal, only the
// 61-frame window is re-coloured.
void BM_MotionPathCachedFrame(benchmark::State& state) {
  Demo d;
  ui::MotionPathCache cache;
  ui::MotionPathKey key;
  key.joint = {0, d.project.scene.characters[0].skeleton.FindJoint("l_ankle")};
  key.range = d.range;
  cache.Update(d.project, key);
  ui::MotionPathOptions o;
  o.enabled = true;
  ui::ViewportOverlays overlays;
  for (auto _ : state) {
    overlays.Clear();
    cache.Update(d.project, key);
    cache.AppendTo(o, 2.0f, &overlays);
    benchmark::DoNotOptimize(overlays.paths.data());
  }
}

BENCHMARK(BM_OnionSkinPoses5Plus5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OnionSkinGeometry5Plus5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MotionPathRecompute)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MotionPathCachedFrame)->Unit(benchmark::kMicrosecond);

}  // namespace

// One 60 fps frame of playback with an N-link spring tail under the demo
// humanoid's hips drawn live: 4 substeps of the chain driven by the walk
// (sampling, FK, integrator, write-back), then the interpolation into the
// pose.
void BM_LiveSpringsFrame60fps(benchmark::State& state) {
  Demo d;
  core::secondary::SpringTail tail;
  tail.parent = "hips";
  tail.links = static_cast<int>(state.range(0));
  tail.length = 0.05f * tail.links;
  auto add = core::secondary::MakeAddSpringTail(d.project, tail);
  if (!add.ok() || !(*add)->Apply(d.project).ok()) {
    state.SkipWithError("no tail");
    return;
  }
  const int walk = d.project.FindClip("walk");
  const core::Clip* clip = &d.project.clips[walk];
  const ui::PoseSource source = ui::SourceFor(d.project, clip, 0);
  const core::Skeleton& sk = d.project.scene.characters[0].skeleton;
  std::vector<float> pose(sk.DofCount());
  std::vector<ui::PoseStage> stage(sk.DofCount(), ui::PoseStage::kSource);
  ui::LiveSprings live;
  int frame = 0;
  for (auto _ : state) {
    // Frames 1..59 of the 1.1 s walk, then back to frame 1: a loop's wrap
    // (the rest of the cycle run out) once every 59 frames, as playback does.
    const float t = static_cast<float>(1 + frame++ % 59) / 60.0f;
    ui::EvaluateSource(sk, source, t, pose);
    benchmark::DoNotOptimize(live.Apply(d.project, 0, source, {1, 1, walk}, t, pose, stage));
  }
}
BENCHMARK(BM_LiveSpringsFrame60fps)->Arg(6)->Arg(20);

// What the viewport computes per frame for one character while a clip plays
// (issue 14): the pose pipeline's Evaluate on the demo humanoid playing each
// of its clips at 60 Hz, then the model matrices the renderer draws, through
// Skeleton::Forward (arg 0) or the runtime path's DofPoseFk (arg 1).
void BM_PosePipelinePlayingFrame(benchmark::State& state) {
  Demo d;
  const core::Character& ch = d.project.scene.characters[0];
  std::vector<const core::Clip*> clips;
  for (const core::Clip& c : d.project.clips) {
    if (c.character == ch.name) clips.push_back(&c);
  }
  ui::PosePipeline pipeline;
  core::DofPoseFk fk = core::DofPoseFk::Build(ch.skeleton).value();
  std::vector<glm::mat4> model(static_cast<size_t>(ch.skeleton.JointCount()));
  const bool runtime = state.range(0) != 0;
  long long frame = 0;
  for (auto _ : state) {
    const core::Clip& clip = *clips[static_cast<size_t>(frame / 600) % clips.size()];
    const float t = std::fmod(static_cast<float>(frame % 600) / 60.0f, clip.duration);
    ui::PoseSource source;
    source.clip = &clip;
    const ui::PoseResult& r = pipeline.Evaluate(ch.skeleton, source, {}, t);
    if (runtime) {
      fk.Run(r.pose, model);
    } else {
      ch.skeleton.Forward(r.pose, model);
    }
    benchmark::DoNotOptimize(model.data());
    ++frame;
  }
  state.counters["clips"] = static_cast<double>(clips.size());
}
BENCHMARK(BM_PosePipelinePlayingFrame)->ArgName("runtime_fk")->Arg(0)->Arg(1);

BENCHMARK_MAIN();
