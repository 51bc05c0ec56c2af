// Assimp import (FBX, Collada, DirectX): the refused files first, then the
// hand-written Collada file whose motion is known exactly, then Blender FBX
// files checked against Assimp's own node transforms, then the real
// captures of tests/data/captures.
#include "core/io/assimp/assimp_import.h"

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "core/base/atomic_file.h"
#include "core/io/bvh/bvh_import.h"
#include "core/io/import_worker.h"
#include "core/io/motion_file.h"
#include "core/project/project_io.h"
#include "tests/support/temp_dir.h"

namespace kinevo::core {
namespace {

const std::string kData = KINEVO_TEST_DATA_DIR;
constexpr float kDeg = 3.14159265358979f / 180.0f;

std::vector<std::string> JointNames(const Skeleton& s) {
  std::vector<std::string> names;
  for (const Joint& j : s.Joints()) names.push_back(j.name);
  return names;
}

float Value(const ImportResult& r, const std::string& dof, int frame) {
  const Clip& clip = r.clips.at(0);
  const int c = clip.FindChannel(dof);
  EXPECT_GE(c, 0) << dof;
  if (c < 0) return NAN;
  return clip.channels[c].curve.key(frame).value;
}

// --- refused files ---

TEST(AssimpImport, RefusesAnEmptyFile) {
  auto r = ImportAssimpFromMemory("", "empty.fbx");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "empty.fbx: the file is empty");
}

TEST(AssimpImport, RefusesGarbageWithAssimpsReason) {
  auto r = ImportAssimpFromMemory("this is not a model", "notes.dae");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message().rfind("notes.dae: Assimp could not read it: ", 0), 0u) << r.message();
  EXPECT_GT(r.message().size(), std::string("notes.dae: Assimp could not read it: ").size());
}

TEST(AssimpImport, RefusesAFileBeyondTheSizeLimit) {
  AssimpImportOptions options;
  options.max_file_bytes = 4;
  auto r = ImportAssimpFromMemory("<COLLADA/>", "big.dae", options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "big.dae: larger than the limit of 4 bytes");
}

TEST(AssimpImport, RefusesAMissingFileNamingIt) {
  auto r = ImportAssimp(kData + "/assimp/no_such_file.fbx");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("no_such_file.fbx"), std::string::npos) << r.message();
}

// A Collada scene with one animated node that carries a mesh and no bones is
// a rigid-object animation: its node is the skeleton. Without any animation
// or bone there is nothing to import.
const char* kStaticCollada = R"(<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_visual_scenes><visual_scene id="s"><node id="a" name="lonely"/></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>)";

TEST(AssimpImport, RefusesAFileWithoutSkeletonOrAnimation) {
  auto r = ImportAssimpFromMemory(kStaticCollada, "static.dae");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(),
            "static.dae: the file holds no skeleton (no mesh has bones and no node is animated)");
}

// three_joints.dae with one key made infinite: the message names the
// animation's channel and the key.
TEST(AssimpImport, RefusesANonFiniteKeyNamingTheChannel) {
  auto text = ReadFile(kData + "/assimp/three_joints.dae");
  ASSERT_TRUE(text.ok());
  std::string bad = *text;
  const std::string good_keys = "0 45 90";
  const size_t at = bad.find(good_keys);
  ASSERT_NE(at, std::string::npos);
  bad.replace(at, good_keys.size(), "0 45 1e400");
  auto r = ImportAssimpFromMemory(bad, "three_joints.dae");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message().rfind("three_joints.dae animation '", 0), 0u) << r.message();
  EXPECT_NE(r.message().find("channel 'knee': rotation key 2 is not finite"), std::string::npos)
      << r.message();
}

// An accessor that reads more values than its array declares: Assimp 5.2
// (Debian's build keeps ai_assert) would abort the process; found by
// assimp_fuzz, kept in tests/fuzz/regressions/assimp_fuzz/.
TEST(AssimpImport, RefusesAnAccessorLongerThanItsArray) {
  auto text = ReadFile(kData + "/assimp/three_joints.dae");
  ASSERT_TRUE(text.ok());
  std::string bad = *text;
  const std::string array = "id=\"hip_move_in_array\" count=\"3\"";
  const size_t at = bad.find(array);
  ASSERT_NE(at, std::string::npos);
  bad.replace(at, array.size(), "id=\"hip_move_in_array\" count=\"2\"");
  auto r = ImportAssimpFromMemory(bad, "short_array.dae");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(),
            "short_array.dae accessor of '#hip_move_in_array': 3 x 1 values from 0, the array "
            "holds 2");
}

TEST(AssimpImport, RefusesAFileAboveTheJointLimit) {
  AssimpImportOptions options;
  options.max_joints = 2;
  auto r = ImportAssimp(kData + "/assimp/three_joints.dae", options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "three_joints.dae node 'foot': more than 2 joints");
}

TEST(AssimpImport, RefusesAnAnimationLongerThanTheLimit) {
  AssimpImportOptions options;
  options.max_duration = 0.5;
  auto r = ImportAssimp(kData + "/assimp/three_joints.dae", options);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("lasts 1.000000 s, more than the limit of 0.500000 s"),
            std::string::npos)
      << r.message();
}

// --- the hand-written Collada file (numbers from its comment) ---

TEST(AssimpImport, ColladaSkeletonAndRate) {
  auto r = ImportAssimp(kData + "/assimp/three_joints.dae");
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->characters.size(), 1u);
  const Skeleton& s = r->characters[0].skeleton;
  EXPECT_EQ(r->characters[0].name, "three_joints");
  EXPECT_EQ(JointNames(s), (std::vector<std::string>{"hip", "knee", "foot"}));
  ASSERT_EQ(r->clips.size(), 1u);
  // Keys every 0.5 s are sampled at 24 fps: 25 frames over 1 s.
  EXPECT_FLOAT_EQ(r->clips[0].frame_rate, 24.0f);
  EXPECT_FLOAT_EQ(r->clips[0].duration, 1.0f);
  EXPECT_EQ(r->clips[0].channels[0].curve.keys().size(), 25u);
  // Z up and centimetres: the hip stands 0.9 m above the foot along +Y.
  const std::vector<glm::mat4> rest = s.Forward(s.DefaultPose());
  EXPECT_NEAR(rest[0][3].y - rest[2][3].y, 0.9f, 1e-5f);
  EXPECT_NEAR(rest[2][3].x, 0.0f, 1e-5f);
  EXPECT_NEAR(rest[2][3].z, 0.0f, 1e-5f);
}

TEST(AssimpImport, ColladaValuesAtFrames) {
  auto r = ImportAssimp(kData + "/assimp/three_joints.dae");
  ASSERT_TRUE(r.ok()) << r.message();
  // The knee's 0 -> 45 -> 90 degree key track, linear, at 24 fps.
  EXPECT_NEAR(Value(*r, "knee.rx", 0), 0.0f, 1e-5f);
  EXPECT_NEAR(Value(*r, "knee.rx", 6), 22.5f * kDeg, 1e-5f);
  EXPECT_NEAR(Value(*r, "knee.rx", 12), 45.0f * kDeg, 1e-5f);
  EXPECT_NEAR(Value(*r, "knee.rx", 24), 90.0f * kDeg, 1e-5f);
  EXPECT_NEAR(Value(*r, "knee.ry", 12), 0.0f, 1e-5f);
  EXPECT_NEAR(Value(*r, "knee.rz", 12), 0.0f, 1e-5f);
  // The hip's 10 cm along the file's +Y is 0.1 m along Kinevo's -Z once Z
  // up has become Y up.
  EXPECT_NEAR(Value(*r, "hip.tz", 12), -0.05f, 1e-6f);
  EXPECT_NEAR(Value(*r, "hip.tz", 24), -0.10f, 1e-6f);
  EXPECT_NEAR(Value(*r, "hip.ty", 24), 0.0f, 1e-6f);
  // The foot, without a channel, has no DOFs.
  const Skeleton& s = r->characters[0].skeleton;
  EXPECT_EQ(s.joint(s.FindJoint("foot")).rotation_dof[0], -1);
}

// --- Blender FBX files and their Collada export, against Assimp itself ---

// The global position of every node at `tick`, from Assimp's keys (linear
// positions, slerped rotations), in the file's units.
std::map<std::string, glm::dvec3> AssimpPositions(const aiScene& scene, double tick) {
  std::map<std::string, const aiNodeAnim*> channels;
  const aiAnimation* anim = scene.mAnimations[0];
  for (unsigned c = 0; c < anim->mNumChannels; ++c)
    channels[anim->mChannels[c]->mNodeName.C_Str()] = anim->mChannels[c];
  std::map<std::string, glm::dvec3> out;
  std::function<void(const aiNode*, const aiMatrix4x4&)> walk = [&](const aiNode* n,
                                                                    const aiMatrix4x4& parent) {
    aiMatrix4x4 local = n->mTransformation;
    auto it = channels.find(n->mName.C_Str());
    if (it != channels.end()) {
      const aiNodeAnim* ch = it->second;
      aiVector3D s, p;
      aiQuaternion q;
      local.Decompose(s, q, p);
      auto lerp = [&](const aiVectorKey* k, unsigned count, aiVector3D v) {
        if (count == 0) return v;
        unsigned i = 0;
        while (i + 1 < count && k[i + 1].mTime <= tick) ++i;
        if (i + 1 >= count || tick <= k[i].mTime) return k[i].mValue;
        const float u = static_cast<float>((tick - k[i].mTime) / (k[i + 1].mTime - k[i].mTime));
        return k[i].mValue + (k[i + 1].mValue - k[i].mValue) * u;
      };
      p = lerp(ch->mPositionKeys, ch->mNumPositionKeys, p);
      s = lerp(ch->mScalingKeys, ch->mNumScalingKeys, s);
      if (ch->mNumRotationKeys > 0) {
        const aiQuatKey* k = ch->mRotationKeys;
        unsigned i = 0;
        while (i + 1 < ch->mNumRotationKeys && k[i + 1].mTime <= tick) ++i;
        if (i + 1 >= ch->mNumRotationKeys || tick <= k[i].mTime) {
          q = k[i].mValue;
        } else {
          const float u = static_cast<float>((tick - k[i].mTime) / (k[i + 1].mTime - k[i].mTime));
          aiQuaternion::Interpolate(q, k[i].mValue, k[i + 1].mValue, u);
        }
      }
      local = aiMatrix4x4(s, q.Normalize(), p);
    }
    const aiMatrix4x4 global = parent * local;
    out[n->mName.C_Str()] = {global.a4, global.b4, global.c4};
    for (unsigned c = 0; c < n->mNumChildren; ++c) walk(n->mChildren[c], global);
  };
  walk(scene.mRootNode, aiMatrix4x4());
  return out;
}

// Kinevo's FK of the imported clip at `frame` puts every joint where
// Assimp's own transforms do, scaled to metres by `metres_per_unit`.
void ExpectSameMotionAsAssimp(const std::string& path, int frame, double metres_per_unit) {
  auto r = ImportAssimp(path);
  ASSERT_TRUE(r.ok()) << r.message();
  const Skeleton& s = r->characters[0].skeleton;
  auto baked = Bake(r->clips[0], s);
  ASSERT_TRUE(baked.ok()) << baked.message();
  ASSERT_LT(frame, baked->frame_count());
  const std::vector<float> q(
      baked->values().begin() + frame * baked->channel_count(),
      baked->values().begin() + frame * baked->channel_count() + s.DofCount());
  const std::vector<glm::mat4> fk = s.Forward(q);

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  const double tps = scene->mAnimations[0]->mTicksPerSecond;
  const auto expected = AssimpPositions(*scene, frame / r->clips[0].frame_rate * tps);
  for (int j = 0; j < s.JointCount(); ++j) {
    const glm::dvec3 want = expected.at(s.joint(j).name) * metres_per_unit;
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_NEAR(fk[j][3][axis], want[axis], 2e-4)
          << path << " joint " << s.joint(j).name << " frame " << frame << " axis " << axis;
    }
  }
}

TEST(AssimpImport, FbxSkeletonFramesAndRate) {
  auto r = ImportAssimp(kData + "/assimp/huesitos.fbx");
  ASSERT_TRUE(r.ok()) << r.message();
  const Skeleton& s = r->characters[0].skeleton;
  EXPECT_EQ(JointNames(s),
            (std::vector<std::string>{"Armature", "Bone", "Bone.001", "Bone.002", "Bone.004",
                                      "Bone.005", "Bone.006", "Bone.006_end", "Bone.003",
                                      "Bone.007", "Bone.008", "Bone.008_end"}));
  // 39 frames of animation at the file's 25 fps: 40 frames.
  EXPECT_FLOAT_EQ(r->clips[0].frame_rate, 25.0f);
  EXPECT_EQ(r->clips[0].channels[0].curve.keys().size(), 40u);
  EXPECT_NEAR(r->clips[0].duration, 39.0f / 25.0f, 1e-6f);
  // The skinned cylinder is reported, not imported.
  bool skin_warned = false;
  for (const std::string& w : r->warnings)
    skin_warned |= w ==
                   "huesitos.fbx: 1 skinned mesh(es) not imported (Kinevo draws characters "
                   "as figures); the skeleton and animation are";
  EXPECT_TRUE(skin_warned);
}

TEST(AssimpImport, FbxMotionMatchesAssimpsTransforms) {
  // UnitScaleFactor 1: centimetres.
  for (int frame : {0, 10, 23, 39})
    ExpectSameMotionAsAssimp(kData + "/assimp/huesitos.fbx", frame, 0.01);
  for (int frame : {0, 7, 20})
    ExpectSameMotionAsAssimp(kData + "/assimp/animation_with_skeleton.fbx", frame, 0.01);
}

TEST(AssimpImport, ColladaExportOfTheFbxFileImportsTheSameSkeleton) {
  auto fbx = ImportAssimp(kData + "/assimp/huesitos.fbx");
  auto dae = ImportAssimp(kData + "/assimp/huesitos.dae");
  ASSERT_TRUE(fbx.ok()) << fbx.message();
  ASSERT_TRUE(dae.ok()) << dae.message();
  EXPECT_EQ(JointNames(dae->characters[0].skeleton), JointNames(fbx->characters[0].skeleton));
  // Assimp 5.2's Collada exporter wrote the FBX's frame numbers as seconds:
  // the file lasts 39 s with a key a second, sampled at 24 fps.
  EXPECT_FLOAT_EQ(dae->clips[0].frame_rate, 24.0f);
  EXPECT_FLOAT_EQ(dae->clips[0].duration, 39.0f);
  EXPECT_EQ(dae->clips[0].channels[0].curve.keys().size(), 39u * 24u + 1u);
  // Collada has no FBX unit header: the rest height is guessed (file units
  // of a few hundred are centimetres), so both files give the same motion.
  for (int frame : {0, 240, 500, 936})
    ExpectSameMotionAsAssimp(kData + "/assimp/huesitos.dae", frame, 0.01);
}

// --- real captures ---

TEST(AssimpImport, DirectXCaptureImports) {
  auto r = ImportMotionFile(kData + "/captures/BCN_Epileptic.X");
  ASSERT_TRUE(r.ok()) << r.message();
  const Skeleton& s = r->characters[0].skeleton;
  EXPECT_EQ(s.joint(0).name, "B_Root_Pelvis_L");
  EXPECT_GE(s.FindJoint("B_Knee_Left"), 0);
  EXPECT_GE(s.FindJoint("B_Hand_Right"), 0);
  // 4800 ticks per second with keys every 160: 30 fps.
  EXPECT_FLOAT_EQ(r->clips[0].frame_rate, 30.0f);
}

TEST(AssimpImport, BoxingCaptureImportsWithItsFramesAndRate) {
  // Another origin than CMU's, 3,069 frames at 100 Hz (Kinevo's BVH reader).
  auto ours = ImportBvh(kData + "/captures/Boxing_Toes.bvh");
  ASSERT_TRUE(ours.ok()) << ours.message();
  EXPECT_EQ(ours->clips[0].channels[0].curve.keys().size(), 3069u);
  EXPECT_FLOAT_EQ(ours->clips[0].frame_rate, 100.0f);
}

TEST(AssimpImport, KnowsItsExtensions) {
  EXPECT_TRUE(IsAssimpFile("a/Walk.FBX"));
  EXPECT_TRUE(IsAssimpFile("b.dae"));
  EXPECT_TRUE(IsAssimpFile("c.x"));
  EXPECT_FALSE(IsAssimpFile("d.bvh"));
  EXPECT_FALSE(IsAssimpFile("e.glb"));
  EXPECT_FALSE(IsAssimpFile("fbx"));
  auto r = ImportMotionFile("walk.obj");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message().rfind("walk.obj: unknown file type", 0), 0u) << r.message();
}

// --- the import worker (kinevo-import) ---

const std::string kWorker = std::string(KINEVO_BINARY_DIR) + "/app/kinevo-import";

// Writes an executable shell script standing in for a worker that misbehaves.
std::string FakeWorker(const std::string& name, const std::string& body) {
  const auto path = kinevo::testing::TestTempDir("kinevo_import_worker_test") / name;
  {
    std::ofstream out(path);
    out << "#!/bin/sh\n" << body << "\n";
  }
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path.string();
}

TEST(ImportWorker, ReadsWhatTheImporterReadsInThisProcess) {
  for (const std::string& file :
       {kData + "/captures/BCN_Epileptic.X", kData + "/assimp/huesitos.dae"}) {
    auto here = ImportMotionFileInProcess(file);
    ASSERT_TRUE(here.ok()) << here.message();
    auto there = ImportInWorker(kWorker, file);
    ASSERT_TRUE(there.ok()) << there.message();
    EXPECT_EQ(there->clips, here->clips) << file;
    EXPECT_EQ(there->warnings, here->warnings) << file;
    ASSERT_EQ(there->characters.size(), here->characters.size());
    // The skeletons, names and placements, value for value (the writer gives
    // equal bytes for equal results).
    EXPECT_EQ(ImportResultToWorkerJson(there.value(), "x"),
              ImportResultToWorkerJson(here.value(), "x"));
  }
}

TEST(ImportWorker, ImportMotionFileUsesTheWorkerOnceItIsSet) {
  const std::string file = kData + "/captures/BCN_Epileptic.X";
  SetImportWorker(FakeWorker("refuses", "echo \"$1: refused by the stand-in worker\" >&2; exit 1"));
  auto refused = ImportMotionFile(file);
  auto bvh = ImportMotionFile(kData + "/captures/Boxing_Toes.bvh");  // read here, never sent
  SetImportWorker("");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.message(), file + ": refused by the stand-in worker");
  EXPECT_TRUE(bvh.ok()) << bvh.message();
  EXPECT_TRUE(ImportMotionFile(file).ok());  // in this process again
}

TEST(ImportWorker, PassesTheImportersRefusalOn) {
  const std::string file = kData + "/no_such_capture.fbx";
  auto here = ImportMotionFileInProcess(file);
  auto there = ImportInWorker(kWorker, file);
  ASSERT_FALSE(here.ok());
  ASSERT_FALSE(there.ok());
  EXPECT_EQ(there.message(), here.message());
}

TEST(ImportWorker, ACrashedImporterIsAnErrorNamingTheFile) {
  auto r = ImportInWorker(FakeWorker("aborts", "kill -ABRT $$"), "walk.fbx");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(),
            "walk.fbx: the importer crashed (SIGABRT) reading it; the file is malformed or uses "
            "something the importer cannot read. Nothing was imported, and the project is "
            "unchanged");
}

TEST(ImportWorker, AHungImporterIsStoppedAtTheDeadline) {
  ImportWorkerOptions options;
  options.timeout_seconds = 0.2;
  auto r = ImportInWorker(FakeWorker("hangs", "exec sleep 20"), "walk.fbx", options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(),
            "walk.fbx: the importer did not finish within 0.2 s and was stopped; nothing was "
            "imported");
}

TEST(ImportWorker, OutputThatIsNotAnImportIsRefusedNamingTheFile) {
  auto garbage = ImportInWorker(FakeWorker("garbage", "echo '{\"version\": 2'"), "walk.fbx");
  ASSERT_FALSE(garbage.ok());
  EXPECT_EQ(garbage.message().rfind("walk.fbx (as kinevo-import read it)", 0), 0u)
      << garbage.message();
  // No output at all.
  EXPECT_FALSE(ImportInWorker(FakeWorker("silent", "exit 0"), "walk.fbx").ok());
  // A valid project without the "import" document.
  Project project;
  auto no_document = ImportResultFromWorkerJson(ProjectToJson(project), "a.fbx");
  ASSERT_FALSE(no_document.ok());
  EXPECT_EQ(no_document.message(),
            "a.fbx (as kinevo-import read it): the worker's output has no \"import\" document");
  // An empty result reads back empty.
  auto empty = ImportResultFromWorkerJson(ImportResultToWorkerJson({}, "empty"), "a.fbx");
  ASSERT_TRUE(empty.ok()) << empty.message();
  EXPECT_TRUE(empty->characters.empty());
  EXPECT_TRUE(empty->clips.empty());
}

}  // namespace
}  // namespace kinevo::core
