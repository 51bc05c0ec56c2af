// The Learn panel's headless half: the labels the inspector offers, the
// clips and counts of a character, a training started on the background job
// landing in the project as one undo step once Tick sees it finished, a
// run dropped when the project was replaced, and classifying the current
// clip with the project's model.
#include "ui/learn/classifier_training.h"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "core/project/project_io.h"

namespace kinevo::ui {
namespace {

const std::string kDemo = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";

class ClassifierTrainingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(state_.Open(kDemo));
    for (auto [clip, label] : {std::pair{"walker_walk", "walk"}, std::pair{"walker_run", "run"},
                               std::pair{"walker_kick", "kick"}}) {
      ASSERT_TRUE(state_.Execute(core::SetClipLabelCommand(state_.project.FindClip(clip), label)));
    }
    training_.SetCharacter("walker");
    training_.options.base.section_hidden_units = 4;
    training_.options.base.motion_hidden_units = 4;
    training_.options.training.network.max_epochs = 20;
    training_.options.training.attempts = 1;
  }

  // Ticks like the editor's frames until the run is handled.
  void Finish() {
    for (int i = 0; i < 24000 && training_.Running(); ++i) {  // at most 120 s (ASan, loaded)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_FALSE(training_.Running());
    training_.Tick(state_);
  }

  EditorState state_;
  ClassifierTraining training_;
};

TEST_F(ClassifierTrainingTest, OffersStandardLabelsThenTheProjectsOwn) {
  ASSERT_TRUE(state_.Execute(core::SetClipLabelCommand(state_.project.FindClip("punch"), "hook")));
  const std::vector<std::string> labels = ProjectLabels(state_.project);
  ASSERT_EQ(labels.size(), learn::kStandardLabels.size() + 1);
  EXPECT_EQ(labels.front(), "walk");
  EXPECT_EQ(labels.back(), "hook");
}

TEST_F(ClassifierTrainingTest, ListsTheCharactersClipsAndCounts) {
  const CharacterClips clips = ClipsOf(state_.project, "walker");
  EXPECT_EQ(clips.clips.size(), 5u);
  EXPECT_EQ(clips.labelled, 3);
  EXPECT_EQ(clips.counts, (std::map<std::string, int>{{"kick", 1}, {"run", 1}, {"walk", 1}}));
  EXPECT_EQ(clips.clips[3], (std::pair<std::string, std::string>{"walker_punch", ""}));
}

TEST_F(ClassifierTrainingTest, RefusesToStartWithOneLabelAndSaysWhy) {
  for (const char* clip : {"walker_run", "walker_kick"}) {
    ASSERT_TRUE(state_.Execute(core::SetClipLabelCommand(state_.project.FindClip(clip), "walk")));
  }
  EXPECT_FALSE(training_.Start(state_, false));
  ASSERT_FALSE(state_.log.empty());
  EXPECT_TRUE(state_.log.back().error);
  EXPECT_NE(state_.log.back().text.find("training needs at least 2 labels"), std::string::npos)
      << state_.log.back().text;
}

TEST_F(ClassifierTrainingTest, FinishedRunBecomesOneUndoStepAndClassifies) {
  ASSERT_TRUE(training_.Start(state_, false));
  Finish();
  ASSERT_EQ(state_.project.extensions.count("classifier"), 1u);
  EXPECT_EQ(state_.undo.UndoLabel(), "Train classifier");
  ASSERT_NE(training_.Model(state_), nullptr);
  const learn::ConfusionMatrix* confusion = training_.Confusion(state_);
  ASSERT_NE(confusion, nullptr);
  EXPECT_GT(confusion->total(), 3);
  EXPECT_EQ(training_.Progress().fraction, 1.0);

  ASSERT_TRUE(state_.SelectClipByName("walker_kick"));
  ASSERT_TRUE(training_.ClassifyCurrentClip(state_));
  ASSERT_TRUE(training_.classification().has_value());
  EXPECT_EQ(training_.classification()->label, "kick");
  EXPECT_EQ(training_.classified_clip(), "walker_kick");

  // Retrain incrementally: another undo step; undo it, then the training.
  ASSERT_TRUE(training_.Start(state_, true));
  Finish();
  EXPECT_EQ(state_.undo.UndoLabel(), "Retrain classifier");
  state_.Undo();
  state_.Undo();
  EXPECT_EQ(state_.project.extensions.count("classifier"), 0u);
  EXPECT_EQ(training_.Model(state_), nullptr);
}

TEST_F(ClassifierTrainingTest, AfterTeachRetrainsWarmOnlyWhenTheModelKnowsTheLabel) {
  // No model yet: a first training, not an error.
  ASSERT_TRUE(training_.StartAfterTeach(state_, "kick"));
  EXPECT_FALSE(training_.last_run_incremental());
  Finish();
  EXPECT_EQ(state_.undo.UndoLabel(), "Train classifier");
  // Another clip of a known class: the incremental mode.
  ASSERT_TRUE(
      state_.Execute(core::SetClipLabelCommand(state_.project.FindClip("walker_jump"), "kick")));
  ASSERT_TRUE(training_.StartAfterTeach(state_, "kick"));
  EXPECT_TRUE(training_.last_run_incremental());
  Finish();
  EXPECT_EQ(state_.undo.UndoLabel(), "Retrain classifier");
  // A class the model does not know: trained afresh, and the log says why.
  ASSERT_TRUE(
      state_.Execute(core::SetClipLabelCommand(state_.project.FindClip("walker_punch"), "punch")));
  ASSERT_TRUE(training_.StartAfterTeach(state_, "punch"));
  EXPECT_FALSE(training_.last_run_incremental());
  bool said = false;
  for (const auto& line : state_.log) {
    said = said || line.text.find("does not know 'punch' yet") != std::string::npos;
  }
  EXPECT_TRUE(said);
  Finish();
  EXPECT_EQ(state_.undo.UndoLabel(), "Train classifier");
}

TEST_F(ClassifierTrainingTest, RunForAReplacedProjectIsDropped) {
  ASSERT_TRUE(training_.Start(state_, false));
  ASSERT_TRUE(state_.Open(kDemo));
  Finish();
  EXPECT_EQ(state_.project.extensions.count("classifier"), 0u);
  EXPECT_NE(state_.log.back().text.find("no longer open"), std::string::npos)
      << state_.log.back().text;
}

}  // namespace
}  // namespace kinevo::ui
