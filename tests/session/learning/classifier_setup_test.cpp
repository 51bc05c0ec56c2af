// The classifier's session setup: sections from a dataset or a bundled
// character, the training setup with its overrides, the skeleton a model
// reads, and the retarget-or-bake rule for clips of other characters.
#include "session/learning/classifier_setup.h"

#include <gtest/gtest.h>

#include <string>

#include "assets/characters/classifier_sections.h"
#include "assets/characters/walker.h"
#include "core/project/project_io.h"

namespace kinevo::session {
namespace {

const std::string kDemo = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";

// The one place that reads BakedClip's layout: frames, channels, values.
::testing::AssertionResult SameMotion(const core::BakedClip& a, const core::BakedClip& b) {
  if (a.frame_count() != b.frame_count() || a.channel_count() != b.channel_count()) {
    return ::testing::AssertionFailure() << a.frame_count() << " x " << a.channel_count() << " vs "
                                         << b.frame_count() << " x " << b.channel_count();
  }
  if (a.values() != b.values()) return ::testing::AssertionFailure() << "values differ";
  return ::testing::AssertionSuccess();
}

class ClassifierSetupTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto loaded = core::LoadProject(kDemo);
    ASSERT_TRUE(loaded.ok()) << loaded.message();
    project_ = std::move(loaded).value();
  }
  const core::Skeleton& SkeletonOf(const std::string& character) const {
    return project_.scene.characters[project_.scene.FindCharacter(character)].skeleton;
  }
  const core::Clip& ClipNamed(const std::string& name) const {
    return project_.clips[project_.FindClip(name)];
  }
  // A classifier config naming `character`, only for BundledTarget.
  static learn::MotionClassifier ClassifierOf(const std::string& character) {
    learn::ClassifierConfig config;
    config.character = character;
    config.sections = {{"legs", {0, 1}}};
    auto classifier = learn::MotionClassifier::Create(config);
    EXPECT_TRUE(classifier.ok()) << classifier.message();
    return std::move(classifier).value();
  }
  // Two walker motions labelled kick and jump, no sections of its own.
  learn::MotionDataset WalkerDataset() const {
    learn::MotionDataset dataset;
    dataset.character = "walker";
    dataset.skeleton = SkeletonOf("walker");
    for (const std::string label : {"kick", "jump"}) {
      auto baked = core::Bake(ClipNamed("walker_" + label), dataset.skeleton);
      EXPECT_TRUE(baked.ok()) << baked.message();
      dataset.examples.push_back({baked.value(), label, {}, label});
    }
    return dataset;
  }

  core::Project project_;
};

// ---- Invalid inputs first.

TEST_F(ClassifierSetupTest, ADatasetWithNeitherSectionsNorCharacterIsRefused) {
  learn::MotionDataset dataset = WalkerDataset();
  dataset.character.clear();
  auto sections = SectionsFor(dataset, "set.json");
  ASSERT_FALSE(sections.ok());
  EXPECT_EQ(sections.message(),
            "set.json: gives neither \"sections\" nor a \"character\" whose sections Kinevo knows");
}

TEST_F(ClassifierSetupTest, ADatasetOfAnUnbundledCharacterMustListItsSections) {
  learn::MotionDataset dataset = WalkerDataset();
  dataset.character = "robot";
  auto sections = SectionsFor(dataset, "set.json");
  ASSERT_FALSE(sections.ok());
  EXPECT_EQ(sections.message(),
            "set.json: character \"robot\" is not a bundled character (humanoid, walker): list "
            "its \"sections\" in the dataset");
}

TEST_F(ClassifierSetupTest, ADatasetWithoutExamplesIsRefused) {
  learn::MotionDataset dataset = WalkerDataset();
  dataset.examples.clear();
  auto setup = MakeTrainingSetup(dataset, "set.json", {}, {}, true);
  ASSERT_FALSE(setup.ok());
  EXPECT_EQ(setup.message(), "set.json: has no training examples");
}

TEST_F(ClassifierSetupTest, AModelOfNoOrAnUnbundledCharacterHasNoBundledTarget) {
  auto none = BundledTarget(ClassifierOf(""));
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.message(), "the model does not say which character it reads");
  auto robot = BundledTarget(ClassifierOf("robot"));
  ASSERT_FALSE(robot.ok());
  EXPECT_EQ(robot.message(), "the model reads character \"robot\", which is not bundled");
}

TEST_F(ClassifierSetupTest, AMissingProjectCharacterOrClipIsNamed) {
  auto target = ProjectTarget(project_, "demo.kinevo", "robot");
  ASSERT_FALSE(target.ok());
  EXPECT_EQ(target.message(), "demo.kinevo: has no character \"robot\"");
  auto walker = ProjectTarget(project_, "demo.kinevo", "walker");
  ASSERT_TRUE(walker.ok());
  auto motions = ProjectMotions(project_, "demo.kinevo", "moonwalk", *walker);
  ASSERT_FALSE(motions.ok());
  EXPECT_EQ(motions.message(), "demo.kinevo: has no clip \"moonwalk\"");
}

// ---- Valid setups.

TEST_F(ClassifierSetupTest, AWalkerDatasetGetsTheBundledWalkerSections) {
  auto sections = SectionsFor(WalkerDataset(), "set.json");
  ASSERT_TRUE(sections.ok()) << sections.message();
  const auto named = assets::ClassifierSections("walker");
  ASSERT_EQ(sections->size(), named.size());
  for (size_t i = 0; i < named.size(); ++i) {
    EXPECT_EQ((*sections)[i].name, named[i].name);
    ASSERT_EQ((*sections)[i].dofs.size(), named[i].dofs.size());
    EXPECT_EQ((*sections)[i].dofs[0], SkeletonOf("walker").FindDof(named[i].dofs[0]));
  }
}

TEST_F(ClassifierSetupTest, TheTrainingSetupTakesTheOverridesAndTheDatasetsCharacter) {
  learn::ClassifierConfig base;
  base.section_hidden_units = 3;
  SpectrumOverride spectrum;
  spectrum.features.emplace();
  spectrum.features->real = false;
  spectrum.features->magnitude = true;
  spectrum.bin_count = 4;
  auto setup = MakeTrainingSetup(WalkerDataset(), "set.json", base, spectrum, false);
  ASSERT_TRUE(setup.ok()) << setup.message();
  EXPECT_EQ(setup->config.character, "walker");
  EXPECT_EQ(setup->config.section_hidden_units, 3);
  EXPECT_EQ(setup->config.spectrum.bin_count, 4);
  EXPECT_EQ(setup->config.spectrum.sample_count, 64);  // the default, not overridden
  EXPECT_FALSE(setup->config.spectrum.real);
  EXPECT_TRUE(setup->config.spectrum.magnitude);
  EXPECT_EQ(setup->config.sections.size(), assets::ClassifierSections("walker").size());
  EXPECT_EQ(setup->examples.size(), 2u);  // not augmented
}

TEST_F(ClassifierSetupTest, AClipOfTheTargetCharacterIsBakedAsItIs) {
  auto walker = BundledTarget(ClassifierOf("walker"));
  ASSERT_TRUE(walker.ok()) << walker.message();
  EXPECT_EQ(walker->skeleton.DofCount(), assets::MakeWalker().DofCount());
  const core::Clip& kick = ClipNamed("walker_kick");
  auto motion = MotionOnTarget(kick, SkeletonOf("walker"), *walker);
  ASSERT_TRUE(motion.ok()) << motion.message();
  auto baked = core::Bake(kick, SkeletonOf("walker"));
  ASSERT_TRUE(baked.ok());
  EXPECT_TRUE(SameMotion(*motion, *baked));
}

TEST_F(ClassifierSetupTest, AClipOfAnotherCharacterIsRetargetedByJointNameThenBaked) {
  auto walker = ProjectTarget(project_, "demo.kinevo", "walker");
  ASSERT_TRUE(walker.ok());
  const core::Clip& kick = ClipNamed("kick");  // the humanoid's
  const core::Skeleton& humanoid = SkeletonOf("humanoid");
  auto motion = MotionOnTarget(kick, humanoid, *walker);
  ASSERT_TRUE(motion.ok()) << motion.message();
  auto retargeted = core::RetargetClip(kick, humanoid, walker->skeleton, "walker",
                                       learn::JointMapByName(humanoid, walker->skeleton));
  ASSERT_TRUE(retargeted.ok()) << retargeted.message();
  auto expected = core::Bake(*retargeted, walker->skeleton);
  ASSERT_TRUE(expected.ok());
  EXPECT_TRUE(SameMotion(*motion, *expected));
  EXPECT_EQ(motion->dof_count(), 10);
}

TEST_F(ClassifierSetupTest, AProjectClipByNameIsNamedAfterItsProject) {
  auto walker = ProjectTarget(project_, "demo.kinevo", "walker");
  ASSERT_TRUE(walker.ok());
  auto one = LoadMotions(kDemo + ":walker_jump", *walker);
  ASSERT_TRUE(one.ok()) << one.message();
  ASSERT_EQ(one->size(), 1u);
  EXPECT_EQ((*one)[0].name, kDemo + ":walker_jump");
  auto all = ProjectMotions(project_, "demo.kinevo", "", *walker);
  ASSERT_TRUE(all.ok()) << all.message();
  EXPECT_EQ(all->size(), project_.clips.size());
}

}  // namespace
}  // namespace kinevo::session
