// The curve editor's drags without a window (ui/edit/curve_drag.h): the click
// slop, the frame-snapped offset, and the property that what a key drag shows
// before release is exactly what the executed command leaves, over seeded
// random drags across curves of different display scales.
#include "ui/edit/curve_drag.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "support/curve_view.h"

namespace kinevo::ui {
namespace {

CurveView View() {
  return testing::TestCurveView();
}

TEST(CurveDrag, WithoutAPreviewShowsNoCurve) {
  CurveDrag drag;
  EXPECT_EQ(drag.Preview(0), nullptr);
  drag.preview.emplace_back(2, core::Curve({core::MakeKey(0.0f, 1.0f)}));
  ASSERT_NE(drag.Preview(2), nullptr);
  EXPECT_EQ(drag.Preview(2)->key(0).value, 1.0f);
  EXPECT_EQ(drag.Preview(1), nullptr);
  drag.kind = CurveDrag::Kind::kKeys;
  drag.Reset();
  EXPECT_EQ(drag.kind, CurveDrag::Kind::kNone);
  EXPECT_EQ(drag.Preview(2), nullptr);
}

TEST(CurveDrag, AClickWithinThreePixelsDoesNotMove) {
  EXPECT_FALSE(PastClickSlop({10, 10}, {10, 10}));
  EXPECT_FALSE(PastClickSlop({10, 10}, {13, 10}));
  EXPECT_TRUE(PastClickSlop({10, 10}, {13, 10.5f}));
  EXPECT_TRUE(PastClickSlop({10, 10}, {10, 6}));
}

TEST(CurveDrag, TheOffsetSnapsTimeToFramesAndKeepsValuesFree) {
  const CurveView v = View();
  // 23 px right = 0.115 s = 2.76 frames at 24 fps -> 3 frames; 7 px up = +0.7.
  const glm::vec2 d = KeyDragOffset(v, {200, 100}, {223, 93}, 24.0f);
  EXPECT_FLOAT_EQ(d.x, 3.0f / 24.0f);
  EXPECT_FLOAT_EQ(d.y, 0.7f);
  EXPECT_EQ(KeyDragOffset(v, {200, 100}, {200, 100}, 24.0f), glm::vec2(0.0f, 0.0f));
}

TEST(CurveDrag, ScaleOfAnUnlistedChannelIsOne) {
  const std::vector<ShownCurve> scales = {{nullptr, 0, 57.0f}, {nullptr, 2, 1.0f}};
  EXPECT_EQ(ScaleOf(scales, 0), 57.0f);
  EXPECT_EQ(ScaleOf(scales, 2), 1.0f);
  EXPECT_EQ(ScaleOf(scales, 1), 1.0f);
}

TEST(DropKeys, AZeroOffsetExecutesNothing) {
  core::Clip clip;
  clip.GetOrAddChannel("j.rx").curve = core::Curve({core::MakeKey(0.0f, 0.0f)});
  const std::vector<core::KeyRef> keys = {{0, 0}};
  const KeyDrop drop = DropKeys(clip, 0, keys, {}, {0.0f, 0.0f});
  EXPECT_EQ(drop.command, nullptr);
  EXPECT_TRUE(drop.times.empty());
}

// A clip of three channels with random keys on frames of 30 fps; channel 0
// and 2 shown in degrees, channel 1 in metres.
core::Project RandomClip(std::mt19937& rng) {
  std::uniform_int_distribution<int> count(1, 6), frame(0, 60);
  std::uniform_real_distribution<float> value(-1.0f, 1.0f);
  core::Project p;
  core::Clip clip;
  clip.name = "c";
  clip.duration = 2.0f;
  for (const char* name : {"j.rx", "j.tx", "k.rz"}) {
    std::vector<core::Key> keys;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
      core::Key k = core::MakeKey(static_cast<float>(frame(rng)) / 30.0f, value(rng));
      if (rng() % 4 == 0) k.interpolation = core::Interpolation::kLinear;
      keys.push_back(k);
    }
    clip.GetOrAddChannel(name).curve = core::Curve(keys);
  }
  p.clips.push_back(std::move(clip));
  return p;
}

TEST(KeyDragRandom, ThePreviewIsExactlyWhatTheDropLeaves) {
  std::mt19937 rng(20261220);
  std::uniform_real_distribution<float> pixels(-150.0f, 150.0f);
  const CurveView view = View();
  const float kDeg = 57.2957795f;
  const std::vector<ShownCurve> scales = {
      {nullptr, 0, kDeg}, {nullptr, 1, 1.0f}, {nullptr, 2, kDeg}};
  int moved_past = 0, merged = 0;
  for (int trial = 0; trial < 400; ++trial) {
    core::Project p = RandomClip(rng);
    const core::Clip& clip = p.clips[0];
    std::vector<core::KeyRef> keys;
    for (int ch = 0; ch < 3; ++ch) {
      for (int k = 0; k < clip.channels[ch].curve.KeyCount(); ++k) {
        if (rng() % 3 == 0) keys.push_back({ch, k});
      }
    }
    if (keys.empty()) keys.push_back({1, 0});
    CurveDrag drag;
    drag.kind = CurveDrag::Kind::kKeys;
    drag.press = {300, 150};
    const glm::vec2 mouse = drag.press + glm::vec2(pixels(rng), pixels(rng));
    UpdateDragPreview(drag, clip, keys, scales, view, mouse, 30.0f);
    std::vector<std::pair<int, core::Curve>> preview = drag.preview;
    std::vector<int> counts;
    for (const auto& ch : clip.channels) counts.push_back(ch.curve.KeyCount());

    KeyDrop drop = DropKeys(clip, 0, keys, scales, KeyDragOffset(view, drag.press, mouse, 30.0f));
    if (drop.command == nullptr) continue;
    core::UndoStack undo;
    ASSERT_TRUE(undo.Execute(p, std::move(drop.command)));
    for (const auto& [ch, curve] : preview) {
      ASSERT_EQ(curve, p.clips[0].channels[ch].curve) << "trial " << trial << " channel " << ch;
      if (curve.KeyCount() < counts[ch]) ++merged;
    }
    // The selection follows the keys that survived to where the drop put them.
    core::KeyRef active = keys.front();
    const std::vector<core::KeyRef> after = FollowDroppedKeys(p.clips[0], keys, drop, active);
    for (const core::KeyRef& r : after) {
      ASSERT_GE(r.key, 0);
      ASSERT_LT(r.key, p.clips[0].channels[r.channel].curve.KeyCount());
    }
    if (!(active == keys.front())) ++moved_past;
  }
  // The random drags did exercise re-sorting and collisions.
  EXPECT_GT(moved_past, 0);
  EXPECT_GT(merged, 0);
}

}  // namespace
}  // namespace kinevo::ui
