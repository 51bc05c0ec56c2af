// The curve editor's geometry and edits, without a window: the view
// transform, fitting, ruler steps, hit tests, box selection, handle drags,
// key moves (as MoveKeysCommand does them) and the interpolation command.
#include "ui/panels/curve_editor.h"

#include <cmath>

#include <gtest/gtest.h>

#include "support/curve_view.h"

namespace kinevo::ui {
namespace {

CurveView View() {
  return testing::TestCurveView();
}

core::Curve ThreeKeys() {
  return core::Curve(
      {core::MakeKey(0.0f, 0.0f), core::MakeKey(1.0f, 0.5f), core::MakeKey(2.0f, -0.25f)});
}

TEST(CurveView, MapsTimeAndValueToPixelsAndBack) {
  const CurveView v = View();
  EXPECT_EQ(v.ToScreen(0.0f, -10.0f), glm::vec2(100, 250));
  EXPECT_EQ(v.ToScreen(2.0f, 10.0f), glm::vec2(500, 50));
  EXPECT_EQ(v.ToScreen(1.0f, 0.0f), glm::vec2(300, 150));
  const glm::vec2 tv = v.FromScreen({200, 100});
  EXPECT_FLOAT_EQ(tv.x, 0.5f);
  EXPECT_FLOAT_EQ(tv.y, 5.0f);
  EXPECT_FLOAT_EQ(v.PixelsPerSecond(), 200.0f);
  EXPECT_FLOAT_EQ(v.PixelsPerValue(), 10.0f);
}

TEST(CurveView, ZoomKeepsThePointUnderTheCursorAndPanMovesTheContent) {
  CurveView v = View();
  v.ZoomTime(2.0f, 200.0f);  // t = 0.5 under the cursor
  EXPECT_NEAR(v.FromScreen({200, 0}).x, 0.5f, 1e-6f);
  EXPECT_NEAR(v.t1 - v.t0, 1.0f, 1e-6f);
  v.ZoomValue(0.5f, 100.0f);  // value 5 under the cursor, range doubled
  EXPECT_NEAR(v.FromScreen({0, 100}).y, 5.0f, 1e-5f);
  EXPECT_NEAR(v.v1 - v.v0, 40.0f, 1e-4f);
  // Dragging the content 40 px right and 20 px down: what was under the
  // cursor follows it.
  const glm::vec2 before = v.FromScreen({300, 150});
  v.Pan({40, 20});
  const glm::vec2 after = v.FromScreen({340, 170});
  EXPECT_NEAR(after.x, before.x, 1e-5f);
  EXPECT_NEAR(after.y, before.y, 1e-4f);
}

TEST(FitCurves, FramesEveryKeyAndTheOvershootBetweenThem) {
  core::Curve a({core::MakeKey(0.5f, 0.1f), core::MakeKey(1.5f, 0.3f)});
  core::Curve b(
      {core::MakeEasedKey(0.0f, 0.0f, {core::EasingFamily::kBack, core::EasingMode::kOut}),
       core::MakeKey(1.0f, 1.0f)});
  std::vector<ShownCurve> shown = {{&a, 0, 10.0f}, {&b, 1, 1.0f}};
  const CurveRange r = FitCurves(shown, 0.0f, 4.0f, 0.0f);
  // Time: keys from 0 to 1.5, padded by 8%.
  EXPECT_NEAR(r.t0, -0.12f, 1e-5f);
  EXPECT_NEAR(r.t1, 1.62f, 1e-5f);
  // Values in display units: curve a spans 1..3, b overshoots 1 (back.out
  // peaks at about 1.1); the lowest is b's 0.
  float peak = 0.0f;
  for (int i = 0; i <= 128; ++i) peak = std::max(peak, b.Evaluate(i / 128.0f));
  EXPECT_GT(peak, 1.05f);
  const float lo = 0.0f, hi = 3.0f;
  EXPECT_NEAR(r.v0, lo - 0.08f * (hi - lo), 1e-4f);
  EXPECT_NEAR(r.v1, hi + 0.08f * (hi - lo), 1e-4f);
}

TEST(FitCurves, WithoutKeysUsesTheClipRangeAndTheValue) {
  core::Curve empty;
  core::Curve one({core::MakeKey(0.3f, 2.0f)});
  std::vector<ShownCurve> none = {{&empty, 0, 1.0f}};
  CurveRange r = FitCurves(none, 0.0f, 1.1f, 5.0f);
  EXPECT_FLOAT_EQ(r.t0, 0.0f);
  EXPECT_FLOAT_EQ(r.t1, 1.1f);
  EXPECT_FLOAT_EQ(r.v0, 4.0f);
  EXPECT_FLOAT_EQ(r.v1, 6.0f);
  std::vector<ShownCurve> single = {{&one, 0, 1.0f}};
  r = FitCurves(single, 0.0f, 1.1f, 5.0f);
  EXPECT_FLOAT_EQ(r.t1, 1.1f);
  EXPECT_FLOAT_EQ(r.v0, 1.0f);
  EXPECT_FLOAT_EQ(r.v1, 3.0f);
}

TEST(NiceStep, IsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(NiceStep(1.0), 1.0);
  EXPECT_DOUBLE_EQ(NiceStep(1.2), 2.0);
  EXPECT_DOUBLE_EQ(NiceStep(3.0), 5.0);
  EXPECT_DOUBLE_EQ(NiceStep(7.0), 10.0);
  EXPECT_DOUBLE_EQ(NiceStep(44.0), 50.0);
  EXPECT_NEAR(NiceStep(0.012), 0.02, 1e-12);
  EXPECT_NEAR(NiceStep(0.3), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(NiceStep(0.0), 1.0);
}

TEST(HitTest, FindsTheNearestKeyWithinTheRadius) {
  const core::Curve c = ThreeKeys();
  std::vector<ShownCurve> shown = {{&c, 4, 10.0f}};
  const CurveView v = View();
  const glm::vec2 k1 = v.ToScreen(1.0f, 5.0f);  // key 1 in display units
  CurveHit hit = HitTest(v, shown, {}, k1 + glm::vec2(3, -2), 6.0f);
  EXPECT_EQ(hit.part, CurvePart::kKey);
  EXPECT_EQ(hit.ref, (core::KeyRef{4, 1}));
  EXPECT_EQ(HitTest(v, shown, {}, k1 + glm::vec2(7, 0), 6.0f).part, CurvePart::kNone);
}

TEST(HitTest, HandlesCountOnlyForListedBezierKeys) {
  const core::Curve c = ThreeKeys();
  std::vector<ShownCurve> shown = {{&c, 0, 10.0f}};
  const CurveView v = View();
  const core::Key& k = c.key(1);
  const glm::vec2 right = v.ToScreen(k.right_handle.x, k.right_handle.y * 10.0f);
  EXPECT_EQ(HitTest(v, shown, {}, right, 3.0f).part, CurvePart::kNone);
  std::vector<core::KeyRef> selected = {{0, 1}};
  CurveHit hit = HitTest(v, shown, selected, right, 3.0f);
  EXPECT_EQ(hit.part, CurvePart::kRightHandle);
  EXPECT_EQ(hit.ref, (core::KeyRef{0, 1}));
  // The first key has no incoming segment, so no left handle to grab.
  selected = {{0, 0}};
  const glm::vec2 left0 = v.ToScreen(c.key(0).left_handle.x, c.key(0).left_handle.y * 10.0f);
  EXPECT_NE(HitTest(v, shown, selected, left0, 3.0f).part, CurvePart::kLeftHandle);
}

TEST(KeysInBox, SelectsTheKeysInsideInAnyDragDirection) {
  const core::Curve c = ThreeKeys();
  std::vector<ShownCurve> shown = {{&c, 2, 10.0f}};
  const CurveView v = View();
  // Keys at (100,150), (300,100), (500,175): a box over the first two.
  std::vector<core::KeyRef> in = KeysInBox(v, shown, {320, 160}, {90, 90});
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in[0], (core::KeyRef{2, 0}));
  EXPECT_EQ(in[1], (core::KeyRef{2, 1}));
  EXPECT_TRUE(KeysInBox(v, shown, {110, 60}, {200, 90}).empty());
}

TEST(DragHandle, AnAutoPairTurnsAlignedAndThePartnerStaysCollinear) {
  const core::Curve c = ThreeKeys();
  ASSERT_EQ(c.key(1).right_type, core::HandleType::kAutoClamped);
  const core::Key k = DragHandle(c, 1, false, {1.3f, 0.9f});
  EXPECT_EQ(k.left_type, core::HandleType::kAligned);
  EXPECT_EQ(k.right_type, core::HandleType::kAligned);
  EXPECT_NEAR(k.right_handle.x, 1.3f, 1e-6f);
  EXPECT_NEAR(k.right_handle.y, 0.9f, 1e-6f);
  // The left handle points the opposite way along the same line.
  const glm::vec2 p(k.time, k.value);
  const glm::vec2 a = k.right_handle - p, b = k.left_handle - p;
  EXPECT_NEAR(a.x * b.y - a.y * b.x, 0.0f, 1e-5f);
  EXPECT_LT(a.x * b.x + a.y * b.y, 0.0f);
  // The key itself does not move.
  EXPECT_EQ(k.time, 1.0f);
  EXPECT_EQ(k.value, 0.5f);
}

TEST(DragHandle, AFreeHandleLeavesItsPartnerAlone) {
  std::vector<core::Key> keys = {core::MakeKey(0.0f, 0.0f), core::MakeKey(1.0f, 0.5f),
                                 core::MakeKey(2.0f, 0.0f)};
  keys[1].left_type = keys[1].right_type = core::HandleType::kFree;
  keys[1].left_handle = {0.7f, 0.2f};
  keys[1].right_handle = {1.3f, 0.6f};
  const core::Curve c(keys);
  const core::Key k = DragHandle(c, 1, true, {0.6f, 0.1f});
  EXPECT_EQ(k.left_type, core::HandleType::kFree);
  EXPECT_EQ(k.right_handle, c.key(1).right_handle);
  EXPECT_NEAR(k.left_handle.x, 0.6f, 1e-6f);
  EXPECT_NEAR(k.left_handle.y, 0.1f, 1e-6f);
}

core::Project OneClip(core::Curve curve) {
  core::Project p;
  core::Clip clip;
  clip.name = "c";
  clip.duration = 3.0f;
  clip.GetOrAddChannel("j.rx").curve = std::move(curve);
  p.clips.push_back(std::move(clip));
  return p;
}

TEST(MovedCurve, IsWhatMoveKeysCommandMakesAndFollowsResortedKeys) {
  core::Project p = OneClip(ThreeKeys());
  const core::Curve before = p.clips[0].channels[0].curve;
  // Key 0 moves past key 1 (to t = 1.5) and up.
  const core::Curve preview = MovedCurve(before, {0}, 1.5f, 0.25f);
  core::UndoStack undo;
  ASSERT_TRUE(undo.Execute(p, core::MoveKeysCommand(0, {{0, 0}}, 1.5f, 0.25f)));
  EXPECT_EQ(preview, p.clips[0].channels[0].curve);
  EXPECT_EQ(MovedKeyIndex(preview, 0.0f, 1.5f), 1);
  EXPECT_FLOAT_EQ(preview.key(1).value, 0.25f);
  // Landing on another key's time replaces it: the moved key is found there.
  const core::Curve merged = MovedCurve(before, {0}, 1.0f, 0.0f);
  EXPECT_EQ(merged.KeyCount(), 2);
  EXPECT_EQ(MovedKeyIndex(merged, 0.0f, 1.0f), 0);
  EXPECT_FLOAT_EQ(merged.key(0).value, 0.0f);
}

TEST(SetInterpolationCommand, SetsEveryListedKeyInOneUndoStep) {
  core::Project p = OneClip(ThreeKeys());
  const core::Project original = p;
  const core::Easing back{core::EasingFamily::kBack, core::EasingMode::kOut};
  std::vector<core::KeyRef> keys = {{0, 0}, {0, 2}};
  core::UndoStack undo;
  auto c = SetInterpolationCommand(p.clips[0], 0, keys, core::Interpolation::kEasing, back);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->Label(), "Set easing back.out");
  ASSERT_TRUE(undo.Execute(p, std::move(c)));
  const core::Curve& curve = p.clips[0].channels[0].curve;
  EXPECT_EQ(curve.key(0).interpolation, core::Interpolation::kEasing);
  EXPECT_EQ(curve.key(0).easing, back);
  EXPECT_EQ(curve.key(1).interpolation, core::Interpolation::kBezier);
  EXPECT_EQ(curve.key(2).easing, back);
  // The eased segment follows back.out: halfway, 0 + 0.5 * ease(0.5).
  EXPECT_NEAR(curve.Evaluate(0.5f), 0.5f * core::Ease(back, 0.5f), 1e-5f);
  // Nothing to change: no command.
  EXPECT_EQ(SetInterpolationCommand(p.clips[0], 0, keys, core::Interpolation::kEasing, back),
            nullptr);
  EXPECT_EQ(SetInterpolationCommand(p.clips[0], 0, {}, core::Interpolation::kLinear, {}), nullptr);
  ASSERT_TRUE(undo.Undo(p));
  EXPECT_EQ(p, original);
  // Out-of-range references are skipped, not applied to another key.
  std::vector<core::KeyRef> stale = {{0, 7}, {3, 0}};
  EXPECT_EQ(SetInterpolationCommand(p.clips[0], 0, stale, core::Interpolation::kLinear, {}),
            nullptr);
}

TEST(ShapeSamples, StartAtZeroAndEndAtOne) {
  for (int i = 0; i < core::kEasingCount; ++i) {
    const std::vector<float> y = EasingSamples(core::EasingAt(i), 32);
    ASSERT_EQ(y.size(), 32u);
    EXPECT_NEAR(y.front(), 0.0f, 1e-5f) << core::EasingName(core::EasingAt(i));
    EXPECT_NEAR(y.back(), 1.0f, 1e-5f) << core::EasingName(core::EasingAt(i));
  }
  const std::vector<float> step = InterpolationSamples(core::Interpolation::kConstant, 8);
  EXPECT_EQ(step[6], 0.0f);
  EXPECT_EQ(step[7], 1.0f);
  EXPECT_FLOAT_EQ(InterpolationSamples(core::Interpolation::kLinear, 5)[2], 0.5f);
  EXPECT_STREQ(InterpolationName(core::Interpolation::kBezier), "bezier");
}

}  // namespace
}  // namespace kinevo::ui
