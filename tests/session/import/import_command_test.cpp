// Import as one undoable command (File > Import and kinevo-cli import): a
// BVH retargeted onto the humanoid, a GLB as new characters, unique names,
// a user joint map, errors naming the file.
#include "session/import/import_command.h"

#include <gtest/gtest.h>

#include <string>

#include "assets/characters/humanoid.h"
#include "session/import/unique_name.h"

namespace kinevo::session {
namespace {

const std::string kData = KINEVO_TEST_DATA_DIR;
const std::string kWalkBvh = kData + "/bvh/cmu/cmu_02_01_walk.bvh";
const std::string kFoxGlb = kData + "/gltf/Fox/glTF-Binary/Fox.glb";

// The humanoid and one empty clip "action" (as File > New makes).
core::Project HumanoidProject() {
  core::Project p;
  p.name = "untitled";
  p.scene.AddCharacter(assets::kHumanoidName, assets::MakeHumanoid());
  core::Clip clip;
  clip.name = "action";
  clip.character = assets::kHumanoidName;
  clip.duration = 2.0f;
  clip.frame_rate = 30.0f;
  p.clips.push_back(std::move(clip));
  return p;
}

ImportOptions Onto(const std::string& character) {
  ImportOptions options;
  options.onto_character = character;
  return options;
}

// ---- Invalid inputs first.

TEST(UniqueName, AFreeNameStaysAndATakenOneIsNumbered) {
  EXPECT_EQ(UniqueName("walk", {}), "walk");
  EXPECT_EQ(UniqueName("walk", {"walk"}), "walk (2)");
  EXPECT_EQ(UniqueName("walk", {"walk", "walk (2)"}), "walk (3)");
}

TEST(Import, AnUnknownTypeIsRefusedNamingTheFile) {
  auto command = BuildImportCommand(HumanoidProject(), "/tmp/walk.fbx", Onto("humanoid"));
  ASSERT_FALSE(command.ok());
  EXPECT_EQ(command.message(), "/tmp/walk.fbx: unknown file type (expected .gltf, .glb or .bvh)");
}

TEST(Import, AMissingFileIsRefusedNamingIt) {
  auto command = BuildImportCommand(HumanoidProject(), "/nonexistent/walk.bvh", Onto("humanoid"));
  ASSERT_FALSE(command.ok());
  EXPECT_NE(command.message().find("/nonexistent/walk.bvh"), std::string::npos)
      << command.message();
}

TEST(Import, AMissingTargetCharacterIsRefused) {
  auto command = BuildImportCommand(HumanoidProject(), kWalkBvh, Onto("robot"));
  ASSERT_FALSE(command.ok());
  EXPECT_EQ(command.message(),
            "Import cmu_02_01_walk.bvh: the project has no character 'robot' to retarget onto");
}

TEST(Import, AddingACharacterWhoseNameIsTakenFails) {
  core::Project p = HumanoidProject();
  auto command = AddCharacterCommand("humanoid", assets::MakeHumanoid());
  const core::Status st = command->Apply(p);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "Add character: the scene already has a 'humanoid'");
  EXPECT_EQ(p.scene.characters.size(), 1u);
}

// ---- Valid imports.

TEST(Import, ABvhIsRetargetedOntoTheHumanoidInOneUndoStep) {
  core::Project p = HumanoidProject();
  const core::Project before = p;
  auto command = BuildImportCommand(p, kWalkBvh, Onto("humanoid"));
  ASSERT_TRUE(command.ok()) << command.message();
  EXPECT_EQ((*command)->Label(), "Import cmu_02_01_walk.bvh (1 clip onto humanoid)");
  core::UndoStack undo;
  ASSERT_TRUE(undo.Execute(p, std::move(command).value()).ok());
  ASSERT_EQ(p.clips.size(), 2u);
  const core::Clip& clip = p.clips[1];
  EXPECT_EQ(clip.character, "humanoid");
  EXPECT_GT(clip.channels.size(), 20u);
  EXPECT_GT(clip.duration, 1.0f);
  EXPECT_EQ(p.scene.characters.size(), 1u);
  EXPECT_TRUE(p.Validate().ok()) << p.Validate().message();
  const core::Project after = p;
  ASSERT_TRUE(undo.Undo(p));
  EXPECT_TRUE(p == before);
  ASSERT_TRUE(undo.Redo(p));
  EXPECT_TRUE(p == after);
}

TEST(Import, ImportingTwiceGivesUniqueClipNames) {
  core::Project p = HumanoidProject();
  core::UndoStack undo;
  for (int i = 0; i < 2; ++i) {
    auto command = BuildImportCommand(p, kWalkBvh, Onto("humanoid"));
    ASSERT_TRUE(command.ok()) << command.message();
    ASSERT_TRUE(undo.Execute(p, std::move(command).value()).ok());
  }
  ASSERT_EQ(p.clips.size(), 3u);
  EXPECT_EQ(p.clips[2].name, p.clips[1].name + " (2)");
}

TEST(Import, AUserJointMapDrivesOnlyTheJointsItNames) {
  core::Project p = HumanoidProject();
  auto by_default = BuildImportCommand(p, kWalkBvh, Onto("humanoid"));
  ImportOptions options = Onto("humanoid");
  options.joint_map = {{"hips", "Hips"}};  // target joint -> source joint
  auto by_map = BuildImportCommand(p, kWalkBvh, options);
  ASSERT_TRUE(by_default.ok()) << by_default.message();
  ASSERT_TRUE(by_map.ok()) << by_map.message();
  core::Project a = p, b = p;
  ASSERT_TRUE((*by_default)->Apply(a).ok());
  ASSERT_TRUE((*by_map)->Apply(b).ok());
  // Only the hips (root translation and rotation) are mapped.
  EXPECT_LT(b.clips[1].channels.size(), a.clips[1].channels.size());
  EXPECT_GT(b.clips[1].channels.size(), 0u);
}

TEST(Import, AGlbAddsItsCharacterAndEveryClipUndoably) {
  core::Project p = HumanoidProject();
  const core::Project before = p;
  auto command = BuildImportCommand(p, kFoxGlb, ImportOptions{});
  ASSERT_TRUE(command.ok()) << command.message();
  core::UndoStack undo;
  ASSERT_TRUE(undo.Execute(p, std::move(command).value()).ok());
  EXPECT_EQ(p.scene.characters.size(), 2u);
  ASSERT_EQ(p.clips.size(), 4u);  // "action" and the fox's three
  EXPECT_EQ(p.clips[1].character, p.scene.characters[1].name);
  // Placed beside the humanoid, not inside it.
  EXPECT_EQ(p.scene.nodes[p.scene.characters[1].node].position.x, 1.5f);
  EXPECT_TRUE(p.Validate().ok()) << p.Validate().message();
  const core::Project after = p;
  ASSERT_TRUE(undo.Undo(p));
  EXPECT_TRUE(p == before);
  ASSERT_TRUE(undo.Redo(p));
  EXPECT_TRUE(p == after);
}

TEST(Import, AGlbImportedTwiceGetsAUniqueCharacterName) {
  core::Project p = HumanoidProject();
  for (int i = 0; i < 2; ++i) {
    auto command = BuildImportCommand(p, kFoxGlb, ImportOptions{});
    ASSERT_TRUE(command.ok()) << command.message();
    ASSERT_TRUE((*command)->Apply(p).ok());
  }
  ASSERT_EQ(p.scene.characters.size(), 3u);
  EXPECT_EQ(p.scene.characters[2].name, p.scene.characters[1].name + " (2)");
  EXPECT_EQ(p.clips.back().character, p.scene.characters[2].name);
  EXPECT_EQ(p.scene.nodes[p.scene.characters[2].node].position.x, 3.0f);
}

}  // namespace
}  // namespace kinevo::session
