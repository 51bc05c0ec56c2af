// BVH import: hierarchy, per-joint channel orders, units, frame time, CRLF,
// continuity of rotations, errors with line numbers, and the CMU captures.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/io/bvh/bvh_import.h"

namespace kinevo::core {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kDeg = kPi / 180.0f;
const std::string kData = KINEVO_TEST_DATA_DIR;

// Two joints: root at the origin with position + ZXY rotation channels, a
// child 1 unit up with Y X Z rotation channels (another order), an End Site.
const char* kTiny =
    "HIERARCHY\n"
    "ROOT root\n"
    "{\n"
    "  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT upper arm\n"
    "  {\n"
    "    OFFSET 0 1 0\n"
    "    CHANNELS 3 Yrotation Xrotation Zrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 0.5 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 3\n"
    "Frame Time: 0.04\n"
    "0 0 0 0 0 0 0 0 0\n"
    "0.5 0.2 0 90 0 0 0 0 30\n"
    "1 0.4 0 179 0 0 0 0 60\n";

float Value(const ImportResult& r, const std::string& dof, int frame) {
  const Clip& clip = r.clips[0];
  const int c = clip.FindChannel(dof);
  EXPECT_GE(c, 0) << dof;
  if (c < 0) return NAN;
  return clip.channels[c].curve.key(frame).value;
}

TEST(BvhImport, ReadsHierarchyChannelsAndOrders) {
  BvhImportOptions options;
  options.scale = 1.0f;
  Expected<ImportResult> r = ImportBvhFromText(kTiny, "tiny.bvh", options);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->characters.size(), 1u);
  const Skeleton& s = r->characters[0].skeleton;
  EXPECT_EQ(r->characters[0].name, "tiny");
  ASSERT_EQ(s.JointCount(), 3);
  EXPECT_EQ(s.joint(1).name, "upper arm");  // names may hold spaces
  EXPECT_EQ(s.joint(2).name, "upper arm_end");
  EXPECT_EQ(s.DofCount(), 9);
  // "Zrotation Xrotation Yrotation" = Rz Rx Ry: Y applies first.
  EXPECT_EQ(s.joint(0).order, RotationOrder::kYXZ);
  EXPECT_EQ(s.joint(1).order, RotationOrder::kZXY);
  EXPECT_EQ(s.joint(1).rest_translation, glm::vec3(0, 1, 0));
  EXPECT_EQ(s.joint(2).rest_translation, glm::vec3(0, 0.5f, 0));
  const Clip& clip = r->clips[0];
  EXPECT_FLOAT_EQ(clip.frame_rate, 25.0f);
  EXPECT_FLOAT_EQ(clip.duration, 0.08f);
  EXPECT_EQ(clip.channels.size(), 9u);
  EXPECT_FLOAT_EQ(Value(*r, "root.tx", 1), 0.5f);
  EXPECT_FLOAT_EQ(Value(*r, "root.ty", 2), 0.4f);
  EXPECT_FLOAT_EQ(Value(*r, "root.rz", 1), 90.0f * kDeg);
  EXPECT_FLOAT_EQ(Value(*r, "upper arm.rz", 2), 60.0f * kDeg);
  EXPECT_FLOAT_EQ(clip.channels[0].curve.key(1).time, 0.04f);
  EXPECT_TRUE(ValidateClip(clip, s).ok());
}

TEST(BvhImport, ForwardKinematicsMatchesTheBvhMatrices) {
  BvhImportOptions options;
  options.scale = 1.0f;
  Expected<ImportResult> r = ImportBvhFromText(kTiny, "tiny.bvh", options);
  ASSERT_TRUE(r.ok());
  const Skeleton& s = r->characters[0].skeleton;
  Expected<BakedClip> b = Bake(r->clips[0], s);
  ASSERT_TRUE(b.ok());
  // Frame 1: root at (0.5, 0.2, 0) turned 90 degrees about Z; the child's
  // offset (0, 1, 0) turns to (-1, 0, 0); the child turns 30 degrees about
  // its Z, so the end site's (0, 0.5, 0) turns by 120 degrees in all.
  const std::vector<glm::mat4> g = s.Forward(b->Pose(1));
  const glm::vec3 child(g[1][3]);
  const glm::vec3 end(g[2][3]);
  EXPECT_NEAR(child.x, -0.5f, 1e-5f);
  EXPECT_NEAR(child.y, 0.2f, 1e-5f);
  EXPECT_NEAR(end.x, -0.5f - 0.5f * std::sin(120.0f * kDeg), 1e-5f);
  EXPECT_NEAR(end.y, 0.2f + 0.5f * std::cos(120.0f * kDeg), 1e-5f);
}

TEST(BvhImport, WrapsAreRemovedSoCurvesStayContinuous) {
  const std::string text =
      std::string(kTiny).replace(std::string(kTiny).find("1 0.4 0 179"), 11, "1 0.4 0 -179");
  BvhImportOptions options;
  options.scale = 1.0f;
  Expected<ImportResult> r = ImportBvhFromText(text, "wrap.bvh", options);
  ASSERT_TRUE(r.ok()) << r.message();
  // 90 then -179: the same rotation as 181 degrees, nearest to 90.
  EXPECT_NEAR(Value(*r, "root.rz", 2), 181.0f * kDeg, 1e-4f);
}

TEST(BvhImport, CrlfAndLfReadTheSame) {
  std::string crlf;
  for (char c : std::string(kTiny)) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  Expected<ImportResult> a = ImportBvhFromText(kTiny, "a.bvh");
  Expected<ImportResult> b = ImportBvhFromText(crlf, "a.bvh");
  ASSERT_TRUE(a.ok() && b.ok()) << b.message();
  EXPECT_EQ(a->clips[0], b->clips[0]);
}

TEST(BvhImport, ErrorsNameTheFileAndLine) {
  std::string short_line = kTiny;
  short_line.replace(short_line.find("0.5 0.2 0 90 0 0 0 0 30"), 23, "0.5 0.2 0 90 0 0 0 0");
  Expected<ImportResult> r = ImportBvhFromText(short_line, "walk.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "walk.bvh line 20: expected 9 channel values, got 8");

  std::string bad_number = kTiny;
  bad_number.replace(bad_number.find("1 0.4 0 179"), 11, "1 0.4 0 1x9");
  r = ImportBvhFromText(bad_number, "walk.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "walk.bvh line 21: value 4 '1x9' is not a number");

  std::string truncated = std::string(kTiny).substr(0, std::string(kTiny).find("1 0.4"));
  r = ImportBvhFromText(truncated, "walk.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("file ends after 2 of 3 frames"), std::string::npos) << r.message();

  std::string bad_channel = kTiny;
  bad_channel.replace(bad_channel.find("Yrotation Xrotation Zrotation"), 9, "Wrotation");
  r = ImportBvhFromText(bad_channel, "walk.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("walk.bvh line 9:"), std::string::npos) << r.message();

  r = ImportBvhFromText("HIERARCHY\nROOT a\n{\n OFFSET 0 0\n", "walk.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("file ends where an OFFSET number was expected"), std::string::npos)
      << r.message();

  r = ImportBvhFromText(
      std::string(kTiny).replace(std::string(kTiny).find("Frames: 3"), 9, "Frames: 99999999999"),
      "walk.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("walk.bvh line 17:"), std::string::npos) << r.message();

  // A frame count whose product with the channel count overflows 64 bits
  // (found by bvh_fuzz): refused by the limit, computed without overflow.
  r = ImportBvhFromText(std::string(kTiny).replace(std::string(kTiny).find("Frames: 3"), 9,
                                                   "Frames: 000002000000000000000000"),
                        "walk.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("walk.bvh line 17: 2000000000000000000 frames of 9 channels exceed "
                             "the limit of 200000000 values"),
            std::string::npos)
      << r.message();

  r = ImportBvhFromText("", "empty.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("empty.bvh line 1: expected HIERARCHY"), std::string::npos)
      << r.message();
}

TEST(BvhImport, CmuWalkPlaysAtTheFileRateInMetres) {
  Expected<ImportResult> r = ImportBvh(kData + "/bvh/cmu/cmu_02_01_walk.bvh");
  ASSERT_TRUE(r.ok()) << r.message();
  const Skeleton& s = r->characters[0].skeleton;
  EXPECT_EQ(s.JointCount(), 31 + 7);  // 31 joints and 7 End Sites
  EXPECT_EQ(s.DofCount(), 96);
  const Clip& clip = r->clips[0];
  EXPECT_EQ(clip.name, "cmu_02_01_walk");
  EXPECT_FLOAT_EQ(clip.frame_rate, 120.0f);  // 1 / 0.008333, snapped
  EXPECT_EQ(clip.FrameCount(), 343);
  EXPECT_FLOAT_EQ(clip.duration, 342.0f / 120.0f);
  // CMU units (0.0254 / 0.45 m): the first frame's hips height 17.759173.
  EXPECT_NEAR(Value(*r, "Hips.ty", 0), 17.759173f * 0.0254f / 0.45f, 1e-5f);
  EXPECT_NEAR(Value(*r, "Hips.rz", 0), -3.144128f * kDeg, 1e-6f);
  // LHipJoint lists Zrotation Yrotation Xrotation: -7.069395 -0.564972 -1.329200.
  EXPECT_NEAR(Value(*r, "LHipJoint.rz", 0), -7.069395f * kDeg, 1e-6f);
  EXPECT_NEAR(Value(*r, "LHipJoint.ry", 0), -0.564972f * kDeg, 1e-6f);
  EXPECT_NEAR(Value(*r, "LHipJoint.rx", 0), -1.329200f * kDeg, 1e-6f);
  // The feet stand near the ground at rest height ~ 1 m for the hips.
  const std::vector<glm::mat4> g = s.Forward(s.DefaultPose());
  const int foot = s.FindJoint("LeftFoot");
  ASSERT_GE(foot, 0);
  EXPECT_NEAR(glm::vec3(g[0][3]).y - glm::vec3(g[foot][3]).y, 0.88f, 0.05f);
}

TEST(BvhImport, CmuMaxCrlfMixedOrdersImport) {
  Expected<ImportResult> r = ImportBvh(kData + "/bvh/cmu/cmu-max_131_01_start_walk_stop.bvh");
  ASSERT_TRUE(r.ok()) << r.message();
  const Skeleton& s = r->characters[0].skeleton;
  EXPECT_EQ(r->clips[0].FrameCount(), 994);
  std::set<RotationOrder> orders;
  for (const Joint& j : s.Joints()) {
    if (j.rotation_dof[0] >= 0) orders.insert(j.order);
  }
  // ZXY and ZYX listings: orders YXZ and XYZ.
  EXPECT_EQ(orders, (std::set<RotationOrder>{RotationOrder::kYXZ, RotationOrder::kXYZ}));
}

TEST(BvhImport, CmuJumpRotationsNeverJump) {
  Expected<ImportResult> r = ImportBvh(kData + "/bvh/cmu/cgspeed_01_01_forward_jumps.bvh");
  ASSERT_TRUE(r.ok()) << r.message();
  const Clip& clip = r->clips[0];
  EXPECT_EQ(clip.FrameCount(), 2752);
  EXPECT_FLOAT_EQ(clip.frame_rate, 120.0f);
  const Skeleton& s = r->characters[0].skeleton;
  for (const Channel& ch : clip.channels) {
    const Dof& dof = s.dof(s.FindDof(ch.target));
    if (!IsRotation(dof.kind)) continue;
    float worst = 0.0f;
    for (int k = 1; k < ch.curve.KeyCount(); ++k) {
      worst = std::max(worst, std::abs(ch.curve.key(k).value - ch.curve.key(k - 1).value));
    }
    // No 2 pi wraps and no Euler flips (a + pi, pi - b, c + pi) between
    // frames 1/120 s apart; near gimbal lock an angle may still swing fast.
    EXPECT_LT(worst, 0.9f * kPi) << ch.target;
  }
}

TEST(BvhImport, GuessesUnitsFromTheRestHeight) {
  EXPECT_EQ(GuessBvhScale(1.7f), 1.0f);
  EXPECT_FLOAT_EQ(GuessBvhScale(30.0f), 0.0254f / 0.45f);
  EXPECT_EQ(GuessBvhScale(170.0f), 0.01f);
  EXPECT_EQ(GuessBvhScale(1700.0f), 0.001f);
}

}  // namespace
}  // namespace kinevo::core
