#include "assets/demo/demo_project.h"

#include <cmath>

#include "assets/characters/humanoid.h"
#include "assets/characters/walker.h"
#include "assets/motions/motions.h"

namespace kinevo::assets {
namespace {

// Walk for `walk_cycles`, then run; the strips overlap by `blend` seconds and
// cross-fade over it.
core::Track WalkThenRun(const std::string& character, const std::string& walk,
                        const std::string& run, int walk_cycles, float run_length) {
  constexpr float kBlend = 0.4f;
  core::Track track;
  track.name = character;
  track.character = character;
  core::ClipStrip walk_strip;
  walk_strip.clip = walk;
  walk_strip.start = 0.0f;
  walk_strip.length = walk_cycles * kWalkCycle;
  walk_strip.blend_out = kBlend;
  walk_strip.loop_clip = true;
  core::ClipStrip run_strip;
  run_strip.clip = run;
  run_strip.start = walk_strip.End() - kBlend;
  run_strip.length = run_length;
  run_strip.blend_in = kBlend;
  run_strip.loop_clip = true;
  track.strips = {walk_strip, run_strip};
  return track;
}

}  // namespace

core::Project MakeDemoProject() {
  core::Project project;
  project.name = kDemoProjectName;
  core::Scene& scene = project.scene;

  const int humanoid = scene.AddCharacter(kHumanoidName, MakeHumanoid());
  scene.nodes[scene.characters[humanoid].node].position = {0.0f, 0.0f, 0.0f};
  const int walker = scene.AddCharacter(kWalkerName, MakeWalker());
  scene.nodes[scene.characters[walker].node].position = {1.5f, 0.0f, 0.0f};

  // Props stand on the ground: a box is placed by its centre, so it sits at
  // half its height. The box is what "walk past the box" and "kick the box"
  // objectives use; the target marks a point to reach.
  const glm::vec3 box_size{0.4f, 0.3f, 0.4f};
  scene.AddProp("box", core::PropKind::kBox, {0.75f, 0.5f * box_size.y, 1.2f}, box_size);
  scene.AddProp("target", core::PropKind::kTarget, {0.0f, 1.2f, 0.75f}, glm::vec3{0.1f});

  // The camera stands in front of the characters, at eye height, looking back
  // along -Z (its view axis) and slightly down at the pair.
  const float tilt = -0.12f;
  scene.AddCamera("camera", {0.75f, 1.5f, 5.5f},
                  glm::quat{std::cos(0.5f * tilt), std::sin(0.5f * tilt), 0.0f, 0.0f});

  for (core::Clip& clip : HumanoidClips()) project.clips.push_back(std::move(clip));
  for (core::Clip& clip : WalkerClips()) project.clips.push_back(std::move(clip));

  core::Timeline& timeline = project.timeline;
  timeline.start = 0.0f;
  timeline.frame_rate = 30.0f;
  timeline.mode = core::PlayMode::kLoop;
  timeline.tracks = {WalkThenRun(kHumanoidName, "walk", "run", 4, 3.0f),
                     WalkThenRun(kWalkerName, "walker_walk", "walker_run", 4, 3.0f)};
  timeline.end = timeline.tracks[0].strips.back().End();
  return project;
}

}  // namespace kinevo::assets
