// The bundled labelled dataset (tests/data/learn/standard_motions.json): the
// example motions of both characters and windows of three CMU captures,
// retargeted onto the humanoid, and the held-out accuracy of a classifier
// trained on it (docs/LEARNING.md §7). Labelled `slow` (tests/CMakeLists.txt):
// importing the captures and training take seconds in Release, minutes under
// the sanitizers.
#include <algorithm>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "learn/classifier/dataset.h"
#include "learn/classifier/motion_classifier.h"

namespace kinevo::learn {
namespace {

const std::string kDatasetPath = std::string(KINEVO_TEST_DATA_DIR) + "/learn/standard_motions.json";

bool IsCapture(const LabelledMotion& m) {
  return m.name.starts_with("cmu_") || m.name.starts_with("cgspeed_");
}

const MotionDataset& Dataset() {
  static const MotionDataset dataset = [] {
    auto loaded = LoadDataset(kDatasetPath);
    EXPECT_TRUE(loaded.ok()) << loaded.message();
    return loaded.ok() ? std::move(loaded).value() : MotionDataset{};
  }();
  return dataset;
}

TEST(StandardDataset, RetargetsEveryMotionOntoTheHumanoid) {
  const MotionDataset& d = Dataset();
  EXPECT_EQ(d.character, "humanoid");
  EXPECT_EQ(d.skeleton.DofCount(), 50);
  ASSERT_EQ(d.examples.size(), 22u);
  ASSERT_EQ(d.test_examples.size(), 6u);
  for (const auto* split : {&d.examples, &d.test_examples}) {
    for (const LabelledMotion& m : *split) {
      EXPECT_EQ(m.clip.dof_count, 50) << m.name;
      EXPECT_GE(m.clip.frame_count, 22) << m.name;  // the 0.7 s run at 30 fps
    }
  }
  // A window of a 120 fps capture: 1.1 s from 0.3 s is frames 36 .. 168.
  const auto walk = std::find_if(d.examples.begin(), d.examples.end(), [](const LabelledMotion& m) {
    return m.name == "cmu_02_01_walk_2";
  });
  ASSERT_NE(walk, d.examples.end());
  EXPECT_EQ(walk->clip.frame_count, 133);
  EXPECT_EQ(walk->clip.frame_rate, 120.0f);
  ASSERT_EQ(d.sections.size(), 5u);
  EXPECT_EQ(d.sections[0].name, "left_leg");
  EXPECT_EQ(d.sections[0].dofs.size(), 7u);
  EXPECT_EQ(d.sections[0].dofs[0], d.skeleton.FindDof("l_thigh.rx"));
}

TEST(StandardDataset, HeldOutSplitIsRealCapturesNeverTrainedOn) {
  const MotionDataset& d = Dataset();
  std::set<std::string> trained;
  for (const LabelledMotion& m : d.examples) trained.insert(m.name);
  int walks = 0, jumps = 0;
  for (const LabelledMotion& m : d.test_examples) {
    EXPECT_TRUE(IsCapture(m)) << m.name;
    EXPECT_FALSE(trained.contains(m.name)) << m.name;
    walks += m.label == "walk";
    jumps += m.label == "jump";
  }
  EXPECT_EQ(walks, 2);
  EXPECT_EQ(jumps, 4);
}

TEST(StandardDataset, HeldOutAccuracyIsAtLeastNinetyPercent) {
  const MotionDataset& d = Dataset();
  ASSERT_FALSE(d.examples.empty());
  ClassifierConfig config;
  config.spectrum = d.spectrum;
  config.sections = d.sections;
  config.labels = DatasetLabels(d);
  config.character = d.character;
  config.section_hidden_units = 6;
  // The settings `kinevo-cli train` uses by default (docs/LEARNING.md §8).
  auto classifier = MotionClassifier::Create(config);
  ASSERT_TRUE(classifier.ok()) << classifier.message();
  auto examples = TrainingExamples(d);
  ASSERT_TRUE(examples.ok()) << examples.message();
  EXPECT_EQ(examples->size(), 596u);
  ClassifierTrainingOptions options;
  options.network.max_epochs = 100;
  options.network.validation_fraction = 0.2;
  options.seed = 1;
  auto report = classifier->Train(*examples, options);
  ASSERT_TRUE(report.ok()) << report.message();
  auto held_out = Evaluate(*classifier, d.test_examples);
  ASSERT_TRUE(held_out.ok()) << held_out.message();
  std::printf("%s", held_out->ToText().c_str());
  EXPECT_GE(held_out->accuracy(), 0.9);
  // Every held-out walk and jump window, each on its own.
  const int walk = classifier->config().LabelIndex("walk");
  const int jump = classifier->config().LabelIndex("jump");
  EXPECT_EQ(held_out->counts[walk][walk], 2);
  EXPECT_EQ(held_out->counts[jump][jump], 4);
}

}  // namespace
}  // namespace kinevo::learn
