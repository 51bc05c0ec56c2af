// The keying toolkit: ClipBuilder closes cycles seamlessly; leg IK puts the
// foot's contact point exactly where it was asked to be.
#include <cmath>

#include <gtest/gtest.h>

#include "assets/characters/humanoid.h"
#include "assets/characters/walker.h"
#include "assets/motions/clip_builder.h"
#include "assets/motions/foot_placement.h"
#include "assets/foot_probe.h"

namespace kinevo::assets {
namespace {

using testing::JointPosition;

TEST(ClipBuilder, LoopClosesOnTheFirstKeyWithTheSameSlopeAtBothEnds) {
  const core::Skeleton s = MakeWalker();
  ClipBuilder b("swing", "walker", s, 1.0f, /*loop=*/true);
  // A triangle-ish wave: 0, 1, 0, -1 at quarter periods.
  b.Key("l_upper_arm.rx", 0.0f, 0.0f);
  b.Key("l_upper_arm.rx", 0.25f, 1.0f);
  b.Key("l_upper_arm.rx", 0.5f, 0.0f);
  b.Key("l_upper_arm.rx", 0.75f, -1.0f);
  // A channel keyed only later holds its value from 0 and closes on it.
  b.Key("hips.ty", 0.5f, -0.05f);
  const core::Clip clip = b.Build();
  ASSERT_EQ(clip.channels.size(), 2u);
  const core::Curve& arm = clip.channels[0].curve;
  ASSERT_EQ(arm.KeyCount(), 5);
  EXPECT_EQ(arm.key(4).time, 1.0f);
  EXPECT_EQ(arm.key(4).value, 0.0f);
  EXPECT_EQ(arm.extrapolation(), core::Extrapolation::kCycle);
  // Across the wrap the neighbours are (-0.25, -1) and (0.25, 1): slope 4 at
  // both ends (auto-clamped does not flatten: 0 is not an extreme there).
  const float h = 1e-3f;
  EXPECT_NEAR((arm.Evaluate(h) - arm.Evaluate(0.0f)) / h, 4.0f, 0.05f);
  EXPECT_NEAR((arm.Evaluate(1.0f) - arm.Evaluate(1.0f - h)) / h, 4.0f, 0.05f);
  // The extremes are flat and never overshot.
  EXPECT_NEAR(arm.Evaluate(0.25f), 1.0f, 1e-6f);
  for (int i = 0; i <= 100; ++i) EXPECT_LE(std::abs(arm.Evaluate(i / 100.0f)), 1.0f + 1e-6f);
  const core::Curve& ty = clip.channels[1].curve;
  EXPECT_NEAR(ty.Evaluate(0.0f), -0.05f, 1e-7f);
  EXPECT_NEAR(ty.Evaluate(1.0f), -0.05f, 1e-7f);
}

TEST(ClipBuilder, EasedSegmentFollowsItsEasing) {
  const core::Skeleton s = MakeWalker();
  ClipBuilder b("rise", "walker", s, 1.0f, /*loop=*/false);
  b.Key("hips.ty", 0.0f, 0.0f, Segment::Eased(core::EasingFamily::kQuad, core::EasingMode::kOut));
  b.Key("hips.ty", 1.0f, 0.5f);
  const core::Clip clip = b.Build();
  // quad.out: 1 - (1 - u)^2; at u = 0.5 that is 0.75 of the rise.
  EXPECT_NEAR(clip.channels[0].curve.Evaluate(0.5f), 0.375f, 1e-6f);
  EXPECT_FALSE(clip.loop);
}

TEST(ClipBuilder, RekeyingAtTheSameTimeReplaces) {
  const core::Skeleton s = MakeWalker();
  ClipBuilder b("x", "walker", s, 1.0f, false);
  b.Key("hips.ty", 0.5f, 1.0f);
  b.Key("hips.ty", 0.5f, 2.0f);
  const core::Clip clip = b.Build();
  ASSERT_EQ(clip.channels[0].curve.KeyCount(), 1);
  EXPECT_EQ(clip.channels[0].curve.key(0).value, 2.0f);
  EXPECT_FALSE(b.Has("spine.rx"));
}

// Poses the leg with SolveLeg and measures by FK.
struct Posed {
  std::vector<glm::mat4> global;
  LegAngles angles;
};
Posed PoseLeft(const core::Skeleton& s, const RootPose& root, const FootTarget& foot) {
  const BipedRig rig = MakeBipedRig(s);
  const LegAngles a = SolveLeg(rig, rig.left, root, foot);
  std::vector<float> q = s.DefaultPose();
  auto set = [&](const char* dof, float v) {
    const int d = s.FindDof(dof);
    if (d >= 0) q[d] = v;
  };
  set("hips.tx", root.tx);
  set("hips.ty", root.ty);
  set("hips.tz", root.tz);
  set("hips.rx", root.rx);
  set("hips.ry", root.ry);
  set("hips.rz", root.rz);
  set("l_thigh.rx", a.thigh_rx);
  set("l_thigh.rz", a.thigh_rz);
  set("l_knee.rx", a.knee_rx);
  set("l_ankle.rx", a.ankle_rx);
  set("l_toe.rx", a.toe_rx);
  return {s.Forward(q), a};
}

TEST(FootPlacement, HeelStrikePutsTheHeelOnTheGroundAtZ) {
  const core::Skeleton s = MakeHumanoid();
  const Posed p =
      PoseLeft(s, {0.0f, -0.05f, 0.0f, 0.05f, 0.0f, 0.0f}, FootTarget::Heel(0.25f, -0.3f));
  EXPECT_TRUE(p.angles.reached);
  const glm::vec3 heel = JointPosition(s, p.global, "l_heel");
  EXPECT_NEAR(heel.y, 0.0f, 1e-4f);
  EXPECT_NEAR(heel.z, 0.25f, 1e-4f);
  EXPECT_NEAR(heel.x, 0.09f, 1e-4f);
  // Toes up by 0.3 rad: the toe tip is 0.25 m * sin(0.3) above the heel, give or take the sole.
  EXPECT_GT(JointPosition(s, p.global, "l_toe_tip").y, 0.05f);
  EXPECT_GT(p.angles.knee_rx, 0.0f);
}

TEST(FootPlacement, FlatFootUnderATiltedTwistedPelvisStaysFlat) {
  const core::Skeleton s = MakeHumanoid();
  const Posed p = PoseLeft(s, {0.02f, -0.06f, 0.0f, 0.1f, -0.07f, 0.05f}, FootTarget::Flat(0.1f));
  EXPECT_NEAR(JointPosition(s, p.global, "l_heel").y, 0.0f, 2e-3f);
  EXPECT_NEAR(JointPosition(s, p.global, "l_toe_tip").y, 0.0f, 2e-3f);
  EXPECT_NEAR(JointPosition(s, p.global, "l_heel").z, 0.1f, 2e-3f);
  // The thigh's abduction keeps the foot under the rest hip despite the sway.
  EXPECT_NEAR(JointPosition(s, p.global, "l_ankle").x, 0.09f, 2e-3f);
}

TEST(FootPlacement, BallKeepsTheBallWhereTheFlatFootHadIt) {
  for (const core::Skeleton& s : {MakeHumanoid(), MakeWalker()}) {
    const Posed flat = PoseLeft(s, {0.0f, -0.03f, 0.0f, 0.0f, 0.0f, 0.0f}, FootTarget::Flat(-0.2f));
    const Posed ball =
        PoseLeft(s, {0.0f, -0.03f, 0.0f, 0.0f, 0.0f, 0.0f}, FootTarget::Ball(-0.2f, 0.6f));
    const bool toes = s.FindJoint("l_toe") >= 0;
    const char* contact = toes ? "l_toe" : "l_toe_tip";
    const glm::vec3 a = JointPosition(s, flat.global, contact);
    const glm::vec3 b = JointPosition(s, ball.global, contact);
    EXPECT_NEAR(a.y, b.y, 1e-4f);
    EXPECT_NEAR(a.z, b.z, 1e-4f);
    // The heel is up, and the toes stay flat on the ground.
    EXPECT_GT(JointPosition(s, ball.global, "l_heel").y, 0.1f);
    EXPECT_NEAR(JointPosition(s, ball.global, "l_toe_tip").y, 0.0f, 1e-4f);
  }
}

TEST(FootPlacement, AirPutsTheAnkleAtTheTarget) {
  const core::Skeleton s = MakeWalker();
  const Posed p =
      PoseLeft(s, {0.0f, -0.05f, 0.0f, 0.0f, 0.0f, 0.0f}, FootTarget::Air(0.2f, 0.3f, 0.1f));
  const glm::vec3 ankle = JointPosition(s, p.global, "l_ankle");
  EXPECT_NEAR(ankle.y, 0.3f, 1e-4f);
  EXPECT_NEAR(ankle.z, 0.2f, 1e-4f);
}

TEST(FootPlacement, OutOfReachIsReported) {
  const core::Skeleton s = MakeWalker();
  const BipedRig rig = MakeBipedRig(s);
  const LegAngles a = SolveLeg(rig, rig.left, {0.0f, 0.5f, 0.0f}, FootTarget::Flat(0.0f));
  EXPECT_FALSE(a.reached);
  EXPECT_NEAR(a.knee_rx, 0.0f, 0.05f);  // stretched straight toward it
}

}  // namespace
}  // namespace kinevo::assets
