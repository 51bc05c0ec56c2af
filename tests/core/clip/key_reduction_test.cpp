// Key reduction of sampled clips: within the tolerance at every time, per
// kind of channel, and only on linear channels.
#include "core/clip/key_reduction.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core {
namespace {

Skeleton Rig() {
  SkeletonBuilder b;
  b.AddJoint("hips", -1, {0, 1, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kZYX,
             {{DofKind::kTranslateX, -50.0f, 50.0f, 0.0f}, {DofKind::kRotateY, -7.0f, 7.0f, 0.0f}});
  return b.Build().value();
}

// A 120 Hz capture of 600 frames: a walk-like sway, a still stretch, noise.
Curve Capture(float amplitude, unsigned seed) {
  std::vector<Key> keys;
  unsigned x = seed;
  for (int f = 0; f < 600; ++f) {
    x = x * 1664525u + 1013904223u;
    const float noise = amplitude * 0.002f * (static_cast<float>(x >> 8) / 16777216.0f - 0.5f);
    const float t = static_cast<float>(f / 120.0);
    const float v = (f > 200 && f < 300) ? 0.3f : amplitude * std::sin(3.0f * t) + noise;
    keys.push_back(MakeKey(t, v, Interpolation::kLinear));
  }
  return Curve(std::move(keys));
}

Clip CaptureClip() {
  Clip c;
  c.name = "capture";
  c.character = "rig";
  c.frame_rate = 120.0f;
  c.duration = 599.0f / 120.0f;
  c.GetOrAddChannel("hips.tx").curve = Capture(0.8f, 1);  // metres
  c.GetOrAddChannel("hips.ry").curve = Capture(1.5f, 2);  // radians
  return c;
}

// The largest |a(t) - b(t)| over the original keys' times and the midpoints.
float MaxDifference(const Curve& a, const Curve& b) {
  float worst = 0.0f;
  for (int i = 0; i < a.KeyCount(); ++i) {
    const float t = a.key(i).time;
    worst = std::max(worst, std::abs(a.Evaluate(t) - b.Evaluate(t)));
    if (i + 1 < a.KeyCount()) {
      const float mid = 0.5f * (t + a.key(i + 1).time);
      worst = std::max(worst, std::abs(a.Evaluate(mid) - b.Evaluate(mid)));
    }
  }
  return worst;
}

TEST(ClipKeyReduction, ZeroToleranceChangesNothing) {
  Clip c = CaptureClip();
  EXPECT_EQ(ReduceClipKeys(c, Rig(), {}), 0u);
  EXPECT_TRUE(c == CaptureClip());
}

TEST(ClipKeyReduction, StaysWithinTheToleranceOfEachKind) {
  const Clip original = CaptureClip();
  for (const float degrees : {0.05f, 0.5f, 2.0f}) {
    const float mm = degrees;  // --reduce TOL: degrees and millimetres
    Clip c = original;
    const KeyReductionTolerance tol{degrees * 3.14159265f / 180.0f, mm * 0.001f};
    const size_t removed = ReduceClipKeys(c, Rig(), tol);
    EXPECT_GT(removed, 0u);
    for (int ch = 0; ch < 2; ++ch) {
      const Curve& before = original.channels[ch].curve;
      const Curve& after = c.channels[ch].curve;
      EXPECT_LT(after.KeyCount(), before.KeyCount());
      EXPECT_EQ(after.key(0).time, before.key(0).time);  // the ends stay
      EXPECT_EQ(after.key(0).value, before.key(0).value);
      EXPECT_EQ(after.key(after.KeyCount() - 1).time, before.key(before.KeyCount() - 1).time);
      const float bound = ch == 0 ? tol.translation : tol.rotation;
      // float32 evaluation rounds at ~1e-7 of the value beyond the bound.
      EXPECT_LE(MaxDifference(before, after), bound + 4e-7f) << degrees << " channel " << ch;
    }
    // The still stretch (100 frames at one value) collapses to its ends.
    EXPECT_LT(c.channels[0].curve.KeyCount(), 600 - 90);
  }
}

TEST(ClipKeyReduction, LooserToleranceKeepsFewerKeys) {
  Clip fine = CaptureClip(), coarse = CaptureClip();
  ReduceClipKeys(fine, Rig(), {0.001f, 0.001f});
  ReduceClipKeys(coarse, Rig(), {0.01f, 0.01f});
  EXPECT_LT(coarse.channels[1].curve.KeyCount(), fine.channels[1].curve.KeyCount());
}

TEST(ClipKeyReduction, OnlyLinearChannelsOfKnownDofsAreReduced) {
  Clip c = CaptureClip();
  Key k = c.channels[1].curve.key(10);
  k.interpolation = Interpolation::kBezier;  // an animator's key
  c.channels[1].curve.SetKey(10, k);
  c.GetOrAddChannel("nobody.rx").curve = Capture(1.0f, 3);
  const Clip before = c;
  ReduceClipKeys(c, Rig(), {0.1f, 0.1f});
  EXPECT_LT(c.channels[0].curve.KeyCount(), before.channels[0].curve.KeyCount());
  EXPECT_EQ(c.channels[1], before.channels[1]);
  EXPECT_EQ(c.channels[2], before.channels[2]);
}

}  // namespace
}  // namespace kinevo::core
