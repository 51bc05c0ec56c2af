// glTF export: document structure, key plans (STEP / LINEAR / resampled),
// tolerances, the GLB container and files on disk. Round trips through the
// importer are in gltf_roundtrip_test.cpp.
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/io/gltf/gltf_export.h"
#include "core/io/gltf/key_reduction.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core {
namespace {

using Json = nlohmann::json;
constexpr float kPi = 3.14159265358979f;
constexpr float kDeg = kPi / 180.0f;

Skeleton TestSkeleton() {
  SkeletonBuilder s_builder;
  s_builder.AddJoint("hips", -1, {0.0f, 1.0f, 0.0f}, glm::quat(1, 0, 0, 0), RotationOrder::kZXY,
                     {{DofKind::kTranslateX, -10, 10, 0},
                      {DofKind::kTranslateY, -10, 10, 0},
                      {DofKind::kTranslateZ, -10, 10, 0},
                      {DofKind::kRotateX},
                      {DofKind::kRotateY},
                      {DofKind::kRotateZ}});
  s_builder.AddJoint("spine", 0, {0.0f, 0.2f, 0.0f},
                     glm::angleAxis(0.3f, glm::normalize(glm::vec3(1, 2, 0))), RotationOrder::kXYZ,
                     {{DofKind::kRotateX}, {DofKind::kRotateY}, {DofKind::kRotateZ}});
  s_builder.AddJoint("arm", 1, {0.2f, 0.3f, 0.0f}, glm::quat(1, 0, 0, 0), RotationOrder::kYZX,
                     {{DofKind::kRotateZ, -3.0f, 3.0f, 0.25f}});
  s_builder.AddJoint("hand", 2, {0.3f, 0.0f, 0.0f}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ, {});
  Skeleton s = s_builder.Build().value();
  EXPECT_TRUE(s.Validate().ok());
  return s;
}

Channel MakeChannel(const std::string& target, std::vector<Key> keys) {
  Channel c;
  c.target = target;
  c.curve = Curve(std::move(keys));
  return c;
}

Project TestProject() {
  Project p;
  p.name = "test";
  p.scene.AddCharacter("dummy", TestSkeleton());
  {
    Clip c;
    c.name = "steps";
    c.character = "dummy";
    c.duration = 1.0f;
    c.frame_rate = 30.0f;
    c.channels.push_back(MakeChannel("hips.ty", {MakeKey(0.0f, 0.0f, Interpolation::kConstant),
                                                 MakeKey(0.5f, 0.2f, Interpolation::kConstant),
                                                 MakeKey(1.0f, 0.1f, Interpolation::kConstant)}));
    p.clips.push_back(c);
  }
  {
    Clip c;
    c.name = "linear";
    c.character = "dummy";
    c.duration = 2.0f;
    c.frame_rate = 24.0f;
    c.channels.push_back(MakeChannel("arm.rz", {MakeKey(0.0f, 0.0f, Interpolation::kLinear),
                                                MakeKey(1.0f, 1.0f, Interpolation::kLinear),
                                                MakeKey(2.0f, -0.2f, Interpolation::kLinear)}));
    c.channels.push_back(MakeChannel("hips.tx", {MakeKey(0.0f, 0.0f, Interpolation::kLinear),
                                                 MakeKey(2.0f, 3.0f, Interpolation::kLinear)}));
    p.clips.push_back(c);
  }
  {
    Clip c;
    c.name = "bounce";
    c.character = "dummy";
    c.duration = 1.5f;
    c.frame_rate = 60.0f;
    c.channels.push_back(MakeChannel(
        "spine.rx", {MakeEasedKey(0.0f, 0.0f, {EasingFamily::kBounce, EasingMode::kOut}),
                     MakeKey(1.5f, 1.2f, Interpolation::kLinear)}));
    c.channels.push_back(
        MakeChannel("spine.ry", {MakeKey(0.0f, -0.4f), MakeKey(0.7f, 0.6f), MakeKey(1.5f, 0.1f)}));
    c.channels.push_back(MakeChannel(
        "hips.rz", {MakeEasedKey(0.0f, 0.0f, {EasingFamily::kElastic, EasingMode::kOut}),
                    MakeKey(1.5f, 0.5f, Interpolation::kLinear)}));
    p.clips.push_back(c);
  }
  EXPECT_TRUE(p.Validate().ok()) << p.Validate().message();
  return p;
}

Json Parse(const GltfDocument& doc) {
  return Json::parse(doc.json);
}

const Json& Animation(const Json& j, const std::string& name) {
  for (const Json& a : j["animations"]) {
    if (a["name"] == name) return a;
  }
  static const Json kNone;
  ADD_FAILURE() << "no animation " << name;
  return kNone;
}

// The sampler of the channel that targets node `node` along `path`.
const Json& SamplerFor(const Json& anim, int node, const std::string& path) {
  for (const Json& c : anim["channels"]) {
    if (c["target"]["node"] == node && c["target"]["path"] == path)
      return anim["samplers"][c["sampler"].get<int>()];
  }
  static const Json kNone;
  ADD_FAILURE() << "no channel for node " << node << " " << path;
  return kNone;
}

int Count(const Json& j, int accessor) {
  return j["accessors"][accessor]["count"].get<int>();
}

TEST(GltfExport, WritesNodesSkinMeshAndOneAnimationPerClip) {
  const Project p = TestProject();
  Expected<GltfDocument> doc = BuildGltf(p, {}, "", false);
  ASSERT_TRUE(doc.ok()) << doc.message();
  const Json j = Parse(*doc);
  EXPECT_EQ(j["asset"]["version"], "2.0");
  // The character's root node, its 4 joints, the figure node.
  ASSERT_EQ(j["nodes"].size(), 6u);
  EXPECT_EQ(j["nodes"][0]["name"], p.scene.characters[0].name);
  EXPECT_EQ(j["nodes"][0]["children"], Json::array({1}));
  EXPECT_EQ(j["nodes"][1]["name"], "hips");
  EXPECT_EQ(j["nodes"][1]["children"], Json::array({2}));
  EXPECT_EQ(j["nodes"][3]["name"], "arm");
  // Rest TRS = local transform with DOFs at their defaults: arm.rz = 0.25 about Z.
  const Json& r = j["nodes"][3]["rotation"];
  EXPECT_NEAR(r[2].get<double>(), std::sin(0.125), 1e-6);
  EXPECT_NEAR(r[3].get<double>(), std::cos(0.125), 1e-6);
  EXPECT_NEAR(j["nodes"][2]["translation"][1].get<double>(), 0.2, 1e-7);
  ASSERT_EQ(j["skins"].size(), 1u);
  EXPECT_EQ(j["skins"][0]["joints"], Json::array({1, 2, 3, 4}));
  EXPECT_EQ(j["skins"][0]["skeleton"], 0);
  EXPECT_EQ(Count(j, j["skins"][0]["inverseBindMatrices"].get<int>()), 4);
  EXPECT_EQ(j["nodes"][5]["skin"], 0);
  EXPECT_EQ(j["nodes"][5]["mesh"], 0);
  EXPECT_EQ(j["scenes"][0]["nodes"], Json::array({0, 5}));
  // One animation per clip, named after it, never merged.
  ASSERT_EQ(j["animations"].size(), 3u);
  EXPECT_EQ(j["animations"][0]["name"], "steps");
  EXPECT_EQ(j["animations"][1]["name"], "linear");
  EXPECT_EQ(j["animations"][2]["name"], "bounce");
  EXPECT_EQ(doc->stats.animations, 3);
  // Every joint with rotational DOFs gets a rotation channel, the root a translation one.
  EXPECT_EQ(j["animations"][0]["channels"].size(), 4u);
  EXPECT_EQ(j["animations"][0]["extras"]["kinevo"]["frame_rate"], 30.0);
  EXPECT_EQ(j["buffers"][0]["byteLength"].get<size_t>(), doc->bin.size());
  EXPECT_EQ(doc->bin.size() % 4, 0u);
}

TEST(GltfExport, InverseBindMatricesInvertTheRestPose) {
  const Project p = TestProject();
  Expected<GltfDocument> doc = BuildGltf(p, {}, "", false);
  ASSERT_TRUE(doc.ok());
  const Json j = Parse(*doc);
  const Json& acc = j["accessors"][j["skins"][0]["inverseBindMatrices"].get<int>()];
  const Json& view = j["bufferViews"][acc["bufferView"].get<int>()];
  const Skeleton& s = p.scene.characters[0].skeleton;
  const std::vector<glm::mat4> bind = s.Forward(s.DefaultPose());
  for (int joint = 0; joint < 4; ++joint) {
    glm::mat4 ibm;
    std::memcpy(&ibm, doc->bin.data() + view["byteOffset"].get<size_t>() + joint * 64, 64);
    const glm::mat4 id = bind[joint] * ibm;
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) EXPECT_NEAR(id[c][r], c == r ? 1.0f : 0.0f, 1e-5f) << joint;
    }
    EXPECT_EQ(ibm[0][3], 0.0f);
    EXPECT_EQ(ibm[3][3], 1.0f);
  }
}

TEST(GltfExport, ConstantCurvesBecomeStepKeysAtTheCurveKeys) {
  Expected<GltfDocument> doc = BuildGltf(TestProject(), {}, "", false);
  ASSERT_TRUE(doc.ok());
  const Json j = Parse(*doc);
  const Json& s = SamplerFor(Animation(j, "steps"), 1, "translation");
  EXPECT_EQ(s["interpolation"], "STEP");
  const Json& in = j["accessors"][s["input"].get<int>()];
  EXPECT_EQ(in["count"], 3);  // keys at 0, 0.5, 1.0
  EXPECT_EQ(in["min"][0], 0.0);
  EXPECT_EQ(in["max"][0], 1.0);
  // Joints the clip does not move hold still with two STEP keys.
  EXPECT_EQ(SamplerFor(Animation(j, "steps"), 2, "rotation")["interpolation"], "STEP");
}

TEST(GltfExport, LinearSingleDofRotationStaysExactLinearKeys) {
  GltfExportOptions options;
  options.clips = {"linear"};
  options.nlerp_tolerance = 0.0f;  // no splits for clients that nlerp (tested below)
  Expected<GltfDocument> doc = BuildGltf(TestProject(), options, "", false);
  ASSERT_TRUE(doc.ok());
  const Json j = Parse(*doc);
  const Json& anim = Animation(j, "linear");
  const Json& arm = SamplerFor(anim, 3, "rotation");
  EXPECT_EQ(arm["interpolation"], "LINEAR");
  EXPECT_EQ(Count(j, arm["input"].get<int>()), 3);  // 0, 1, 2 s: no resampling
  const Json& hips = SamplerFor(anim, 1, "translation");
  EXPECT_EQ(hips["interpolation"], "LINEAR");
  EXPECT_EQ(Count(j, hips["input"].get<int>()), 2);
  EXPECT_LT(doc->stats.max_rotation_error, 1e-5);
  EXPECT_EQ(doc->stats.resampled_channels, 0);
}

TEST(GltfExport, EasingIsResampledAndReducedWithinTolerance) {
  GltfExportOptions options;
  options.clips = {"bounce"};
  options.nlerp_tolerance = 0.0f;  // the reduction alone, as the tolerance allows
  options.position_tolerance = 0.0f;
  Expected<GltfDocument> doc = BuildGltf(TestProject(), options, "", false);
  ASSERT_TRUE(doc.ok());
  const Json j = Parse(*doc);
  ASSERT_EQ(j["animations"].size(), 1u);
  const Json& spine = SamplerFor(j["animations"][0], 2, "rotation");
  EXPECT_EQ(spine["interpolation"], "LINEAR");
  const int keys = Count(j, spine["input"].get<int>());
  // 1.5 s at 60 fps = 91 frames; bounce and bezier need many but not all.
  EXPECT_GT(keys, 10);
  EXPECT_LT(keys, 91);
  EXPECT_EQ(doc->stats.resampled_channels, 2);  // spine and hips rotations
  EXPECT_LE(doc->stats.max_rotation_error, options.rotation_tolerance);
  EXPECT_GT(doc->stats.max_rotation_error, 0.0);
}

TEST(GltfExport, TighterToleranceKeepsMoreKeys) {
  GltfExportOptions loose, tight;
  loose.clips = tight.clips = {"bounce"};
  loose.rotation_tolerance = 1.0f * kDeg;
  tight.rotation_tolerance = 0.01f * kDeg;
  Expected<GltfDocument> a = BuildGltf(TestProject(), loose, "", false);
  Expected<GltfDocument> b = BuildGltf(TestProject(), tight, "", false);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT(a->stats.keys, b->stats.keys);
  EXPECT_LE(a->stats.max_rotation_error, 1.0f * kDeg);
  EXPECT_LE(b->stats.max_rotation_error, 0.01f * kDeg);
}

TEST(GltfExport, RefusesUnknownClipsAndExtensions) {
  GltfExportOptions options;
  options.clips = {"nope"};
  Expected<GltfDocument> doc = BuildGltf(TestProject(), options, "", false);
  ASSERT_FALSE(doc.ok());
  EXPECT_NE(doc.message().find("'nope'"), std::string::npos);
  const Status s = ExportGltf(TestProject(), {}, "/tmp/kinevo_out.fbx");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(".fbx"), std::string::npos);
}

TEST(GltfExport, GlbContainerIsAlignedAndSelfConsistent) {
  Expected<GltfDocument> doc = BuildGltf(TestProject(), {}, "", false);
  ASSERT_TRUE(doc.ok());
  const std::string glb = PackGlb(*doc);
  auto u32 = [&](size_t at) {
    uint32_t v;
    std::memcpy(&v, glb.data() + at, 4);
    return v;
  };
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_EQ(u32(4), 2u);
  EXPECT_EQ(u32(8), glb.size());
  const uint32_t json_len = u32(12);
  EXPECT_EQ(json_len % 4, 0u);
  EXPECT_EQ(u32(16), 0x4E4F534Au);
  const size_t bin_at = 20 + json_len;
  EXPECT_EQ(u32(bin_at), doc->bin.size());
  EXPECT_EQ(u32(bin_at + 4), 0x004E4942u);
  EXPECT_EQ(bin_at + 8 + doc->bin.size(), glb.size());
}

TEST(GltfExport, WritesGltfWithBinBesideAndEmbedded) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("kinevo_gltf_export_test_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Project p = TestProject();
  ASSERT_TRUE(ExportGltf(p, {}, (dir / "my clip.gltf").string()).ok());
  EXPECT_TRUE(std::filesystem::exists(dir / "my clip.bin"));
  std::ifstream in(dir / "my clip.gltf");
  const Json j = Json::parse(in);
  EXPECT_EQ(j["buffers"][0]["uri"], "my%20clip.bin");
  EXPECT_EQ(std::filesystem::file_size(dir / "my clip.bin"),
            j["buffers"][0]["byteLength"].get<size_t>());

  GltfExportOptions embed;
  embed.embed_buffers = true;
  ASSERT_TRUE(ExportGltf(p, embed, (dir / "embedded.gltf").string()).ok());
  std::ifstream in2(dir / "embedded.gltf");
  const Json e = Json::parse(in2);
  EXPECT_EQ(
      e["buffers"][0]["uri"].get<std::string>().rfind("data:application/octet-stream;base64,", 0),
      0u);
  EXPECT_FALSE(std::filesystem::exists(dir / "embedded.bin"));

  GltfExportStats stats;
  ASSERT_TRUE(ExportGltf(p, {}, (dir / "all.GLB").string(), &stats).ok());
  EXPECT_EQ(stats.animations, 3);
  std::filesystem::remove_all(dir);
}

TEST(KeyReduction, StraightRunsCollapseToTheirEnds) {
  std::vector<float> t, v;
  for (int i = 0; i <= 100; ++i) {
    t.push_back(i * 0.01f);
    v.push_back(i <= 50 ? 2.0f * t.back() : 1.0f);  // a ramp then a hold
  }
  const std::vector<int> kept = ReduceScalarSamples(t, v, 1e-5f);
  EXPECT_EQ(kept, (std::vector<int>{0, 50, 100}));
}

TEST(KeyReduction, SlerpReductionRespectsTheAngle) {
  std::vector<float> t;
  std::vector<glm::quat> q;
  for (int i = 0; i <= 60; ++i) {
    t.push_back(i / 60.0f);
    // A wobble about X on top of a steady turn about Y.
    q.push_back(glm::angleAxis(t.back() * 2.0f, glm::vec3(0, 1, 0)) *
                glm::angleAxis(0.2f * std::sin(12.0f * t.back()), glm::vec3(1, 0, 0)));
  }
  const float tol = 0.1f * kDeg;
  const std::vector<int> kept = ReduceSlerpSamples(t, q, tol);
  ASSERT_GE(kept.size(), 3u);
  EXPECT_LT(kept.size(), 61u);
  for (size_t s = 0; s + 1 < kept.size(); ++s) {
    for (int i = kept[s]; i <= kept[s + 1]; ++i) {
      const float u = (t[i] - t[kept[s]]) / (t[kept[s + 1]] - t[kept[s]]);
      const glm::quat r = GltfSlerp(q[kept[s]], q[kept[s + 1]], u);
      const float angle = 2.0f * std::acos(std::min(1.0f, std::abs(glm::dot(r, q[i]))));
      EXPECT_LE(angle, tol * 1.001f) << i;
    }
  }
}

// The reduction steps the slerp angle along a uniform grid; samples off the
// grid (a clip whose duration ends between frames, uneven capture times) must
// be checked at their true times.
TEST(KeyReduction, SlerpReductionRespectsTheAngleOnAnUnevenGrid) {
  std::vector<float> t;
  std::vector<glm::quat> q;
  for (int i = 0; i <= 90; ++i) {
    t.push_back((i + 0.4f * std::sin(0.7f * i)) / 60.0f);
    q.push_back(glm::angleAxis(t.back() * 5.0f, glm::vec3(0, 1, 0)) *
                glm::angleAxis(0.4f * std::sin(9.0f * t.back()), glm::vec3(1, 0, 0)));
  }
  t.back() = t[t.size() - 2] + 0.3f / 60.0f;  // a shortened last frame
  const float tol = 0.1f * kDeg;
  const std::vector<int> kept = ReduceSlerpSamples(t, q, tol);
  ASSERT_GE(kept.size(), 3u);
  EXPECT_LT(kept.size(), 91u);
  for (size_t s = 0; s + 1 < kept.size(); ++s) {
    for (int i = kept[s]; i <= kept[s + 1]; ++i) {
      const float u = (t[i] - t[kept[s]]) / (t[kept[s + 1]] - t[kept[s]]);
      const glm::quat r = GltfSlerp(q[kept[s]], q[kept[s + 1]], u);
      const float angle = 2.0f * std::acos(std::min(1.0f, std::abs(glm::dot(r, q[i]))));
      EXPECT_LE(angle, tol * 1.001f) << i;
    }
  }
}

TEST(KeyReduction, SamplesMarkedKeepAreKeptAndSplitTheRuns) {
  std::vector<float> t, v;
  std::vector<char> keep(101, 0);
  for (int i = 0; i <= 100; ++i) {
    t.push_back(i * 0.01f);
    v.push_back(3.0f * t.back());  // one straight run
  }
  keep[17] = keep[60] = 1;
  EXPECT_EQ(ReduceScalarSamples(t, v, 1e-5f, keep), (std::vector<int>{0, 17, 60, 100}));
}

TEST(KeyReduction, SlerpSegmentMatchesGltfSlerpBitForBit) {
  const glm::quat a = glm::angleAxis(0.3f, glm::normalize(glm::vec3(1, 2, 0.5f)));
  const glm::quat b =
      -glm::angleAxis(1.9f, glm::normalize(glm::vec3(-0.2f, 1, 0.7f)));  // other hemisphere
  const glm::quat c =
      glm::normalize(a + glm::quat(0, 1e-7f, 0, 0));  // nearly equal: the lerp branch
  for (const auto& [p, r] : {std::pair{a, b}, std::pair{a, c}}) {
    const GltfSlerpSegment segment(p, r);
    for (float u : {0.0f, 0.125f, 0.5f, 0.77f, 1.0f}) {
      const glm::quat x = segment.At(u), y = GltfSlerp(p, r, u);
      EXPECT_EQ(x.x, y.x);
      EXPECT_EQ(x.y, y.y);
      EXPECT_EQ(x.z, y.z);
      EXPECT_EQ(x.w, y.w);
    }
  }
}

TEST(KeyReduction, CubicSplineMatchesHermiteAtEndsAndTangents) {
  EXPECT_FLOAT_EQ(GltfCubicSpline(1.0f, 5.0f, -3.0f, 2.0f, 0.5f, 0.0f), 1.0f);
  EXPECT_FLOAT_EQ(GltfCubicSpline(1.0f, 5.0f, -3.0f, 2.0f, 0.5f, 1.0f), 2.0f);
  // Midpoint: (v0 + v1) / 2 + dt (b0 - a1) / 8.
  EXPECT_FLOAT_EQ(GltfCubicSpline(1.0f, 5.0f, -3.0f, 2.0f, 0.5f, 0.5f), 1.5f + 0.5f * 8.0f / 8.0f);
}

}  // namespace
}  // namespace kinevo::core
