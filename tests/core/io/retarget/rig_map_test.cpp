// Automatic joint mapping: refusals first, then every convention's
// hierarchy-only rig (tests/data/rigs) mapped joint by joint onto the test
// humanoid, then round trips of a CMU capture renamed into each convention,
// and Z-up / unit variants of it, retargeted to the same motion.
#include "core/io/retarget/rig_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>

#include "core/base/random.h"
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

TEST(RigMap, RandomTreesWithHumanoidNamesNeverCrash) {
  // 2,000 random skeletons (1-60 joints, random parents, offsets and names
  // drawn from the conventions' words): AutoMap maps them or refuses them.
  static const char* const kWords[] = {
      "Hips",           "LeftUpLeg",    "thigh_l",        "calf_r", "Spine", "Neck",
      "Head",           "LeftArm",      "hand_r",         "toe.L",  "Bone",  "twist",
      "LeftHandIndex1", "Bip01 L Foot", "CC_Base_Pelvis", "end"};
  Rng rng(17);
  int ok = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    SkeletonBuilder b;
    const int n = 1 + static_cast<int>(rng.Below(60));
    for (int j = 0; j < n; ++j) {
      const int parent = j == 0 ? -1 : static_cast<int>(rng.Below(static_cast<uint64_t>(j)));
      const glm::vec3 offset(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
      const std::string name =
          std::string(kWords[rng.Below(std::size(kWords))]) + "_" + std::to_string(j);
      b.AddJoint(name, parent, offset, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ,
                 {{DofKind::kRotateX}, {DofKind::kRotateY}, {DofKind::kRotateZ}});
    }
    Expected<Skeleton> s = b.Build();
    ASSERT_TRUE(s.ok()) << s.message();
    Expected<AutoJointMap> map = AutoMap(*s, Humanoid());
    if (map.ok()) {
      ++ok;
      for (const JointMapEntry& e : map->entries) EXPECT_GE(s->FindJoint(e.source), 0);
    } else {
      EXPECT_FALSE(map.message().empty());
    }
  }
  EXPECT_GT(ok, 0);  // some random trees do have two legs and a spine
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

namespace kinevo::core {
namespace {

// ------------------------------------------------ round trips of a capture

// The CMU walk written back as BVH text with each joint renamed (`names`,
// in joint order; end sites stay End Sites), seen through `turn` (a rig
// whose up axis differs: offsets, root positions and every joint's local
// rotation conjugated by it) and `scale` (metres per written unit inverted:
// 100 writes centimetres).
std::string WriteBvh(const Skeleton& s, const BakedClip& baked,
                     const std::vector<std::string>& names, const glm::quat& turn, float scale) {
  std::string out = "HIERARCHY\n";
  auto is_end = [&](int j) { return s.Children(j).empty() && s.joint(j).rotation_dof[0] < 0; };
  auto offset = [&](int j) {
    const glm::vec3 o = turn * s.joint(j).rest_translation * scale;
    char b[96];
    std::snprintf(b, sizeof b, "OFFSET %.6f %.6f %.6f\n", o.x, o.y, o.z);
    return std::string(b);
  };
  std::vector<int> written;  // joints with channels, in file order
  std::function<void(int, int)> emit = [&](int j, int depth) {
    const std::string pad(depth, '\t');
    if (is_end(j)) {
      out += pad + "End Site\n" + pad + "{\n" + pad + "\t" + offset(j) + pad + "}\n";
      return;
    }
    out += pad + (j == 0 ? "ROOT " : "JOINT ") + names[j] + "\n" + pad + "{\n" + pad + "\t" +
           offset(j);
    out +=
        pad + (j == 0 ? "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                      : "\tCHANNELS 3 Zrotation Yrotation Xrotation\n");
    written.push_back(j);
    for (int c : s.Children(j)) emit(c, depth + 1);
    out += pad + "}\n";
  };
  emit(0, 0);
  out += "MOTION\nFrames: " + std::to_string(baked.frame_count()) + "\nFrame Time: 0.008333\n";
  std::vector<glm::vec3> prev(s.JointCount(), glm::vec3(0.0f));
  const glm::quat turn_inv = glm::inverse(turn);
  for (int f = 0; f < baked.frame_count(); ++f) {
    const std::span<const float> q = baked.Pose(f);
    std::string line;
    char b[64];
    for (int j : written) {
      const Joint& joint = s.joint(j);
      if (j == 0) {
        glm::vec3 t(0.0f);
        for (int a = 0; a < 3; ++a) {
          if (joint.translation_dof[a] >= 0) t[a] = q[joint.translation_dof[a]];
        }
        t = turn * t * scale;
        std::snprintf(b, sizeof b, "%.6f %.6f %.6f ", t.x, t.y, t.z);
        line += b;
      }
      glm::vec3 e(0.0f);
      for (int a = 0; a < 3; ++a) {
        if (joint.rotation_dof[a] >= 0) e[a] = q[joint.rotation_dof[a]];
      }
      const glm::quat local = turn * EulerToQuat(joint.order, e) * turn_inv;
      const glm::vec3 xyz = QuatToEulerNear(RotationOrder::kXYZ, local, prev[j]);
      prev[j] = xyz;
      constexpr float kDeg = 180.0f / 3.14159265358979f;
      std::snprintf(b, sizeof b, "%.6f %.6f %.6f ", xyz.z * kDeg, xyz.y * kDeg, xyz.x * kDeg);
      line += b;
    }
    out += line + "\n";
  }
  return out;
}

struct Capture {
  Skeleton skeleton;
  Clip clip;
};

Capture CmuWalk() {
  Expected<ImportResult> r = ImportBvh(kData + "/bvh/cmu/cmu_02_01_walk.bvh");
  EXPECT_TRUE(r.ok()) << r.message();
  return {r->characters[0].skeleton, r->clips[0]};
}

// Retargets `text` (a BVH) onto the humanoid with the automatic map.
Expected<Clip> ImportAndRetarget(const std::string& text, const std::string& name) {
  Expected<ImportResult> r = ImportBvhFromText(text, name);
  if (!r) return r.status();
  const Skeleton& src = r->characters[0].skeleton;
  Expected<AutoJointMap> map = AutoMap(src, Humanoid());
  if (!map) return map.status();
  return RetargetClip(r->clips[0], src, Humanoid(), "humanoid", map->ToJointMap());
}

// The largest angle (degrees) between the humanoid's joint rotations, and
// the largest distance (metres) between its hips, over all frames of `a`
// and `b`; joints named in `except` are not compared.
std::pair<float, float> Difference(const Clip& a, const Clip& b,
                                   const std::set<std::string>& except = {}) {
  const Skeleton h = Humanoid();
  Expected<BakedClip> ba = Bake(a, h), bb = Bake(b, h);
  EXPECT_TRUE(ba.ok() && bb.ok());
  EXPECT_EQ(ba->frame_count(), bb->frame_count());
  float angle = 0.0f, distance = 0.0f;
  for (int f = 0; f < std::min(ba->frame_count(), bb->frame_count()); ++f) {
    const std::vector<glm::mat4> ga = h.Forward(ba->Pose(f)), gb = h.Forward(bb->Pose(f));
    for (int j = 0; j < h.JointCount(); ++j) {
      if (except.count(h.joint(j).name)) continue;
      const glm::quat qa = glm::quat_cast(glm::mat3(ga[j])), qb = glm::quat_cast(glm::mat3(gb[j]));
      const float d = std::min(1.0f, std::abs(glm::dot(qa, qb)));
      angle = std::max(angle, 2.0f * std::acos(d) * 180.0f / 3.14159265f);
    }
    distance = std::max(distance, glm::length(glm::vec3(ga[0][3]) - glm::vec3(gb[0][3])));
  }
  return {angle, distance};
}

struct Convention {
  const char* name;
  std::vector<std::string> trunk;  // hips, 3 spine, 2 neck, head
  std::vector<std::string> limb;   // with {S}: hip joint, thigh, shin, foot, toe, clavicle,
                                   // upper arm, forearm, hand, 2 finger joints, thumb
  std::string left, right;
  std::set<std::string> not_mapped;  // humanoid joints the convention leaves at rest
};

// CMU's joint order: Hips, the left leg (LHipJoint .. LeftToeBase), the
// right leg, LowerBack, Spine, Spine1, Neck, Neck1, Head, the left arm
// (LeftShoulder .. LThumb), the right arm.
std::vector<std::string> CmuOrderNames(const Skeleton& s, const Convention& c) {
  auto side = [&](std::string n, const std::string& v) {
    const size_t at = n.find("{S}");
    if (at != std::string::npos) n.replace(at, 3, v);
    return n;
  };
  std::vector<std::string> ordered;
  ordered.push_back(c.trunk[0]);
  for (const std::string& v : {c.left, c.right}) {
    for (int k = 0; k < 5; ++k) ordered.push_back(side(c.limb[k], v));
  }
  for (int k = 1; k < 7; ++k) ordered.push_back(c.trunk[k]);
  for (const std::string& v : {c.left, c.right}) {
    for (int k = 5; k < 12; ++k) ordered.push_back(side(c.limb[k], v));
  }
  std::vector<std::string> names;
  size_t next = 0;
  for (int j = 0; j < s.JointCount(); ++j) {
    const bool end = s.Children(j).empty() && s.joint(j).rotation_dof[0] < 0;
    names.push_back(end ? "" : ordered.at(next++));
  }
  EXPECT_EQ(next, ordered.size());
  return names;
}

std::vector<Convention> Conventions() {
  std::vector<Convention> list = {
      {"mixamo",
       {"mixamorig:Hips", "mixamorig:Spine", "mixamorig:Spine1", "mixamorig:Spine2",
        "mixamorig:Neck", "mixamorig:Neck1", "mixamorig:Head"},
       {"mixamorig:{S}HipJoint", "mixamorig:{S}UpLeg", "mixamorig:{S}Leg", "mixamorig:{S}Foot",
        "mixamorig:{S}ToeBase", "mixamorig:{S}Shoulder", "mixamorig:{S}Arm", "mixamorig:{S}ForeArm",
        "mixamorig:{S}Hand", "mixamorig:{S}HandIndex1", "mixamorig:{S}HandIndex2",
        "mixamorig:{S}HandThumb1"},
       "Left",
       "Right"},
      {"unreal",
       {"pelvis", "spine_01", "spine_02", "spine_03", "neck_01", "neck_02", "head"},
       {"hip_{S}", "thigh_{S}", "calf_{S}", "foot_{S}", "ball_{S}", "clavicle_{S}", "upperarm_{S}",
        "lowerarm_{S}", "hand_{S}", "index_01_{S}", "index_02_{S}", "thumb_01_{S}"},
       "l",
       "r"},
      {"unity",
       {"Hips", "Spine", "Chest", "UpperChest", "Neck", "UpperNeck", "Head"},
       {"Hip_{S}", "UpperLeg_{S}", "LowerLeg_{S}", "Foot_{S}", "Toes_{S}", "Shoulder_{S}",
        "UpperArm_{S}", "LowerArm_{S}", "Hand_{S}", "Index_Proximal_{S}", "Index_Intermediate_{S}",
        "Thumb_Proximal_{S}"},
       "L",
       "R"},
      {"reallusion",
       {"CC_Base_Hip", "CC_Base_Waist", "CC_Base_Spine01", "CC_Base_Spine02", "CC_Base_NeckTwist01",
        "CC_Base_NeckTwist02", "CC_Base_Head"},
       {"CC_Base_{S}_Hip", "CC_Base_{S}_Thigh", "CC_Base_{S}_Calf", "CC_Base_{S}_Foot",
        "CC_Base_{S}_ToeBase", "CC_Base_{S}_Clavicle", "CC_Base_{S}_Upperarm",
        "CC_Base_{S}_Forearm", "CC_Base_{S}_Hand", "CC_Base_{S}_Index1", "CC_Base_{S}_Index2",
        "CC_Base_{S}_Thumb1"},
       "L",
       "R"},
      {"rokoko",
       {"Hips", "Spine1", "Spine2", "Spine3", "Neck", "Neck2", "Head"},
       {"{S}Hip", "{S}Thigh", "{S}Shin", "{S}Foot", "{S}Toe", "{S}Shoulder", "{S}Arm", "{S}ForeArm",
        "{S}Hand", "{S}IndexProximal", "{S}IndexMedial", "{S}ThumbProximal"},
       "Left",
       "Right"},
      {"biped",
       {"Bip01 Pelvis", "Bip01 Spine", "Bip01 Spine1", "Bip01 Spine2", "Bip01 Neck", "Bip01 Neck1",
        "Bip01 Head"},
       {"Bip01 {S} Hip", "Bip01 {S} Thigh", "Bip01 {S} Calf", "Bip01 {S} Foot", "Bip01 {S} Toe0",
        "Bip01 {S} Clavicle", "Bip01 {S} UpperArm", "Bip01 {S} Forearm", "Bip01 {S} Hand",
        "Bip01 {S} Finger0", "Bip01 {S} Finger01", "Bip01 {S} Finger1"},
       "L",
       "R"},
      {"rigify",
       {"DEF-spine", "DEF-spine.001", "DEF-spine.002", "DEF-spine.003", "DEF-spine.004",
        "DEF-spine.005", "DEF-spine.006"},
       {"DEF-pelvis.{S}", "DEF-thigh.{S}", "DEF-shin.{S}", "DEF-foot.{S}", "DEF-toe.{S}",
        "DEF-shoulder.{S}", "DEF-upper_arm.{S}", "DEF-forearm.{S}", "DEF-hand.{S}",
        "DEF-palm.01.{S}", "DEF-f_index.01.{S}", "DEF-thumb.01.{S}"},
       "L",
       "R"},
      {"makehuman",
       {"root", "spine03", "spine02", "spine01", "neck01", "neck02", "head"},
       {"pelvis.{S}", "upperleg01.{S}", "lowerleg01.{S}", "foot.{S}", "toe1-1.{S}", "clavicle.{S}",
        "upperarm01.{S}", "lowerarm01.{S}", "wrist.{S}", "metacarpal2.{S}", "finger2-1.{S}",
        "finger1-1.{S}"},
       "L",
       "R",
       {"l_toe", "r_toe", "l_toe_tip", "r_toe_tip"}},
      {"vrm",
       {"J_Bip_C_Hips", "J_Bip_C_Spine", "J_Bip_C_Chest", "J_Bip_C_UpperChest", "J_Bip_C_Neck",
        "J_Adj_C_Neck2", "J_Bip_C_Head"},
       {"J_Bip_{S}_Hip", "J_Bip_{S}_UpperLeg", "J_Bip_{S}_LowerLeg", "J_Bip_{S}_Foot",
        "J_Bip_{S}_ToeBase", "J_Bip_{S}_Shoulder", "J_Bip_{S}_UpperArm", "J_Bip_{S}_LowerArm",
        "J_Bip_{S}_Hand", "J_Bip_{S}_Index1", "J_Bip_{S}_Index2", "J_Bip_{S}_Thumb1"},
       "L",
       "R"}};
  // Names that say nothing: Bone.000 ...
  Convention unusual{"unusual", {}, {}, "", ""};
  for (int i = 0; i < 7; ++i) unusual.trunk.push_back("Bone.0" + std::to_string(10 + i));
  for (int i = 0; i < 12; ++i) unusual.limb.push_back("Bone.{S}" + std::to_string(10 + i));
  unusual.left = "1";
  unusual.right = "2";
  list.push_back(unusual);
  return list;
}

TEST(RigMapRoundTrip, TheCmuWalkRenamedIntoEachConventionGivesTheSameMotion) {
  const Capture cmu = CmuWalk();
  Expected<BakedClip> baked = Bake(cmu.clip, cmu.skeleton);
  ASSERT_TRUE(baked.ok());
  std::vector<std::string> original;
  for (const Joint& j : cmu.skeleton.Joints()) original.push_back(j.name);
  // The reference: the walk written back under its own names.
  Expected<Clip> reference = ImportAndRetarget(
      WriteBvh(cmu.skeleton, *baked, original, glm::quat(1, 0, 0, 0), 1.0f), "cmu.bvh");
  ASSERT_TRUE(reference.ok()) << reference.message();
  for (const Convention& c : Conventions()) {
    const std::string text =
        WriteBvh(cmu.skeleton, *baked, CmuOrderNames(cmu.skeleton, c), glm::quat(1, 0, 0, 0), 1.0f);
    Expected<Clip> out = ImportAndRetarget(text, std::string(c.name) + ".bvh");
    ASSERT_TRUE(out.ok()) << c.name << ": " << out.message();
    const auto [angle, distance] = Difference(*reference, *out, c.not_mapped);
    EXPECT_LT(angle, 0.5f) << c.name;
    EXPECT_LT(distance, 1e-3f) << c.name;
  }
}

TEST(RigMapRoundTrip, ZUpCentimetreAndInchVariantsGiveTheSameMotion) {
  const Capture cmu = CmuWalk();
  Expected<BakedClip> baked = Bake(cmu.clip, cmu.skeleton);
  ASSERT_TRUE(baked.ok());
  std::vector<std::string> names;
  for (const Joint& j : cmu.skeleton.Joints()) names.push_back(j.name);
  const glm::quat identity(1, 0, 0, 0);
  // Y up to Z up: +90 degrees about X (+Y becomes +Z, forward +Z becomes -Y).
  const glm::quat z_up = glm::angleAxis(3.14159265f / 2.0f, glm::vec3(1, 0, 0));
  Expected<Clip> reference =
      ImportAndRetarget(WriteBvh(cmu.skeleton, *baked, names, identity, 1.0f), "m.bvh");
  ASSERT_TRUE(reference.ok()) << reference.message();
  struct Variant {
    const char* name;
    glm::quat turn;
    float scale;
  };
  for (const Variant& v :
       {Variant{"z_up_m", z_up, 1.0f}, Variant{"y_up_cm", identity, 100.0f},
        Variant{"z_up_cm", z_up, 100.0f}, Variant{"y_up_inch", identity, 1.0f / 0.0254f}}) {
    Expected<Clip> out =
        ImportAndRetarget(WriteBvh(cmu.skeleton, *baked, names, v.turn, v.scale), v.name);
    ASSERT_TRUE(out.ok()) << v.name << ": " << out.message();
    const auto [angle, distance] = Difference(*reference, *out);
    EXPECT_LT(angle, 0.5f) << v.name;
    EXPECT_LT(distance, 1e-3f) << v.name;
  }
}

}  // namespace
}  // namespace kinevo::core
