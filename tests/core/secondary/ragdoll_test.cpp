#include "core/secondary/ragdoll.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/project/project_io.h"
#include "core/secondary/spring_chain.h"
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

// The demo's humanoid (50 DOFs) and its walk.
struct Demo {
  Project project;
  const Skeleton* skeleton = nullptr;
  const Clip* walk = nullptr;
};

const Demo& LoadDemo() {
  static const Demo demo = [] {
    Demo d;
    auto p = LoadProject(std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo");
    if (!p.ok()) return d;
    d.project = std::move(p).value();
    for (const Clip& c : d.project.clips)
      if (c.name == "walk") d.walk = &c;
    for (const auto& ch : d.project.scene.characters)
      if (d.walk != nullptr && ch.name == d.walk->character) d.skeleton = &ch.skeleton;
    return d;
  }();
  return demo;
}

// The fall's pose at time t of its clip.
std::vector<float> PoseAt(const Clip& c, const Skeleton& s, float t) {
  std::vector<float> q(s.DofCount());
  SamplePose(c, ResolveDofChannels(c, s), s, t, q);
  return q;
}

// Bounds of the humanoid's fall (measured: asleep after 2.72 s, every
// joint of every baked frame at most 0.5 mm under the contact plane, the rest poses at 30 and 60
// fps equal to float precision).
constexpr float kRestEnergy = 1e-3f;      // J, for a 66 kg body: a mean speed of 5 mm/s
constexpr float kRestJointSpeed = 0.02f;  // rad/s, any DOF over the last 0.5 s
constexpr float kRateAgreement = 1e-3f;   // rad or m between the 30 and 60 fps rest poses

TEST(Ragdoll, TheDemoHumanoidFallsFromMidStrideAndComesToRest) {
  const Demo& demo = LoadDemo();
  ASSERT_NE(demo.walk, nullptr);
  ASSERT_NE(demo.skeleton, nullptr);
  const Skeleton& s = *demo.skeleton;
  ASSERT_EQ(s.DofCount(), 50);
  RagdollSettings settings;
  settings.duration = 4.0f;
  const float start = 0.5f * demo.walk->duration;
  auto fall = BakeRagdoll(*demo.walk, s, start, settings);
  ASSERT_TRUE(fall.ok()) << fall.message();
  const Clip& c = fall->clip;
  ASSERT_TRUE(ValidateClip(c, s).ok());

  // At rest after 3 s, the kinetic energy never rising over the last second.
  const std::vector<float>& e = fall->energy;
  ASSERT_EQ(e.size(), 961u);
  EXPECT_LT(e[720], kRestEnergy);
  EXPECT_GT(*std::max_element(e.begin(), e.end()), 100.0f);  // it did fall (66 kg, ~1 m)
  for (size_t i = 721; i < e.size(); ++i) EXPECT_LE(e[i], e[i - 1]) << "substep " << i;
  EXPECT_GT(fall->rest_time, 0.5f);
  EXPECT_LT(fall->rest_time, 3.0f);
  EXPECT_LT(fall->final_speed, 0.01f);

  // No jitter: every DOF still over the last half second (frame to frame).
  const float rate = c.frame_rate;
  std::vector<float> before = PoseAt(c, s, c.duration - 0.5f);
  for (int f = 1; f <= static_cast<int>(0.5f * rate + 0.5f); ++f) {
    const std::vector<float> q = PoseAt(c, s, c.duration - 0.5f + f / rate);
    for (int d = 0; d < s.DofCount(); ++d)
      EXPECT_LT(std::abs(q[d] - before[d]) * rate, kRestJointSpeed) << s.dof(d).name;
    before = q;
  }

  // Lying down, every sphere above the ground within 1 cm and every joint
  // too at every frame; every DOF within its limits.
  EXPECT_GE(fall->lowest, fall->contact_height - 0.01f);
  const std::vector<float> rest = PoseAt(c, s, c.duration);
  EXPECT_LT(s.Forward(rest)[0][3].y, 0.3f);  // the hips, 0.98 m up standing
  for (int f = 0; f < c.FrameCount(); ++f) {
    const std::vector<float> q = PoseAt(c, s, f / rate);
    const std::vector<glm::mat4> g = s.Forward(q);
    if (f / rate >= start) {
      for (int j = 0; j < s.JointCount(); ++j)
        EXPECT_GE(g[j][3].y, fall->contact_height - 0.01f) << s.joint(j).name << " frame " << f;
    }
    for (int d = 0; d < s.DofCount(); ++d) {
      EXPECT_GE(q[d], s.dof(d).min - 1e-5f) << s.dof(d).name << " frame " << f;
      EXPECT_LE(q[d], s.dof(d).max + 1e-5f) << s.dof(d).name << " frame " << f;
    }
  }

  // The same rest at 60 fps (the simulation's substep is fixed), and the
  // same fall again (deterministic).
  Clip walk60 = *demo.walk;
  walk60.frame_rate = 60.0f;
  auto fall60 = BakeRagdoll(walk60, s, start, settings);
  ASSERT_TRUE(fall60.ok()) << fall60.message();
  const std::vector<float> rest60 = PoseAt(fall60->clip, s, c.duration);
  for (int d = 0; d < s.DofCount(); ++d)
    EXPECT_NEAR(rest60[d], rest[d], kRateAgreement) << s.dof(d).name;
  auto again = BakeRagdoll(*demo.walk, s, start, settings);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->energy, fall->energy);
  EXPECT_EQ(again->clip, fall->clip);
}

}  // namespace
}  // namespace kinevo::core::secondary
