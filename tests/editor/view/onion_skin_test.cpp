// Onion skinning: which ghosts, at which times, how faded, at which pose.
#include "ui/view/onion_skin.h"

#include <gtest/gtest.h>

#include "core/skeleton/skeleton_builder.h"

namespace kinevo::ui {
namespace {

// A one-DOF arm (root.rz) with a clip "swing" keyed at 0, 0.5 and 1 s.
core::Project SwingProject() {
  core::SkeletonBuilder b;
  const int root = b.AddJoint("root", -1, {0, 1, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
                              {core::DofSpec{core::DofKind::kRotateZ, -2.0f, 2.0f, 0.0f}});
  b.AddJoint("tip", root, {1, 0, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ, {});
  core::Project p;
  p.scene.AddCharacter("arm", b.Build().value());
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

constexpr ViewRange kSecond{0.0f, 1.0f, 30.0f};

TEST(OnionSkinTimes, NoGhostsWhenBothCountsAreZero) {
  OnionSkinOptions o;
  o.before = 0;
  o.after = 0;
  EXPECT_TRUE(OnionSkinTimes(o, 0.5f, kSecond, {}).empty());
}

TEST(OnionSkinTimes, ZeroFrameRateGivesNoGhosts) {
  OnionSkinOptions o;
  EXPECT_TRUE(OnionSkinTimes(o, 0.5f, {0.0f, 1.0f, 0.0f}, {}).empty());
}

TEST(OnionSkinTimes, StepModeSpacesGhostsEveryStepFramesAndFadesLinearly) {
  OnionSkinOptions o;
  o.before = 2;
  o.after = 3;
  o.step = 3;
  o.opacity = 0.6f;
  const std::vector<GhostTime> g = OnionSkinTimes(o, 15.0f / 30.0f, kSecond, {});
  ASSERT_EQ(g.size(), 5u);
  // Past, nearest first: frames 12 and 9.
  EXPECT_NEAR(g[0].time, 12.0f / 30.0f, 1e-6f);
  EXPECT_NEAR(g[1].time, 9.0f / 30.0f, 1e-6f);
  EXPECT_TRUE(g[0].past && g[1].past);
  EXPECT_EQ(g[0].rank, 1);
  EXPECT_EQ(g[1].rank, 2);
  EXPECT_FLOAT_EQ(g[0].alpha, 0.6f);
  EXPECT_FLOAT_EQ(g[1].alpha, 0.3f);  // the farthest of 2: opacity / 2
  // Future: frames 18, 21, 24 at 0.6, 0.4, 0.2.
  EXPECT_NEAR(g[2].time, 18.0f / 30.0f, 1e-6f);
  EXPECT_NEAR(g[4].time, 24.0f / 30.0f, 1e-6f);
  EXPECT_FALSE(g[2].past);
  EXPECT_FLOAT_EQ(g[2].alpha, 0.6f);
  EXPECT_NEAR(g[3].alpha, 0.4f, 1e-6f);
  EXPECT_NEAR(g[4].alpha, 0.2f, 1e-6f);
}

TEST(OnionSkinTimes, GhostsOutsideTheRangeAreDropped) {
  OnionSkinOptions o;
  o.before = 3;
  o.after = 3;
  o.step = 5;
  // Frame 7: frames 2 (past) and 12, 17, 22 (future) exist; -3 and -8 do not.
  const std::vector<GhostTime> near_start = OnionSkinTimes(o, 7.0f / 30.0f, kSecond, {});
  ASSERT_EQ(near_start.size(), 4u);
  EXPECT_NEAR(near_start[0].time, 2.0f / 30.0f, 1e-6f);
  EXPECT_FALSE(near_start[1].past);
  // At the last frame only the past remains; a ghost on the first frame (0) counts.
  const std::vector<GhostTime> last = OnionSkinTimes(o, 15.0f / 30.0f, {0.0f, 0.5f, 30.0f}, {});
  ASSERT_EQ(last.size(), 3u);
  EXPECT_NEAR(last[2].time, 0.0f, 1e-6f);
  EXPECT_TRUE(last[2].past);
}

TEST(OnionSkinTimes, KeyedModeTakesTheNearestKeysOnEachSide) {
  OnionSkinOptions o;
  o.keyed = true;
  o.before = 2;
  o.after = 1;
  o.opacity = 0.5f;
  const std::vector<float> keys = {0.0f, 0.2f, 0.4f, 0.5f, 0.8f, 1.0f};
  // The playhead on the key at 0.5: that key is not a ghost.
  const std::vector<GhostTime> g = OnionSkinTimes(o, 0.5f, kSecond, keys);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_FLOAT_EQ(g[0].time, 0.4f);
  EXPECT_FLOAT_EQ(g[1].time, 0.2f);
  EXPECT_FLOAT_EQ(g[2].time, 0.8f);
  EXPECT_TRUE(g[1].past);
  EXPECT_FALSE(g[2].past);
  EXPECT_FLOAT_EQ(g[1].alpha, 0.25f);
  EXPECT_FLOAT_EQ(g[2].alpha, 0.5f);
}

TEST(OnionSkinTimes, KeyedModeSkipsKeysOutsideTheRange) {
  OnionSkinOptions o;
  o.keyed = true;
  o.before = 3;
  o.after = 3;
  const std::vector<float> keys = {-1.0f, 0.1f, 0.9f, 2.0f};
  const std::vector<GhostTime> g = OnionSkinTimes(o, 0.5f, kSecond, keys);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_FLOAT_EQ(g[0].time, 0.1f);
  EXPECT_FLOAT_EQ(g[1].time, 0.9f);
}

TEST(SourceKeyTimes, AClipsKeysAreSortedAndUnique) {
  const core::Project p = SwingProject();
  core::Clip clip = p.clips[0];
  clip.GetOrAddChannel("other.rx").curve.InsertKey(core::MakeKey(0.5f, 3.0f));
  clip.GetOrAddChannel("other.rx").curve.InsertKey(core::MakeKey(0.25f, 3.0f));
  PoseSource source;
  source.clip = &clip;
  EXPECT_EQ(SourceKeyTimes(source), (std::vector<float>{0.0f, 0.25f, 0.5f, 1.0f}));
  const std::vector<std::string> only_root = {"root.rz"};
  EXPECT_EQ(SourceKeyTimes(source, only_root), (std::vector<float>{0.0f, 0.5f, 1.0f}));
}

TEST(SourceKeyTimes, TimelineStripsMapTheirClipsKeysThroughOffsetSpeedAndLoops) {
  core::Project p = SwingProject();
  core::Track track;
  track.character = "arm";
  // Clip time 0.5 .. 2.5 (two passes) over timeline 1 .. 2 at speed 2.
  track.strips.push_back({"swing", 1.0f, 0.5f, 1.0f, 2.0f, 0.0f, 0.0f, true});
  p.timeline.tracks.push_back(track);
  const PoseSource source = SourceFor(p, nullptr, 0);
  // Clip keys 0.5, 1 | 1.5 (=0.5), 2 (=0 and 1) | 2.5 (=0.5): timeline 1 + (k - 0.5) / 2.
  EXPECT_EQ(SourceKeyTimes(source), (std::vector<float>{1.0f, 1.25f, 1.5f, 1.75f, 2.0f}));
}

TEST(OnionSkinTimes, LoopingStepGhostsWrapAroundTheEnds) {
  OnionSkinOptions o;
  o.before = 2;
  o.after = 2;
  o.step = 5;
  ViewRange loop = kSecond;
  loop.loop = true;
  // Frame 27 of 30: the future's frames 32 and 37 are frames 2 and 7 of the next pass.
  const std::vector<GhostTime> g = OnionSkinTimes(o, 27.0f / 30.0f, loop, {});
  ASSERT_EQ(g.size(), 4u);
  EXPECT_NEAR(g[0].time, 22.0f / 30.0f, 1e-5f);
  EXPECT_NEAR(g[1].time, 17.0f / 30.0f, 1e-5f);
  EXPECT_NEAR(g[2].time, 2.0f / 30.0f, 1e-5f);
  EXPECT_NEAR(g[3].time, 7.0f / 30.0f, 1e-5f);
  EXPECT_FALSE(g[2].past);
  // Frame 3: the past's frames -2 and -7 are frames 28 and 23 of the last pass.
  const std::vector<GhostTime> h = OnionSkinTimes(o, 3.0f / 30.0f, loop, {});
  ASSERT_EQ(h.size(), 4u);
  EXPECT_NEAR(h[0].time, 28.0f / 30.0f, 1e-5f);
  EXPECT_NEAR(h[1].time, 23.0f / 30.0f, 1e-5f);
  EXPECT_TRUE(h[1].past);
  // Not looping, the same playhead keeps only what is inside the range.
  EXPECT_EQ(OnionSkinTimes(o, 3.0f / 30.0f, kSecond, {}).size(), 2u);
}

TEST(OnionSkinTimes, LoopingKeyedGhostsWrapAndNeverRepeatAKey) {
  OnionSkinOptions o;
  o.keyed = true;
  o.before = 2;
  o.after = 3;
  ViewRange loop = kSecond;
  loop.loop = true;
  const std::vector<float> keys = {0.0f, 0.2f, 0.5f, 0.8f};
  // Playhead at 0.1: before are 0.0, then (wrapping) 0.8; after 0.2, 0.5, 0.8.
  const std::vector<GhostTime> g = OnionSkinTimes(o, 0.1f, loop, keys);
  ASSERT_EQ(g.size(), 5u);
  EXPECT_FLOAT_EQ(g[0].time, 0.0f);
  EXPECT_FLOAT_EQ(g[1].time, 0.8f);
  EXPECT_FLOAT_EQ(g[2].time, 0.2f);
  EXPECT_FLOAT_EQ(g[3].time, 0.5f);
  EXPECT_FLOAT_EQ(g[4].time, 0.8f);
  // On the key at 0.8 with 3 after: 0.0, 0.2, 0.5 wrapped; only 3 other keys
  // exist, so asking for more gives no repeats and never the playhead's own.
  o.after = 5;
  const std::vector<GhostTime> h = OnionSkinTimes(o, 0.8f, loop, keys);
  ASSERT_EQ(h.size(), 5u);  // 2 before + 3 after
  EXPECT_FLOAT_EQ(h[0].time, 0.5f);
  EXPECT_FLOAT_EQ(h[1].time, 0.2f);
  EXPECT_FLOAT_EQ(h[2].time, 0.0f);
  EXPECT_FLOAT_EQ(h[3].time, 0.2f);
  EXPECT_FLOAT_EQ(h[4].time, 0.5f);
}

TEST(AddOnionSkin, ACharacterNothingAnimatesGetsNoGhosts) {
  core::Project p = SwingProject();
  p.scene.AddCharacter("statue", p.scene.characters[0].skeleton);
  OnionSkinOptions o;
  o.enabled = true;
  o.before = 1;
  o.after = 1;
  ViewportOverlays overlays;
  // The swing clip is the arm's: the statue stands still and is not ghosted.
  AddOnionSkin(p, &p.clips[0], kSecond, 0.5f, -1, o, &overlays);
  ASSERT_EQ(overlays.ghosts.size(), 2u);
  EXPECT_EQ(overlays.ghosts[0].character, 0);
  EXPECT_EQ(overlays.ghosts[1].character, 0);
}

TEST(AddOnionSkin, DisabledAddsNothing) {
  const core::Project p = SwingProject();
  ViewportOverlays overlays;
  AddOnionSkin(p, &p.clips[0], kSecond, 0.5f, -1, OnionSkinOptions{}, &overlays);
  EXPECT_TRUE(overlays.ghosts.empty());
}

TEST(AddOnionSkin, GhostPosesAreTheClipSampledAtTheirTimesInTheirSidesColours) {
  const core::Project p = SwingProject();
  OnionSkinOptions o;
  o.enabled = true;
  o.before = 1;
  o.after = 2;
  o.step = 6;
  o.opacity = 0.8f;
  ViewportOverlays overlays;
  AddOnionSkin(p, &p.clips[0], kSecond, 0.5f, -1, o, &overlays);
  ASSERT_EQ(overlays.ghosts.size(), 3u);
  // Farthest first: the future's rank 2 (frame 27), then rank 1 of each side.
  const Ghost& far_future = overlays.ghosts[0];
  EXPECT_EQ(far_future.character, 0);
  // root.rz at 0.9 s: linear from 1 (0.5 s) to 0.5 (1 s): 1 - 0.5 * 0.8 = 0.6.
  ASSERT_EQ(far_future.pose.size(), 1u);
  EXPECT_NEAR(far_future.pose[0], 0.6f, 1e-5f);
  EXPECT_EQ(far_future.color, glm::vec4(o.future_color, 0.4f));
  const Ghost& past = overlays.ghosts[1];
  // 0.3 s: 0.3 / 0.5 = 0.6.
  EXPECT_NEAR(past.pose[0], 0.6f, 1e-5f);
  EXPECT_EQ(past.color, glm::vec4(o.past_color, 0.8f));
  // The same as the pose pipeline's stage 1 at that time.
  std::vector<float> expected;
  EvaluateSource(p.scene.characters[0].skeleton, SourceFor(p, &p.clips[0], 0), 0.7f, expected);
  EXPECT_EQ(overlays.ghosts[2].pose, expected);
}

TEST(AddOnionSkin, SelectedOnlyGhostsOnlyTheSelectedCharacter) {
  core::Project p = SwingProject();
  p.scene.AddCharacter("arm2", p.scene.characters[0].skeleton);
  for (const char* name : {"arm", "arm2"}) {  // the timeline animates both
    core::Track track;
    track.character = name;
    track.strips.push_back({"swing", 0.0f, 0.0f, 1.0f, 1.0f, 0.0f, 0.0f, true});
    p.timeline.tracks.push_back(track);
  }
  OnionSkinOptions o;
  o.enabled = true;
  o.before = 1;
  o.after = 1;
  ViewportOverlays all, selected, none;
  AddOnionSkin(p, nullptr, kSecond, 0.5f, 1, o, &all);
  EXPECT_EQ(all.ghosts.size(), 4u);
  o.selected_only = true;
  AddOnionSkin(p, nullptr, kSecond, 0.5f, 1, o, &selected);
  ASSERT_EQ(selected.ghosts.size(), 2u);
  EXPECT_EQ(selected.ghosts[0].character, 1);
  AddOnionSkin(p, nullptr, kSecond, 0.5f, -1, o, &none);
  EXPECT_TRUE(none.ghosts.empty());
}

TEST(AddOnionSkin, KeyedGhostsSitOnTheKeys) {
  const core::Project p = SwingProject();
  OnionSkinOptions o;
  o.enabled = true;
  o.keyed = true;
  o.before = 5;
  o.after = 5;
  ViewportOverlays overlays;
  AddOnionSkin(p, &p.clips[0], kSecond, 0.3f, -1, o, &overlays);
  // Keys at 0 (past), 0.5 and 1 (future): their values 0, 1, 0.5.
  ASSERT_EQ(overlays.ghosts.size(), 3u);
  std::vector<float> values;
  for (const Ghost& g : overlays.ghosts) values.push_back(g.pose[0]);
  std::sort(values.begin(), values.end());
  EXPECT_NEAR(values[0], 0.0f, 1e-6f);
  EXPECT_NEAR(values[1], 0.5f, 1e-6f);
  EXPECT_NEAR(values[2], 1.0f, 1e-6f);
}

}  // namespace
}  // namespace kinevo::ui
