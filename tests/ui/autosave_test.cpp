// Autosave and recovery: the policy on a fake clock (when to write), which
// file, the newer-than rule for the startup offer, and a simulated crash: an
// autosave written, the editor gone without cleaning up, the next start
// offered the file with the unsaved edit in it.
#include "ui/autosave.h"

#include <gtest/gtest.h>
#include <unistd.h>  // getpid: one temp folder per test process

#include <chrono>
#include <filesystem>
#include <string>

#include "core/project/project_io.h"
#include "ui/editor_state.h"
#include "ui/panels/menu_bar.h"

namespace kinevo::ui {
namespace {

namespace fs = std::filesystem;

TEST(AutosavePolicy, OffWhenTheIntervalIsZero) {
  EXPECT_FALSE(AutosaveDue(0.0f, true, 5, std::nullopt, 1000.0, 0.0));
}

TEST(AutosavePolicy, NeverForACleanProject) {
  EXPECT_FALSE(AutosaveDue(60.0f, false, 5, std::nullopt, 1000.0, 0.0));
}

TEST(AutosavePolicy, DueOnceTheIntervalHasPassed) {
  EXPECT_FALSE(AutosaveDue(60.0f, true, 5, std::nullopt, 59.9, 0.0));
  EXPECT_TRUE(AutosaveDue(60.0f, true, 5, std::nullopt, 60.0, 0.0));
  EXPECT_TRUE(AutosaveDue(60.0f, true, 5, std::nullopt, 500.0, 100.0));
}

TEST(AutosavePolicy, NotAgainForTheSameRevision) {
  EXPECT_FALSE(AutosaveDue(60.0f, true, 5, 5, 1000.0, 0.0));
  EXPECT_TRUE(AutosaveDue(60.0f, true, 6, 5, 1000.0, 0.0));
}

TEST(RecoveryFile, SitsBesideTheProject) {
  EXPECT_EQ(RecoveryFileFor("/p/walk.kinevo", "/cfg"), "/p/walk.recovery.kinevo");
  EXPECT_EQ(RecoveryBaseFor("/p/walk.kinevo", "/cfg"), "/p/walk.kinevo");
}

TEST(RecoveryFile, AnUntitledProjectGoesToThePreferencesFolder) {
  EXPECT_EQ(RecoveryFileFor("", "/cfg/kinevo"), "/cfg/kinevo/untitled.recovery.kinevo");
}

TEST(RecoveryFile, NowhereWithoutAPathOrAFolder) {
  EXPECT_EQ(RecoveryFileFor("", ""), "");
  EXPECT_FALSE(FindRecovery("", "").has_value());
}

class AutosaveTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("kinevo_autosave_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    project_path_ = (dir_ / "walk.kinevo").string();
    recovery_path_ = (dir_ / "walk.recovery.kinevo").string();
    ASSERT_TRUE(core::SaveProject(NewProject(), project_path_).ok());
    state_.SetProject(NewProject(), project_path_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // An edit through the undo stack: the project becomes dirty.
  void Edit(float value) {
    ASSERT_TRUE(state_.Execute(core::InsertKeyCommand(0, "l_elbow.ry", core::ChannelKind::kDof,
                                                      core::MakeKey(0.0f, value))));
  }
  void SetTime(const std::string& path, fs::file_time_type t) { fs::last_write_time(path, t); }

  fs::path dir_;
  std::string project_path_, recovery_path_;
  EditorState state_;
};

TEST_F(AutosaveTest, NoOfferWithoutARecoveryFile) {
  EXPECT_FALSE(FindRecovery(project_path_, "").has_value());
}

TEST_F(AutosaveTest, OffersARecoveryFileNewerThanTheProject) {
  ASSERT_TRUE(core::SaveRecovery(state_.project, project_path_).ok());
  const auto t = fs::last_write_time(project_path_);
  SetTime(recovery_path_, t + std::chrono::seconds(5));
  auto offer = FindRecovery(project_path_, "");
  ASSERT_TRUE(offer.has_value());
  EXPECT_EQ(offer->recovery_path, recovery_path_);
}

TEST_F(AutosaveTest, NoOfferWhenTheProjectWasSavedAfterTheAutosave) {
  ASSERT_TRUE(core::SaveRecovery(state_.project, project_path_).ok());
  const auto t = fs::last_write_time(project_path_);
  SetTime(recovery_path_, t - std::chrono::seconds(5));
  EXPECT_FALSE(FindRecovery(project_path_, "").has_value());
  SetTime(recovery_path_, t);  // same time: the save holds everything
  EXPECT_FALSE(FindRecovery(project_path_, "").has_value());
}

TEST_F(AutosaveTest, OffersTheRecoveryFileWhenTheProjectIsGone) {
  ASSERT_TRUE(core::SaveRecovery(state_.project, project_path_).ok());
  fs::remove(project_path_);
  EXPECT_TRUE(FindRecovery(project_path_, "").has_value());
}

TEST_F(AutosaveTest, AFolderNamedLikeTheRecoveryFileIsNotOffered) {
  fs::create_directories(recovery_path_);
  EXPECT_FALSE(FindRecovery(project_path_, "").has_value());
}

TEST_F(AutosaveTest, WritesNothingWhileTheProjectIsClean) {
  Autosave autosave;
  for (double t = 0.0; t < 1000.0; t += 30.0) autosave.Tick(state_, t);
  autosave.Wait();
  EXPECT_FALSE(fs::exists(recovery_path_));
}

TEST_F(AutosaveTest, WritesTheDirtyProjectAfterTheIntervalOnAWorker) {
  Autosave autosave;
  autosave.Tick(state_, 0.0);
  Edit(0.5f);
  autosave.Tick(state_, 30.0);
  autosave.Tick(state_, 59.0);
  autosave.Wait();
  EXPECT_FALSE(fs::exists(recovery_path_));  // the interval counts from the last clean moment
  autosave.Tick(state_, 60.0);
  EXPECT_TRUE(autosave.Busy());
  autosave.Wait();
  autosave.Tick(state_, 60.5);  // collects the finished write
  EXPECT_FALSE(autosave.Busy());
  EXPECT_EQ(autosave.written(), recovery_path_);
  auto saved = core::LoadProject(recovery_path_);
  ASSERT_TRUE(saved.ok()) << saved.message();
  EXPECT_TRUE(saved.value() == state_.project);
  // The project file itself is untouched.
  auto original = core::LoadProject(project_path_);
  ASSERT_TRUE(original.ok());
  EXPECT_TRUE(original.value() == NewProject());
}

TEST_F(AutosaveTest, AnEditWhileTheWriteIsInFlightDoesNotReachIt) {
  Autosave autosave;
  autosave.Tick(state_, 0.0);
  Edit(0.5f);
  const core::Project snapshot = state_.project;
  autosave.Tick(state_, 60.0);  // starts the write of `snapshot`
  // Edits right away, while the worker may still be reading the same curves
  // (their keys are shared until written to).
  Edit(0.75f);
  ASSERT_TRUE(state_.Execute(
      core::InsertKeyCommand(0, "l_elbow.ry", core::ChannelKind::kDof, core::MakeKey(0.5f, 2.0f))));
  autosave.Wait();
  autosave.Tick(state_, 60.5);
  auto saved = core::LoadProject(recovery_path_);
  ASSERT_TRUE(saved.ok()) << saved.message();
  EXPECT_TRUE(saved.value() == snapshot);
  EXPECT_FALSE(saved.value() == state_.project);
  const int ch = saved->clips[0].FindChannel("l_elbow.ry");
  ASSERT_GE(ch, 0);
  EXPECT_EQ(saved->clips[0].channels[ch].curve.Evaluate(0.0f), 0.5f);
}

TEST_F(AutosaveTest, WritesOncePerChange) {
  Autosave autosave;
  state_.preferences.autosave_seconds = 10.0f;
  autosave.Tick(state_, 0.0);
  Edit(0.5f);
  autosave.Tick(state_, 10.0);
  autosave.Wait();
  autosave.Tick(state_, 10.1);
  const auto first = fs::last_write_time(recovery_path_);
  fs::last_write_time(recovery_path_, first - std::chrono::hours(1));
  autosave.Tick(state_, 100.0);  // no new edit: nothing to write
  autosave.Wait();
  EXPECT_EQ(fs::last_write_time(recovery_path_), first - std::chrono::hours(1));
  Edit(0.7f);
  autosave.Tick(state_, 111.0);
  autosave.Wait();
  autosave.Tick(state_, 111.1);
  EXPECT_GT(fs::last_write_time(recovery_path_), first - std::chrono::hours(1));
}

TEST_F(AutosaveTest, ASaveRemovesTheRecoveryFile) {
  Autosave autosave;
  autosave.SetIntervalOverride(1.0f);
  autosave.Tick(state_, 0.0);
  Edit(0.5f);
  autosave.Tick(state_, 1.0);
  autosave.Wait();
  autosave.Tick(state_, 1.1);
  ASSERT_TRUE(fs::exists(recovery_path_));
  ASSERT_TRUE(state_.Save(project_path_));
  autosave.Tick(state_, 1.2);
  EXPECT_FALSE(fs::exists(recovery_path_));
  EXPECT_EQ(autosave.written(), "");
}

TEST_F(AutosaveTest, DiscardRemovesTheRecoveryFile) {
  Autosave autosave;
  autosave.SetIntervalOverride(1.0f);
  autosave.Tick(state_, 0.0);
  Edit(0.5f);
  autosave.Tick(state_, 1.0);  // still in flight: Discard waits for it
  autosave.Discard(state_);
  EXPECT_FALSE(fs::exists(recovery_path_));
}

TEST_F(AutosaveTest, AnUntitledProjectIsAutosavedInTheGivenFolder) {
  state_.SetProject(NewProject(), "");
  Autosave autosave;
  autosave.SetUntitledFolder((dir_ / "cfg").string());
  autosave.SetIntervalOverride(1.0f);
  autosave.Tick(state_, 0.0);
  Edit(0.5f);
  autosave.Tick(state_, 2.0);
  autosave.Wait();
  autosave.Tick(state_, 2.1);
  EXPECT_TRUE(fs::exists(dir_ / "cfg" / "untitled.recovery.kinevo"));
  EXPECT_TRUE(FindRecovery("", (dir_ / "cfg").string()).has_value());
}

TEST_F(AutosaveTest, AfterACrashTheNextStartOffersTheUnsavedEdit) {
  {
    Autosave autosave;
    autosave.SetIntervalOverride(1.0f);
    autosave.Tick(state_, 0.0);
    Edit(0.25f);
    autosave.Tick(state_, 1.0);
    autosave.Wait();
    autosave.Tick(state_, 1.1);
    // The process dies here: no save, no Discard, no clean quit.
  }
  auto offer = FindRecovery(project_path_, "");
  ASSERT_TRUE(offer.has_value());
  auto recovered = core::LoadProject(offer->recovery_path);
  ASSERT_TRUE(recovered.ok()) << recovered.message();
  const core::Clip& clip = recovered->clips[0];
  const int ch = clip.FindChannel("l_elbow.ry");
  ASSERT_GE(ch, 0);
  ASSERT_EQ(clip.channels[ch].curve.keys().size(), 1u);
  EXPECT_EQ(clip.channels[ch].curve.keys()[0].value, 0.25f);
}

TEST_F(AutosaveTest, AFailedWriteIsLoggedAsAnError) {
  state_.SetProject(NewProject(), (dir_ / "gone" / "walk.kinevo").string());
  Autosave autosave;
  autosave.SetIntervalOverride(1.0f);
  autosave.Tick(state_, 0.0);
  Edit(0.5f);
  autosave.Tick(state_, 1.0);
  autosave.Wait();
  autosave.Tick(state_, 1.1);
  ASSERT_FALSE(state_.log.empty());
  EXPECT_TRUE(state_.log.back().error);
  EXPECT_NE(state_.log.back().text.find("Autosave failed: "), std::string::npos);
  EXPECT_NE(state_.log.back().text.find("walk.recovery.kinevo"), std::string::npos);
}

TEST(LocalTime, FormatsDateAndTime) {
  const std::string t = FormatLocalTime(0);
  ASSERT_EQ(t.size(), 19u);
  EXPECT_EQ(t[4], '-');
  EXPECT_EQ(t[13], ':');
}

}  // namespace
}  // namespace kinevo::ui
