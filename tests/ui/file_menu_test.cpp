// File > New, Import and Export without a window: the new project, imports
// as one undoable step (BVH retargeted onto the humanoid, glTF as new
// characters), unique names, errors naming the file, and glTF export.
#include <gtest/gtest.h>
#include <unistd.h>  // getpid: one temp folder per test process

#include <filesystem>
#include <string>

#include "core/io/gltf/gltf_import.h"
#include "ui/panels/menu_bar.h"

namespace kinevo::ui {
namespace {

namespace fs = std::filesystem;

const std::string kData = KINEVO_TEST_DATA_DIR;
const std::string kWalkBvh = kData + "/bvh/cmu/cmu_02_01_walk.bvh";
const std::string kFoxGlb = kData + "/gltf/Fox/glTF-Binary/Fox.glb";

TEST(NewProject, HoldsTheHumanoidAndAnEmptyClip) {
  core::Project p = NewProject();
  EXPECT_TRUE(p.Validate().ok()) << p.Validate().message();
  ASSERT_EQ(p.scene.characters.size(), 1u);
  EXPECT_EQ(p.scene.characters[0].name, "humanoid");
  EXPECT_EQ(p.scene.characters[0].skeleton.DofCount(), 50);
  ASSERT_EQ(p.clips.size(), 1u);
  EXPECT_EQ(p.clips[0].name, "action");
  EXPECT_EQ(p.clips[0].character, "humanoid");
  EXPECT_TRUE(p.clips[0].channels.empty());
}

TEST(Import, ABvhIsRetargetedOntoTheHumanoidInOneUndoStep) {
  core::Project p = NewProject();
  const core::Project before = p;
  auto command = BuildImportCommand(p, kWalkBvh, "humanoid");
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
  ASSERT_TRUE(undo.Undo(p));
  EXPECT_TRUE(p == before);
}

TEST(Import, ImportingTwiceGivesUniqueClipNames) {
  core::Project p = NewProject();
  core::UndoStack undo;
  for (int i = 0; i < 2; ++i) {
    auto command = BuildImportCommand(p, kWalkBvh, "humanoid");
    ASSERT_TRUE(command.ok()) << command.message();
    ASSERT_TRUE(undo.Execute(p, std::move(command).value()).ok());
  }
  ASSERT_EQ(p.clips.size(), 3u);
  EXPECT_EQ(p.clips[2].name, p.clips[1].name + " (2)");
}

TEST(Import, AGlbAddsItsCharacterAndEveryClipUndoably) {
  core::Project p = NewProject();
  const core::Project before = p;
  auto command = BuildImportCommand(p, kFoxGlb, "");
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

TEST(Import, AnUnknownTypeIsRefusedNamingTheFile) {
  auto command = BuildImportCommand(NewProject(), "/tmp/walk.fbx", "humanoid");
  ASSERT_FALSE(command.ok());
  EXPECT_EQ(command.message(), "/tmp/walk.fbx: unknown file type (expected .gltf, .glb or .bvh)");
}

TEST(Import, AMissingFileIsRefusedNamingIt) {
  auto command = BuildImportCommand(NewProject(), "/nonexistent/walk.bvh", "humanoid");
  ASSERT_FALSE(command.ok());
  EXPECT_NE(command.message().find("/nonexistent/walk.bvh"), std::string::npos)
      << command.message();
}

TEST(Import, AMissingTargetCharacterIsRefused) {
  auto command = BuildImportCommand(NewProject(), kWalkBvh, "robot");
  ASSERT_FALSE(command.ok());
  EXPECT_EQ(command.message(),
            "Import cmu_02_01_walk.bvh: the project has no character 'robot' to retarget onto");
}

class ExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("kinevo_file_menu_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    project_ = NewProject();
    auto command = BuildImportCommand(project_, kWalkBvh, "humanoid");
    ASSERT_TRUE(command.ok()) << command.message();
    core::UndoStack undo;
    ASSERT_TRUE(undo.Execute(project_, std::move(command).value()).ok());
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  core::Project project_;
};

TEST_F(ExportTest, OneClipToGlbImportsBackAsOneAnimation) {
  const std::string out = (dir_ / "walk.glb").string();
  core::GltfExportStats stats;
  ASSERT_TRUE(ExportClips(project_, out, project_.clips[1].name, &stats).ok());
  EXPECT_EQ(stats.animations, 1);
  auto back = core::ImportGltf(out);
  ASSERT_TRUE(back.ok()) << back.message();
  ASSERT_EQ(back->clips.size(), 1u);
  EXPECT_EQ(back->clips[0].name, project_.clips[1].name);
}

TEST_F(ExportTest, AllClipsToGltf) {
  const std::string out = (dir_ / "all.gltf").string();
  core::GltfExportStats stats;
  ASSERT_TRUE(ExportClips(project_, out, "", &stats).ok());
  EXPECT_EQ(stats.animations, 2);
  EXPECT_TRUE(fs::exists(out));
}

TEST_F(ExportTest, RefusesAnUnknownClipOrType) {
  auto clip = ExportClips(project_, (dir_ / "x.glb").string(), "nope");
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.message(), "Export: no clip named 'nope'");
  auto type = ExportClips(project_, (dir_ / "x.fbx").string(), "");
  ASSERT_FALSE(type.ok());
  EXPECT_EQ(type.message(), (dir_ / "x.fbx").string() + ": export writes .glb or .gltf");
}

}  // namespace
}  // namespace kinevo::ui
