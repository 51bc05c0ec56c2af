// Training the project's classifier from its labelled clips: the training
// set (counts per label, unlabelled clips skipped, errors that name the clip
// and the character), progress and cancellation on a background job,
// determinism, the model saved as the project's "classifier" extension (one
// undo step) that classifies the training clips, and the incremental warm
// start.
#include "session/learning/project_training.h"

#include <gtest/gtest.h>

#include <atomic>
#include <string>

#include "core/base/background_job.h"
#include "core/project/project_io.h"

namespace kinevo::session {
namespace {

const std::string kDemo = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";

void Label(core::Project* project, const std::string& clip, const std::string& label) {
  const int k = project->FindClip(clip);
  ASSERT_GE(k, 0) << clip;
  project->clips[static_cast<size_t>(k)].label = label;
}

// Small and quick: the walker (10 DOFs), few epochs, one attempt.
ProjectTrainingOptions QuickOptions() {
  ProjectTrainingOptions o = DefaultProjectTraining();
  o.base.section_hidden_units = 4;
  o.base.motion_hidden_units = 4;
  o.training.network.max_epochs = 25;
  o.training.attempts = 1;
  o.incremental_epochs = 5;
  o.augment.variants_per_example = 2;
  return o;
}

class ProjectTrainingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto loaded = core::LoadProject(kDemo);
    ASSERT_TRUE(loaded.ok()) << loaded.message();
    project_ = std::move(loaded).value();
    Label(&project_, "walker_walk", "walk");
    Label(&project_, "walker_run", "run");
    Label(&project_, "walker_kick", "kick");
    Label(&project_, "kick", "kick");  // the humanoid's: another character, not used
  }
  core::Project project_;
};

// ---- the training set: invalid inputs first ----

TEST_F(ProjectTrainingTest, UnknownCharacterIsNamed) {
  auto set = MakeProjectTrainingSet(project_, "demo.kinevo", "robot", QuickOptions());
  ASSERT_FALSE(set.ok());
  EXPECT_EQ(set.message(), "demo.kinevo: has no character 'robot'");
}

TEST_F(ProjectTrainingTest, NamedClipWithoutLabelIsAnError) {
  ProjectTrainingOptions o = QuickOptions();
  o.clips = {"walker_walk", "walker_punch"};
  auto set = MakeProjectTrainingSet(project_, "demo.kinevo", "walker", o);
  ASSERT_FALSE(set.ok());
  EXPECT_EQ(set.message(), "demo.kinevo: clip 'walker_punch' of character 'walker' has no label");
}

TEST_F(ProjectTrainingTest, OneLabelIsNotEnough) {
  Label(&project_, "walker_run", "walk");
  Label(&project_, "walker_kick", "");
  auto set = MakeProjectTrainingSet(project_, "demo.kinevo", "walker", QuickOptions());
  ASSERT_FALSE(set.ok());
  EXPECT_EQ(set.message(),
            "demo.kinevo: character 'walker': training needs at least 2 labels, the labelled "
            "clips use only 'walk'");
}

TEST_F(ProjectTrainingTest, NoLabelledClipsSaysWhereToLabel) {
  for (const char* clip : {"walker_walk", "walker_run", "walker_kick"}) Label(&project_, clip, "");
  auto set = MakeProjectTrainingSet(project_, "demo.kinevo", "walker", QuickOptions());
  ASSERT_FALSE(set.ok());
  EXPECT_EQ(set.message(),
            "demo.kinevo: character 'walker' has no labelled clips (give clips a label in the "
            "inspector)");
}

TEST_F(ProjectTrainingTest, RetrainingRefusesALabelTheModelDoesNotKnow) {
  Label(&project_, "walker_jump", "jump");
  auto set = MakeProjectTrainingSet(project_, "demo.kinevo", "walker", QuickOptions(),
                                    {"walk", "run", "kick"});
  ASSERT_FALSE(set.ok());
  EXPECT_EQ(set.message(),
            "demo.kinevo: clip 'walker_jump' is labelled 'jump', which the project's classifier "
            "does not know (it knows 'walk', 'run', 'kick'): train it afresh instead of "
            "retraining");
}

TEST_F(ProjectTrainingTest, IncrementalWithoutAModelIsAnError) {
  auto session = MakeTrainingSession(project_, "demo.kinevo", "walker", QuickOptions(), true);
  ASSERT_FALSE(session.ok());
  EXPECT_EQ(session.message(), "demo.kinevo: has no classifier to retrain yet (train one first)");
}

TEST_F(ProjectTrainingTest, CountsLabelledClipsOfTheCharacterAndSkipsUnlabelled) {
  Label(&project_, "walker_jump", "walk");
  const ProjectTrainingOptions o = QuickOptions();
  auto set = MakeProjectTrainingSet(project_, "demo.kinevo", "walker", o);
  ASSERT_TRUE(set.ok()) << set.message();
  EXPECT_EQ(set->clips,
            (std::vector<std::string>{"walker_walk", "walker_run", "walker_kick", "walker_jump"}));
  EXPECT_EQ(set->counts, (std::map<std::string, int>{{"walk", 2}, {"run", 1}, {"kick", 1}}));
  // Standard labels in their order (walk, run, kick), only those used.
  EXPECT_EQ(set->config.labels, (std::vector<std::string>{"walk", "run", "kick"}));
  EXPECT_EQ(set->config.character, "walker");
  // Each clip, its mirror image, and variants of both.
  const size_t per_clip = 2 + 2 * static_cast<size_t>(o.augment.variants_per_example);
  EXPECT_EQ(set->examples.size(), 4 * per_clip);
  EXPECT_EQ(set->examples[0].name, "walker_walk");
  EXPECT_EQ(set->examples[3].label, "walk");  // walker_jump, labelled walk here
  for (const learn::LabelledMotion& e : set->examples) EXPECT_NE(e.label, "punch");
}

TEST_F(ProjectTrainingTest, BundledCharacterGetsItsSectionsOthersTheLimbRule) {
  const core::Skeleton& walker =
      project_.scene.characters[static_cast<size_t>(project_.scene.FindCharacter("walker"))]
          .skeleton;
  const std::vector<learn::Section> bundled = CharacterSections(walker, "walker");
  ASSERT_FALSE(bundled.empty());
  EXPECT_EQ(bundled[0].name, "left_leg");
  // The same skeleton under another name: one section per child of the root.
  const std::vector<learn::Section> rule = CharacterSections(walker, "robot");
  ASSERT_FALSE(rule.empty());
  for (const int child : walker.Children(0)) {
    const std::string& name = walker.joint(child).name;
    EXPECT_TRUE(std::any_of(rule.begin(), rule.end(), [&](const learn::Section& s) {
      return s.name == name;
    })) << name;
  }
  // The root's ground-plane DOFs are in no section.
  const core::Joint& root = walker.joint(0);
  for (const learn::Section& s : rule) {
    for (int d : s.dofs) {
      EXPECT_NE(d, root.translation_dof[0]);
      EXPECT_NE(d, root.rotation_dof[1]);
    }
  }
}

// ---- training ----

TEST_F(ProjectTrainingTest, TrainsPublishesProgressAndIsDeterministic) {
  auto session = MakeTrainingSession(project_, "demo.kinevo", "walker", QuickOptions(), false);
  ASSERT_TRUE(session.ok()) << session.message();
  core::BackgroundJob job;
  TrainingSession* s = session->get();
  core::Status status = core::Status::Ok();
  ASSERT_TRUE(job.Start([&](const std::atomic<bool>& stop) { status = s->Run(&stop); }));
  job.Wait();
  ASSERT_TRUE(status.ok()) << status.message();
  const TrainingProgress p = s->Progress();
  EXPECT_TRUE(p.finished);
  EXPECT_FALSE(p.running);
  EXPECT_FALSE(p.cancelled);
  EXPECT_DOUBLE_EQ(p.fraction, 1.0);
  const int networks = static_cast<int>(s->set().config.sections.size()) + 1;
  EXPECT_EQ(p.network_count, networks);
  ASSERT_EQ(static_cast<int>(p.network_starts.size()), networks);
  int epochs = 0;
  for (const auto& [name, result] : s->report().networks) epochs += result.epochs;
  EXPECT_EQ(static_cast<int>(p.loss.size()), epochs);
  EXPECT_EQ(p.network, "motion");
  ASSERT_EQ(p.networks.size(), p.network_starts.size());
  EXPECT_EQ(p.networks.front(), s->set().config.sections.front().name);
  EXPECT_EQ(p.networks.back(), "motion");
  ASSERT_NE(s->result(), nullptr);

  // The same project and seed on this thread: the same bytes.
  auto direct = TrainProjectClassifier(project_, "demo.kinevo", "walker", QuickOptions());
  ASSERT_TRUE(direct.ok()) << direct.message();
  EXPECT_EQ(learn::ClassifierText(*direct), s->ModelText());
  // Another seed: another model.
  ProjectTrainingOptions other = QuickOptions();
  other.training.seed = 7;
  auto reseeded = TrainProjectClassifier(project_, "demo.kinevo", "walker", other);
  ASSERT_TRUE(reseeded.ok()) << reseeded.message();
  EXPECT_NE(learn::ClassifierText(*reseeded), s->ModelText());
}

TEST_F(ProjectTrainingTest, CancelLeavesNoModel) {
  auto session = MakeTrainingSession(project_, "demo.kinevo", "walker", QuickOptions(), false);
  ASSERT_TRUE(session.ok()) << session.message();
  std::atomic<bool> stop{true};
  EXPECT_TRUE((*session)->Run(&stop).ok());
  const TrainingProgress p = (*session)->Progress();
  EXPECT_TRUE(p.finished);
  EXPECT_TRUE(p.cancelled);
  EXPECT_EQ(p.loss.size(), 1u);  // the epoch after which it saw the flag
  EXPECT_EQ((*session)->result(), nullptr);
  EXPECT_EQ((*session)->ModelText(), "");
}

TEST_F(ProjectTrainingTest, SavedModelIsOneUndoStepAndClassifiesTheTrainingClips) {
  auto model = TrainProjectClassifier(project_, "demo.kinevo", "walker", QuickOptions());
  ASSERT_TRUE(model.ok()) << model.message();
  core::UndoStack undo;
  ASSERT_TRUE(undo.Execute(project_, SaveModelCommand(*model)).ok());
  EXPECT_EQ(undo.UndoLabel(), "Train classifier");
  ASSERT_EQ(project_.extensions.count("classifier"), 1u);
  EXPECT_EQ(project_.extensions.at("classifier"), learn::ClassifierText(*model));

  // Through a save and a load, as the editor reopens it.
  auto text = core::ProjectToJson(project_);
  auto reopened = core::ProjectFromJson(text, "saved.kinevo");
  ASSERT_TRUE(reopened.ok()) << reopened.message();
  auto loaded = ProjectClassifier(*reopened, "saved.kinevo");
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  ASSERT_TRUE(loaded->has_value());
  EXPECT_TRUE(**loaded == *model);
  const core::Skeleton& walker =
      reopened->scene.characters[static_cast<size_t>(reopened->scene.FindCharacter("walker"))]
          .skeleton;
  for (const char* clip : {"walker_walk", "walker_run", "walker_kick"}) {
    const core::Clip& c = reopened->clips[static_cast<size_t>(reopened->FindClip(clip))];
    auto baked = core::Bake(c, walker);
    ASSERT_TRUE(baked.ok());
    auto result = (*loaded)->Classify(*baked);
    ASSERT_TRUE(result.ok()) << result.message();
    EXPECT_EQ(result->label, c.label) << clip;
  }

  ASSERT_TRUE(undo.Undo(project_));
  EXPECT_EQ(project_.extensions.count("classifier"), 0u);
}

TEST_F(ProjectTrainingTest, UnreadableModelNamesTheExtension) {
  project_.extensions["classifier"] = R"({"format":"kinevo-motion-classifier","version":99})";
  auto loaded = ProjectClassifier(project_, "demo.kinevo");
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.message().find("demo.kinevo /extensions/classifier"), std::string::npos)
      << loaded.message();
}

TEST_F(ProjectTrainingTest, IncrementalRetrainingStartsAtTheOldLoss) {
  const ProjectTrainingOptions o = QuickOptions();
  auto full = MakeTrainingSession(project_, "demo.kinevo", "walker", o, false);
  ASSERT_TRUE(full.ok()) << full.message();
  ASSERT_TRUE((*full)->Run().ok());
  const TrainingProgress fresh = (*full)->Progress();
  const float fresh_first_loss = fresh.loss.front();
  const double old_loss = (*full)->report().networks.front().second.train_mse;
  project_.extensions["classifier"] = (*full)->ModelText();

  // A newly labelled clip, one of the labels the model knows.
  Label(&project_, "walker_jump", "run");
  auto warm = MakeTrainingSession(project_, "demo.kinevo", "walker", o, true);
  ASSERT_TRUE(warm.ok()) << warm.message();
  EXPECT_TRUE((*warm)->incremental());
  EXPECT_EQ((*warm)->set().clip_count(), 4);
  ASSERT_TRUE((*warm)->Run().ok());
  const TrainingProgress p = (*warm)->Progress();
  ASSERT_FALSE(p.loss.empty());
  // The first network's first epoch starts near where the old model ended
  // (on a larger set), far below a fresh start's first epoch.
  EXPECT_LT(p.loss.front(), 0.5f * fresh_first_loss);
  EXPECT_LT(p.loss.front(), 4.0 * old_loss + 0.05);
  // A few epochs per network, one attempt.
  for (const auto& [name, result] : (*warm)->report().networks) {
    EXPECT_LE(result.epochs, o.incremental_epochs) << name;
  }
  EXPECT_GE((*warm)->training_confusion().accuracy(), 0.75);
}

}  // namespace
}  // namespace kinevo::session
