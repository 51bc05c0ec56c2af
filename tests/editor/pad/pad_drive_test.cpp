#include "ui/pad/pad_drive.h"

#include <gtest/gtest.h>

#include <cmath>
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

}  // namespace
}  // namespace kinevo::ui
