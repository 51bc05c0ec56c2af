// The variants of the example motions (HumanoidVariantClips(), the
// classifier's held-out test motions): the default variant is exactly the
// example clip, every variant is as sound as the examples (validates, stays in
// its DOF limits, keeps the feet above the ground), each differs from its base
// the way its name says, and tests/data/learn/humanoid_variants.kinevo is what
// MakeVariantProject() builds today (regenerate with `make variants`).
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "assets/characters/humanoid.h"
#include "assets/demo/variant_project.h"
#include "assets/motions/motions.h"
#include "core/clip/clip.h"
#include "core/project/project_io.h"
#include "assets/foot_probe.h"

namespace kinevo::assets {
namespace {

using testing::JointPosition;
using testing::LowestSole;

const core::Skeleton& Skeleton() {
  static const core::Skeleton s = MakeHumanoid();
  return s;
}

const std::vector<core::Clip>& Variants() {
  static const std::vector<core::Clip> clips = HumanoidVariantClips();
  return clips;
}

const core::Clip& Variant(const std::string& name) {
  for (const core::Clip& clip : Variants()) {
    if (clip.name == name) return clip;
  }
  ADD_FAILURE() << "no variant " << name;
  return Variants().front();
}

core::BakedClip BakeOrDie(const core::Clip& clip) {
  core::Expected<core::BakedClip> baked = core::Bake(clip, Skeleton());
  EXPECT_TRUE(baked.ok()) << baked.message();
  return baked.ok() ? std::move(baked).value() : core::BakedClip{};
}

std::vector<std::vector<glm::mat4>> FrameFk(const core::BakedClip& baked) {
  std::vector<std::vector<glm::mat4>> out;
  for (int f = 0; f < baked.frame_count(); ++f) out.push_back(Skeleton().Forward(baked.Pose(f)));
  return out;
}

// The highest a joint gets over the clip.
float HighestY(const core::Clip& clip, const char* joint) {
  const auto fk = FrameFk(BakeOrDie(clip));
  float best = -1e9f;
  for (const auto& g : fk) best = std::max(best, JointPosition(Skeleton(), g, joint).y);
  return best;
}

// Range (max - min) of one DOF over the clip.
float Range(const core::Clip& clip, const char* dof) {
  const core::BakedClip baked = BakeOrDie(clip);
  const int d = Skeleton().FindDof(dof);
  EXPECT_GE(d, 0) << dof;
  float lo = 1e9f, hi = -1e9f;
  for (int f = 0; f < baked.frame_count(); ++f) {
    lo = std::min(lo, baked.at(f, d));
    hi = std::max(hi, baked.at(f, d));
  }
  return hi - lo;
}

float Extreme(const core::Clip& clip, const char* dof, bool highest) {
  const core::BakedClip baked = BakeOrDie(clip);
  const int d = Skeleton().FindDof(dof);
  float v = baked.at(0, d);
  for (int f = 0; f < baked.frame_count(); ++f) {
    v = highest ? std::max(v, baked.at(f, d)) : std::min(v, baked.at(f, d));
  }
  return v;
}

TEST(MotionVariants, DefaultVariantIsTheExampleClip) {
  const core::Skeleton& s = Skeleton();
  EXPECT_TRUE(MakeWalk(s, kHumanoidName, "w", GaitVariant{}) == MakeWalk(s, kHumanoidName, "w"));
  EXPECT_TRUE(MakeRun(s, kHumanoidName, "r", GaitVariant{}) == MakeRun(s, kHumanoidName, "r"));
  EXPECT_TRUE(MakeKick(s, kHumanoidName, "k", KickVariant{}) == MakeKick(s, kHumanoidName, "k"));
  EXPECT_TRUE(MakePunch(s, kHumanoidName, "p", PunchVariant{}) == MakePunch(s, kHumanoidName, "p"));
  EXPECT_TRUE(MakeJump(s, kHumanoidName, "j", JumpVariant{}) == MakeJump(s, kHumanoidName, "j"));
}

TEST(MotionVariants, HasTwelveNamedVariantsOfTheFiveMotions) {
  ASSERT_EQ(Variants().size(), 12u);
  for (const char* name :
       {"walk_long_stride", "walk_short_quick", "run_jog", "run_sprint", "kick_low", "kick_high",
        "kick_left", "punch_jab_left", "punch_hook", "punch_hook_left", "jump_hop", "jump_tuck"}) {
    EXPECT_EQ(Variant(name).name, name);
    EXPECT_EQ(Variant(name).character, kHumanoidName);
  }
}

TEST(MotionVariants, EveryVariantValidatesStaysInItsLimitsAndAboveTheGround) {
  const core::Skeleton& s = Skeleton();
  for (const core::Clip& clip : Variants()) {
    const core::Status status = core::ValidateClip(clip, s);
    EXPECT_TRUE(status.ok()) << clip.name << ": " << status.message();
    const core::BakedClip baked = BakeOrDie(clip);
    const auto fk = FrameFk(baked);
    for (int f = 0; f < baked.frame_count(); ++f) {
      for (int d = 0; d < baked.dof_count(); ++d) {
        const float v = baked.at(f, d);
        ASSERT_TRUE(std::isfinite(v)) << clip.name;
        EXPECT_GE(v, s.dof(d).min - 1e-5f) << clip.name << " frame " << f << " " << s.dof(d).name;
        EXPECT_LE(v, s.dof(d).max + 1e-5f) << clip.name << " frame " << f << " " << s.dof(d).name;
      }
      for (const char* side : {"l_", "r_"}) {
        EXPECT_GE(LowestSole(s, fk[f], side, kHumanoidSoleBelowToe), -0.02f)
            << clip.name << " frame " << f << " " << side;
      }
    }
  }
}

TEST(MotionVariants, MirrorExchangesTheSidesAndIsItsOwnInverse) {
  const core::Clip kick = MakeKick(Skeleton(), kHumanoidName, "kick");
  const core::Clip mirrored = MirrorClip(kick);
  EXPECT_TRUE(MirrorClip(mirrored) == kick);
  const core::Curve& right_knee = kick.channels[kick.FindChannel("r_knee.rx")].curve;
  const core::Curve& left_knee = mirrored.channels[mirrored.FindChannel("l_knee.rx")].curve;
  const core::Curve& yaw = kick.channels[kick.FindChannel("hips.ry")].curve;
  const core::Curve& mirrored_yaw = mirrored.channels[mirrored.FindChannel("hips.ry")].curve;
  for (float t = 0.0f; t <= kick.duration; t += 0.05f) {
    EXPECT_FLOAT_EQ(left_knee.Evaluate(t), right_knee.Evaluate(t)) << t;
    EXPECT_FLOAT_EQ(mirrored_yaw.Evaluate(t), -yaw.Evaluate(t)) << t;
  }
}

TEST(MotionVariants, GaitsChangeTempoAndReach) {
  const core::Clip walk = MakeWalk(Skeleton(), kHumanoidName, "walk");
  const core::Clip run = MakeRun(Skeleton(), kHumanoidName, "run");
  EXPECT_FLOAT_EQ(Variant("walk_long_stride").duration, kWalkCycle * 1.1f);
  EXPECT_FLOAT_EQ(Variant("walk_short_quick").duration, kWalkCycle * 0.85f);
  EXPECT_FLOAT_EQ(Variant("run_jog").duration, kRunCycle * 1.2f);
  EXPECT_FLOAT_EQ(Variant("run_sprint").duration, kRunCycle * 0.8f);
  for (const core::Clip* clip : {&Variant("walk_long_stride"), &Variant("walk_short_quick"),
                                 &Variant("run_jog"), &Variant("run_sprint")}) {
    EXPECT_TRUE(clip->loop) << clip->name;
  }
  // The thighs swing further with a longer stride, less with a shorter one.
  EXPECT_GT(Range(Variant("walk_long_stride"), "l_thigh.rx"), Range(walk, "l_thigh.rx") + 0.1f);
  EXPECT_LT(Range(Variant("walk_short_quick"), "l_thigh.rx"), Range(walk, "l_thigh.rx") - 0.1f);
  EXPECT_LT(Range(Variant("run_jog"), "l_thigh.rx"), Range(run, "l_thigh.rx") - 0.1f);
  EXPECT_GT(Range(Variant("run_sprint"), "l_thigh.rx"), Range(run, "l_thigh.rx") + 0.1f);
}

TEST(MotionVariants, KicksReachTheirHeightsWithTheirLeg) {
  const core::Clip kick = MakeKick(Skeleton(), kHumanoidName, "kick");
  const float keyed = HighestY(kick, "r_ankle");
  EXPECT_GT(HighestY(Variant("kick_high"), "r_ankle"), keyed + 0.05f);
  EXPECT_LT(HighestY(Variant("kick_low"), "r_ankle"), keyed - 0.2f);
  // The low kick still lifts the foot well off the ground.
  EXPECT_GT(HighestY(Variant("kick_low"), "r_ankle"), 0.5f);
  // The left kick lifts the left foot; the right one stays low.
  EXPECT_GT(HighestY(Variant("kick_left"), "l_ankle"), 0.8f);
  EXPECT_LT(HighestY(Variant("kick_left"), "r_ankle"), 0.2f);
}

TEST(MotionVariants, PunchesTakeTheirOwnPaths) {
  const core::Clip cross = MakePunch(Skeleton(), kHumanoidName, "punch");
  // The hook raises the upper arm sideways; the cross does not.
  EXPECT_LT(Extreme(Variant("punch_hook"), "r_upper_arm.rz", false),
            Extreme(cross, "r_upper_arm.rz", false) - 0.6f);
  EXPECT_GT(Extreme(Variant("punch_hook_left"), "l_upper_arm.rz", true),
            -Extreme(cross, "r_upper_arm.rz", false) + 0.6f);
  // The hook keeps the elbow bent at full reach: it never straightens.
  EXPECT_LT(Extreme(Variant("punch_hook"), "r_elbow.rx", true), -1.4f);
  // The jab is thrown by the left arm, with less body turn than the cross.
  EXPECT_GT(Range(Variant("punch_jab_left"), "l_elbow.rx"), 1.5f);
  EXPECT_LT(Range(Variant("punch_jab_left"), "r_elbow.rx"), 0.2f);
  EXPECT_LT(Range(Variant("punch_jab_left"), "hips.ry"), 0.7f * Range(cross, "hips.ry"));
  EXPECT_LT(Range(Variant("punch_jab_left"), "chest.ry"), 0.5f * Range(cross, "chest.ry"));
}

TEST(MotionVariants, JumpsChangeHeightAndTuck) {
  const core::Clip jump = MakeJump(Skeleton(), kHumanoidName, "jump");
  const float apex = Extreme(jump, "hips.ty", true);
  const float hop = Extreme(Variant("jump_hop"), "hips.ty", true);
  EXPECT_LT(hop, apex - 0.15f);
  EXPECT_GT(hop, 0.1f);  // still leaves the ground
  EXPECT_GT(Extreme(Variant("jump_tuck"), "l_knee.rx", true),
            Extreme(jump, "l_knee.rx", true) + 0.4f);
}

TEST(VariantProject, CommittedFileIsUpToDate) {
  const core::Project project = MakeVariantProject();
  ASSERT_TRUE(project.Validate().ok()) << project.Validate().message();
  const std::string path = std::string(KINEVO_TEST_DATA_DIR) + "/learn/humanoid_variants.kinevo";
  const core::Expected<core::Project> loaded = core::LoadProject(path);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_TRUE(*loaded == project) << path
                                  << " differs from MakeVariantProject(): run `make variants`";
}

}  // namespace
}  // namespace kinevo::assets
