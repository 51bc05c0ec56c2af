// The example motions, checked by sampling and FK like an animator's eye would:
// they validate and bake, stay within every DOF limit, loop seamlessly, keep
// the feet on (not through) the ground, swing the arms against the legs, and
// each does what its name says (the kick's foot rises above the knee, the jump
// leaves the ground, the punch reaches forward).
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "assets/characters/humanoid.h"
#include "assets/characters/walker.h"
#include "assets/motions/motions.h"
#include "core/clip/clip.h"
#include "assets/foot_probe.h"

namespace kinevo::assets {
namespace {

using testing::Correlation;
using testing::JointPosition;
using testing::LowestSole;

struct Character {
  std::string name;
  core::Skeleton skeleton;
  std::vector<core::Clip> clips;
  std::string prefix;
  float sole_below_toe;
};

const Character& Humanoid() {
  static const Character c{kHumanoidName, MakeHumanoid(), HumanoidClips(), "",
                           kHumanoidSoleBelowToe};
  return c;
}
const Character& Walker() {
  static const Character c{kWalkerName, MakeWalker(), WalkerClips(), "walker_", 0.0f};
  return c;
}

const core::Clip& ClipNamed(const Character& c, const std::string& motion) {
  const std::string name = c.prefix + motion;
  for (const core::Clip& clip : c.clips) {
    if (clip.name == name) return clip;
  }
  ADD_FAILURE() << "no clip " << name;
  return c.clips.front();
}

core::BakedClip BakeOrDie(const Character& c, const core::Clip& clip) {
  core::Expected<core::BakedClip> baked = core::Bake(clip, c.skeleton);
  EXPECT_TRUE(baked.ok()) << baked.message();
  return baked.ok() ? std::move(baked).value() : core::BakedClip{};
}

// FK of every frame.
std::vector<std::vector<glm::mat4>> FrameFk(const Character& c, const core::BakedClip& baked) {
  std::vector<std::vector<glm::mat4>> out;
  for (int f = 0; f < baked.frame_count(); ++f) out.push_back(c.skeleton.Forward(baked.Pose(f)));
  return out;
}

class EveryCharacter : public ::testing::TestWithParam<const char*> {
 protected:
  const Character& character() const {
    return std::string(GetParam()) == kHumanoidName ? Humanoid() : Walker();
  }
};

TEST_P(EveryCharacter, HasTheFiveNamedClipsWithPlausibleDurations) {
  const Character& c = character();
  ASSERT_EQ(c.clips.size(), 5u);
  const char* motions[] = {"walk", "run", "kick", "punch", "jump"};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(c.clips[i].name, c.prefix + motions[i]);
    EXPECT_EQ(c.clips[i].character, c.name);
  }
  EXPECT_TRUE(ClipNamed(c, "walk").loop);
  EXPECT_TRUE(ClipNamed(c, "run").loop);
  EXPECT_FALSE(ClipNamed(c, "kick").loop);
  EXPECT_FALSE(ClipNamed(c, "punch").loop);
  EXPECT_FALSE(ClipNamed(c, "jump").loop);
  const float walk = ClipNamed(c, "walk").duration;
  EXPECT_GE(walk, 1.0f);
  EXPECT_LE(walk, 1.2f);
  EXPECT_NEAR(ClipNamed(c, "run").duration, 0.7f, 1e-6f);
  EXPECT_NEAR(ClipNamed(c, "kick").duration, 1.2f, 1e-6f);
  EXPECT_NEAR(ClipNamed(c, "punch").duration, 0.8f, 1e-6f);
  EXPECT_NEAR(ClipNamed(c, "jump").duration, 1.3f, 1e-6f);
}

TEST_P(EveryCharacter, EveryClipValidatesAndBakes) {
  const Character& c = character();
  for (const core::Clip& clip : c.clips) {
    const core::Status status = core::ValidateClip(clip, c.skeleton);
    EXPECT_TRUE(status.ok()) << clip.name << ": " << status.message();
    const core::BakedClip baked = BakeOrDie(c, clip);
    EXPECT_EQ(baked.frame_count(), clip.FrameCount()) << clip.name;
    EXPECT_EQ(baked.dof_count(), c.skeleton.DofCount()) << clip.name;
    for (float v : baked.values()) ASSERT_TRUE(std::isfinite(v)) << clip.name;
  }
}

TEST_P(EveryCharacter, EverySampleStaysWithinItsDofLimits) {
  const Character& c = character();
  for (const core::Clip& clip : c.clips) {
    const core::BakedClip baked = BakeOrDie(c, clip);
    for (int f = 0; f < baked.frame_count(); ++f) {
      for (int d = 0; d < baked.dof_count(); ++d) {
        const core::Dof& dof = c.skeleton.dof(d);
        const float v = baked.at(f, d);
        EXPECT_GE(v, dof.min - 1e-5f) << clip.name << " frame " << f << " " << dof.name;
        EXPECT_LE(v, dof.max + 1e-5f) << clip.name << " frame " << f << " " << dof.name;
      }
    }
  }
}

TEST_P(EveryCharacter, CyclesCloseOnTheirFirstFrameWithContinuousVelocity) {
  const Character& c = character();
  for (const char* motion : {"walk", "run"}) {
    const core::Clip& clip = ClipNamed(c, motion);
    const core::BakedClip baked = BakeOrDie(c, clip);
    ASSERT_GT(baked.frame_count(), 2);
    const int last = baked.frame_count() - 1;
    for (int d = 0; d < baked.dof_count(); ++d) {
      EXPECT_NEAR(baked.at(0, d), baked.at(last, d), 1e-5f)
          << motion << " " << c.skeleton.dof(d).name;
    }
    // Velocity on both sides of the seam, from the curves (rad/s or m/s).
    // One-sided differences over h differ by about |acceleration| * h (a few
    // hundred rad/s^2 in the run); a seam that breaks the tangent differs by
    // the velocity itself (several rad/s).
    const float h = 1e-4f;
    for (const core::Channel& channel : clip.channels) {
      const core::Curve& curve = channel.curve;
      const float start = (curve.Evaluate(h) - curve.Evaluate(0.0f)) / h;
      const float end = (curve.Evaluate(clip.duration) - curve.Evaluate(clip.duration - h)) / h;
      EXPECT_NEAR(start, end, 0.1f) << motion << " " << channel.target;
    }
  }
}

TEST_P(EveryCharacter, NoFootGoesThroughTheGround) {
  const Character& c = character();
  for (const core::Clip& clip : c.clips) {
    const core::BakedClip baked = BakeOrDie(c, clip);
    const auto fk = FrameFk(c, baked);
    for (int f = 0; f < baked.frame_count(); ++f) {
      for (const char* side : {"l_", "r_"}) {
        EXPECT_GE(LowestSole(c.skeleton, fk[f], side, c.sole_below_toe), -0.02f)
            << clip.name << " frame " << f << " " << side;
      }
    }
  }
}

TEST_P(EveryCharacter, WalkAlwaysHasAFootPlanted) {
  const Character& c = character();
  const core::BakedClip baked = BakeOrDie(c, ClipNamed(c, "walk"));
  const auto fk = FrameFk(c, baked);
  for (int f = 0; f < baked.frame_count(); ++f) {
    const float lowest = std::min(LowestSole(c.skeleton, fk[f], "l_", c.sole_below_toe),
                                  LowestSole(c.skeleton, fk[f], "r_", c.sole_below_toe));
    EXPECT_LE(lowest, 0.03f) << "frame " << f;
    EXPECT_GE(lowest, -0.02f) << "frame " << f;
  }
}

TEST_P(EveryCharacter, PlantedFeetMoveWithTheGroundAndDoNotSlideSideways) {
  const Character& c = character();
  for (const char* motion : {"walk", "run"}) {
    const core::Clip& clip = ClipNamed(c, motion);
    const float speed = std::string(motion) == "walk" ? kWalkSpeed : kRunSpeed;
    const core::BakedClip baked = BakeOrDie(c, clip);
    const auto fk = FrameFk(c, baked);
    const float dt = 1.0f / baked.frame_rate();
    for (const char* side : {"l_", "r_"}) {
      const std::string ankle = std::string(side) + "ankle";
      float min_x = 1e9f, max_x = -1e9f;
      double speed_sum = 0.0;
      int planted = 0;
      for (int f = 0; f + 1 < baked.frame_count(); ++f) {
        // Planted: the whole sole within 1.5 cm of the ground on both frames.
        const bool down = LowestSole(c.skeleton, fk[f], side, c.sole_below_toe) < 0.015f &&
                          LowestSole(c.skeleton, fk[f + 1], side, c.sole_below_toe) < 0.015f &&
                          JointPosition(c.skeleton, fk[f], std::string(side) + "heel").y < 0.015f;
        if (!down) continue;
        ++planted;
        const glm::vec3 a = JointPosition(c.skeleton, fk[f], ankle);
        const glm::vec3 b = JointPosition(c.skeleton, fk[f + 1], ankle);
        min_x = std::min(min_x, a.x);
        max_x = std::max(max_x, a.x);
        speed_sum += -(b.z - a.z) / dt;
      }
      ASSERT_GE(planted, 3) << motion << " " << side;
      EXPECT_LT(max_x - min_x, 0.015f) << motion << " " << side;
      EXPECT_NEAR(speed_sum / planted, speed, 0.2 * speed) << motion << " " << side;
    }
  }
}

TEST_P(EveryCharacter, ArmsSwingAgainstTheLegs) {
  const Character& c = character();
  for (const char* motion : {"walk", "run"}) {
    const core::BakedClip baked = BakeOrDie(c, ClipNamed(c, motion));
    for (const char* side : {"l_", "r_"}) {
      const int arm = c.skeleton.FindDof(std::string(side) + "upper_arm.rx");
      const int thigh = c.skeleton.FindDof(std::string(side) + "thigh.rx");
      std::vector<double> a, t;
      for (int f = 0; f + 1 < baked.frame_count(); ++f) {
        a.push_back(baked.at(f, arm));
        t.push_back(baked.at(f, thigh));
      }
      EXPECT_LT(Correlation(a, t), -0.7) << motion << " " << side;
    }
  }
}

TEST_P(EveryCharacter, HipsBobTwicePerCycle) {
  const Character& c = character();
  for (const char* motion : {"walk", "run"}) {
    const core::BakedClip baked = BakeOrDie(c, ClipNamed(c, motion));
    const int ty = c.skeleton.FindDof("hips.ty");
    const int n = baked.frame_count() - 1;  // the last frame repeats the first
    int minima = 0;
    for (int f = 0; f < n; ++f) {
      const float prev = baked.at((f + n - 1) % n, ty), here = baked.at(f, ty);
      const float next = baked.at((f + 1) % n, ty);
      minima += here < prev && here <= next;
    }
    EXPECT_EQ(minima, 2) << motion;
  }
}

TEST_P(EveryCharacter, KickRaisesTheFootAboveTheKnee) {
  const Character& c = character();
  const core::BakedClip baked = BakeOrDie(c, ClipNamed(c, "kick"));
  const auto fk = FrameFk(c, baked);
  const float rest_knee =
      JointPosition(c.skeleton, c.skeleton.Forward(c.skeleton.DefaultPose()), "r_knee").y;
  int best = 0;
  for (int f = 0; f < baked.frame_count(); ++f) {
    if (JointPosition(c.skeleton, fk[f], "r_ankle").y >
        JointPosition(c.skeleton, fk[best], "r_ankle").y)
      best = f;
  }
  const float ankle = JointPosition(c.skeleton, fk[best], "r_ankle").y;
  EXPECT_GT(ankle, JointPosition(c.skeleton, fk[best], "r_knee").y);
  EXPECT_GT(ankle, rest_knee + 0.3f);
  // The kicking foot is in front of the body, and the support foot stays down.
  EXPECT_GT(JointPosition(c.skeleton, fk[best], "r_ankle").z, 0.5f);
  for (int f = 0; f < baked.frame_count(); ++f) {
    EXPECT_LT(LowestSole(c.skeleton, fk[f], "l_", c.sole_below_toe), 0.01f) << "frame " << f;
  }
}

TEST_P(EveryCharacter, JumpLeavesTheGroundWithBothFeet) {
  const Character& c = character();
  const core::BakedClip baked = BakeOrDie(c, ClipNamed(c, "jump"));
  const auto fk = FrameFk(c, baked);
  const int ty = c.skeleton.FindDof("hips.ty");
  int apex = 0;
  for (int f = 0; f < baked.frame_count(); ++f) {
    if (baked.at(f, ty) > baked.at(apex, ty)) apex = f;
  }
  EXPECT_GT(baked.at(apex, ty), 0.2f);
  EXPECT_GT(LowestSole(c.skeleton, fk[apex], "l_", c.sole_below_toe), 0.2f);
  EXPECT_GT(LowestSole(c.skeleton, fk[apex], "r_", c.sole_below_toe), 0.2f);
  // Starts and ends standing on the ground, crouches below rest first.
  for (int f : {0, baked.frame_count() - 1}) {
    EXPECT_LT(LowestSole(c.skeleton, fk[f], "l_", c.sole_below_toe), 0.01f);
    EXPECT_LT(LowestSole(c.skeleton, fk[f], "r_", c.sole_below_toe), 0.01f);
  }
  float lowest_root = 0.0f;
  for (int f = 0; f < apex; ++f) lowest_root = std::min(lowest_root, baked.at(f, ty));
  EXPECT_LT(lowest_root, -0.15f);
}

TEST_P(EveryCharacter, PunchExtendsTheFistForward) {
  const Character& c = character();
  const core::BakedClip baked = BakeOrDie(c, ClipNamed(c, "punch"));
  const auto fk = FrameFk(c, baked);
  const char* fist = c.skeleton.FindJoint("r_wrist") >= 0 ? "r_wrist" : "r_hand_tip";
  const float start = JointPosition(c.skeleton, fk[0], fist).z;
  float reach = start;
  int best = 0;
  for (int f = 0; f < baked.frame_count(); ++f) {
    const float z = JointPosition(c.skeleton, fk[f], fist).z;
    if (z > reach) {
      reach = z;
      best = f;
    }
  }
  EXPECT_GT(reach - start, 0.3f);
  // At full reach the fist is at shoulder height, give or take 15 cm.
  const float shoulder = JointPosition(c.skeleton, fk[best], "r_upper_arm").y;
  EXPECT_NEAR(JointPosition(c.skeleton, fk[best], fist).y, shoulder, 0.15f);
  // And it comes back: the last frame is the guard again.
  EXPECT_NEAR(JointPosition(c.skeleton, fk.back(), fist).z, start, 1e-4f);
}

INSTANTIATE_TEST_SUITE_P(Characters, EveryCharacter, ::testing::Values(kHumanoidName, kWalkerName));

}  // namespace
}  // namespace kinevo::assets
