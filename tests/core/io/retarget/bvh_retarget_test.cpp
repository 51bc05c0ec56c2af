// Retargeting BVH captures onto a humanoid by joint-name maps: the default
// map for CMU / Mixamo names, user JSON maps, and the transfer itself.
#include <gtest/gtest.h>

#include <cmath>

#include "core/io/bvh/bvh_import.h"
#include "core/io/retarget/foot_lock.h"
#include "core/io/retarget/retarget.h"
#include "core/skeleton/skeleton_builder.h"
#include "support/test_humanoid.h"

namespace kinevo::core {
namespace {

constexpr float kPi = 3.14159265358979f;
const std::string kData = KINEVO_TEST_DATA_DIR;

using testing::Humanoid;

TEST(BvhRetarget, DefaultMapCoversCmuCgspeedNames) {
  Expected<ImportResult> r = ImportBvh(kData + "/bvh/cmu/cmu_02_01_walk.bvh");
  ASSERT_TRUE(r.ok()) << r.message();
  const JointMap map = DefaultJointMap(r->characters[0].skeleton, Humanoid());
  const JointMap expected = {{"hips", "Hips"},
                             {"spine", "LowerBack"},
                             {"chest", "Spine1"},
                             {"neck", "Neck"},
                             {"head", "Head"},
                             {"l_shoulder", "LeftShoulder"},
                             {"l_upper_arm", "LeftArm"},
                             {"l_elbow", "LeftForeArm"},
                             {"l_wrist", "LeftHand"},
                             {"l_thigh", "LeftUpLeg"},
                             {"l_knee", "LeftLeg"},
                             {"l_ankle", "LeftFoot"},
                             {"l_toe", "LeftToeBase"},
                             {"r_shoulder", "RightShoulder"},
                             {"r_upper_arm", "RightArm"},
                             {"r_elbow", "RightForeArm"},
                             {"r_wrist", "RightHand"},
                             {"r_thigh", "RightUpLeg"},
                             {"r_knee", "RightLeg"},
                             {"r_ankle", "RightFoot"},
                             {"r_toe", "RightToeBase"}};
  EXPECT_EQ(map, expected);
}

TEST(BvhRetarget, DefaultMapReadsCmuMaxNamesWhereLeftShoulderIsTheUpperArm) {
  Expected<ImportResult> r = ImportBvh(kData + "/bvh/cmu/cmu-max_131_01_start_walk_stop.bvh");
  ASSERT_TRUE(r.ok()) << r.message();
  const JointMap map = DefaultJointMap(r->characters[0].skeleton, Humanoid());
  EXPECT_EQ(map.at("l_upper_arm"), "LeftShoulder");
  EXPECT_EQ(map.at("l_shoulder"), "LeftCollar");
  EXPECT_EQ(map.at("l_elbow"), "LeftElbow");
  EXPECT_EQ(map.at("l_thigh"), "LeftHip");
  EXPECT_EQ(map.at("r_knee"), "RightKnee");
  EXPECT_EQ(map.at("spine"), "lowerback");
  EXPECT_EQ(map.at("chest"), "Chest2");
  EXPECT_EQ(map.size(), 21u);
}

TEST(BvhRetarget, DefaultMapIsEmptyWhenTheRigHasOneLeg) {
  SkeletonBuilder m_builder;
  const glm::quat id(1, 0, 0, 0);
  int p = m_builder.AddJoint("mixamorig:Hips", -1, {0, 1, 0}, id, RotationOrder::kXYZ, {});
  for (const char* n : {"mixamorig:Spine", "mixamorig:Spine1", "mixamorig:Spine2", "mixamorig:Neck",
                        "mixamorig:Head"}) {
    p = m_builder.AddJoint(n, p, {0, 0.1f, 0}, id, RotationOrder::kXYZ, {});
  }
  m_builder.AddJoint("mixamorig:LeftUpLeg", 0, {0.1f, 0, 0}, id, RotationOrder::kXYZ, {});
  Skeleton m = m_builder.Build().value();
  EXPECT_TRUE(DefaultJointMap(m, Humanoid()).empty());
}

TEST(BvhRetarget, UserJsonMapsAreCheckedWithPaths) {
  Expected<JointMap> ok = ParseJointMap(R"({"hips": "pelvis", "l_knee": "LKnee"})", "map.json");
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok->at("l_knee"), "LKnee");
  Expected<JointMap> bad = ParseJointMap(R"({"hips": "pelvis", "l_knee": 3})", "map.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.message(), "map.json /l_knee: expected the source joint's name as a string");
  EXPECT_FALSE(ParseJointMap("[1, 2]", "map.json").ok());
  // A number too large for a double is an error, not an uncaught exception.
  EXPECT_FALSE(ParseJointMap(R"({"hips": 1e99999})", "map.json").ok());
  Expected<JointMap> syntax = ParseJointMap("{\"hips\": ", "map.json");
  ASSERT_FALSE(syntax.ok());
  EXPECT_NE(syntax.message().find("map.json: invalid JSON at byte"), std::string::npos);
  // A map naming a joint that does not exist is refused by RetargetClip.
  const Skeleton h = Humanoid();
  Clip c;
  c.name = "x";
  c.character = "h";
  Expected<Clip> r = RetargetClip(c, h, h, "h", {{"hips", "nope"}});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("'nope'"), std::string::npos);
}

TEST(BvhRetarget, OntoItselfReproducesTheMotion) {
  const Skeleton h = Humanoid();
  Clip clip;
  clip.name = "wave";
  clip.character = "h";
  clip.duration = 1.0f;
  clip.frame_rate = 30.0f;
  auto add = [&](const std::string& dof, float a, float b) {
    Channel ch;
    ch.target = dof;
    ch.curve = Curve({MakeKey(0, a), MakeKey(0.5f, b), MakeKey(1.0f, a)});
    clip.channels.push_back(ch);
  };
  add("hips.tz", 0.0f, 0.4f);
  add("hips.ry", 0.0f, 0.8f);
  add("l_upper_arm.rz", 0.2f, 1.4f);
  add("l_upper_arm.rx", 0.0f, -0.5f);
  add("l_elbow.rx", 0.0f, -1.2f);
  add("r_thigh.rx", 0.1f, -0.7f);
  add("r_knee.rx", 0.0f, 1.1f);
  add("spine.rx", 0.0f, 0.3f);
  JointMap identity;
  for (const Joint& j : h.Joints()) {
    if (j.rotation_dof[0] >= 0) identity[j.name] = j.name;
  }
  Expected<Clip> r = RetargetClip(clip, h, h, "h", identity);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_TRUE(ValidateClip(*r, h).ok());
  Expected<BakedClip> a = Bake(clip, h);
  Expected<BakedClip> b = Bake(*r, h);
  ASSERT_TRUE(a.ok() && b.ok());
  for (int f = 0; f < a->frame_count(); ++f) {
    const std::vector<glm::mat4> ga = h.Forward(a->Pose(f));
    const std::vector<glm::mat4> gb = h.Forward(b->Pose(f));
    for (int j = 0; j < h.JointCount(); ++j) {
      EXPECT_LT(glm::length(glm::vec3(ga[j][3]) - glm::vec3(gb[j][3])), 1e-4f)
          << f << " " << h.joint(j).name;
    }
  }
}

TEST(BvhRetarget, CmuWalkDrivesTheHumanoid) {
  Expected<ImportResult> r = ImportBvh(kData + "/bvh/cmu/cmu_02_01_walk.bvh");
  ASSERT_TRUE(r.ok()) << r.message();
  const Skeleton& src = r->characters[0].skeleton;
  const Skeleton h = Humanoid();
  Expected<Clip> out = RetargetClip(r->clips[0], src, h, "humanoid", DefaultJointMap(src, h));
  ASSERT_TRUE(out.ok()) << out.message();
  ASSERT_TRUE(ValidateClip(*out, h).ok()) << ValidateClip(*out, h).message();
  EXPECT_EQ(out->frame_rate, 120.0f);
  EXPECT_EQ(out->FrameCount(), 343);
  Expected<BakedClip> b = Bake(*out, h);
  Expected<BakedClip> s = Bake(r->clips[0], src);
  ASSERT_TRUE(b.ok() && s.ok());
  const int knee = h.FindDof("l_knee.rx");
  float knee_lo = 1e9f, knee_hi = -1e9f;
  for (int f = 0; f < b->frame_count(); ++f) {
    knee_lo = std::min(knee_lo, b->at(f, knee));
    knee_hi = std::max(knee_hi, b->at(f, knee));
    const std::vector<glm::mat4> g = h.Forward(b->Pose(f));
    // The hips stay at walking height; the feet stay below the knees.
    EXPECT_GT(g[0][3].y, 0.75f) << f;
    EXPECT_LT(g[0][3].y, 1.15f) << f;
    EXPECT_LT(g[h.FindJoint("l_ankle")][3].y, g[h.FindJoint("l_knee")][3].y) << f;
  }
  EXPECT_GT(knee_hi - knee_lo, 30.0f * kPi / 180.0f);  // the knee bends through the stride
  // The humanoid travels as far as the capture's hips.
  const std::vector<glm::mat4> s0 = src.Forward(s->Pose(0)),
                               s1 = src.Forward(s->Pose(s->frame_count() - 1));
  const std::vector<glm::mat4> t0 = h.Forward(b->Pose(0)),
                               t1 = h.Forward(b->Pose(b->frame_count() - 1));
  auto ground = [](const glm::mat4& a, const glm::mat4& c) {
    return glm::length(glm::vec2(c[3].x - a[3].x, c[3].z - a[3].z));
  };
  // Scaled by leg length (thigh to knee to ankle): 0.44 + 0.43 m on the humanoid.
  const std::vector<glm::mat4> rest = src.Forward(src.DefaultPose());
  float source_legs = 0.0f;
  for (const char* side : {"Left", "Right"}) {
    const glm::vec3 th(rest[src.FindJoint(std::string(side) + "UpLeg")][3]);
    const glm::vec3 kn(rest[src.FindJoint(std::string(side) + "Leg")][3]);
    const glm::vec3 an(rest[src.FindJoint(std::string(side) + "Foot")][3]);
    source_legs += glm::length(kn - th) + glm::length(an - kn);
  }
  const float ratio = 2.0f * (0.44f + 0.43f) / source_legs;
  EXPECT_NEAR(ground(t0[0], t1[0]), ground(s0[0], s1[0]) * ratio, 1e-3f);
  EXPECT_GT(ground(t0[0], t1[0]), 1.0f);
}

// ---------------------------------------------------------------------------
// Foot locking (core/io/retarget/foot_lock.h)

// The capture retargeted onto the humanoid with the automatic map.
Clip RetargetedCapture(const std::string& file) {
  Expected<ImportResult> r = ImportBvh(file);
  EXPECT_TRUE(r.ok()) << r.message();
  if (!r.ok()) return {};
  const Skeleton& source = r->characters[0].skeleton;
  Expected<Clip> c = RetargetClip(r->clips[0], source, Humanoid(), "humanoid",
                                  DefaultJointMap(source, Humanoid()));
  EXPECT_TRUE(c.ok()) << c.message();
  return c.ok() ? std::move(c).value() : Clip{};
}

std::vector<glm::vec3> AnklePath(const Clip& clip, const char* ankle) {
  Expected<BakedClip> baked = Bake(clip, Humanoid());
  EXPECT_TRUE(baked.ok()) << baked.message();
  const int j = Humanoid().FindJoint(ankle);
  std::vector<glm::vec3> path;
  std::vector<glm::mat4> global(static_cast<size_t>(Humanoid().JointCount()));
  for (int f = 0; baked.ok() && f < baked->frame_count(); ++f) {
    Humanoid().Forward(baked->Pose(f), global);
    path.push_back(glm::vec3(global[j][3]));
  }
  return path;
}

// The stated tolerance (docs/CAPTURES.md): stance skate under 2.5 cm/s (the
// walk keeps ~2 cm/s where the plant lies beyond the stretched leg at heel
// strike and toe-off; Boxing_Toes gets under 1 mm/s), and no frame's ankle
// moved more than 10 cm; the swing frames not at all.
constexpr double kStanceSkate = 0.025;   // m/s
constexpr float kMaxAnkleShift = 0.10f;  // m

TEST(FootLock, PlantsTheStanceFeetOfTheCmuWalkAndBoxingToes) {
  for (const std::string file :
       {kData + "/bvh/cmu/cmu_02_01_walk.bvh", kData + "/captures/Boxing_Toes.bvh"}) {
    SCOPED_TRACE(file);
    Clip clip = RetargetedCapture(file);
    const Clip original = clip;
    Expected<FootLockReport> report = LockFeet(clip, Humanoid());
    ASSERT_TRUE(report.ok()) << report.message();
    EXPECT_GE(report->stances, 2);
    for (int side = 0; side < 2; ++side) {
      // It skated before, it stands after.
      EXPECT_GT(report->stance_speed_before[side], 0.05) << side;
      EXPECT_LT(report->stance_speed_after[side], kStanceSkate) << side;
      const char* ankle = side == 0 ? "l_ankle" : "r_ankle";
      const std::vector<glm::vec3> a = AnklePath(original, ankle);
      const std::vector<glm::vec3> b = AnklePath(clip, ankle);
      ASSERT_EQ(a.size(), b.size());
      int untouched = 0;
      float shift = 0.0f;
      for (size_t f = 0; f < a.size(); ++f) {
        shift = std::max(shift, glm::length(a[f] - b[f]));
        untouched += a[f] == b[f];
      }
      EXPECT_LE(shift, kMaxAnkleShift) << side;
      EXPECT_GT(untouched, 0) << side;
    }
  }
}

TEST(FootLock, ASkeletonWithoutLegChainsIsLeftAlone) {
  SkeletonBuilder b;
  b.AddJoint("root", -1, {0, 1, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ,
             {{DofKind::kRotateX, -3.0f, 3.0f, 0.0f}});
  const Skeleton sk = b.Build().value();
  Clip clip;
  clip.character = "x";
  clip.GetOrAddChannel("root.rx").curve = Curve({MakeKey(0.0f, 0.0f), MakeKey(1.0f, 1.0f)});
  const Clip before = clip;
  Expected<FootLockReport> report = LockFeet(clip, sk);
  ASSERT_TRUE(report.ok());
  EXPECT_EQ(report->stances, 0);
  EXPECT_TRUE(clip == before);
}

}  // namespace
}  // namespace kinevo::core
