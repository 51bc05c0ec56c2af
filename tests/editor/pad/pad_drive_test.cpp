#include "ui/pad/pad_drive.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/project/project_io.h"
#include "ui/editor_state.h"
#include "ui/mogen/mogen_workspace.h"
#include "ui/pad/live_drive.h"

namespace kinevo::ui {
namespace {

const std::string kDemo = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";
constexpr float kDt = 1.0f / 60.0f;

class PadDriveTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto p = core::LoadProject(kDemo);
    ASSERT_TRUE(p.ok()) << p.message();
    state_.SetProject(std::move(p).value(), "demo.kinevo");
    ASSERT_TRUE(state_.SelectClipByName("walk"));
    state_.EvaluatePoses();
  }
  const core::Skeleton& skeleton(int c = 0) const {
    return state_.project.scene.characters[static_cast<size_t>(c)].skeleton;
  }
  int Dof(const std::string& name) const { return skeleton().FindDof(name); }
  // The project saved and opened again in `reopened`, its MoGen mode synced.
  void Reopen(EditorState& reopened) const {
    auto copy = core::ProjectFromJson(core::ProjectToJson(state_.project), "copy.kinevo");
    ASSERT_TRUE(copy.ok()) << copy.message();
    reopened.SetProject(std::move(copy).value(), "copy.kinevo");
    reopened.mogen().Sync(reopened);
  }
  glm::vec3 JointPosition(const std::string& joint) const {
    const std::vector<glm::mat4> m = skeleton().Forward(state_.poses[0]);
    return glm::vec3(m[static_cast<size_t>(skeleton().FindJoint(joint))][3]);
  }
  static int TargetIndex(PadTarget t) {
    const auto targets = PadTargets();
    for (size_t k = 0; k < targets.size(); ++k) {
      if (targets[k] == t) return static_cast<int>(k);
    }
    return -1;
  }
  // One editor frame with the pen at p (down or not) and the pad open.
  void Frame(glm::vec2 p, bool down) {
    state_.EvaluatePoses();
    state_.pad_open = true;
    PenSample pen;
    pen.over = true;
    pen.down = down;
    pen.pos = p;
    state_.pad().Tick(kDt, pen);
    UpdateLiveDrive(state_, kDt);
  }

  EditorState state_;
};

TEST_F(PadDriveTest, RightHandFollowsThePenOntoThePlaneInFrontOfTheChest) {
  ASSERT_TRUE(SetPadDrive(state_, TargetIndex(PadTarget::kRightHand), 0));
  const glm::vec3 chest0 = JointPosition("chest");
  // A reachable point: a little right of the centre (the character's left
  // side is the canvas's right, so the right hand reaches across less),
  // at shoulder height.
  const glm::vec2 p(0.35f, 0.25f);
  for (int k = 0; k < 3; ++k) Frame(p, true);
  state_.EvaluatePoses();
  const glm::vec3 target = state_.pad_drive.last_target();
  // The plane, in arm reaches L: 0.5 L ahead of the chest (+z for the
  // demo's humanoid), 2 L wide, its top 0.6 L above the chest. The facing
  // comes from the feet, which in the walk's first frame point a few
  // degrees off +z: 3 cm.
  const float l = state_.pad_drive.reach();
  EXPECT_NEAR(l, 0.5f, 0.15f);  // a human arm
  EXPECT_NEAR(target.x, chest0.x + (p.x - 0.5f) * PadDrive::kPlaneWidth * l, 0.03f);
  EXPECT_NEAR(target.y, chest0.y + (PadDrive::kPlaneTop - p.y * PadDrive::kPlaneHeight) * l, 0.02f);
  EXPECT_NEAR(target.z, chest0.z + PadDrive::kPlaneAhead * l, 0.03f);
  // The hand (the rig's r_hand role: the demo's r_wrist) is on the target.
  EXPECT_LT(glm::length(JointPosition("r_wrist") - target), 0.01f);
  EXPECT_LT(state_.pad_drive.last_error(), 0.01f);
  // Only the right arm's rotations are driven, and the pose shows them as driven.
  ASSERT_FALSE(state_.live_drive.empty());
  for (const auto& [key, value] : state_.live_drive) {
    EXPECT_EQ(key.first, 0);
    const std::string& name = skeleton().dof(key.second).name;
    EXPECT_TRUE(name.rfind("r_upper_arm.", 0) == 0 || name.rfind("r_elbow.", 0) == 0 ||
                name.rfind("r_shoulder.", 0) == 0)
        << name;
    EXPECT_EQ(state_.pose_stages[0][static_cast<size_t>(key.second)], PoseStage::kDriven) << name;
    EXPECT_FLOAT_EQ(state_.poses[0][static_cast<size_t>(key.second)], value) << name;
  }
}

TEST_F(PadDriveTest, HandHoldsWhenThePenLiftsAndLetsGoWhenTheTargetIsNone) {
  ASSERT_TRUE(SetPadDrive(state_, TargetIndex(PadTarget::kRightHand), 0));
  // Nothing driven before the pen touched: the clip shows through.
  Frame({0.4f, 0.3f}, false);
  EXPECT_TRUE(state_.live_drive.empty());
  Frame({0.4f, 0.3f}, true);
  Frame({0.4f, 0.3f}, true);
  const auto held = state_.live_drive;
  ASSERT_FALSE(held.empty());
  Frame({0.9f, 0.9f}, false);  // pen up, hovering elsewhere: the hand stays
  EXPECT_EQ(state_.live_drive, held);
  ASSERT_TRUE(SetPadDrive(state_, TargetIndex(PadTarget::kNone), 0));
  Frame({0.4f, 0.3f}, true);
  EXPECT_TRUE(state_.live_drive.empty());
}

TEST_F(PadDriveTest, HipsFollowTheGroundSquareAndTurnTowardTravel) {
  ASSERT_TRUE(SetPadDrive(state_, TargetIndex(PadTarget::kHips), 0));
  const int tx = Dof("hips.tx"), tz = Dof("hips.tz"), ry = Dof("hips.ry");
  ASSERT_GE(tx, 0);
  ASSERT_GE(tz, 0);
  ASSERT_GE(ry, 0);
  // A stroke along +x across the canvas at 0.6 canvas/s = 3.6 m/s for 1 s.
  for (int k = 0; k <= 60; ++k) Frame({0.2f + 0.01f * static_cast<float>(k), 0.5f}, true);
  state_.EvaluatePoses();
  EXPECT_NEAR(state_.poses[0][static_cast<size_t>(tx)], (0.8f - 0.5f) * PadDrive::kGroundSize,
              1e-4f);
  EXPECT_NEAR(state_.poses[0][static_cast<size_t>(tz)], 0.0f, 1e-4f);
  // Travelling +x: the heading atan2(1, 0) = 90°, reached within the second
  // (the turn is at most 360°/s).
  EXPECT_NEAR(state_.poses[0][static_cast<size_t>(ry)], 1.5707963f, 1e-3f);
  // Standing still keeps the heading and the place.
  for (int k = 0; k < 10; ++k) Frame({0.8f, 0.5f}, true);
  state_.EvaluatePoses();
  EXPECT_NEAR(state_.poses[0][static_cast<size_t>(ry)], 1.5707963f, 1e-3f);
  // Then toward the camera (+z): the heading turns to 0 at the turn rate.
  Frame({0.8f, 0.51f}, true);
  state_.EvaluatePoses();
  EXPECT_NEAR(state_.poses[0][static_cast<size_t>(ry)], 1.5707963f - PadDrive::kTurnRate * kDt,
              1e-3f);
}

TEST_F(PadDriveTest, GamepadStickMovesTheDrivePointAtItsSpeed) {
  ASSERT_TRUE(SetPadDrive(state_, TargetIndex(PadTarget::kHips), 0));
  state_.drive_source = EditorState::DriveSource::kGamepad;
  const glm::vec2 start = state_.drive_point;
  state_.gamepad.connected = true;
  state_.gamepad.left = {1.0f, 0.0f};
  for (int k = 0; k < 60; ++k) Frame({0.0f, 0.0f}, false);  // the pen plays no part
  EXPECT_NEAR(state_.drive_point.x, start.x + kStickSpeed, 1e-4f);
  EXPECT_NEAR(state_.drive_point.y, start.y, 1e-6f);
  // Inside the dead zone the point stays.
  state_.gamepad.left = {0.1f, -0.1f};
  const glm::vec2 held = state_.drive_point;
  for (int k = 0; k < 10; ++k) Frame({0.0f, 0.0f}, false);
  EXPECT_EQ(state_.drive_point, held);
}

TEST_F(PadDriveTest, RefusesARigWithoutTheNamedPart) {
  // The walker has no forearm: no hand to drive.
  const auto& chars = state_.project.scene.characters;
  int walker = -1;
  for (size_t c = 0; c < chars.size(); ++c) {
    if (chars[c].name == "walker") walker = static_cast<int>(c);
  }
  ASSERT_GE(walker, 0);
  PadDrive drive;
  core::Status s =
      drive.SetTarget(PadTarget::kRightHand, walker, chars[static_cast<size_t>(walker)].skeleton);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("right hand"), std::string::npos) << s.message();
  EXPECT_EQ(drive.target(), PadTarget::kNone);
  EXPECT_FALSE(SetPadDrive(state_, TargetIndex(PadTarget::kRightHand), walker));
  EXPECT_NE(state_.log.back().text.find("walker"), std::string::npos);
}

TEST_F(PadDriveTest, SupervisedMogenTakesOverADofThePadDrives) {
  MogenWorkspace& ws = state_.mogen();
  ws.Sync(state_);
  ASSERT_TRUE(ws.TrainOnClip(state_, state_.current_clip, 2));
  ASSERT_TRUE(ws.ApplyPreset(state_, "hips"));
  const int arm = Dof("r_upper_arm.rx");
  ASSERT_GE(arm, 0);
  ASSERT_EQ(ws.driven()[static_cast<size_t>(arm)], 0);
  ASSERT_TRUE(SetPadDrive(state_, TargetIndex(PadTarget::kRightHand), 0));
  Frame({0.35f, 0.25f}, true);
  ASSERT_TRUE(ws.Start(state_, MogenMode::kSupervise));
  state_.EvaluatePoses();
  ws.Update(state_, kDt);
  // The pad's pen on a completed DOF: the user takes it over, one undo step.
  EXPECT_EQ(ws.driven()[static_cast<size_t>(arm)], 1);
  ws.Stop(state_);
}

// The pen as two DIM channels (issue 12): trained with the pad driving the
// right hand over a repeated circle, the memory holds "pad x" / "pad y";
// supervised with only the pen driven, MoGen completes the arm from what it
// learned with the pen (relation, not IK), and the completed arm stays near
// the IK's arm for the same pen points.
TEST_F(PadDriveTest, PenOnlySuperviseCompletesTheArmFromTheLearnedPen) {
  MogenWorkspace& ws = state_.mogen();
  ws.Sync(state_);
  ASSERT_TRUE(SetPadDrive(state_, TargetIndex(PadTarget::kRightHand), 0));
  // Pen only needs the pen channels: refused before any training with them.
  EXPECT_FALSE(ws.SetPenOnly(state_, true));
  EXPECT_NE(ws.error().find("no pen channels"), std::string::npos) << ws.error();
  // A circle every 2 s (60 steps), the body held at the walk's first frame.
  auto circle = [](int frame) {
    const float a = 6.2831853f * static_cast<float>(frame) / 120.0f;
    return glm::vec2(0.5f + 0.25f * std::cos(a), 0.45f + 0.25f * std::sin(a));
  };
  auto frame = [&](int k) {
    Frame(circle(k), true);
    state_.EvaluatePoses();
    ws.Update(state_, kDt);
  };
  ASSERT_TRUE(ws.Start(state_, MogenMode::kTrain));
  state_.playing = false;
  // The IK drive's pose for each pen point of the circle (its last lap).
  std::vector<std::vector<float>> ik_pose(120);
  int k = 0;
  for (; k < 120 * 6; ++k) {
    frame(k);
    ik_pose[static_cast<size_t>(k % 120)] = state_.poses[0];
  }
  ws.Stop(state_);
  ASSERT_TRUE(ws.has_memory());
  const int dofs = skeleton().DofCount();
  ASSERT_EQ(ws.env_channels(), 2);
  ASSERT_EQ(ws.channel_count(), dofs + 2);
  EXPECT_EQ(ws.ChannelName(dofs), "pad x");
  EXPECT_EQ(ws.ChannelName(dofs + 1), "pad y");
  // Saved with the memory in the project's document.
  const std::string& doc = state_.project.extensions.at(MogenWorkspace::kExtension);
  EXPECT_NE(doc.find("\"pad x\""), std::string::npos);
  EXPECT_NE(doc.find("\"pad y\""), std::string::npos);

  // Pen only: the pad's DOFs go to MoGen (one undo step), the rest as set.
  const std::vector<int> arm = state_.pad_drive.dofs();
  ASSERT_FALSE(arm.empty());
  const std::vector<uint8_t> before = ws.driven();
  ASSERT_TRUE(ws.SetPenOnly(state_, true)) << ws.error();
  for (int d : arm) EXPECT_EQ(ws.driven()[static_cast<size_t>(d)], 0) << d;
  ASSERT_TRUE(ws.Start(state_, MogenMode::kSupervise)) << ws.error();
  double sum_deg = 0.0, max_deg = 0.0, sum_hand = 0.0, max_hand = 0.0;
  int samples = 0;
  const int hand = skeleton().FindJoint("r_wrist"), elbow = skeleton().FindJoint("r_elbow");
  ASSERT_GE(hand, 0);
  ASSERT_GE(elbow, 0);
  for (int end = k + 120 * 2; k < end; ++k) {
    frame(k);
    // Over the last lap, against the IK drive's arm for the same pen point.
    // Completed DOFs are shown interpolated between the last two committed
    // steps (Show), so they trail the user's input by one step, ΔT = two
    // 60 Hz frames: the pen point of two frames ago is the one to compare.
    if (k < end - 120) continue;
    const std::vector<float>& shown = state_.poses[0];
    const std::vector<float>& ik = ik_pose[static_cast<size_t>((k + 120 - 2) % 120)];
    for (int d : arm) {
      // An angle and the same angle a turn away are one pose.
      const double diff = std::remainder(
          static_cast<double>(shown[static_cast<size_t>(d)] - ik[static_cast<size_t>(d)]),
          6.283185307179586);
      sum_deg += std::abs(diff) * 57.29578;
      max_deg = std::max(max_deg, std::abs(diff) * 57.29578);
    }
    // The arm's pose is where its elbow and hand are: a forearm twist the
    // IK left different on another lap moves neither.
    const std::vector<glm::mat4> fa = skeleton().Forward(shown), fb = skeleton().Forward(ik);
    double e = 0.0;
    for (int j : {elbow, hand}) {
      e = std::max(e, static_cast<double>(glm::length(glm::vec3(fa[static_cast<size_t>(j)][3]) -
                                                      glm::vec3(fb[static_cast<size_t>(j)][3]))));
    }
    sum_hand += e;
    max_hand = std::max(max_hand, e);
    ++samples;
  }
  ws.Stop(state_);
  ASSERT_GT(samples, 0);
  const double mean_deg = sum_deg / (samples * static_cast<double>(arm.size()));
  const double mean_hand = sum_hand / samples;
  std::printf(
      "pen only over the last circle: arm DOFs %.2f deg mean, %.2f deg max; elbow / hand "
      "%.1f mm mean, %.1f mm max from the IK's\n",
      mean_deg, max_deg, mean_hand * 1000.0, max_hand * 1000.0);
  // The circle is about 28 cm across (half the canvas, an arm's reach L of
  // 0.55 m): the elbow and hand within 5 mm on average, 3 cm at worst
  // (measured 0.5 mm, 15 mm), go round with the pen as the IK put them. The
  // DOFs themselves may differ by angles that move neither (an Euler triple
  // equal to another, a twist about the bone; measured 11 degrees mean, on
  // a few samples), so the joints' places are what is compared.
  EXPECT_LT(mean_hand, 0.005);
  EXPECT_LT(max_hand, 0.03);

  // Reopened: the memory keeps the pen channels and the pen-only choice.
  EditorState reopened;
  ASSERT_NO_FATAL_FAILURE(Reopen(reopened));
  EXPECT_EQ(reopened.mogen().error(), "");
  EXPECT_EQ(reopened.mogen().env_channels(), 2);
  EXPECT_TRUE(reopened.mogen().pen_only());
  // Undo gives the arm back to the pad's IK: the driven set as it was.
  ASSERT_EQ(state_.undo.UndoLabel(), "MoGen: the pen only");
  state_.Undo();
  ws.Sync(state_);
  EXPECT_FALSE(ws.pen_only());
  EXPECT_EQ(ws.driven(), before);
}

// A memory trained without the pad (every memory from before the pen
// channels) keeps its DOF-only channels and still loads; the pen cannot
// then drive alone.
TEST_F(PadDriveTest, MemoryWithoutPenChannelsLoadsAndRefusesPenOnly) {
  MogenWorkspace& ws = state_.mogen();
  ws.Sync(state_);
  ASSERT_TRUE(ws.TrainOnClip(state_, state_.current_clip, 1));
  EXPECT_EQ(ws.env_channels(), 0);
  EXPECT_EQ(ws.channel_count(), skeleton().DofCount());
  EditorState reopened;
  ASSERT_NO_FATAL_FAILURE(Reopen(reopened));
  EXPECT_EQ(reopened.mogen().error(), "");
  EXPECT_TRUE(reopened.mogen().has_memory());
  EXPECT_EQ(reopened.mogen().env_channels(), 0);
  ASSERT_TRUE(SetPadDrive(state_, TargetIndex(PadTarget::kRightHand), 0));
  EXPECT_FALSE(ws.SetPenOnly(state_, true));
  EXPECT_FALSE(ws.pen_only());
  // A damaged "pen" is refused with its place named.
  std::string doc = state_.project.extensions.at(MogenWorkspace::kExtension);
  doc.insert(1, "\"pen\":\"elbow\",");
  state_.project.extensions[MogenWorkspace::kExtension] = doc;
  ++state_.project_serial;
  ws.Sync(state_);
  EXPECT_NE(ws.error().find("/extensions/mogen/pen"), std::string::npos) << ws.error();
}

}  // namespace
}  // namespace kinevo::ui
