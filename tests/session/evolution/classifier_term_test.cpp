// The classifier as a fitness term: a model trained for another character,
// or one reading DOFs the skeleton lacks, is refused with a message naming
// the model file and both characters (it used to score every candidate 0).
#include "session/evolution/classifier_term.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/project/project_io.h"
#include "learn/classifier/motion_classifier.h"
#include "session/evolution/evolution_session.h"
#include "session/evolution/evolve_setup.h"
#include "support/temp_dir.h"

namespace kinevo::session {
namespace {

namespace fs = std::filesystem;
using Mode = evolve::ClassConstraintTerm::Mode;

const std::string kDemo = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";

class ClassifierTermTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TestTempDir("kinevo_classifier_term_test");
    auto loaded = core::LoadProject(kDemo);
    ASSERT_TRUE(loaded.ok()) << loaded.message();
    project_ = std::move(loaded).value();
    walker_ = &project_.scene.characters[project_.scene.FindCharacter("walker")].skeleton;
  }

  // A small classifier over three leg DOFs of `trained_on` ("walker" or
  // "humanoid"), trained a few epochs on the demo's kick and jump of that
  // character, saved as `name`. `character` is what the model says it
  // reads ("" for unnamed).
  std::string SaveModel(const std::string& name, const std::string& character,
                        const std::string& trained_on) {
    const core::Skeleton& skeleton =
        project_.scene.characters[project_.scene.FindCharacter(trained_on)].skeleton;
    learn::ClassifierConfig config;
    config.character = character;
    config.section_hidden_units = 2;
    config.motion_hidden_units = 2;
    config.labels = {"kick", "jump"};
    learn::Section legs{"legs", {}};
    for (const char* d : {"l_thigh.rx", "r_thigh.rx", "r_knee.rx"}) {
      legs.dofs.push_back(skeleton.FindDof(d));
    }
    config.sections.push_back(legs);
    std::vector<learn::LabelledMotion> examples;
    for (const std::string label : {"kick", "jump"}) {
      const int ci = project_.FindClip(trained_on == "walker" ? "walker_" + label : label);
      auto baked = core::Bake(project_.clips[static_cast<size_t>(ci)], skeleton);
      EXPECT_TRUE(baked.ok()) << baked.message();
      examples.push_back({baked.value(), label, {}, label});
      examples.push_back({baked.value(), label, {}, label});
    }
    auto classifier = learn::MotionClassifier::Create(config);
    EXPECT_TRUE(classifier.ok()) << classifier.message();
    learn::ClassifierTrainingOptions options;
    options.network.max_epochs = 5;
    options.attempts = 1;
    options.seed = 3;
    auto report = classifier->Train(examples, options);
    EXPECT_TRUE(report.ok()) << report.message();
    const std::string path = (dir_ / name).string();
    EXPECT_TRUE(learn::SaveClassifier(classifier.value(), path).ok());
    return path;
  }

  fs::path dir_;
  core::Project project_;
  const core::Skeleton* walker_ = nullptr;
};

TEST_F(ClassifierTermTest, AModelOfAnotherCharacterIsRefusedNamingBoth) {
  const std::string model = SaveModel("humanoid_model.json", "humanoid", "humanoid");
  auto term = ClassifierTerm::Load(model, "kick", Mode::kMustBe, "", "walker", *walker_);
  ASSERT_FALSE(term.ok());
  EXPECT_EQ(term.message(), model +
                                ": the classifier was trained for character \"humanoid\", but the "
                                "evolved character is \"walker\"");
}

TEST_F(ClassifierTermTest, AModelReadingMissingDofsIsRefusedNamingTheFile) {
  // Trained on the humanoid's 50 DOFs without saying so, used on the walker's 10.
  const std::string model = SaveModel("unnamed_model.json", "", "humanoid");
  const core::Skeleton& humanoid =
      project_.scene.characters[project_.scene.FindCharacter("humanoid")].skeleton;
  const int first = humanoid.FindDof("l_thigh.rx");
  ASSERT_GE(first, walker_->DofCount());
  auto term = ClassifierTerm::Load(model, "kick", Mode::kMustBe, "", "walker", *walker_);
  ASSERT_FALSE(term.ok());
  EXPECT_EQ(term.message(), model + ": the classifier's section \"legs\" reads DOF " +
                                std::to_string(first) + ", but the character has 10 DOFs (the " +
                                "model was trained for an unnamed character)");
}

TEST_F(ClassifierTermTest, AnUnknownClassOrSectionIsNamed) {
  const std::string model = SaveModel("walker_model.json", "walker", "walker");
  auto label = ClassifierTerm::Load(model, "kik", Mode::kMustBe, "", "walker", *walker_);
  ASSERT_FALSE(label.ok());
  EXPECT_EQ(label.message(), model + " has no class \"kik\" (it knows kick, jump)");
  auto section = ClassifierTerm::Load(model, "kick", Mode::kMustBe, "arms", "walker", *walker_);
  ASSERT_FALSE(section.ok());
  EXPECT_EQ(section.message(), model + " has no section \"arms\"");
}

TEST_F(ClassifierTermTest, TheConfigReaderNamesTheTermsPathForARefusedModel) {
  SaveModel("humanoid_model.json", "humanoid", "humanoid");
  const nlohmann::json config = nlohmann::json::parse(R"({
    "character": "walker", "base_clip": "walker_kick",
    "examples": [{"clip": "walker_kick", "dofs": ["r_knee.rx"]}],
    "population": 4, "generations": 1, "threads": 1,
    "fitness": [{"term": "classifier", "model": "humanoid_model.json", "label": "kick"}]
  })");
  const std::string source = (dir_ / "evolve.json").string();
  auto setup = MakeEvolveSetup(project_, config, source);
  ASSERT_FALSE(setup.ok());
  EXPECT_EQ(setup.message(), source + " /fitness/0: " + (dir_ / "humanoid_model.json").string() +
                                 ": the classifier was trained for character \"humanoid\", but "
                                 "the evolved character is \"walker\"");
}

TEST_F(ClassifierTermTest, AModelOfTheEvolvedCharacterScoresAProbability) {
  const std::string model = SaveModel("walker_model.json", "walker", "walker");
  auto term = ClassifierTerm::Load(model, "kick", Mode::kMustBe, "legs", "walker", *walker_);
  ASSERT_TRUE(term.ok()) << term.message();
  EXPECT_TRUE((*term)->Validate(*walker_).ok());
  auto baked = core::Bake(project_.clips[project_.FindClip("walker_kick")], *walker_);
  ASSERT_TRUE(baked.ok());
  evolve::Candidate candidate;
  candidate.motion = &baked.value();
  const double p = (*term)->ClassProbability(candidate);
  EXPECT_GT(p, 0.0);
  EXPECT_LE(p, 1.0);
}

}  // namespace
}  // namespace kinevo::session

namespace kinevo::session {
namespace {

TEST_F(ClassifierTermTest, TheProjectsClassifierIsReadFromItsText) {
  const std::string model = SaveModel("walker_model.json", "walker", "walker");
  auto text = core::ReadFile(model);
  ASSERT_TRUE(text.ok());
  project_.extensions["classifier"] = *text;
  auto config_for = [](const std::string& model_name) {
    nlohmann::json c = nlohmann::json::parse(R"({
      "character": "walker", "base_clip": "walker_kick",
      "examples": [{"clip": "walker_kick", "dofs": ["r_thigh.rx", "r_knee.rx"]},
                   {"clip": "walker_jump", "dofs": ["r_thigh.rx", "r_knee.rx"]}],
      "population": 6, "seed": 2, "threads": 2,
      "fitness": [{"term": "classifier", "weight": 1, "label": "kick", "section": "legs"}]})");
    c["fitness"][0]["model"] = model_name;
    return c;
  };
  auto from_project = EvolutionSession::FromConfig(project_, config_for("project"), "t.json");
  ASSERT_TRUE(from_project.ok()) << from_project.message();
  ASSERT_TRUE(from_project->Start().ok());
  ASSERT_TRUE(from_project->HasClassifier());
  auto seen = from_project->RecognizeCandidate(from_project->ga().population()[0]);
  ASSERT_TRUE(seen.ok()) << seen.message();
  EXPECT_TRUE(seen->whole_label == "kick" || seen->whole_label == "jump") << seen->whole_label;
  ASSERT_EQ(seen->section_labels.size(), 1u);
  EXPECT_EQ(seen->section_labels[0].rfind("legs: ", 0), 0u) << seen->section_labels[0];
  EXPECT_GE(seen->class_score, 0.0);
  EXPECT_LE(seen->class_score, 1.0);
  // The same model from its file scores every candidate the same.
  auto from_file = EvolutionSession::FromConfig(project_, config_for(model), "t.json");
  ASSERT_TRUE(from_file.ok()) << from_file.message();
  ASSERT_TRUE(from_file->Start().ok());
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(from_file->ga().population()[i].fitness, from_project->ga().population()[i].fitness);
  }
  // The plot's classifier score: NaN until a front end records it.
  EXPECT_TRUE(std::isnan(from_project->document().records[0].class_score));
  from_project->RecordClassScore(seen->class_score);
  EXPECT_EQ(from_project->document().records[0].class_score, seen->class_score);
}

}  // namespace
}  // namespace kinevo::session
