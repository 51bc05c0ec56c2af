// Motion paths: the points are FK of the joint at every frame, the cache
// recomputes only when what they depend on changes, and the drawn window
// follows the playhead in the past and future colours.
#include "ui/view/motion_path.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/command/command.h"
#include "core/skeleton/skeleton_builder.h"
#include "ui/pose/pose_pipeline.h"

namespace kinevo::ui {
namespace {

// A one-DOF arm (root.rz) placed at x = 2 with a clip "swing" keyed at 0,
// 0.5 and 1 s.
core::Project SwingProject() {
  core::SkeletonBuilder b;
  const int root = b.AddJoint("root", -1, {0, 1, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
                              {core::DofSpec{core::DofKind::kRotateZ, -2.0f, 2.0f, 0.0f}});
  b.AddJoint("tip", root, {1, 0, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ, {});
  core::Project p;
  const int arm = p.scene.AddCharacter("arm", b.Build().value());
  p.scene.nodes[p.scene.characters[arm].node].position = {2.0f, 0.0f, 0.0f};
  core::Clip clip;
  clip.name = "swing";
  clip.character = "arm";
  clip.duration = 1.0f;
  clip.frame_rate = 30.0f;
  core::Curve& c = clip.GetOrAddChannel("root.rz").curve;
  c.InsertKey(core::MakeKey(0.0f, 0.0f, core::Interpolation::kLinear));
  c.InsertKey(core::MakeKey(0.5f, 1.0f, core::Interpolation::kLinear));
  c.InsertKey(core::MakeKey(1.0f, 0.5f, core::Interpolation::kLinear));
  p.clips.push_back(clip);
  return p;
}

MotionPathKey TipKey(uint64_t revision) {
  MotionPathKey key;
  key.revision = revision;
  key.clip = 0;
  key.joint = {0, 1};  // the tip
  key.range = {0.0f, 1.0f, 30.0f};
  return key;
}

TEST(MotionPathCache, AJointThatDoesNotExistGivesAnEmptyPath) {
  const core::Project p = SwingProject();
  MotionPathCache cache;
  MotionPathKey key = TipKey(0);
  key.joint = {0, 7};
  EXPECT_TRUE(cache.Update(p, key));
  EXPECT_TRUE(cache.points().empty());
  key.joint = {3, 0};
  EXPECT_TRUE(cache.Update(p, key));
  EXPECT_TRUE(cache.points().empty());
  ViewportOverlays overlays;
  MotionPathOptions o;
  o.enabled = true;
  cache.AppendTo(o, 0.5f, &overlays);
  EXPECT_TRUE(overlays.paths.empty());
}

TEST(MotionPathCache, PointsAreForwardKinematicsOfTheJointAtEveryFrame) {
  const core::Project p = SwingProject();
  MotionPathCache cache;
  ASSERT_TRUE(cache.Update(p, TipKey(0)));
  ASSERT_EQ(cache.points().size(), 31u);  // frames 0 .. 30
  const core::Skeleton& sk = p.scene.characters[0].skeleton;
  const PoseSource source = SourceFor(p, &p.clips[0], 0);
  const glm::mat4 base = p.scene.WorldMatrices()[p.scene.characters[0].node];
  for (int f = 0; f <= 30; ++f) {
    std::vector<float> pose;
    EvaluateSource(sk, source, f / 30.0f, pose);
    const glm::vec3 expected(base * sk.Forward(pose)[1][3]);
    EXPECT_NEAR(glm::length(cache.points()[f] - expected), 0.0f, 1e-6f) << "frame " << f;
  }
  // Frame 15 (0.5 s): root.rz = 1 rad, the tip at (2 + cos 1, 1 + sin 1, 0).
  EXPECT_NEAR(cache.points()[15].x, 2.0f + std::cos(1.0f), 1e-5f);
  EXPECT_NEAR(cache.points()[15].y, 1.0f + std::sin(1.0f), 1e-5f);
  // Keys at frames 0, 15, 30 only.
  for (int f = 0; f <= 30; ++f) EXPECT_EQ(cache.keyed()[f], f % 15 == 0 ? 1 : 0) << f;
}

TEST(MotionPathCache, RecomputesAfterAnEditAndItsUndoButNotOtherwise) {
  core::Project p = SwingProject();
  core::UndoStack undo;
  MotionPathCache cache;
  ASSERT_TRUE(cache.Update(p, TipKey(undo.revision())));
  EXPECT_EQ(cache.computations(), 1);
  const std::vector<glm::vec3> before(cache.points().begin(), cache.points().end());
  // Nothing changed: the same points, no FK.
  EXPECT_FALSE(cache.Update(p, TipKey(undo.revision())));
  EXPECT_EQ(cache.computations(), 1);
  // Move the key at 0.5 s up to 1.5 rad.
  ASSERT_TRUE(undo.Execute(
      p, core::InsertKeyCommand(0, "root.rz", core::ChannelKind::kDof,
                                core::MakeKey(0.5f, 1.5f, core::Interpolation::kLinear))));
  EXPECT_TRUE(cache.Update(p, TipKey(undo.revision())));
  EXPECT_EQ(cache.computations(), 2);
  EXPECT_NEAR(cache.points()[15].y, 1.0f + std::sin(1.5f), 1e-5f);
  EXPECT_FALSE(cache.Update(p, TipKey(undo.revision())));
  ASSERT_TRUE(undo.Undo(p));
  EXPECT_TRUE(cache.Update(p, TipKey(undo.revision())));
  EXPECT_EQ(cache.computations(), 3);
  ASSERT_EQ(cache.points().size(), before.size());
  for (size_t f = 0; f < before.size(); ++f) EXPECT_EQ(cache.points()[f], before[f]);
}

TEST(MotionPathCache, AnotherJointClipOrRangeRecomputes) {
  const core::Project p = SwingProject();
  MotionPathCache cache;
  cache.Update(p, TipKey(0));
  MotionPathKey key = TipKey(0);
  key.joint = {0, 0};
  EXPECT_TRUE(cache.Update(p, key));
  // The root does not move: every point at (2, 1, 0).
  EXPECT_EQ(cache.points()[20], glm::vec3(2.0f, 1.0f, 0.0f));
  key.range.end = 0.5f;
  EXPECT_TRUE(cache.Update(p, key));
  EXPECT_EQ(cache.points().size(), 16u);
  key.clip = -1;  // the timeline: no tracks, the rest pose
  EXPECT_TRUE(cache.Update(p, key));
  EXPECT_EQ(cache.computations(), 4);
}

TEST(MotionPathCache, TheWindowAroundThePlayheadIsColouredPastAndFuture) {
  const core::Project p = SwingProject();
  MotionPathCache cache;
  cache.Update(p, TipKey(0));
  MotionPathOptions o;
  o.enabled = true;
  o.before = 5;
  o.after = 10;
  ViewportOverlays overlays;
  cache.AppendTo(o, 10.0f / 30.0f, &overlays);
  ASSERT_EQ(overlays.paths.size(), 1u);
  const MotionPath& path = overlays.paths[0];
  // Frames 5 .. 20.
  ASSERT_EQ(path.points.size(), 16u);
  EXPECT_EQ(path.points.front(), cache.points()[5]);
  EXPECT_EQ(path.points.back(), cache.points()[20]);
  ASSERT_EQ(path.colors.size(), 16u);
  // The playhead's frame is the past's, opaque; the window's ends fade to 0.3.
  EXPECT_EQ(path.colors[5], glm::vec4(o.past_color, 1.0f));
  EXPECT_EQ(glm::vec3(path.colors[6]), o.future_color);
  EXPECT_NEAR(path.colors.front().a, 0.3f, 1e-6f);
  EXPECT_NEAR(path.colors.back().a, 0.3f, 1e-6f);
  // A tick per frame; a dot on the key at frame 15 (index 10 in the window).
  EXPECT_EQ(path.ticks.size(), 16u);
  EXPECT_EQ(path.dots, std::vector<int>{10});
}

TEST(MotionPathCache, WholeRangeShowsEveryFrameAndTicksCanBeOff) {
  const core::Project p = SwingProject();
  MotionPathCache cache;
  cache.Update(p, TipKey(0));
  MotionPathOptions o;
  o.enabled = true;
  o.whole_range = true;
  o.frame_ticks = false;
  ViewportOverlays overlays;
  cache.AppendTo(o, 0.0f, &overlays);
  ASSERT_EQ(overlays.paths.size(), 1u);
  EXPECT_EQ(overlays.paths[0].points.size(), 31u);
  EXPECT_TRUE(overlays.paths[0].ticks.empty());
  EXPECT_TRUE(overlays.paths[0].dots.empty());
  o.enabled = false;
  cache.AppendTo(o, 0.0f, &overlays);
  EXPECT_EQ(overlays.paths.size(), 1u);
}

}  // namespace
}  // namespace kinevo::ui
