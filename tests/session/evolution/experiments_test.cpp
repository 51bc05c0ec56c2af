// The paper's two experiments as presets (session/evolution/experiments.h):
// invalid characters and clips are refused by name, the boxes stand where
// docs/EVOLUTION_RESULTS.md says, the original motions fail, a short seeded
// run succeeds, the classifier constraint is added as one more term, and
// the simulated user drives ranking-only evolution to its threshold.
#include "session/evolution/experiments.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/project/project_io.h"
#include "evolve/fitness/motion_evaluator.h"

namespace kinevo::session {
namespace {

const std::string kDemo = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";

class ExperimentsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto loaded = core::LoadProject(kDemo);
    ASSERT_TRUE(loaded.ok()) << loaded.message();
    project_ = std::move(loaded).value();
    options_.population = 12;
    options_.generations = 5;
    options_.threads = 1;
  }

  const core::Skeleton& Skeleton(const std::string& character) const {
    return project_.scene.characters[static_cast<size_t>(project_.scene.FindCharacter(character))]
        .skeleton;
  }

  // A small classifier of the walker's kick and jump (one section: the
  // legs), trained on the demo's two clips: enough to tell them apart.
  std::shared_ptr<const learn::MotionClassifier> KickOrJump(const std::string& character) {
    const core::Skeleton& s = Skeleton("walker");
    learn::ClassifierConfig config;
    config.character = character;
    config.section_hidden_units = 3;
    config.motion_hidden_units = 3;
    config.labels = {"kick", "jump"};
    learn::Section legs{"legs", {}};
    for (const char* d : {"l_thigh.rx", "r_thigh.rx", "l_knee.rx", "r_knee.rx"}) {
      legs.dofs.push_back(s.FindDof(d));
    }
    config.sections.push_back(legs);
    std::vector<learn::LabelledMotion> examples;
    for (const std::string label : {"kick", "jump"}) {
      auto baked =
          core::Bake(project_.clips[static_cast<size_t>(project_.FindClip("walker_" + label))], s);
      EXPECT_TRUE(baked.ok()) << baked.message();
      examples.push_back({baked.value(), label, {}, label});
    }
    auto classifier = learn::MotionClassifier::Create(config);
    EXPECT_TRUE(classifier.ok()) << classifier.message();
    learn::ClassifierTrainingOptions training;
    training.network.max_epochs = 30;
    training.attempts = 1;
    training.seed = 2;
    auto report = classifier->Train(examples, training);
    EXPECT_TRUE(report.ok()) << report.message();
    return std::make_shared<const learn::MotionClassifier>(std::move(classifier).value());
  }

  core::Project project_;
  ExperimentOptions options_;
};

TEST_F(ExperimentsTest, AnUnknownCharacterIsRefusedByName) {
  auto kick = KickExperiment(project_, "robot", options_);
  ASSERT_FALSE(kick.ok());
  EXPECT_EQ(kick.message(), "experiments: the project has no character \"robot\"");
  auto walk = WalkExperiment(project_, "robot", options_);
  ASSERT_FALSE(walk.ok());
  EXPECT_EQ(walk.message(), "experiments: the project has no character \"robot\"");
}

TEST_F(ExperimentsTest, AMissingExampleClipIsRefusedByName) {
  project_.clips.erase(project_.clips.begin() + project_.FindClip("walker_run"));
  auto walk = WalkExperiment(project_, "walker", options_);
  ASSERT_FALSE(walk.ok());
  EXPECT_EQ(walk.message(), "experiments: the project has no clip \"walker_run\"");
}

TEST_F(ExperimentsTest, TheKickBoxFloatsTwentyCentimetresAboveTheOriginalToePeak) {
  for (const std::string character : {"walker", "humanoid"}) {
    auto e = KickExperiment(project_, character, options_);
    ASSERT_TRUE(e.ok()) << e.message();
    EXPECT_EQ(e->wanted_class, "kick");
    const float underside = e->box.center.y - 0.5f * e->box.size.y;
    EXPECT_NEAR(underside, e->original_toe_peak + 0.20f, 1e-5f) << character;
    EXPECT_FLOAT_EQ(e->box.size.x, 0.25f);
    EXPECT_FLOAT_EQ(e->box.size.y, 0.20f);
    // The toe that rises highest is the kicking one, and the foot is its
    // toe tip and ankle on the same side.
    const std::string toe = Skeleton(character).Joints()[static_cast<size_t>(e->toe)].name;
    ASSERT_EQ(e->foot.size(), 2u);
    EXPECT_EQ(e->foot[0].joint, e->toe);
    EXPECT_EQ(Skeleton(character).Joints()[static_cast<size_t>(e->foot[1].joint)].name,
              toe.substr(0, 2) + "ankle");
    EXPECT_EQ(e->kicking_leg_section, toe.substr(0, 2) == "l_" ? "left_leg" : "right_leg");
  }
}

TEST_F(ExperimentsTest, TheWalkBoxStandsOnTheFloorThreeCentimetresAboveTheSwing) {
  for (const std::string character : {"walker", "humanoid"}) {
    auto e = WalkExperiment(project_, character, options_);
    ASSERT_TRUE(e.ok()) << e.message();
    EXPECT_EQ(e->wanted_class, "walk");
    EXPECT_NEAR(e->box.center.y - 0.5f * e->box.size.y, 0.0f, 1e-6f) << character;
    EXPECT_NEAR(e->box.size.y, e->original_toe_peak + 0.03f, 1e-6f) << character;
    EXPECT_EQ(Skeleton(character).Joints()[static_cast<size_t>(e->toe)].name, "r_toe_tip");
    ASSERT_TRUE(e->config.contains("root_motion"));
    EXPECT_EQ(e->config["root_motion"][0]["dof"], "hips.tz");
  }
}

TEST_F(ExperimentsTest, TheArmsFromAPunchVariantMarksBothArmsInTheKickAndThePunch) {
  options_.arms_from_punch = true;
  auto e = KickExperiment(project_, "humanoid", options_);
  ASSERT_TRUE(e.ok()) << e.message();
  const nlohmann::json& examples = e->config["examples"];
  ASSERT_EQ(examples.size(), 2u);
  EXPECT_EQ(examples[0]["clip"], "kick");
  EXPECT_EQ(examples[1]["clip"], "punch");
  std::vector<std::string> dofs = examples[1]["dofs"];
  EXPECT_EQ(dofs.size(), 12u);  // 4 of the leg, hips.rx, spine.rx, 3 per arm
  EXPECT_NE(std::find(dofs.begin(), dofs.end(), "l_elbow.rx"), dofs.end());
  EXPECT_NE(std::find(dofs.begin(), dofs.end(), "r_upper_arm.rz"), dofs.end());
  auto setup = MakeExperimentSetup(project_, *e, 1);
  ASSERT_TRUE(setup.ok()) << setup.message();
  EXPECT_EQ(setup->limits.size(), 12u);
  EXPECT_FALSE(Succeeded(*e, *setup->problem, OriginalGenome(*setup)));
}

TEST_F(ExperimentsTest, TheOriginalMotionsFail) {
  for (const bool kick : {true, false}) {
    for (const std::string character : {"walker", "humanoid"}) {
      auto e = kick ? KickExperiment(project_, character, options_)
                    : WalkExperiment(project_, character, options_);
      ASSERT_TRUE(e.ok()) << e.message();
      auto setup = MakeExperimentSetup(project_, *e, 1);
      ASSERT_TRUE(setup.ok()) << setup.message();
      EXPECT_FALSE(Succeeded(*e, *setup->problem, OriginalGenome(*setup)))
          << e->title << ", " << character;
    }
  }
}

TEST_F(ExperimentsTest, AShortSeededKickRunSucceeds) {
  auto e = KickExperiment(project_, "walker", options_);
  ASSERT_TRUE(e.ok()) << e.message();
  auto runs = RunExperiment(project_, *e, 1, {}, nullptr);
  ASSERT_TRUE(runs.ok()) << runs.message();
  ASSERT_EQ(runs->size(), 1u);
  const ExperimentRun& run = runs->front();
  ASSERT_EQ(run.success.size(), 6u);  // generations 0 .. 5
  EXPECT_FALSE(run.success.front());  // the initial population's best misses the box
  EXPECT_TRUE(run.success.back());
  EXPECT_GT(run.best_fitness.back(), run.best_fitness.front());
  EXPECT_TRUE(run.recognised.empty());  // no judge given
}

TEST_F(ExperimentsTest, RunsDoNotDependOnTheThreadCount) {
  auto e1 = WalkExperiment(project_, "walker", options_);
  options_.threads = 2;
  auto e2 = WalkExperiment(project_, "walker", options_);
  ASSERT_TRUE(e1.ok() && e2.ok());
  auto a = RunExperiment(project_, *e1, 2, {}, nullptr);
  auto b = RunExperiment(project_, *e2, 2, {}, nullptr);
  ASSERT_TRUE(a.ok() && b.ok());
  for (size_t r = 0; r < 2; ++r) {
    EXPECT_EQ((*a)[r].best_fitness, (*b)[r].best_fitness);
    EXPECT_EQ((*a)[r].success, (*b)[r].success);
  }
}

TEST_F(ExperimentsTest, AClassifierOfAnotherCharacterIsRefused) {
  auto e = KickExperiment(project_, "walker", options_);
  ASSERT_TRUE(e.ok());
  auto setup = MakeExperimentSetup(project_, *e, 1);
  ASSERT_TRUE(setup.ok());
  core::Status st = AddClassConstraint(*setup, KickOrJump("humanoid"), "kick", "", 1.0);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(),
            "class constraint: the classifier was trained for character \"humanoid\", but the "
            "evolved character is \"walker\"");
}

TEST_F(ExperimentsTest, AnUnknownClassOrSectionIsRefused) {
  auto e = KickExperiment(project_, "walker", options_);
  ASSERT_TRUE(e.ok());
  auto setup = MakeExperimentSetup(project_, *e, 1);
  ASSERT_TRUE(setup.ok());
  auto classifier = KickOrJump("walker");
  core::Status st = AddClassConstraint(*setup, classifier, "walk", "", 1.0);
  EXPECT_EQ(st.message(), "class constraint: the classifier has no class \"walk\"");
  st = AddClassConstraint(*setup, classifier, "kick", "tail", 1.0);
  EXPECT_EQ(st.message(), "class constraint: the classifier has no section \"tail\"");
}

TEST_F(ExperimentsTest, TheConstraintIsOneMoreTermScoringTheClassProbability) {
  auto e = KickExperiment(project_, "walker", options_);
  ASSERT_TRUE(e.ok());
  auto setup = MakeExperimentSetup(project_, *e, 1);
  ASSERT_TRUE(setup.ok());
  const size_t terms = setup->problem->fitness().terms().size();
  auto classifier = KickOrJump("walker");
  ASSERT_TRUE(AddClassConstraint(*setup, classifier, "kick", "legs", 0.5).ok());
  const auto& after = setup->problem->fitness().terms();
  ASSERT_EQ(after.size(), terms + 1);
  EXPECT_EQ(after.back().term->Name(), "is a kick");
  EXPECT_DOUBLE_EQ(after.back().weight, 0.5);
  // The term's value is the classifier's probability of "kick" for the legs.
  const evolve::Genome original = OriginalGenome(*setup);
  evolve::CandidateBaker baker(setup->problem);
  const evolve::Candidate& c = baker.Bake(original, 0);
  auto classified = classifier->Classify(*c.motion);
  ASSERT_TRUE(classified.ok());
  EXPECT_DOUBLE_EQ(after.back().term->Evaluate(c), classified->sections[0].probabilities[0]);
  // The small classifier tells the walker's kick from its jump.
  EXPECT_TRUE(RecognisedAs(*classifier, *setup->problem, original, "kick"));
  EXPECT_FALSE(RecognisedAs(*classifier, *setup->problem, original, "jump"));
}

TEST_F(ExperimentsTest, TheSimulatedUserRaisesTheToeByRankingAlone) {
  auto e = KickExperiment(project_, "walker", options_);
  ASSERT_TRUE(e.ok());
  SimulatedUserOptions user;
  user.grid = 6;
  user.max_generations = 10;
  user.threshold = e->original_toe_peak + 0.15f;
  auto run = RunSimulatedUser(project_, *e, 1, user);
  ASSERT_TRUE(run.ok()) << run.message();
  ASSERT_GE(run->generations_needed, 0);
  ASSERT_EQ(run->favourite_toe.size(), static_cast<size_t>(run->generations_needed + 1));
  EXPECT_GE(run->favourite_toe.back(), user.threshold);
  EXPECT_LT(run->favourite_toe.front(), user.threshold);
  // The same seed gives the same run.
  auto again = RunSimulatedUser(project_, *e, 1, user);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->favourite_toe, run->favourite_toe);
}

TEST_F(ExperimentsTest, TheSimulatedUserDoesNotDependOnTheThreadCount) {
  auto one = KickExperiment(project_, "humanoid", options_);
  options_.threads = 2;
  auto two = KickExperiment(project_, "humanoid", options_);
  ASSERT_TRUE(one.ok() && two.ok());
  SimulatedUserOptions user;
  user.grid = 12;
  user.max_generations = 4;
  user.threshold = 100.0f;  // never reached: all generations run
  auto a = RunSimulatedUser(project_, *one, 3, user);
  auto b = RunSimulatedUser(project_, *two, 3, user);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->favourite_toe.size(), 5u);
  EXPECT_EQ(a->favourite_toe, b->favourite_toe);
}

TEST_F(ExperimentsTest, AnUnreachableThresholdIsReportedAsNotReached) {
  auto e = KickExperiment(project_, "walker", options_);
  ASSERT_TRUE(e.ok());
  SimulatedUserOptions user;
  user.max_generations = 3;
  user.threshold = 100.0f;
  auto run = RunSimulatedUser(project_, *e, 1, user);
  ASSERT_TRUE(run.ok()) << run.message();
  EXPECT_EQ(run->generations_needed, -1);
  EXPECT_EQ(run->favourite_toe.size(), 4u);  // generations 0 .. 3
}

}  // namespace
}  // namespace kinevo::session
