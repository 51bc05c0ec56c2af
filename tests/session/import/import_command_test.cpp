// Import as one undoable command (File > Import and kinevo-cli import) into
// the demo project: a BVH retargeted onto the humanoid, a GLB as new
// characters, unique names, a user joint map, errors naming the file.
#include "session/import/import_command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "assets/characters/humanoid.h"
#include "assets/characters/walker.h"
#include "core/io/bvh/bvh_import.h"
#include "core/io/gltf/gltf_export.h"
#include "core/project/project_io.h"
#include "support/undo_redo.h"

namespace kinevo::session {
namespace {

const std::string kData = KINEVO_TEST_DATA_DIR;
const std::string kWalkBvh = kData + "/bvh/cmu/cmu_02_01_walk.bvh";
const std::string kFoxGlb = kData + "/gltf/Fox/glTF-Binary/Fox.glb";

// The demo: the humanoid and the walker, ten clips.
core::Project Demo() {
  auto demo = core::LoadProject(std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo");
  EXPECT_TRUE(demo.ok()) << demo.message();
  return demo.ok() ? std::move(demo).value() : core::Project{};
}

ImportOptions Onto(const std::string& character) {
  ImportOptions options;
  options.onto_character = character;
  return options;
}

// ---- Invalid inputs first.

TEST(Import, AnUnknownTypeIsRefusedNamingTheFile) {
  // (.fbx is read since issue 17, through Assimp.)
  auto command = BuildImportCommand(Demo(), "/tmp/walk.obj", Onto("humanoid"));
  ASSERT_FALSE(command.ok());
  EXPECT_EQ(command.message(),
            "/tmp/walk.obj: unknown file type (expected .gltf, .glb, .bvh, .fbx, .dae, .x, .smd, "
            ".md5mesh, .b3d, .ms3d or .ogex)");
}

TEST(Import, AMissingFileIsRefusedNamingIt) {
  auto command = BuildImportCommand(Demo(), "/nonexistent/walk.bvh", Onto("humanoid"));
  ASSERT_FALSE(command.ok());
  EXPECT_NE(command.message().find("/nonexistent/walk.bvh"), std::string::npos)
      << command.message();
}

TEST(Import, AMissingTargetCharacterIsRefused) {
  auto command = BuildImportCommand(Demo(), kWalkBvh, Onto("robot"));
  ASSERT_FALSE(command.ok());
  EXPECT_EQ(command.message(),
            "Import cmu_02_01_walk.bvh: the project has no character 'robot' to retarget onto");
}

TEST(Import, AddingACharacterWhoseNameIsTakenFails) {
  core::Project p = Demo();
  auto command = AddCharacterCommand("humanoid", assets::MakeHumanoid());
  const core::Status st = command->Apply(p);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "Add character: the scene already has a 'humanoid'");
  EXPECT_EQ(p.scene.characters.size(), 2u);
}

// ---- Valid imports.

TEST(Import, ABvhIsRetargetedOntoTheHumanoidInOneUndoStep) {
  core::Project p = Demo();
  const core::Project before = p;
  auto command = BuildImportCommand(p, kWalkBvh, Onto("humanoid"));
  ASSERT_TRUE(command.ok()) << command.message();
  EXPECT_EQ((*command)->Label(), "Import cmu_02_01_walk.bvh (1 clip onto humanoid)");
  core::UndoStack undo;
  ASSERT_TRUE(undo.Execute(p, std::move(command).value()).ok());
  ASSERT_EQ(p.clips.size(), 11u);
  const core::Clip& clip = p.clips[10];
  EXPECT_EQ(clip.name, "cmu_02_01_walk");
  EXPECT_EQ(clip.character, "humanoid");
  EXPECT_EQ(clip.channels.size(), 50u);
  EXPECT_NEAR(clip.duration, 2.85f, 1e-3f);
  EXPECT_EQ(p.scene.characters.size(), 2u);
  EXPECT_TRUE(p.Validate().ok()) << p.Validate().message();
  EXPECT_TRUE(testing::UndoAndRedoRestore(undo, p, before));
}

TEST(Import, KeyReductionKeepsTheCaptureWithinItsTolerance) {
  ImportOptions full = Onto("humanoid");
  ImportOptions reduced = full;
  reduced.reduce_tolerance = 0.5f;  // degrees and millimetres
  core::Project a = Demo(), b = Demo();
  auto ca = BuildImportCommand(a, kWalkBvh, full);
  auto cb = BuildImportCommand(b, kWalkBvh, reduced);
  ASSERT_TRUE(ca.ok() && cb.ok());
  ASSERT_TRUE((*ca)->Apply(a).ok());
  ASSERT_TRUE((*cb)->Apply(b).ok());
  const core::Clip& dense = a.clips.back();
  const core::Clip& sparse = b.clips.back();
  ASSERT_EQ(dense.channels.size(), sparse.channels.size());
  const core::Skeleton& skeleton = a.scene.characters[a.scene.FindCharacter("humanoid")].skeleton;
  size_t dense_keys = 0, sparse_keys = 0;
  for (size_t c = 0; c < dense.channels.size(); ++c) {
    const core::Curve& x = dense.channels[c].curve;
    const core::Curve& y = sparse.channels[c].curve;
    dense_keys += x.KeyCount();
    sparse_keys += y.KeyCount();
    const bool rotation =
        core::IsRotation(skeleton.dof(skeleton.FindDof(dense.channels[c].target)).kind);
    const float bound = rotation ? 0.5f * 3.14159265f / 180.0f : 0.0005f;
    for (const core::Key& k : x.keys()) {
      ASSERT_LE(std::abs(x.Evaluate(k.time) - y.Evaluate(k.time)), bound + 4e-7f)
          << dense.channels[c].target << " at " << k.time;
    }
  }
  EXPECT_LT(sparse_keys * 2, dense_keys) << sparse_keys << " of " << dense_keys;
  EXPECT_TRUE(b.Validate().ok());
}

TEST(Import, ImportingTwiceGivesUniqueClipNames) {
  core::Project p = Demo();
  core::UndoStack undo;
  for (int i = 0; i < 2; ++i) {
    auto command = BuildImportCommand(p, kWalkBvh, Onto("humanoid"));
    ASSERT_TRUE(command.ok()) << command.message();
    ASSERT_TRUE(undo.Execute(p, std::move(command).value()).ok());
  }
  ASSERT_EQ(p.clips.size(), 12u);
  EXPECT_EQ(p.clips[11].name, "cmu_02_01_walk (2)");
}

TEST(Import, AUserJointMapDrivesOnlyTheJointsItNames) {
  core::Project p = Demo();
  auto by_default = BuildImportCommand(p, kWalkBvh, Onto("humanoid"));
  ImportOptions options = Onto("humanoid");
  options.joint_map = {{"hips", "Hips"}};  // target joint -> source joint
  options.auto_map = false;                // the whole map, as the Import dialog's table
  auto by_map = BuildImportCommand(p, kWalkBvh, options);
  ASSERT_TRUE(by_default.ok()) << by_default.message();
  ASSERT_TRUE(by_map.ok()) << by_map.message();
  core::Project a = p, b = p;
  ASSERT_TRUE((*by_default)->Apply(a).ok());
  ASSERT_TRUE((*by_map)->Apply(b).ok());
  // Only the hips (root translation and rotation) are mapped.
  EXPECT_LT(b.clips.back().channels.size(), a.clips.back().channels.size());
  EXPECT_GT(b.clips.back().channels.size(), 0u);
}

TEST(Import, ARigWithoutLegsIsRefusedSayingHowToGiveAMap) {
  const std::string snake = ::testing::TempDir() + "/rigmap_snake.bvh";
  {
    FILE* f = std::fopen(snake.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(
        "HIERARCHY\nROOT Hips\n{\n OFFSET 0 1 0\n CHANNELS 3 Xposition Yposition Zposition\n"
        " JOINT Spine\n {\n  OFFSET 0 0.3 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
        "  End Site\n  {\n   OFFSET 0 0.3 0\n  }\n }\n}\nMOTION\nFrames: 1\n"
        "Frame Time: 0.033\n0 0 0 0 0 0\n",
        f);
    std::fclose(f);
  }
  auto command = BuildImportCommand(Demo(), snake, Onto("humanoid"));
  ASSERT_FALSE(command.ok());
  EXPECT_EQ(command.message().rfind(snake + ": the source skeleton: no recognisable legs", 0), 0u)
      << command.message();
  EXPECT_NE(command.message().find("--map MAP.json"), std::string::npos);
  // A map given by hand imports it.
  ImportOptions options = Onto("humanoid");
  options.joint_map = {{"hips", "Hips"}, {"spine", "Spine"}};
  EXPECT_TRUE(BuildImportCommand(Demo(), snake, options).ok());
}

TEST(Import, MapImportShowsTheAutomaticMapWithUserEntriesLaidOver) {
  const std::string cc = kData + "/rigs/reallusion_cc.bvh";
  auto plain = MapImport(Demo(), cc, "humanoid");
  ASSERT_TRUE(plain.ok()) << plain.message();
  EXPECT_TRUE(plain->refusal.empty());
  EXPECT_EQ(plain->map.at("l_knee"), "CC_Base_L_Calf");
  EXPECT_EQ(plain->map.size(), 21u);
  EXPECT_FLOAT_EQ(plain->automatic.confidence, 1.0f);
  EXPECT_EQ(plain->source_joints.front(), "RL_BoneRoot");
  auto over = MapImport(Demo(), cc, "humanoid", {{"l_knee", "CC_Base_L_Thigh"}});
  ASSERT_TRUE(over.ok());
  EXPECT_EQ(over->map.at("l_knee"), "CC_Base_L_Thigh");
  EXPECT_EQ(over->map.at("r_knee"), "CC_Base_R_Calf");
  // An override reaches the import: the left knee now follows the thigh.
  ImportOptions options = Onto("humanoid");
  options.joint_map = {{"l_knee", "CC_Base_L_Thigh"}};
  EXPECT_TRUE(BuildImportCommand(Demo(), cc, options).ok());
  EXPECT_FALSE(MapImport(Demo(), cc, "robot").ok());
}

TEST(Import, TheAutomaticMapFindsTheWalkersArmsAndLegs) {
  // The walker has no neck and no clavicles: its arms leave the chest alone.
  auto r = core::ImportBvh(kWalkBvh);
  ASSERT_TRUE(r.ok());
  auto map = core::AutoMap(r->characters[0].skeleton, assets::MakeWalker());
  ASSERT_TRUE(map.ok()) << map.message();
  const core::JointMap expected = {
      {"hips", "Hips"},         {"l_upper_arm", "LeftArm"}, {"r_upper_arm", "RightArm"},
      {"l_thigh", "LeftUpLeg"}, {"r_thigh", "RightUpLeg"},  {"l_knee", "LeftLeg"},
      {"r_knee", "RightLeg"},   {"l_ankle", "LeftFoot"},    {"r_ankle", "RightFoot"}};
  EXPECT_EQ(map->ToJointMap(), expected);
}

TEST(Import, AGlbAddsItsCharacterAndEveryClipUndoably) {
  core::Project p = Demo();
  const core::Project before = p;
  auto command = BuildImportCommand(p, kFoxGlb, ImportOptions{});
  ASSERT_TRUE(command.ok()) << command.message();
  core::UndoStack undo;
  ASSERT_TRUE(undo.Execute(p, std::move(command).value()).ok());
  ASSERT_EQ(p.scene.characters.size(), 3u);
  ASSERT_EQ(p.clips.size(), 13u);  // the demo's ten and the fox's three
  EXPECT_EQ(p.clips[10].character, p.scene.characters[2].name);
  // Placed beside the humanoid and the walker, not inside them.
  EXPECT_EQ(p.scene.nodes[p.scene.characters[2].node].position.x, 3.0f);
  EXPECT_TRUE(p.Validate().ok()) << p.Validate().message();
  EXPECT_TRUE(testing::UndoAndRedoRestore(undo, p, before));
}

TEST(Import, AGlbImportedTwiceGetsAUniqueCharacterName) {
  core::Project p = Demo();
  for (int i = 0; i < 2; ++i) {
    auto command = BuildImportCommand(p, kFoxGlb, ImportOptions{});
    ASSERT_TRUE(command.ok()) << command.message();
    ASSERT_TRUE((*command)->Apply(p).ok());
  }
  ASSERT_EQ(p.scene.characters.size(), 4u);
  EXPECT_EQ(p.scene.characters[3].name, p.scene.characters[2].name + " (2)");
  EXPECT_EQ(p.clips.back().character, p.scene.characters[3].name);
  EXPECT_EQ(p.scene.nodes[p.scene.characters[3].node].position.x, 4.5f);
}

TEST(Import, TheExportedDemoComesBackAsTheSameSceneInAnEmptyProject) {
  const core::Project demo = Demo();
  const std::string glb = ::testing::TempDir() + "/demo_roundtrip.glb";
  ASSERT_TRUE(core::ExportGltf(demo, {}, glb).ok());
  core::Project p;
  const core::Project before = p;
  auto command = BuildImportCommand(p, glb, ImportOptions{});
  ASSERT_TRUE(command.ok()) << command.message();
  core::UndoStack undo;
  ASSERT_TRUE(undo.Execute(p, std::move(command).value()).ok());
  ASSERT_EQ(p.scene.characters.size(), demo.scene.characters.size());
  ASSERT_EQ(p.clips.size(), demo.clips.size());
  // Each character where the demo puts it (the walker 1.5 m along +X), not
  // re-spaced, with the same skeleton and clips.
  for (const core::Character& want : demo.scene.characters) {
    const int c = p.scene.FindCharacter(want.name);
    ASSERT_GE(c, 0) << want.name;
    const core::Node& got = p.scene.nodes[p.scene.characters[c].node];
    const core::Node& was = demo.scene.nodes[want.node];
    EXPECT_LE(glm::length(got.position - was.position), 1e-4f) << want.name;
    EXPECT_GT(std::abs(glm::dot(got.rotation, was.rotation)), 1.0f - 1e-6f) << want.name;
    EXPECT_EQ(p.scene.characters[c].skeleton.JointCount(), want.skeleton.JointCount());
  }
  for (size_t i = 0; i < demo.clips.size(); ++i) {
    EXPECT_EQ(p.clips[i].name, demo.clips[i].name);
    EXPECT_EQ(p.clips[i].character, demo.clips[i].character);
    EXPECT_FLOAT_EQ(p.clips[i].duration, demo.clips[i].duration);
  }
  EXPECT_TRUE(p.Validate().ok()) << p.Validate().message();
  EXPECT_TRUE(testing::UndoAndRedoRestore(undo, p, before));
}

}  // namespace
}  // namespace kinevo::session
