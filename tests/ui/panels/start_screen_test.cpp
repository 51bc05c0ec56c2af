// The start screen's plain logic: where the bundled demo project is found
// (build tree, installed tree, working folder, nowhere) and how the recent
// files are listed (name, folder with ~, missing files marked).
#include "ui/panels/start_screen.h"

#include <gtest/gtest.h>
#include <unistd.h>  // getpid: one temp folder per test process

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace kinevo::ui {
namespace {

namespace fs = std::filesystem;

class StartScreenTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("kinevo_start_screen_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path Touch(const fs::path& relative) {
    const fs::path p = dir_ / relative;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << "{}";
    return p;
  }

  fs::path dir_;
};

TEST_F(StartScreenTest, FindsTheDemoAboveTheExecutableInABuildTree) {
  const fs::path demo = Touch("src/assets/demo/demo.kinevo");
  const fs::path exe = Touch("src/build/release/app/kinevo");
  EXPECT_EQ(FindDemoProject(exe, dir_ / "elsewhere"), demo.string());
}

TEST_F(StartScreenTest, FindsTheDemoOfAnInstalledTree) {
  const fs::path demo = Touch("usr/share/kinevo/demo/demo.kinevo");
  const fs::path exe = Touch("usr/bin/kinevo");
  EXPECT_EQ(FindDemoProject(exe, dir_), demo.string());
}

TEST_F(StartScreenTest, FallsBackToTheWorkingFolder) {
  const fs::path exe = Touch("bin/kinevo");
  const fs::path demo = Touch("work/assets/demo/demo.kinevo");
  EXPECT_EQ(FindDemoProject(exe, dir_ / "work"), demo.string());
  EXPECT_EQ(FindDemoProject(fs::path(), dir_ / "work"), demo.string());
}

TEST_F(StartScreenTest, TheExecutablesTreeWinsOverTheWorkingFolder) {
  const fs::path mine = Touch("src/assets/demo/demo.kinevo");
  Touch("work/assets/demo/demo.kinevo");
  const fs::path exe = Touch("src/build/app/kinevo");
  EXPECT_EQ(FindDemoProject(exe, dir_ / "work"), mine.string());
}

TEST_F(StartScreenTest, NoDemoAnywhereIsEmpty) {
  const fs::path exe = Touch("bin/kinevo");
  EXPECT_EQ(FindDemoProject(exe, dir_ / "work"), "");
  EXPECT_EQ(FindDemoProject(fs::path(), fs::path()), "");
}

TEST_F(StartScreenTest, AFolderNamedLikeTheDemoIsNotTheDemo) {
  fs::create_directories(dir_ / "src/assets/demo/demo.kinevo");
  const fs::path exe = Touch("src/build/app/kinevo");
  EXPECT_EQ(FindDemoProject(exe, fs::path()), "");
}

TEST_F(StartScreenTest, RecentFilesShowNameFolderAndWhetherTheyExist) {
  const fs::path here = Touch("projects/walk.kinevo");
  const std::string gone = (dir_ / "old/run.kinevo").string();
  const std::vector<RecentEntry> list = ListRecentFiles({here.string(), gone}, nullptr);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].name, "walk.kinevo");
  EXPECT_EQ(list[0].folder, (dir_ / "projects").string());
  EXPECT_TRUE(list[0].exists);
  EXPECT_EQ(list[1].path, gone);
  EXPECT_EQ(list[1].name, "run.kinevo");
  EXPECT_FALSE(list[1].exists);
}

TEST(RecentFileList, ShortensTheHomeFolderToATilde) {
  const std::vector<RecentEntry> list = ListRecentFiles(
      {"/home/me/anim/walk.kinevo", "/home/me/kick.kinevo", "/home/meg/jump.kinevo"}, "/home/me");
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].folder, "~/anim");
  EXPECT_EQ(list[1].folder, "~");
  EXPECT_EQ(list[2].folder, "/home/meg");  // another user's folder, not under /home/me
}

TEST(RecentFileList, AnEmptyListIsEmpty) {
  EXPECT_TRUE(ListRecentFiles({}, "/home/me").empty());
}

}  // namespace
}  // namespace kinevo::ui
