// The demo project: what it holds, that it validates, that its timeline plays
// the walk and blends into the run, and that the committed demo.kinevo is what
// MakeDemoProject() builds today (regenerate with `make demo`).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "assets/characters/humanoid.h"
#include "assets/characters/walker.h"
#include "assets/demo/demo_project.h"
#include "assets/motions/motions.h"
#include "core/project/project_io.h"
#include "core/timeline/timeline.h"

namespace kinevo::assets {
namespace {

const core::Project& Demo() {
  static const core::Project project = MakeDemoProject();
  return project;
}

TEST(DemoProject, Validates) {
  const core::Status status = Demo().Validate();
  EXPECT_TRUE(status.ok()) << status.message();
}

TEST(DemoProject, HoldsBothCharactersSideBySide) {
  const core::Scene& scene = Demo().scene;
  ASSERT_EQ(scene.characters.size(), 2u);
  const int h = scene.FindCharacter(kHumanoidName), w = scene.FindCharacter(kWalkerName);
  ASSERT_GE(h, 0);
  ASSERT_GE(w, 0);
  EXPECT_EQ(scene.characters[h].skeleton.DofCount(), 50);
  EXPECT_EQ(scene.characters[w].skeleton.DofCount(), 10);
  const std::vector<glm::mat4> world = scene.WorldMatrices();
  EXPECT_NEAR(world[scene.characters[h].node][3].x, 0.0f, 1e-6f);
  EXPECT_NEAR(world[scene.characters[w].node][3].x, 1.5f, 1e-6f);
}

TEST(DemoProject, HasABoxATargetAndACamera) {
  const core::Scene& scene = Demo().scene;
  ASSERT_EQ(scene.props.size(), 2u);
  EXPECT_EQ(scene.props[0].kind, core::PropKind::kBox);
  EXPECT_EQ(scene.props[1].kind, core::PropKind::kTarget);
  // The box rests on the ground.
  const core::Node& box = scene.nodes[scene.props[0].node];
  EXPECT_NEAR(box.position.y, 0.5f * scene.props[0].size.y, 1e-6f);
  ASSERT_EQ(scene.cameras.size(), 1u);
  const core::Node& camera = scene.nodes[scene.cameras[0].node];
  EXPECT_GT(camera.position.z, 3.0f);  // in front of the characters, who face +Z
  EXPECT_NEAR(glm::length(camera.rotation), 1.0f, 1e-6f);
}

TEST(DemoProject, HoldsAllTenClips) {
  const core::Project& p = Demo();
  ASSERT_EQ(p.clips.size(), 10u);
  for (const char* name : {"walk", "run", "kick", "punch", "jump", "walker_walk", "walker_run",
                           "walker_kick", "walker_punch", "walker_jump"}) {
    EXPECT_GE(p.FindClip(name), 0) << name;
  }
  EXPECT_EQ(p.clips[p.FindClip("walk")].character, kHumanoidName);
  EXPECT_EQ(p.clips[p.FindClip("walker_run")].character, kWalkerName);
}

TEST(DemoProject, TimelineWalksThenBlendsIntoARun) {
  const core::Project& p = Demo();
  const core::Timeline& tl = p.timeline;
  ASSERT_EQ(tl.tracks.size(), 2u);
  EXPECT_EQ(tl.tracks[0].character, kHumanoidName);
  EXPECT_EQ(tl.tracks[1].character, kWalkerName);
  for (const core::Track& track : tl.tracks) {
    ASSERT_EQ(track.strips.size(), 2u);
    const core::ClipStrip& walk = track.strips[0];
    const core::ClipStrip& run = track.strips[1];
    EXPECT_EQ(walk.start, 0.0f);
    EXPECT_NEAR(walk.length, 4 * kWalkCycle, 1e-5f);
    // The run fades in exactly while the walk fades out.
    EXPECT_GT(run.blend_in, 0.0f);
    EXPECT_EQ(run.blend_in, walk.blend_out);
    EXPECT_NEAR(run.start, walk.End() - run.blend_in, 1e-6f);
  }
  EXPECT_NEAR(tl.end, tl.tracks[0].strips[1].End(), 1e-6f);

  // At t = 1.0 only the walk plays: the timeline's pose is the walk's.
  const core::Character& humanoid = p.scene.characters[p.scene.FindCharacter(kHumanoidName)];
  const core::Skeleton& s = humanoid.skeleton;
  std::vector<float> from_timeline(s.DofCount()), from_clip(s.DofCount());
  core::EvaluateTimeline(tl, p.clips, kHumanoidName, s, 1.0f, from_timeline);
  const core::Clip& walk = p.clips[p.FindClip("walk")];
  core::SamplePose(walk, core::ResolveDofChannels(walk, s), s, 1.0f, from_clip);
  for (int d = 0; d < s.DofCount(); ++d)
    EXPECT_NEAR(from_timeline[d], from_clip[d], 1e-5f) << s.dof(d).name;
  // Late in the timeline only the run plays.
  const float t = tl.end - 0.5f;
  const core::ClipStrip& run_strip = tl.tracks[0].strips[1];
  const core::Clip& run = p.clips[p.FindClip("run")];
  core::EvaluateTimeline(tl, p.clips, kHumanoidName, s, t, from_timeline);
  core::SamplePose(run, core::ResolveDofChannels(run, s), s, run_strip.ClipTime(t, run.duration),
                   from_clip);
  for (int d = 0; d < s.DofCount(); ++d)
    EXPECT_NEAR(from_timeline[d], from_clip[d], 1e-5f) << s.dof(d).name;
}

TEST(DemoProject, SurvivesAJsonRoundTrip) {
  const std::string json = core::ProjectToJson(Demo());
  const core::Expected<core::Project> loaded = core::ProjectFromJson(json, "demo");
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_TRUE(*loaded == Demo());
}

TEST(DemoProject, CommittedFileIsUpToDate) {
  const std::string path = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";
  const core::Expected<core::Project> loaded = core::LoadProject(path);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_TRUE(*loaded == Demo()) << path << " differs from MakeDemoProject(): run `make demo`";
}

}  // namespace
}  // namespace kinevo::assets
