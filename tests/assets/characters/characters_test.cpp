// The bundled characters: DOF counts, limits, rest-pose proportions by FK,
// sign conventions, sections.
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "assets/characters/humanoid.h"
#include "assets/characters/walker.h"
#include "assets/foot_probe.h"

namespace kinevo::assets {
namespace {

using testing::JointPosition;

std::vector<glm::mat4> RestFk(const core::Skeleton& s) {
  return s.Forward(s.DefaultPose());
}

float Limit(const core::Skeleton& s, const char* dof, bool max) {
  const int d = s.FindDof(dof);
  EXPECT_GE(d, 0) << dof;
  return d < 0 ? NAN : (max ? s.dof(d).max : s.dof(d).min);
}

TEST(Humanoid, HasFiftyDofsAndValidates) {
  const core::Skeleton s = MakeHumanoid();
  EXPECT_EQ(s.DofCount(), 50);
  EXPECT_EQ(s.DofCount(), kHumanoidDofCount);
  EXPECT_GE(s.DofCount(), 45);
  EXPECT_LE(s.DofCount(), 55);
  EXPECT_EQ(s.JointCount(), kHumanoidJointCount);
  const core::Status status = s.Validate();
  EXPECT_TRUE(status.ok()) << status.message();
}

TEST(Humanoid, JointsAreTheDocumentedList) {
  const core::Skeleton s = MakeHumanoid();
  const std::vector<std::string> expected = {
      "hips",        "spine",       "chest",   "neck",       "head",       "head_top",
      "l_shoulder",  "l_upper_arm", "l_elbow", "l_wrist",    "l_hand_tip", "r_shoulder",
      "r_upper_arm", "r_elbow",     "r_wrist", "r_hand_tip", "l_thigh",    "l_knee",
      "l_ankle",     "l_heel",      "l_toe",   "l_toe_tip",  "r_thigh",    "r_knee",
      "r_ankle",     "r_heel",      "r_toe",   "r_toe_tip"};
  ASSERT_EQ(s.JointCount(), static_cast<int>(expected.size()));
  for (int j = 0; j < s.JointCount(); ++j) EXPECT_EQ(s.joint(j).name, expected[j]);
}

TEST(Humanoid, RootHasThreeTranslationsAndThreeRotations) {
  const core::Skeleton s = MakeHumanoid();
  const core::Joint& hips = s.joint(0);
  EXPECT_EQ(hips.name, "hips");
  EXPECT_EQ(hips.parent, -1);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_GE(hips.translation_dof[axis], 0);
    EXPECT_GE(hips.rotation_dof[axis], 0);
  }
  // Per-joint DOF counts of the documented list.
  auto count = [&](const char* joint) {
    int n = 0;
    for (const core::Dof& d : s.Dofs()) n += s.joint(d.joint).name == joint;
    return n;
  };
  EXPECT_EQ(count("hips"), 6);
  EXPECT_EQ(count("spine"), 3);
  EXPECT_EQ(count("chest"), 3);
  EXPECT_EQ(count("neck"), 3);
  EXPECT_EQ(count("head"), 3);
  EXPECT_EQ(count("l_shoulder"), 2);
  EXPECT_EQ(count("l_upper_arm"), 3);
  EXPECT_EQ(count("l_elbow"), 2);
  EXPECT_EQ(count("l_wrist"), 2);
  EXPECT_EQ(count("l_thigh"), 3);
  EXPECT_EQ(count("l_knee"), 1);
  EXPECT_EQ(count("l_ankle"), 2);
  EXPECT_EQ(count("l_toe"), 1);
  EXPECT_EQ(count("head_top"), 0);
}

TEST(Humanoid, RestPoseIsOneSeventyFiveTallWithFeetOnTheGround) {
  const core::Skeleton s = MakeHumanoid();
  const std::vector<glm::mat4> g = RestFk(s);
  EXPECT_NEAR(JointPosition(s, g, "head_top").y, 1.75f, 1e-4f);
  EXPECT_NEAR(JointPosition(s, g, "hips").y, 0.98f, 1e-5f);
  for (const char* side : {"l_", "r_"}) {
    const std::string p = side;
    EXPECT_NEAR(JointPosition(s, g, p + "ankle").y, kHumanoidAnkleHeight, 1e-5f) << p;
    EXPECT_NEAR(JointPosition(s, g, p + "heel").y, 0.0f, 1e-5f) << p;
    EXPECT_NEAR(JointPosition(s, g, p + "toe_tip").y, 0.0f, 1e-5f) << p;
    EXPECT_NEAR(JointPosition(s, g, p + "toe").y, kHumanoidSoleBelowToe, 1e-5f) << p;
    // Knee at 0.51 m, hip joint at 0.95 m, wrist at 0.87 m, shoulder at 1.44 m.
    EXPECT_NEAR(JointPosition(s, g, p + "knee").y, 0.51f, 1e-5f) << p;
    EXPECT_NEAR(JointPosition(s, g, p + "thigh").y, 0.95f, 1e-5f) << p;
    EXPECT_NEAR(JointPosition(s, g, p + "wrist").y, 0.87f, 1e-5f) << p;
    EXPECT_NEAR(JointPosition(s, g, p + "upper_arm").y, 1.44f, 1e-5f) << p;
  }
  // Left is +X (facing +Z, Y up); the foot points forward.
  EXPECT_NEAR(JointPosition(s, g, "l_upper_arm").x, 0.18f, 1e-5f);
  EXPECT_NEAR(JointPosition(s, g, "r_upper_arm").x, -0.18f, 1e-5f);
  EXPECT_NEAR(JointPosition(s, g, "l_toe_tip").z, 0.20f, 1e-5f);
  EXPECT_NEAR(JointPosition(s, g, "l_heel").z, -0.05f, 1e-5f);
}

TEST(Humanoid, KneeAndElbowBendOneWayOnly) {
  const core::Skeleton s = MakeHumanoid();
  for (const char* side : {"l_", "r_"}) {
    const std::string p = side;
    EXPECT_EQ(Limit(s, (p + "knee.rx").c_str(), false), 0.0f);
    EXPECT_GT(Limit(s, (p + "knee.rx").c_str(), true), 2.0f);
    EXPECT_EQ(Limit(s, (p + "elbow.rx").c_str(), true), 0.0f);
    EXPECT_LT(Limit(s, (p + "elbow.rx").c_str(), false), -2.0f);
  }
}

TEST(Humanoid, PositiveKneeFlexionFoldsTheShinBackward) {
  const core::Skeleton s = MakeHumanoid();
  std::vector<float> q = s.DefaultPose();
  q[s.FindDof("l_knee.rx")] = 1.5707963f;
  const std::vector<glm::mat4> g = s.Forward(q);
  // Shin horizontal behind the knee: ankle at knee height, 0.43 m back.
  EXPECT_NEAR(JointPosition(s, g, "l_ankle").y, 0.51f, 1e-4f);
  EXPECT_NEAR(JointPosition(s, g, "l_ankle").z, -0.43f, 1e-4f);
}

TEST(Humanoid, NegativeThighAndElbowFlexionSwingForward) {
  const core::Skeleton s = MakeHumanoid();
  std::vector<float> q = s.DefaultPose();
  q[s.FindDof("r_thigh.rx")] = -1.5707963f;
  q[s.FindDof("l_elbow.rx")] = -1.5707963f;
  const std::vector<glm::mat4> g = s.Forward(q);
  EXPECT_NEAR(JointPosition(s, g, "r_knee").z, 0.44f, 1e-4f);
  EXPECT_NEAR(JointPosition(s, g, "r_knee").y, 0.95f, 1e-4f);
  EXPECT_NEAR(JointPosition(s, g, "l_wrist").z, 0.26f, 1e-4f);
  EXPECT_NEAR(JointPosition(s, g, "l_wrist").y, 1.13f, 1e-4f);
}

TEST(Humanoid, SideLimitsAreMirrored) {
  const core::Skeleton s = MakeHumanoid();
  for (const char* dof : {"upper_arm.rz", "thigh.rz", "ankle.rz", "wrist.rz", "shoulder.ry"}) {
    const std::string l = std::string("l_") + dof, r = std::string("r_") + dof;
    EXPECT_EQ(Limit(s, l.c_str(), false), -Limit(s, r.c_str(), true)) << dof;
    EXPECT_EQ(Limit(s, l.c_str(), true), -Limit(s, r.c_str(), false)) << dof;
  }
  for (const char* dof :
       {"upper_arm.rx", "elbow.rx", "thigh.rx", "knee.rx", "ankle.rx", "toe.rx"}) {
    const std::string l = std::string("l_") + dof, r = std::string("r_") + dof;
    EXPECT_EQ(Limit(s, l.c_str(), false), Limit(s, r.c_str(), false)) << dof;
    EXPECT_EQ(Limit(s, l.c_str(), true), Limit(s, r.c_str(), true)) << dof;
  }
}

TEST(Humanoid, SectionsPartitionEveryDof) {
  const core::Skeleton s = MakeHumanoid();
  const std::vector<Section> sections = HumanoidSections();
  ASSERT_EQ(sections.size(), 5u);
  EXPECT_EQ(sections[0].name, "left_leg");
  EXPECT_EQ(sections[1].name, "right_leg");
  EXPECT_EQ(sections[2].name, "left_arm");
  EXPECT_EQ(sections[3].name, "right_arm");
  EXPECT_EQ(sections[4].name, "spine_head");
  std::multiset<int> all;
  const std::vector<size_t> sizes = {7, 7, 9, 9, 18};
  for (size_t i = 0; i < sections.size(); ++i) {
    for (const std::string& joint : sections[i].joints) EXPECT_GE(s.FindJoint(joint), 0) << joint;
    const std::vector<int> dofs = SectionDofs(s, sections[i]);
    EXPECT_EQ(dofs.size(), sizes[i]) << sections[i].name;
    all.insert(dofs.begin(), dofs.end());
  }
  EXPECT_EQ(all.size(), 50u);
  EXPECT_EQ(std::set<int>(all.begin(), all.end()).size(), 50u);
}

TEST(Walker, HasExactlyTenDofs) {
  const core::Skeleton s = MakeWalker();
  EXPECT_EQ(s.DofCount(), 10);
  EXPECT_EQ(s.DofCount(), kWalkerDofCount);
  const core::Status status = s.Validate();
  EXPECT_TRUE(status.ok()) << status.message();
  std::set<std::string> names;
  for (const core::Dof& d : s.Dofs()) names.insert(d.name);
  const std::set<std::string> expected = {
      "hips.ty",   "hips.tz",    "l_upper_arm.rx", "r_upper_arm.rx", "l_thigh.rx",
      "l_knee.rx", "l_ankle.rx", "r_thigh.rx",     "r_knee.rx",      "r_ankle.rx"};
  EXPECT_EQ(names, expected);
}

TEST(Walker, RestPoseStandsOnTheGround) {
  const core::Skeleton s = MakeWalker();
  const std::vector<glm::mat4> g = RestFk(s);
  EXPECT_NEAR(JointPosition(s, g, "head_top").y, kWalkerHeight, 1e-4f);
  for (const char* side : {"l_", "r_"}) {
    const std::string p = side;
    EXPECT_NEAR(JointPosition(s, g, p + "ankle").y, kWalkerAnkleHeight, 1e-5f);
    EXPECT_NEAR(JointPosition(s, g, p + "heel").y, 0.0f, 1e-5f);
    EXPECT_NEAR(JointPosition(s, g, p + "toe_tip").y, 0.0f, 1e-5f);
  }
  EXPECT_EQ(Limit(s, "l_knee.rx", false), 0.0f);
}

TEST(Walker, SectionsPartitionEveryDof) {
  const core::Skeleton s = MakeWalker();
  std::set<int> all;
  size_t total = 0;
  for (const Section& section : WalkerSections()) {
    const std::vector<int> dofs = SectionDofs(s, section);
    EXPECT_FALSE(dofs.empty()) << section.name;
    total += dofs.size();
    all.insert(dofs.begin(), dofs.end());
  }
  EXPECT_EQ(total, 10u);
  EXPECT_EQ(all.size(), 10u);
}

}  // namespace
}  // namespace kinevo::assets
