// Export then import gives back every DOF within the export tolerance (0.1
// degree, 0.1 mm) at every frame, the same skeleton, and the clips' names,
// rates, durations and loop flags; bounce and elastic easing survive.
#include <gtest/gtest.h>

#include <cmath>

#include "core/io/gltf/gltf_export.h"
#include "core/io/gltf/gltf_import.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr double kRotTol = 0.1 * 3.14159265358979 / 180.0;
constexpr double kTransTol = 1e-4;

Channel MakeChannel(const std::string& target, std::vector<Key> keys) {
  Channel c;
  c.target = target;
  c.curve = Curve(std::move(keys));
  return c;
}

// A small humanoid-ish rig with every kind of joint: root with 6 DOFs, a
// 3-DOF joint with a rest rotation, 1- and 2-DOF joints, a DOF whose default
// is not zero, and an end joint without DOFs.
Skeleton Rig() {
  SkeletonBuilder s_builder;
  s_builder.AddJoint("hips", -1, {0.0f, 0.95f, 0.0f}, glm::quat(1, 0, 0, 0), RotationOrder::kZXY,
                     {{DofKind::kTranslateX, -10, 10, 0},
                      {DofKind::kTranslateY, -10, 10, 0},
                      {DofKind::kTranslateZ, -10, 10, 0},
                      {DofKind::kRotateX},
                      {DofKind::kRotateY},
                      {DofKind::kRotateZ}});
  s_builder.AddJoint("spine", 0, {0.0f, 0.15f, 0.02f},
                     glm::angleAxis(0.2f, glm::normalize(glm::vec3(1, 0.5f, 0.2f))),
                     RotationOrder::kYXZ,
                     {{DofKind::kRotateX}, {DofKind::kRotateY}, {DofKind::kRotateZ}});
  s_builder.AddJoint("l_thigh", 0, {0.1f, -0.05f, 0.0f}, glm::quat(1, 0, 0, 0), RotationOrder::kYZX,
                     {{DofKind::kRotateX, -2, 2, 0}, {DofKind::kRotateZ, -1, 1, 0.1f}});
  s_builder.AddJoint("l_knee", 2, {0.0f, -0.42f, 0.0f}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ,
                     {{DofKind::kRotateX, 0, 2.6f, 0}});
  s_builder.AddJoint("l_foot", 3, {0.0f, -0.42f, 0.05f}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ,
                     {});
  Skeleton s = s_builder.Build().value();
  EXPECT_TRUE(s.Validate().ok());
  return s;
}

Project RigProject() {
  Project p;
  p.name = "roundtrip";
  p.scene.AddCharacter("rig", Rig());
  Clip walk;
  walk.name = "walk";
  walk.character = "rig";
  walk.duration = 1.2f;
  walk.frame_rate = 30.0f;
  walk.loop = true;
  walk.channels.push_back(MakeChannel("hips.tz", {MakeKey(0, 0, Interpolation::kLinear),
                                                  MakeKey(1.2f, 1.5f, Interpolation::kLinear)}));
  walk.channels.push_back(
      MakeChannel("hips.ty", {MakeKey(0, 0), MakeKey(0.3f, 0.04f), MakeKey(0.6f, 0),
                              MakeKey(0.9f, 0.04f), MakeKey(1.2f, 0)}));
  walk.channels.push_back(
      MakeChannel("hips.ry", {MakeKey(0, -0.2f), MakeKey(0.6f, 0.2f), MakeKey(1.2f, -0.2f)}));
  walk.channels.push_back(
      MakeChannel("hips.rx", {MakeKey(0, 0.05f), MakeKey(0.6f, -0.05f), MakeKey(1.2f, 0.05f)}));
  walk.channels.push_back(
      MakeChannel("l_thigh.rx", {MakeKey(0, -0.6f), MakeKey(0.6f, 0.5f), MakeKey(1.2f, -0.6f)}));
  walk.channels.push_back(
      MakeChannel("l_thigh.rz", {MakeKey(0, 0.1f), MakeKey(0.6f, 0.2f), MakeKey(1.2f, 0.1f)}));
  walk.channels.push_back(MakeChannel("l_knee.rx", {MakeKey(0, 0.1f), MakeKey(0.3f, 1.2f),
                                                    MakeKey(0.8f, 0.05f), MakeKey(1.2f, 0.1f)}));
  walk.channels.push_back(
      MakeChannel("spine.rz", {MakeKey(0, 0.1f), MakeKey(0.6f, -0.1f), MakeKey(1.2f, 0.1f)}));
  walk.channels.push_back(MakeChannel("spine.rx", {MakeKey(0, 0.3f, Interpolation::kConstant),
                                                   MakeKey(0.5f, 0.1f, Interpolation::kConstant)}));
  p.clips.push_back(walk);

  Clip ease;
  ease.name = "ease";
  ease.character = "rig";
  ease.duration = 2.0f;
  ease.frame_rate = 60.0f;
  ease.channels.push_back(MakeChannel(
      "l_knee.rx", {MakeEasedKey(0, 0, {EasingFamily::kBounce, EasingMode::kOut}),
                    MakeKey(1.0f, 2.0f, Interpolation::kLinear),
                    MakeEasedKey(1.0f + 1e-3f, 2.0f, {EasingFamily::kElastic, EasingMode::kInOut}),
                    MakeKey(2.0f, 0.5f)}));
  ease.channels.push_back(MakeChannel(
      "spine.ry",
      {MakeEasedKey(0, -1.0f, {EasingFamily::kBack, EasingMode::kInOut}), MakeKey(2.0f, 1.0f)}));
  ease.channels.push_back(MakeChannel(
      "spine.rx",
      {MakeEasedKey(0, 0.4f, {EasingFamily::kElastic, EasingMode::kOut}), MakeKey(2.0f, -0.3f)}));
  ease.channels.push_back(MakeChannel(
      "hips.ty",
      {MakeEasedKey(0, 0.0f, {EasingFamily::kBounce, EasingMode::kIn}), MakeKey(2.0f, 0.3f)}));
  p.clips.push_back(ease);

  Clip spin;  // a fast full turn: quaternions wrap, Euler curves must not
  spin.name = "spin";
  spin.character = "rig";
  spin.duration = 1.0f;
  spin.frame_rate = 24.0f;
  spin.channels.push_back(MakeChannel(
      "hips.ry",
      {MakeKey(0, 0, Interpolation::kLinear), MakeKey(1.0f, 4.0f * kPi, Interpolation::kLinear)}));
  spin.channels.push_back(MakeChannel("spine.rx", {MakeKey(0, 0), MakeKey(1.0f, 2.5f)}));
  p.clips.push_back(spin);
  EXPECT_TRUE(p.Validate().ok()) << p.Validate().message();
  return p;
}

void ExpectSameMotion(const Project& original, const ImportResult& imported) {
  ASSERT_EQ(imported.characters.size(), 1u);
  const Skeleton& a = original.scene.characters[0].skeleton;
  const Skeleton& b = imported.characters[0].skeleton;
  EXPECT_EQ(imported.characters[0].name, "rig");
  ASSERT_EQ(a.JointCount(), b.JointCount());
  ASSERT_EQ(a.DofCount(), b.DofCount());
  for (int j = 0; j < a.JointCount(); ++j) {
    EXPECT_EQ(a.joint(j).name, b.joint(j).name);
    EXPECT_EQ(a.joint(j).parent, b.joint(j).parent);
    EXPECT_EQ(a.joint(j).order, b.joint(j).order);
    EXPECT_NEAR(glm::length(a.joint(j).rest_translation - b.joint(j).rest_translation), 0.0f,
                1e-6f);
    EXPECT_NEAR(std::abs(glm::dot(a.joint(j).rest_rotation, b.joint(j).rest_rotation)), 1.0f,
                1e-6f);
  }
  for (int d = 0; d < a.DofCount(); ++d) {
    EXPECT_EQ(a.dof(d).name, b.dof(d).name);
    EXPECT_EQ(a.dof(d).min, b.dof(d).min);
    EXPECT_EQ(a.dof(d).max, b.dof(d).max);
    EXPECT_EQ(a.dof(d).default_value, b.dof(d).default_value);
  }
  ASSERT_EQ(imported.clips.size(), original.clips.size());
  for (size_t c = 0; c < original.clips.size(); ++c) {
    const Clip& ca = original.clips[c];
    const Clip& cb = imported.clips[c];
    EXPECT_EQ(ca.name, cb.name);
    EXPECT_EQ(ca.frame_rate, cb.frame_rate);
    EXPECT_EQ(ca.duration, cb.duration);
    EXPECT_EQ(ca.loop, cb.loop);
    EXPECT_EQ(cb.character, "rig");
    ASSERT_TRUE(ValidateClip(cb, b).ok()) << ValidateClip(cb, b).message();
    Expected<BakedClip> ba = Bake(ca, a);
    Expected<BakedClip> bb = Bake(cb, b);
    ASSERT_TRUE(ba.ok() && bb.ok());
    ASSERT_EQ(ba->frame_count(), bb->frame_count());
    double worst_rot = 0, worst_trans = 0;
    for (int f = 0; f < ba->frame_count(); ++f) {
      for (int d = 0; d < a.DofCount(); ++d) {
        const double e = std::abs(static_cast<double>(ba->at(f, d)) - bb->at(f, d));
        if (IsRotation(a.dof(d).kind)) {
          worst_rot = std::max(worst_rot, e);
          EXPECT_LE(e, kRotTol) << ca.name << " frame " << f << " " << a.dof(d).name;
        } else {
          worst_trans = std::max(worst_trans, e);
          EXPECT_LE(e, kTransTol) << ca.name << " frame " << f << " " << a.dof(d).name;
        }
      }
    }
    ::testing::Test::RecordProperty(ca.name + "_max_rotation_error_deg",
                                    std::to_string(worst_rot * 180 / kPi));
  }
}

TEST(GltfRoundTrip, GlbGivesBackEveryDofWithinTolerance) {
  const Project p = RigProject();
  Expected<GltfDocument> doc = BuildGltf(p, {}, "", false);
  ASSERT_TRUE(doc.ok()) << doc.message();
  EXPECT_GT(doc->stats.resampled_channels, 0);
  EXPECT_GT(doc->stats.linear_channels, 0);
  EXPECT_GT(doc->stats.step_channels, 0);
  Expected<ImportResult> r = ImportGltfFromMemory(PackGlb(*doc), "roundtrip.glb");
  ASSERT_TRUE(r.ok()) << r.message();
  ExpectSameMotion(p, *r);
}

TEST(GltfRoundTrip, EmbeddedGltfGivesBackTheSame) {
  const Project p = RigProject();
  Expected<GltfDocument> doc = BuildGltf(p, {}, "", true);
  ASSERT_TRUE(doc.ok());
  Expected<ImportResult> r = ImportGltfFromMemory(doc->json, "roundtrip.gltf");
  ASSERT_TRUE(r.ok()) << r.message();
  ExpectSameMotion(p, *r);
}

TEST(GltfRoundTrip, SpinStaysContinuousAfterImport) {
  const Project p = RigProject();
  Expected<GltfDocument> doc = BuildGltf(p, {}, "", false);
  ASSERT_TRUE(doc.ok());
  Expected<ImportResult> r = ImportGltfFromMemory(PackGlb(*doc), "spin.glb");
  ASSERT_TRUE(r.ok());
  const Clip& spin = r->clips[2];
  const Skeleton& s = r->characters[0].skeleton;
  Expected<BakedClip> b = Bake(spin, s);
  ASSERT_TRUE(b.ok());
  const int ry = s.FindDof("hips.ry");
  // Two full turns come back as a curve from 0 to 4 pi, never wrapped.
  EXPECT_NEAR(b->at(b->frame_count() - 1, ry), 4.0f * kPi, 1e-3f);
  for (int f = 1; f < b->frame_count(); ++f)
    EXPECT_LT(std::abs(b->at(f, ry) - b->at(f - 1, ry)), 1.0f) << f;
}

TEST(GltfRoundTrip, GenericImportWithoutExtrasReproducesTheJointTransforms) {
  // Without Kinevo's extras every joint gets 3 rotations in the importer's
  // order; the model-space joint transforms must still match frame by frame.
  const Project p = RigProject();
  Expected<GltfDocument> doc = BuildGltf(p, {}, "", false);
  ASSERT_TRUE(doc.ok());
  GltfImportOptions options;
  options.use_kinevo_extras = false;
  options.order = RotationOrder::kZYX;
  Expected<ImportResult> r = ImportGltfFromMemory(PackGlb(*doc), "generic.glb", options);
  ASSERT_TRUE(r.ok()) << r.message();
  const Skeleton& a = p.scene.characters[0].skeleton;
  const Skeleton& b = r->characters[0].skeleton;
  ASSERT_EQ(b.JointCount(), a.JointCount());
  EXPECT_EQ(b.DofCount(), 3 * 5 + 3);  // rotations everywhere, translations on the root
  EXPECT_EQ(b.joint(2).order, RotationOrder::kZYX);
  for (size_t c = 0; c < p.clips.size(); ++c) {
    Expected<BakedClip> ba = Bake(p.clips[c], a);
    ASSERT_TRUE(ba.ok());
    // The imported clip may have inferred another frame rate: sample it at
    // the original's frame times.
    const std::vector<int> dof_channel = ResolveDofChannels(r->clips[c], b);
    std::vector<float> qb(b.DofCount());
    for (int f = 0; f < ba->frame_count(); ++f) {
      const float t = std::min(static_cast<float>(f / static_cast<double>(p.clips[c].frame_rate)),
                               p.clips[c].duration);
      SamplePose(r->clips[c], dof_channel, b, t, qb);
      const std::vector<glm::mat4> ga = a.Forward(ba->Pose(f));
      const std::vector<glm::mat4> gb = b.Forward(qb);
      for (int j = 0; j < a.JointCount(); ++j) {
        // Each joint may carry the export's 0.1 degree: a few mm at the foot.
        EXPECT_LT(glm::length(glm::vec3(ga[j][3]) - glm::vec3(gb[j][3])), 5e-3f)
            << p.clips[c].name << " " << f << " " << j;
        const glm::quat qa = glm::quat_cast(glm::mat3(ga[j])),
                        qb = glm::quat_cast(glm::mat3(gb[j]));
        EXPECT_GT(std::abs(glm::dot(qa, qb)), std::cos(0.5 * 2 * kRotTol * 5))
            << p.clips[c].name << " " << f << " " << j;
      }
    }
  }
}

}  // namespace
}  // namespace kinevo::core

// glTF has no modifiers: export writes the motion they make, baked to keys,
// so the imported clip plays what the modified clip played.
namespace kinevo::core {
namespace {

TEST(GltfRoundTrip, ModifiersAreExportedBakedIntoTheMotion) {
  Project p = RigProject();
  Clip& clip = p.clips[0];
  ASSERT_GE(clip.channels.size(), 2u);
  clip.channels[0].modifiers = {{NoiseModifier{0.05f, 0.1f, 0.0f, 7}}};
  clip.channels[1].modifiers = {{SteppedModifier{2.0f, 0.0f}},
                                {GeneratorModifier{{0.02f, 0.01f}, true}}};
  ASSERT_TRUE(p.Validate().ok()) << p.Validate().message();
  Expected<GltfDocument> doc = BuildGltf(p, {}, "", false);
  ASSERT_TRUE(doc.ok()) << doc.message();
  Expected<ImportResult> r = ImportGltfFromMemory(PackGlb(*doc), "modified.glb");
  ASSERT_TRUE(r.ok()) << r.message();
  for (const Channel& ch : r->clips[0].channels) EXPECT_TRUE(ch.modifiers.empty());
  ExpectSameMotion(p, *r);
}

}  // namespace
}  // namespace kinevo::core
