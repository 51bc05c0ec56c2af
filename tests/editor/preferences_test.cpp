// Preferences file: where it lives, the JSON round trip, bad files named by
// their JSON path, atomic save with a backup, and the Open Recent list.
#include "ui/preferences.h"

#include <gtest/gtest.h>
#include <unistd.h>  // getpid: one temp folder per test process

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/project/project_io.h"

namespace kinevo::ui {
namespace {

namespace fs = std::filesystem;

class PreferencesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("kinevo_preferences_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

  fs::path dir_;
};

TEST(PreferencesPath, UsesXdgConfigHomeFirst) {
  EXPECT_EQ(PreferencesPathFrom("/x/config", "/home/me"), "/x/config/kinevo/preferences.json");
}

TEST(PreferencesPath, FallsBackToDotConfigUnderHome) {
  EXPECT_EQ(PreferencesPathFrom(nullptr, "/home/me"), "/home/me/.config/kinevo/preferences.json");
  EXPECT_EQ(PreferencesPathFrom("", "/home/me"), "/home/me/.config/kinevo/preferences.json");
}

TEST(PreferencesPath, IsEmptyWithoutXdgOrHome) {
  EXPECT_EQ(PreferencesPathFrom(nullptr, nullptr), "");
  EXPECT_EQ(PreferencesPathFrom("", ""), "");
}

TEST(PreferencesJson, RoundTripsEveryField) {
  EditorPreferences p;
  p.autosave_seconds = 15.0f;
  p.undo_depth = 250;
  p.ui_scale = 1.5f;
  p.recent = {"/a/walk.kinevo", "/b/run.kinevo"};
  auto back = PreferencesFromJson(PreferencesToJson(p), "p.json");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(back->autosave_seconds, 15.0f);
  EXPECT_EQ(back->undo_depth, 250);
  EXPECT_EQ(back->ui_scale, 1.5f);
  EXPECT_EQ(back->recent, p.recent);
}

TEST(PreferencesJson, MissingFieldsKeepTheirDefaults) {
  auto p = PreferencesFromJson(R"({"ui_scale": 2})", "p.json");
  ASSERT_TRUE(p.ok()) << p.message();
  EXPECT_EQ(p->ui_scale, 2.0f);
  EXPECT_EQ(p->autosave_seconds, 60.0f);
  EXPECT_EQ(p->undo_depth, 1000);
  EXPECT_TRUE(p->recent.empty());
}

TEST(PreferencesJson, StartScreenFlagRoundTrips) {
  EditorPreferences p;
  p.show_start_screen = false;
  auto back = PreferencesFromJson(PreferencesToJson(p), "p.json");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_FALSE(back->show_start_screen);
  p.show_start_screen = true;
  back = PreferencesFromJson(PreferencesToJson(p), "p.json");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_TRUE(back->show_start_screen);
}

// A file written before the start screen existed has no show_start_screen:
// it loads, every other field kept, and the start screen shows.
TEST(PreferencesJson, AFileWithoutTheStartScreenFlagShowsIt) {
  auto p = PreferencesFromJson(
      R"({"version": 1, "autosave_seconds": 30, "undo_depth": 500, "ui_scale": 1.25,
          "recent": ["/a/walk.kinevo"]})",
      "old.json");
  ASSERT_TRUE(p.ok()) << p.message();
  EXPECT_TRUE(p->show_start_screen);
  EXPECT_EQ(p->autosave_seconds, 30.0f);
  EXPECT_EQ(p->undo_depth, 500);
  EXPECT_EQ(p->recent, std::vector<std::string>{"/a/walk.kinevo"});
}

TEST(PreferencesJson, AStartScreenFlagThatIsNotABoolNamesItsPath) {
  auto p = PreferencesFromJson(R"({"show_start_screen": 0})", "p.json");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.message(), "p.json /show_start_screen: expected true or false");
}

TEST(PreferencesJson, NotJsonIsRefusedNamingTheFile) {
  auto p = PreferencesFromJson("{autosave", "/c/preferences.json");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.message(), "/c/preferences.json: not valid JSON");
}

TEST(PreferencesJson, WrongTypeNamesTheJsonPath) {
  auto p = PreferencesFromJson(R"({"autosave_seconds": "soon"})", "p.json");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.message(), "p.json /autosave_seconds: expected a number");
}

TEST(PreferencesJson, OutOfRangeValuesAreRefused) {
  auto depth = PreferencesFromJson(R"({"undo_depth": 3})", "p.json");
  ASSERT_FALSE(depth.ok());
  EXPECT_EQ(depth.message(), "p.json /undo_depth: expected 10 to 100000 steps, got 3");
  auto scale = PreferencesFromJson(R"({"ui_scale": 9.5})", "p.json");
  ASSERT_FALSE(scale.ok());
  EXPECT_EQ(scale.message(), "p.json /ui_scale: expected 0.5 to 3, got 9.5");
  EXPECT_FALSE(PreferencesFromJson(R"({"autosave_seconds": -1})", "p.json").ok());
}

TEST(PreferencesJson, ARecentEntryThatIsNotAStringNamesItsIndex) {
  auto p = PreferencesFromJson(R"({"recent": ["/a.kinevo", 7]})", "p.json");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.message(), "p.json /recent/1: expected a path (a string)");
}

TEST(PreferencesJson, ANewerVersionIsRefused) {
  auto p = PreferencesFromJson(R"({"version": 2})", "p.json");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.message(), "p.json /version: version 2 is newer than this editor reads (1)");
}

// Found in the fuzzing audit: the version was narrowed to int before the
// comparison, so 2^32 + 1 read as 1 and a far newer file was accepted.
TEST(PreferencesJson, AVersionBeyondIntIsNewerNotWrappedAround) {
  auto p = PreferencesFromJson(R"({"version": 4294967297})", "p.json");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.message(), "p.json /version: version 4294967297 is newer than this editor reads (1)");
  auto q = PreferencesFromJson(R"({"version": 18446744073709551615})", "p.json");
  ASSERT_FALSE(q.ok());
  EXPECT_EQ(q.message(),
            "p.json /version: version 18446744073709551615 is newer than this editor reads (1)");
}

TEST_F(PreferencesTest, AMissingFileGivesTheDefaults) {
  auto p = LoadPreferences((dir_ / "none" / "preferences.json").string());
  ASSERT_TRUE(p.ok()) << p.message();
  EXPECT_EQ(p->autosave_seconds, 60.0f);
  EXPECT_EQ(p->undo_depth, 1000);
}

TEST_F(PreferencesTest, ABadFileIsAnErrorNamingIt) {
  const fs::path file = dir_ / "preferences.json";
  Write(file, R"({"undo_depth": "many"})");
  auto p = LoadPreferences(file.string());
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.message(), file.string() + " /undo_depth: expected an integer");
}

TEST_F(PreferencesTest, SaveCreatesTheFolderAndKeepsThePreviousFile) {
  const fs::path file = dir_ / "config" / "kinevo" / "preferences.json";
  EditorPreferences first;
  first.ui_scale = 1.25f;
  ASSERT_TRUE(SavePreferences(first, file.string()).ok());
  EditorPreferences second;
  second.ui_scale = 2.0f;
  ASSERT_TRUE(SavePreferences(second, file.string()).ok());
  auto now = LoadPreferences(file.string());
  ASSERT_TRUE(now.ok()) << now.message();
  EXPECT_EQ(now->ui_scale, 2.0f);
  auto before = LoadPreferences(core::BackupPathFor(file.string()));
  ASSERT_TRUE(before.ok()) << before.message();
  EXPECT_EQ(before->ui_scale, 1.25f);
}

TEST_F(PreferencesTest, SaveWithoutAPathSaysWhy) {
  core::Status s = SavePreferences(EditorPreferences{}, "");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "cannot save preferences: neither XDG_CONFIG_HOME nor HOME is set");
}

TEST(RecentFiles, MostRecentFirstWithoutDuplicates) {
  EditorPreferences p;
  AddRecentFile(p, "/a.kinevo");
  AddRecentFile(p, "/b.kinevo");
  AddRecentFile(p, "/a.kinevo");
  EXPECT_EQ(p.recent, (std::vector<std::string>{"/a.kinevo", "/b.kinevo"}));
}

TEST(RecentFiles, KeepsTheTenMostRecent) {
  EditorPreferences p;
  for (int i = 0; i < 12; ++i) AddRecentFile(p, "/f" + std::to_string(i) + ".kinevo");
  ASSERT_EQ(p.recent.size(), 10u);
  EXPECT_EQ(p.recent.front(), "/f11.kinevo");
  EXPECT_EQ(p.recent.back(), "/f2.kinevo");
}

TEST(RecentFiles, AFileWithMoreThanTenEntriesLoadsTheFirstTen) {
  std::string json = R"({"recent": [)";
  for (int i = 0; i < 12; ++i) json += (i ? ",\"/f" : "\"/f") + std::to_string(i) + "\"";
  json += "]}";
  auto p = PreferencesFromJson(json, "p.json");
  ASSERT_TRUE(p.ok()) << p.message();
  ASSERT_EQ(p->recent.size(), 10u);
  EXPECT_EQ(p->recent.front(), "/f0");
  EXPECT_EQ(p->recent.back(), "/f9");
}

}  // namespace
}  // namespace kinevo::ui
