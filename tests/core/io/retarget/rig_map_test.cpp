// Automatic joint mapping: refusals first, then every convention's
// hierarchy-only rig (tests/data/rigs) mapped joint by joint onto the test
// humanoid, then round trips of a CMU capture renamed into each convention,
// and Z-up / unit variants of it, retargeted to the same motion.
#include "core/io/retarget/rig_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "core/io/bvh/bvh_import.h"
#include "core/math/euler.h"
#include "core/skeleton/skeleton_builder.h"
#include "support/test_humanoid.h"

namespace kinevo::core {
namespace {

using testing::Humanoid;

const std::string kData = KINEVO_TEST_DATA_DIR;

Skeleton RigFromFile(const std::string& file) {
  Expected<ImportResult> r = ImportBvh(kData + "/rigs/" + file);
  EXPECT_TRUE(r.ok()) << r.message();
  return r.ok() ? r->characters[0].skeleton : Skeleton();
}

// The 13 parts of each side and the trunk: target joint -> source joint.
JointMap Expect(std::vector<std::string> names) {
  static const char* const kTargets[] = {
      "hips",        "spine",   "chest",   "neck",    "head",    "l_shoulder", "l_upper_arm",
      "l_elbow",     "l_wrist", "l_thigh", "l_knee",  "l_ankle", "l_toe",      "r_shoulder",
      "r_upper_arm", "r_elbow", "r_wrist", "r_thigh", "r_knee",  "r_ankle",    "r_toe"};
  JointMap map;
  for (size_t i = 0; i < names.size(); ++i) {
    if (!names[i].empty()) map[kTargets[i]] = names[i];
  }
  return map;
}

// Names with {S} for the side: each entry is expanded for L then R.
std::vector<std::string> Sides(std::vector<std::string> trunk, std::vector<std::string> limb,
                               const std::string& left, const std::string& right) {
  std::vector<std::string> out = std::move(trunk);
  for (const std::string& side : {left, right}) {
    for (std::string n : limb) {
      const size_t at = n.find("{S}");
      if (at != std::string::npos) n.replace(at, 3, side);
      out.push_back(n);
    }
  }
  return out;
}

void ExpectMap(const std::string& file, const JointMap& expected) {
  const Skeleton src = RigFromFile(file);
  Expected<AutoJointMap> map = AutoMap(src, Humanoid());
  ASSERT_TRUE(map.ok()) << file << ": " << map.message();
  const JointMap got = map->ToJointMap();
  for (const auto& [t, s] : expected) {
    auto it = got.find(t);
    EXPECT_TRUE(it != got.end() && it->second == s)
        << file << ": " << t << " <- " << (it == got.end() ? "(unmapped)" : it->second)
        << ", expected " << s;
  }
  for (const auto& [t, s] : got) {
    EXPECT_TRUE(expected.count(t)) << file << ": unexpected " << t << " <- " << s;
  }
  EXPECT_GT(map->confidence, 0.5f) << file;
}

// --------------------------------------------------------------- refusals

SkeletonBuilder Chain(const std::vector<std::pair<std::string, glm::vec3>>& joints,
                      const std::vector<int>& parents) {
  SkeletonBuilder b;
  const std::vector<DofSpec> rot = {{DofKind::kRotateX}, {DofKind::kRotateY}, {DofKind::kRotateZ}};
  for (size_t i = 0; i < joints.size(); ++i) {
    b.AddJoint(joints[i].first, parents[i], joints[i].second, glm::quat(1, 0, 0, 0),
               RotationOrder::kXYZ, rot);
  }
  return b;
}

TEST(RigMap, RefusesARigWithoutLegsSayingWhatItFound) {
  // A snake: one chain.
  SkeletonBuilder b = Chain({{"Hips", {0, 1, 0}},
                             {"Spine", {0, 0.2f, 0}},
                             {"Neck", {0, 0.2f, 0}},
                             {"Head", {0, 0.2f, 0}}},
                            {-1, 0, 1, 2});
  Expected<AutoJointMap> r = AutoMap(b.Build().value(), Humanoid());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("the source skeleton: no recognisable legs"), std::string::npos)
      << r.message();
  EXPECT_NE(r.message().find("--map MAP.json"), std::string::npos) << r.message();
}

TEST(RigMap, RefusesThreeLegChains) {
  SkeletonBuilder b = Chain({{"Hips", {0, 1, 0}},
                             {"Spine", {0, 0.5f, 0}},
                             {"A", {0.1f, -0.5f, 0}},
                             {"A2", {0, -0.5f, 0}},
                             {"B", {-0.1f, -0.5f, 0}},
                             {"B2", {0, -0.5f, 0}},
                             {"C", {0, -0.5f, 0.1f}},
                             {"C2", {0, -0.5f, 0}}},
                            {-1, 0, 0, 2, 0, 4, 0, 6});
  Expected<RigRoles> r = FindRigRoles(b.Build().value());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message().rfind("no recognisable legs: expected two leg chains leaving 'Hips', "
                              "found 3 ('A > A2', 'B > B2', 'C > C2')",
                              0),
            0u)
      << r.message();
}

TEST(RigMap, RefusesTwoHips) {
  SkeletonBuilder b =
      Chain({{"Root", {0, 0, 0}}, {"Hips", {0, 1, 0}}, {"Hips_2", {1, 1, 0}}}, {-1, 0, 0});
  Expected<RigRoles> r = FindRigRoles(b.Build().value());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message().rfind("two hips: 'Hips' and 'Hips_2', neither above the other", 0), 0u)
      << r.message();
}

TEST(RigMap, AnEmptyMapIsRefusedWithHowToGiveOne) {
  const Skeleton h = Humanoid();
  Clip c;
  c.name = "x";
  c.character = "h";
  Expected<Clip> r = RetargetClip(c, h, h, "h", {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("the joint map maps no joint; give one by hand"), std::string::npos)
      << r.message();
}

// ---------------------------------------------------------- name tokens

TEST(RigMap, JsonRoundTripsThroughParseJointMap) {
  const JointMap map = {{"hips", "mixamorig:Hips"}, {"l_knee", "Bip01 L Calf"}};
  Expected<JointMap> back = ParseJointMap(JointMapToJson(map), "map.json");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(*back, map);
}

// ------------------------------------------------------------ conventions

TEST(RigMap, CmuCgspeed) {
  Expected<ImportResult> r = ImportBvh(kData + "/bvh/cmu/cmu_02_01_walk.bvh");
  ASSERT_TRUE(r.ok());
  Expected<AutoJointMap> map = AutoMap(r->characters[0].skeleton, Humanoid());
  ASSERT_TRUE(map.ok()) << map.message();
  EXPECT_EQ(map->ToJointMap(), Expect(Sides({"Hips", "LowerBack", "Spine1", "Neck", "Head"},
                                            {"{S}Shoulder", "{S}Arm", "{S}ForeArm", "{S}Hand",
                                             "{S}UpLeg", "{S}Leg", "{S}Foot", "{S}ToeBase"},
                                            "Left", "Right")));
  EXPECT_FLOAT_EQ(map->confidence, 1.0f);
  EXPECT_TRUE(map->unmapped_target.empty());
  // The hip joints and the second neck joint drive nothing; the fingers are skipped.
  EXPECT_EQ(map->unmapped_source,
            (std::vector<std::string>{"LHipJoint", "RHipJoint", "Spine", "Neck1"}));
  EXPECT_NE(std::find(map->skipped_source.begin(), map->skipped_source.end(), "LeftHandIndex1"),
            map->skipped_source.end());
}

TEST(RigMap, CmuMaxRelease) {
  Expected<ImportResult> r = ImportBvh(kData + "/bvh/cmu/cmu-max_131_01_start_walk_stop.bvh");
  ASSERT_TRUE(r.ok());
  Expected<AutoJointMap> map = AutoMap(r->characters[0].skeleton, Humanoid());
  ASSERT_TRUE(map.ok()) << map.message();
  EXPECT_EQ(map->ToJointMap(), Expect(Sides({"Hips", "lowerback", "Chest2", "lowerneck", "Head"},
                                            {"{S}Collar", "{S}Shoulder", "{S}Elbow", "{S}Wrist",
                                             "{S}Hip", "{S}Knee", "{S}Ankle", "{S}Toe"},
                                            "Left", "Right")));
}

TEST(RigMap, Mixamo) {
  ExpectMap("mixamo.bvh",
            Expect(Sides({"mixamorig:Hips", "mixamorig:Spine", "mixamorig:Spine2", "mixamorig:Neck",
                          "mixamorig:Head"},
                         {"mixamorig:{S}Shoulder", "mixamorig:{S}Arm", "mixamorig:{S}ForeArm",
                          "mixamorig:{S}Hand", "mixamorig:{S}UpLeg", "mixamorig:{S}Leg",
                          "mixamorig:{S}Foot", "mixamorig:{S}ToeBase"},
                         "Left", "Right")));
}

TEST(RigMap, UnrealMannequinUe4) {
  ExpectMap("unreal_ue4.bvh",
            Expect(Sides({"pelvis", "spine_01", "spine_03", "neck_01", "head"},
                         {"clavicle_{S}", "upperarm_{S}", "lowerarm_{S}", "hand_{S}", "thigh_{S}",
                          "calf_{S}", "foot_{S}", "ball_{S}"},
                         "l", "r")));
}

TEST(RigMap, UnrealMannequinUe5) {
  ExpectMap("unreal_ue5.bvh",
            Expect(Sides({"pelvis", "spine_01", "spine_05", "neck_01", "head"},
                         {"clavicle_{S}", "upperarm_{S}", "lowerarm_{S}", "hand_{S}", "thigh_{S}",
                          "calf_{S}", "foot_{S}", "ball_{S}"},
                         "l", "r")));
}

TEST(RigMap, UnityHumanoidUnderAReferenceRoot) {
  ExpectMap("unity_humanoid.bvh",
            Expect(Sides({"Hips", "Spine", "UpperChest", "Neck", "Head"},
                         {"Shoulder_{S}", "UpperArm_{S}", "LowerArm_{S}", "Hand_{S}",
                          "UpperLeg_{S}", "LowerLeg_{S}", "Foot_{S}", "Toes_{S}"},
                         "L", "R")));
}

TEST(RigMap, ReallusionCharacterCreator) {
  ExpectMap("reallusion_cc.bvh",
            Expect(Sides({"CC_Base_Hip", "CC_Base_Waist", "CC_Base_Spine02", "CC_Base_NeckTwist01",
                          "CC_Base_Head"},
                         {"CC_Base_{S}_Clavicle", "CC_Base_{S}_Upperarm", "CC_Base_{S}_Forearm",
                          "CC_Base_{S}_Hand", "CC_Base_{S}_Thigh", "CC_Base_{S}_Calf",
                          "CC_Base_{S}_Foot", "CC_Base_{S}_ToeBase"},
                         "L", "R")));
}

TEST(RigMap, Rokoko) {
  ExpectMap("rokoko.bvh", Expect(Sides({"Hips", "Spine1", "Spine4", "Neck", "Head"},
                                       {"{S}Shoulder", "{S}Arm", "{S}ForeArm", "{S}Hand",
                                        "{S}Thigh", "{S}Shin", "{S}Foot", "{S}Toe"},
                                       "Left", "Right")));
}

TEST(RigMap, MaxBipedWithClaviclesOnTheNeck) {
  ExpectMap("max_biped.bvh",
            Expect(Sides(
                {"Bip01 Pelvis", "Bip01 Spine", "Bip01 Spine2", "Bip01 Neck", "Bip01 Head"},
                {"Bip01 {S} Clavicle", "Bip01 {S} UpperArm", "Bip01 {S} Forearm", "Bip01 {S} Hand",
                 "Bip01 {S} Thigh", "Bip01 {S} Calf", "Bip01 {S} Foot", "Bip01 {S} Toe0"},
                "L", "R")));
}

TEST(RigMap, BlenderRigifyDeformBones) {
  ExpectMap("blender_rigify.bvh",
            Expect(Sides(
                {"DEF-spine", "DEF-spine.001", "DEF-spine.003", "DEF-spine.004", "DEF-spine.006"},
                {"DEF-shoulder.{S}", "DEF-upper_arm.{S}", "DEF-forearm.{S}", "DEF-hand.{S}",
                 "DEF-thigh.{S}", "DEF-shin.{S}", "DEF-foot.{S}", "DEF-toe.{S}"},
                "L", "R")));
}

TEST(RigMap, MakeHumanDefaultRigSkipsToeDigits) {
  ExpectMap("makehuman_mpfb.bvh",
            Expect(Sides({"root", "spine05", "spine01", "neck01", "head"},
                         {"clavicle.{S}", "upperarm01.{S}", "lowerarm01.{S}", "wrist.{S}",
                          "upperleg01.{S}", "lowerleg01.{S}", "foot.{S}", ""},
                         "L", "R")));
}

TEST(RigMap, VrmVroid) {
  ExpectMap(
      "vrm.bvh",
      Expect(Sides(
          {"J_Bip_C_Hips", "J_Bip_C_Spine", "J_Bip_C_UpperChest", "J_Bip_C_Neck", "J_Bip_C_Head"},
          {"J_Bip_{S}_Shoulder", "J_Bip_{S}_UpperArm", "J_Bip_{S}_LowerArm", "J_Bip_{S}_Hand",
           "J_Bip_{S}_UpperLeg", "J_Bip_{S}_LowerLeg", "J_Bip_{S}_Foot", "J_Bip_{S}_ToeBase"},
          "L", "R")));
}

TEST(RigMap, UnusualNamesByHierarchyAndRestPoseAlone) {
  auto b = [](int i) {
    char s[16];
    std::snprintf(s, sizeof s, "Bone.%03d", i);
    return std::string(s);
  };
  ExpectMap("unusual_names.bvh",
            Expect({b(0),  b(1),  b(2), b(3),  b(4),  b(5),  b(6),  b(7),  b(8),  b(13), b(14),
                    b(15), b(16), b(9), b(10), b(11), b(12), b(17), b(18), b(19), b(20)}));
  const Skeleton src = RigFromFile("unusual_names.bvh");
  Expected<RigRoles> roles = FindRigRoles(src);
  ASSERT_TRUE(roles.ok());
  EXPECT_FALSE(roles->sides_from_names);
  EXPECT_EQ(roles->Find("l_thigh")->reason,
            "hierarchy: the first of the two longest leg bones, side from the rest pose");
}

TEST(RigMap, ZUpRigsAreSeenAsZUp) {
  for (const char* file : {"unreal_ue4.bvh", "max_biped.bvh", "blender_rigify.bvh"}) {
    Expected<RigRoles> roles = FindRigRoles(RigFromFile(file));
    ASSERT_TRUE(roles.ok()) << file;
    EXPECT_EQ(roles->up, glm::vec3(0, 0, 1)) << file;
  }
  Expected<RigRoles> roles = FindRigRoles(RigFromFile("mixamo.bvh"));
  ASSERT_TRUE(roles.ok());
  EXPECT_EQ(roles->up, glm::vec3(0, 1, 0));
}

}  // namespace
}  // namespace kinevo::core
