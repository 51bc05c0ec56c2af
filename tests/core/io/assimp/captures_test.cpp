// The real captures of tests/data/captures (other origins than CMU's) map
// onto the humanoid automatically, joint by joint.
#include <gtest/gtest.h>

#include "core/io/motion_file.h"
#include "core/io/retarget/rig_map.h"
#include "support/test_humanoid.h"

namespace kinevo::core {
namespace {

const std::string kCaptures = std::string(KINEVO_TEST_DATA_DIR) + "/captures/";

JointMap MapOf(const std::string& file) {
  auto imported = ImportMotionFile(kCaptures + file);
  EXPECT_TRUE(imported.ok()) << imported.message();
  if (!imported.ok()) return {};
  auto map = AutoMap(imported->characters[0].skeleton, testing::Humanoid());
  EXPECT_TRUE(map.ok()) << map.message();
  return map.ok() ? map->ToJointMap() : JointMap{};
}

// DirectX, a hand-keyed jump (assimp-testmodels X/BCN_Epileptic.X): the
// pelvis splits into a legs part and a spine part under a root pelvis, the
// thighs are called hips, and a ponytail and mouth corners leave the neck.
TEST(Captures, DirectXRigMapsJointByJoint) {
  const JointMap map = MapOf("BCN_Epileptic.X");
  const JointMap expected = {{"hips", "B_Root_Pelvis_L"},
                             {"spine", "B_Root_Pelvis_T"},
                             {"chest", "B_Spine4"},
                             {"neck", "B_Root_Neck_T"},
                             {"head", "B_Neck"},
                             {"l_shoulder", "B_Clavicle_Left"},
                             {"l_upper_arm", "B_UpperArm_Left"},
                             {"l_elbow", "B_ForeArm_Left"},
                             {"l_wrist", "B_Hand_Left"},
                             {"r_shoulder", "B_Clavicle_Right"},
                             {"r_upper_arm", "B_UpperArm_Right"},
                             {"r_elbow", "B_ForeArm_Right"},
                             {"r_wrist", "B_Hand_Right"},
                             {"l_thigh", "B_Hip_Left"},
                             {"l_knee", "B_Knee_Left"},
                             {"l_ankle", "B_Ankle_Left"},
                             {"l_toe", "B_Toe_Left"},
                             {"r_thigh", "B_Hip_Right"},
                             {"r_knee", "B_Knee_Right"},
                             {"r_ankle", "B_Ankle_Right"},
                             {"r_toe", "B_Toe_Right"}};
  EXPECT_EQ(map, expected);
}

// BVH from another studio than CMU (assimp-testmodels BVH/Boxing_Toes.bvh):
// "Ab" / "Chest" spine, "LeftShoulder" as the upper arm.
TEST(Captures, BoxingRigMapsJointByJoint) {
  const JointMap map = MapOf("Boxing_Toes.bvh");
  EXPECT_EQ(map.at("hips"), "Hips");
  EXPECT_EQ(map.at("spine"), "Ab");
  EXPECT_EQ(map.at("chest"), "Chest");
  EXPECT_EQ(map.at("l_upper_arm"), "LeftShoulder");
  EXPECT_EQ(map.at("r_elbow"), "RightElbow");
  EXPECT_EQ(map.at("l_wrist"), "LeftWrist");
  EXPECT_EQ(map.at("l_toe"), "LeftToes");
  EXPECT_EQ(map.at("l_thigh"), "LeftHip");
  EXPECT_EQ(map.at("r_knee"), "RightKnee");
  EXPECT_EQ(map.at("l_ankle"), "LeftAnkle");
  EXPECT_EQ(map.size(), 21u);
}

}  // namespace
}  // namespace kinevo::core
