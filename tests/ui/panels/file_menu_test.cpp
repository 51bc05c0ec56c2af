// File > New and Export without a window: the new project and glTF export.
// File > Import is session::BuildImportCommand, tested in
// tests/session/import/import_command_test.cpp.
#include <gtest/gtest.h>
#include <unistd.h>  // getpid: one temp folder per test process

#include <filesystem>
#include <string>

#include "core/io/gltf/gltf_import.h"
#include "session/import/import_command.h"
#include "ui/panels/menu_bar.h"

namespace kinevo::ui {
namespace {

namespace fs = std::filesystem;

const std::string kData = KINEVO_TEST_DATA_DIR;
const std::string kWalkBvh = kData + "/bvh/cmu/cmu_02_01_walk.bvh";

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

class ExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("kinevo_file_menu_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    project_ = NewProject();
    session::ImportOptions onto_humanoid;
    onto_humanoid.onto_character = "humanoid";
    auto command = session::BuildImportCommand(project_, kWalkBvh, onto_humanoid);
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
