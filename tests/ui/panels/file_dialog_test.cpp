// The file dialog's logic without a window: types per mode, listing
// (folders first, filtered, hidden files off), breadcrumbs, and the checks
// that refuse a path with a message before the editor tries it.
#include "ui/panels/file_dialog.h"

#include <gtest/gtest.h>
#include <unistd.h>  // getpid: one temp folder per test process

#include <filesystem>
#include <fstream>
#include <string>

namespace kinevo::ui {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Names(const std::vector<FolderEntry>& entries) {
  std::vector<std::string> names;
  for (const FolderEntry& e : entries) names.push_back(e.folder ? e.name + "/" : e.name);
  return names;
}

class FileDialogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("kinevo_file_dialog_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "b_shots");
    fs::create_directories(dir_ / "A_takes");
    fs::create_directories(dir_ / ".cache");
    Touch("walk.kinevo", "{}");
    Touch("Run.KINEVO", "{}");
    Touch("notes.txt", "hello");
    Touch(".hidden.kinevo", "{}");
    Touch("jump.bvh", "HIERARCHY");
    Touch("fox.glb", "glTF");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Touch(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  std::string D() const { return dir_.string(); }

  fs::path dir_;
};

TEST(FileDialogTypes, EachModeHasItsExtensions) {
  EXPECT_EQ(FileDialogExtensions(FileDialogMode::kOpen), std::vector<std::string>{".kinevo"});
  EXPECT_EQ(FileDialogExtensions(FileDialogMode::kSave), std::vector<std::string>{".kinevo"});
  EXPECT_EQ(FileDialogExtensions(FileDialogMode::kImport),
            (std::vector<std::string>{".gltf", ".glb", ".bvh", ".fbx", ".dae", ".x", ".smd",
                                      ".md5mesh", ".b3d", ".ms3d", ".ogex"}));
  EXPECT_EQ(FileDialogExtensions(FileDialogMode::kExport),
            (std::vector<std::string>{".glb", ".gltf"}));
  EXPECT_TRUE(WritesFile(FileDialogMode::kSave));
  EXPECT_TRUE(WritesFile(FileDialogMode::kExport));
  EXPECT_FALSE(WritesFile(FileDialogMode::kOpen));
  EXPECT_FALSE(WritesFile(FileDialogMode::kImport));
}

TEST(FileDialogTypes, ExtensionsCompareIgnoringCase) {
  const std::vector<std::string> bvh = {".bvh"};
  EXPECT_TRUE(HasExtension("Walk.BVH", bvh));
  EXPECT_TRUE(HasExtension("walk.bvh", bvh));
  EXPECT_FALSE(HasExtension("walk.bvh.txt", bvh));
  EXPECT_FALSE(HasExtension(".bvh", bvh));  // a hidden file with no name
  EXPECT_FALSE(HasExtension("bvh", bvh));
}

TEST(FileDialogSort, FoldersFirstThenNamesIgnoringCase) {
  std::vector<FolderEntry> e = {{"zeta.kinevo", false, 1},
                                {"beta", true, 0},
                                {"Alpha.kinevo", false, 1},
                                {"alpha.kinevo", false, 1},
                                {"Omega", true, 0}};
  SortEntries(e);
  EXPECT_EQ(Names(e), (std::vector<std::string>{"beta/", "Omega/", "Alpha.kinevo", "alpha.kinevo",
                                                "zeta.kinevo"}));
}

TEST_F(FileDialogTest, ListsFoldersThenTheModesFilesWithoutHiddenOnes) {
  auto listed = ListFolder(D(), FileDialogExtensions(FileDialogMode::kOpen), false);
  ASSERT_TRUE(listed.ok()) << listed.message();
  EXPECT_EQ(Names(*listed),
            (std::vector<std::string>{"A_takes/", "b_shots/", "Run.KINEVO", "walk.kinevo"}));
  EXPECT_EQ(listed->back().size, 2u);
}

TEST_F(FileDialogTest, ImportListsGltfGlbAndBvh) {
  auto listed = ListFolder(D(), FileDialogExtensions(FileDialogMode::kImport), false);
  ASSERT_TRUE(listed.ok()) << listed.message();
  EXPECT_EQ(Names(*listed),
            (std::vector<std::string>{"A_takes/", "b_shots/", "fox.glb", "jump.bvh"}));
}

TEST_F(FileDialogTest, HiddenFilesAndFoldersOnRequest) {
  auto listed = ListFolder(D(), FileDialogExtensions(FileDialogMode::kOpen), true);
  ASSERT_TRUE(listed.ok()) << listed.message();
  EXPECT_EQ(Names(*listed),
            (std::vector<std::string>{".cache/", "A_takes/", "b_shots/", ".hidden.kinevo",
                                      "Run.KINEVO", "walk.kinevo"}));
}

TEST_F(FileDialogTest, NoExtensionsListsEveryFile) {
  auto listed = ListFolder(D(), {}, false);
  ASSERT_TRUE(listed.ok()) << listed.message();
  EXPECT_EQ(listed->size(), 7u);
}

TEST_F(FileDialogTest, ALinkToAFolderIsAFolderAndADanglingLinkIsSkipped) {
  fs::create_directory_symlink(dir_ / "A_takes", dir_ / "linked");
  fs::create_symlink(dir_ / "nowhere.kinevo", dir_ / "dangling.kinevo");
  auto listed = ListFolder(D(), FileDialogExtensions(FileDialogMode::kOpen), false);
  ASSERT_TRUE(listed.ok()) << listed.message();
  EXPECT_EQ(Names(*listed), (std::vector<std::string>{"A_takes/", "b_shots/", "linked/",
                                                      "Run.KINEVO", "walk.kinevo"}));
}

TEST_F(FileDialogTest, AMissingFolderCannotBeListed) {
  auto listed = ListFolder(D() + "/nope", {}, false);
  ASSERT_FALSE(listed.ok());
  EXPECT_EQ(listed.message(), "The folder " + D() + "/nope does not exist");
}

TEST_F(FileDialogTest, AFileIsNotAFolder) {
  auto listed = ListFolder(D() + "/notes.txt", {}, false);
  ASSERT_FALSE(listed.ok());
  EXPECT_EQ(listed.message(), D() + "/notes.txt is not a folder");
}

TEST(FileDialogPaths, BreadcrumbsFromTheRoot) {
  auto crumbs = Breadcrumbs("/home/me/../me/walk/");
  ASSERT_EQ(crumbs.size(), 4u);
  EXPECT_EQ(crumbs[0].label, "/");
  EXPECT_EQ(crumbs[0].path, "/");
  EXPECT_EQ(crumbs[1].label, "home");
  EXPECT_EQ(crumbs[1].path, "/home");
  EXPECT_EQ(crumbs[3].label, "walk");
  EXPECT_EQ(crumbs[3].path, "/home/me/walk");
}

TEST(FileDialogPaths, ParentFolderStopsAtTheRoot) {
  EXPECT_EQ(ParentFolder("/home/me"), "/home");
  EXPECT_EQ(ParentFolder("/home/me/"), "/home");
  EXPECT_EQ(ParentFolder("/home"), "/");
  EXPECT_EQ(ParentFolder("/"), "/");
}

TEST_F(FileDialogTest, OpenAcceptsAnExistingProject) {
  auto c = ValidateFileChoice(FileDialogMode::kOpen, D(), "walk.kinevo");
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->path, D() + "/walk.kinevo");
  EXPECT_FALSE(c->exists);
  auto absolute = ValidateFileChoice(FileDialogMode::kOpen, "/", D() + "/Run.KINEVO");
  ASSERT_TRUE(absolute.ok()) << absolute.message();
  EXPECT_EQ(absolute->path, D() + "/Run.KINEVO");
}

TEST_F(FileDialogTest, OpenRefusesWhatCannotBeOpened) {
  auto none = ValidateFileChoice(FileDialogMode::kOpen, D(), "");
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.message(), "Choose a file");
  auto missing = ValidateFileChoice(FileDialogMode::kOpen, D(), "gone.kinevo");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.message(), D() + "/gone.kinevo does not exist");
  auto folder = ValidateFileChoice(FileDialogMode::kOpen, D(), "A_takes");
  ASSERT_FALSE(folder.ok());
  EXPECT_EQ(folder.message(), D() + "/A_takes is a folder");
  auto type = ValidateFileChoice(FileDialogMode::kOpen, D(), "notes.txt");
  ASSERT_FALSE(type.ok());
  EXPECT_EQ(type.message(), "notes.txt is not a *.kinevo file");
  fs::create_symlink(dir_ / "nowhere.kinevo", dir_ / "dangling.kinevo");
  auto dangling = ValidateFileChoice(FileDialogMode::kOpen, D(), "dangling.kinevo");
  ASSERT_FALSE(dangling.ok());
  EXPECT_EQ(dangling.message(), D() + "/dangling.kinevo does not exist");
}

TEST_F(FileDialogTest, ImportAcceptsEachTypeAndRefusesOthers) {
  EXPECT_TRUE(ValidateFileChoice(FileDialogMode::kImport, D(), "jump.bvh").ok());
  EXPECT_TRUE(ValidateFileChoice(FileDialogMode::kImport, D(), "fox.glb").ok());
  auto project = ValidateFileChoice(FileDialogMode::kImport, D(), "walk.kinevo");
  ASSERT_FALSE(project.ok());
  EXPECT_EQ(project.message(),
            "walk.kinevo is not a *.gltf *.glb *.bvh *.fbx *.dae *.x *.smd *.md5mesh *.b3d "
            "*.ms3d *.ogex file");
}

TEST_F(FileDialogTest, SaveAppendsTheExtensionAndFlagsAnExistingFile) {
  auto fresh = ValidateFileChoice(FileDialogMode::kSave, D(), "take2");
  ASSERT_TRUE(fresh.ok()) << fresh.message();
  EXPECT_EQ(fresh->path, D() + "/take2.kinevo");
  EXPECT_FALSE(fresh->exists);
  auto existing = ValidateFileChoice(FileDialogMode::kSave, D(), "walk");
  ASSERT_TRUE(existing.ok()) << existing.message();
  EXPECT_EQ(existing->path, D() + "/walk.kinevo");
  EXPECT_TRUE(existing->exists);  // the dialog asks before replacing it
}

TEST_F(FileDialogTest, SaveRefusesWhatCannotBeWritten) {
  auto empty = ValidateFileChoice(FileDialogMode::kSave, D(), "");
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.message(), "Type a file name");
  auto no_folder = ValidateFileChoice(FileDialogMode::kSave, D(), "missing/take.kinevo");
  ASSERT_FALSE(no_folder.ok());
  EXPECT_EQ(no_folder.message(), "The folder " + D() + "/missing does not exist");
  fs::create_directories(dir_ / "dir.kinevo");
  auto folder = ValidateFileChoice(FileDialogMode::kSave, D(), "dir.kinevo");
  ASSERT_FALSE(folder.ok());
  EXPECT_EQ(folder.message(), D() + "/dir.kinevo is a folder");
}

TEST_F(FileDialogTest, ExportDefaultsToGlbAndRefusesOtherTypes) {
  auto glb = ValidateFileChoice(FileDialogMode::kExport, D(), "walk");
  ASSERT_TRUE(glb.ok()) << glb.message();
  EXPECT_EQ(glb->path, D() + "/walk.glb");
  auto gltf = ValidateFileChoice(FileDialogMode::kExport, D(), "walk.GLTF");
  ASSERT_TRUE(gltf.ok()) << gltf.message();
  EXPECT_EQ(gltf->path, D() + "/walk.GLTF");
  auto fbx = ValidateFileChoice(FileDialogMode::kExport, D(), "walk.fbx");
  ASSERT_FALSE(fbx.ok());
  EXPECT_EQ(fbx.message(), "walk.fbx: export writes .glb or .gltf");
}

}  // namespace
}  // namespace kinevo::ui
