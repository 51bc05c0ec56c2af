#include "core/secondary/ragdoll.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core::secondary {
namespace {

// A small biped standing on y = 0: hips 0.9 m up, spine and head above,
// two legs of thigh, shin and foot; knees bend one way only.
Skeleton Biped() {
  SkeletonBuilder b;
  const glm::quat id(1.0f, 0.0f, 0.0f, 0.0f);
  const int hips = b.AddJoint("hips", -1, {0, 0.9f, 0}, id, RotationOrder::kXYZ,
                              {{DofKind::kTranslateX, -10, 10},
                               {DofKind::kTranslateY, -10, 10},
                               {DofKind::kTranslateZ, -10, 10},
                               {DofKind::kRotateX},
                               {DofKind::kRotateY},
                               {DofKind::kRotateZ}});
  const int spine =
      b.AddJoint("spine", hips, {0, 0.3f, 0}, id, RotationOrder::kXYZ,
                 {{DofKind::kRotateX, -0.5f, 0.8f}, {DofKind::kRotateZ, -0.4f, 0.4f}});
  b.AddJoint("head", spine, {0, 0.3f, 0}, id, RotationOrder::kXYZ, {});
  for (const char* side : {"l", "r"}) {
    const float x = side[0] == 'l' ? 0.1f : -0.1f;
    const int thigh =
        b.AddJoint(std::string(side) + "_thigh", hips, {x, -0.05f, 0}, id, RotationOrder::kXYZ,
                   {{DofKind::kRotateX, -1.5f, 1.0f}, {DofKind::kRotateZ, -0.5f, 0.5f}});
    const int knee = b.AddJoint(std::string(side) + "_knee", thigh, {0, -0.4f, 0}, id,
                                RotationOrder::kXYZ, {{DofKind::kRotateX, 0.0f, 2.4f}});
    b.AddJoint(std::string(side) + "_foot", knee, {0, -0.4f, 0}, id, RotationOrder::kXYZ, {});
  }
  return std::move(b.Build()).value();
}

// Leaning forward (hips pitched 0.3 rad) and walking forward at 1 m/s.
Clip Lean() {
  Clip clip;
  clip.name = "lean";
  clip.character = "hero";
  clip.duration = 1.0f;
  clip.GetOrAddChannel("hips.rx").curve = Curve({MakeKey(0.0f, 0.3f, Interpolation::kLinear)});
  clip.GetOrAddChannel("hips.tz").curve = Curve(
      {MakeKey(0.0f, 0.0f, Interpolation::kLinear), MakeKey(1.0f, 1.0f, Interpolation::kLinear)});
  return clip;
}

TEST(Ragdoll, RefusesBadSettingsAndAStartOutsideTheClip) {
  RagdollSettings s;
  s.friction = 2.0f;
  auto bad = BakeRagdoll(Lean(), Biped(), 0.5f, s);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.message(), "ragdoll: friction 2 is outside [0, 1]");
  auto late = BakeRagdoll(Lean(), Biped(), 1.5f, RagdollSettings{});
  ASSERT_FALSE(late.ok());
  EXPECT_EQ(late.message(), "ragdoll: start 1.5 s is outside clip 'lean' (0 to 1 s)");
}

TEST(Ragdoll, FallsAndComesToRestOnTheGroundWithinTheLimits) {
  const Skeleton s = Biped();
  RagdollSettings settings;
  settings.duration = 3.0f;
  auto fall = BakeRagdoll(Lean(), s, 0.5f, settings);
  ASSERT_TRUE(fall.ok()) << fall.message();
  const Clip& c = fall->clip;
  EXPECT_FLOAT_EQ(c.duration, 3.5f);
  EXPECT_TRUE(ValidateClip(c, s).ok());
  // Never through the ground (the joints' spheres rest on it) ...
  EXPECT_GE(fall->lowest, fall->contact_height - 1e-3f);
  // ... and at rest at the end.
  EXPECT_LT(fall->final_speed, 0.05f);
  // It fell: the hips end far lower than standing (0.9 m).
  const std::vector<int> map = ResolveDofChannels(c, s);
  std::vector<float> q(s.DofCount());
  SamplePose(c, map, s, c.duration, q);
  const std::vector<glm::mat4> g = s.Forward(q);
  EXPECT_LT(g[0][3].y, 0.45f);
  // Every frame within every DOF's limits.
  for (int f = 0; f < c.FrameCount(); ++f) {
    SamplePose(c, map, s, f / c.frame_rate, q);
    for (int d = 0; d < s.DofCount(); ++d) {
      EXPECT_GE(q[d], s.dof(d).min - 1e-5f) << s.dof(d).name << " frame " << f;
      EXPECT_LE(q[d], s.dof(d).max + 1e-5f) << s.dof(d).name << " frame " << f;
    }
  }
}

TEST(Ragdoll, KeepsTheMotionBeforeTheStart) {
  const Skeleton s = Biped();
  const Clip lean = Lean();
  auto fall = BakeRagdoll(lean, s, 0.5f, RagdollSettings{});
  ASSERT_TRUE(fall.ok());
  for (int f = 0; f <= 15; ++f) {
    const float t = f / 30.0f;
    const int tz = fall->clip.FindChannel("hips.tz");
    EXPECT_NEAR(fall->clip.channels[tz].curve.Evaluate(t), t, 1e-5f) << "frame " << f;
  }
  // The fall carries the walk's forward speed: the hips move on after 0.5 s.
  const int tz = fall->clip.FindChannel("hips.tz");
  EXPECT_GT(fall->clip.channels[tz].curve.Evaluate(0.6f), 0.55f);
}

}  // namespace
}  // namespace kinevo::core::secondary
