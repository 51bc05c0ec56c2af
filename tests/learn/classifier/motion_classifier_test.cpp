#include "learn/classifier/motion_classifier.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "learn/synthetic_motions.h"

#include "support/temp_dir.h"

namespace kinevo::learn {
namespace {

using testing::SyntheticMotions;
using testing::WalkerSections;

ClassifierConfig WalkerConfig() {
  ClassifierConfig config;
  config.sections = WalkerSections();
  config.section_hidden_units = 6;
  config.motion_hidden_units = 6;
  return config;
}

ClassifierTrainingOptions FastTraining() {
  ClassifierTrainingOptions options;
  options.network.max_epochs = 30;
  options.network.validation_fraction = 0.2;
  options.seed = 3;
  return options;
}

std::string TempPath(const std::string& name) {
  return (kinevo::testing::TestTempDir("kinevo_classifier_test") / name).string();
}

// One classifier trained on 20 synthetic motions per label, shared by the
// tests that only read it (training is the slow part).
class TrainedWalker : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SyntheticMotions train_source(101);
    train_ = new std::vector<LabelledMotion>(train_source.Set(20));
    SyntheticMotions test_source(202);  // another seed: motions never seen
    test_ = new std::vector<LabelledMotion>(test_source.Set(20));
    auto made = MotionClassifier::Create(WalkerConfig());
    ASSERT_TRUE(made.ok());
    classifier_ = new MotionClassifier(std::move(made).value());
    auto report = classifier_->Train(*train_, FastTraining());
    ASSERT_TRUE(report.ok()) << report.message();
    report_ = new ClassifierTrainingReport(*report);
  }
  static void TearDownTestSuite() {
    delete train_;
    delete test_;
    delete classifier_;
    delete report_;
  }

  static std::vector<LabelledMotion>* train_;
  static std::vector<LabelledMotion>* test_;
  static MotionClassifier* classifier_;
  static ClassifierTrainingReport* report_;
};
std::vector<LabelledMotion>* TrainedWalker::train_ = nullptr;
std::vector<LabelledMotion>* TrainedWalker::test_ = nullptr;
MotionClassifier* TrainedWalker::classifier_ = nullptr;
ClassifierTrainingReport* TrainedWalker::report_ = nullptr;

// --- configuration ---

TEST(ClassifierConfig, RejectsBadConfigurations) {
  ClassifierConfig config = WalkerConfig();
  EXPECT_TRUE(config.Validate().ok());

  config.labels = {"walk"};
  EXPECT_EQ(config.Validate().message(), "classifier labels: at least two labels are needed");
  config.labels = {"walk", "kick", "walk"};
  EXPECT_EQ(config.Validate().message(), "classifier labels/2: \"walk\" is listed twice");

  config = WalkerConfig();
  config.sections.clear();
  EXPECT_EQ(config.Validate().message(), "classifier sections: at least one section is needed");

  config = WalkerConfig();
  config.target_on = -0.95;
  EXPECT_EQ(config.Validate().message(),
            "classifier targets: expected -1 < target_off < target_on < 1");

  config = WalkerConfig();
  config.spectrum.sample_count = 100;
  EXPECT_FALSE(MotionClassifier::Create(config).ok());
}

TEST(ClassifierConfig, StandardLabelsAreTheDefaultsAndUsersMayAddMore) {
  ClassifierConfig config;
  ASSERT_EQ(config.labels.size(), 5u);
  EXPECT_EQ(config.labels[0], "walk");
  EXPECT_EQ(config.labels[4], "jump");
  config.labels.push_back("cartwheel");
  config.sections = WalkerSections();
  EXPECT_TRUE(config.Validate().ok());
  EXPECT_EQ(config.LabelIndex("cartwheel"), 5);
  EXPECT_EQ(config.LabelIndex("moonwalk"), -1);
}

TEST(FeatureScaling, MapsTheTrainingRangeOntoMinusOneToOne) {
  Eigen::MatrixXd f(3, 3);
  f << 0, 5, 10,   //
      -2, -4, -3,  //
      7, 7, 7;     // constant: no information
  const FeatureScaling s = FeatureScaling::Fit(f);
  const Eigen::MatrixXd x = s.ApplyBatch(f);
  EXPECT_DOUBLE_EQ(x(0, 0), -1.0);
  EXPECT_DOUBLE_EQ(x(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(x(0, 2), 1.0);
  EXPECT_DOUBLE_EQ(x(1, 0), 1.0);
  EXPECT_DOUBLE_EQ(x(1, 1), -1.0);
  EXPECT_DOUBLE_EQ(x(2, 0), 0.0);
  EXPECT_DOUBLE_EQ(s.scale(2), 0.0);
  Eigen::VectorXd outside(3);
  outside << 20, -3, 100;
  EXPECT_DOUBLE_EQ(s.Apply(outside)(0), 3.0);  // beyond the training range: linear
}

// --- probabilities, from a hand-made model file ---

// A trained model whose networks ignore their inputs: every weight 0, so
// each output is tanh(output bias). Section networks have biases `section`,
// the motion network `motion`.
nlohmann::json ConstantModel(const std::vector<double>& section, const std::vector<double>& motion,
                             const std::string& mode) {
  auto net = [](int inputs, const std::vector<double>& bias) {
    nlohmann::json j;
    j["format"] = "kinevo-mlp";
    j["version"] = 1;
    j["activation"] = "tanh";
    j["inputs"] = inputs;
    j["hidden"] = 1;
    j["outputs"] = bias.size();
    j["hidden_weights"] = {std::vector<double>(inputs, 0.0)};
    j["hidden_biases"] = {0.0};
    j["output_weights"] = nlohmann::json::array();
    for (size_t o = 0; o < bias.size(); ++o) j["output_weights"].push_back({0.0});
    j["output_biases"] = bias;
    return j;
  };
  nlohmann::json j;
  j["format"] = "kinevo-motion-classifier";
  j["version"] = 1;
  j["labels"] = {"walk", "kick", "wave"};
  j["spectrum"] = {{"sample_count", 8}, {"bin_count", 2}};
  j["section_hidden_units"] = 1;
  j["motion_hidden_units"] = 1;
  j["probability_mode"] = mode;
  j["softmax_sharpness"] = 2.0;
  j["target_on"] = 0.9;
  j["target_off"] = -0.9;
  j["trained"] = true;
  j["sections"] = {{{"name", "legs"},
                    {"dofs", {0, 1}},
                    {"scaling", {{"center", {0, 0, 0, 0}}, {"scale", {1, 1, 1, 1}}}},
                    {"network", net(4, section)}}};
  j["motion_network"] = net(3, motion);
  return j;
}

core::BakedClip StillClip(int frames, int channels) {
  if (frames == 0) return core::BakedClip();  // the empty clip: no frames, no channels
  return core::BakedClip::FromFrames(30.0f, channels, {},
                                     std::vector<float>(static_cast<size_t>(frames) * channels))
      .value();
}

TEST(ClassifierProbabilities, NormalisedMapsTanhToZeroOneThenDividesBySum) {
  // Motion outputs tanh(b) = 0.6, 0.2, -1 (b = atanh): q = 0.8, 0.6, 0 -> p = 4/7, 3/7, 0.
  const std::vector<double> motion = {std::atanh(0.6), std::atanh(0.2), -30.0};
  auto classifier =
      ClassifierFromJson(ConstantModel({0.0, 0.0, 0.0}, motion, "normalised"), "constant.json");
  ASSERT_TRUE(classifier.ok()) << classifier.message();
  auto c = classifier->Classify(StillClip(10, 2));
  ASSERT_TRUE(c.ok()) << c.message();
  ASSERT_EQ(c->probabilities.size(), 3u);
  EXPECT_NEAR(c->probabilities[0], 4.0 / 7.0, 1e-12);
  EXPECT_NEAR(c->probabilities[1], 3.0 / 7.0, 1e-12);
  EXPECT_NEAR(c->probabilities[2], 0.0, 1e-12);
  EXPECT_EQ(c->best, 0);
  EXPECT_EQ(c->label, "walk");
  // Section outputs all tanh(0) = 0: q = 1/2 each, uniform.
  ASSERT_EQ(c->sections.size(), 1u);
  EXPECT_EQ(c->sections[0].section, "legs");
  for (double p : c->sections[0].probabilities) EXPECT_NEAR(p, 1.0 / 3.0, 1e-12);

  // Constraint scores: positive p(kick) = 3/7, negative "not a walk" = 3/7.
  auto kick = classifier->ConstraintScore(*c, {"kick", false, ""});
  ASSERT_TRUE(kick.ok());
  EXPECT_NEAR(*kick, 3.0 / 7.0, 1e-12);
  auto not_walk = classifier->ConstraintScore(*c, {"walk", true, ""});
  EXPECT_NEAR(*not_walk, 1.0 - 4.0 / 7.0, 1e-12);
  auto legs_wave = classifier->ConstraintScore(*c, {"wave", false, "legs"});
  EXPECT_NEAR(*legs_wave, 1.0 / 3.0, 1e-12);
  EXPECT_EQ(classifier->ConstraintScore(*c, {"moonwalk", false, ""}).message(),
            "classifier constraint: unknown label \"moonwalk\"");
  EXPECT_EQ(classifier->ConstraintScore(*c, {"kick", false, "tail"}).message(),
            "classifier constraint: unknown section \"tail\"");
}

TEST(ClassifierProbabilities, SoftmaxOfSharpenedOutputs) {
  // Outputs y = 0.5, 0, -0.5 with sharpness 2: p ∝ e^1, e^0, e^-1.
  const std::vector<double> motion = {std::atanh(0.5), 0.0, std::atanh(-0.5)};
  auto classifier =
      ClassifierFromJson(ConstantModel({0.0, 0.0, 0.0}, motion, "softmax"), "constant.json");
  ASSERT_TRUE(classifier.ok()) << classifier.message();
  auto c = classifier->Classify(StillClip(4, 2));
  ASSERT_TRUE(c.ok());
  const double z = std::exp(1.0) + 1.0 + std::exp(-1.0);
  EXPECT_NEAR(c->probabilities[0], std::exp(1.0) / z, 1e-12);
  EXPECT_NEAR(c->probabilities[1], 1.0 / z, 1e-12);
  EXPECT_NEAR(c->probabilities[2], std::exp(-1.0) / z, 1e-12);
}

// Found in the fuzzing audit: a section's DOF count times the features per
// DOF was multiplied in int, so 21846 DOFs x 98307 features (a 44 KB file)
// overflowed before any network was read.
TEST(ClassifierFile, NetworkInputsBeyondTheLimitAreRefusedBeforeMultiplyingInInt) {
  nlohmann::json j = ConstantModel({0, 0, 0}, {0, 0, 0}, "normalised");
  j["spectrum"] = {{"sample_count", 65536},
                   {"bin_count", 32769},
                   {"real", true},
                   {"imaginary", true},
                   {"magnitude", true}};
  j["sections"][0]["dofs"] = std::vector<int>(21846, 0);
  EXPECT_EQ(ClassifierFromJson(j, "m.json").message(),
            "m.json /sections/0: 21846 DOFs x 98307 features exceed the limit of 1048576 network "
            "inputs");
}

TEST(ClassifierFile, DamagedModelsNameTheJsonPath) {
  nlohmann::json j = ConstantModel({0, 0, 0}, {0, 0, 0}, "normalised");
  j["sections"][0]["network"]["inputs"] = 6;
  j["sections"][0]["network"]["hidden_weights"] = {std::vector<double>(6, 0.0)};
  EXPECT_EQ(ClassifierFromJson(j, "m.json").message(),
            "m.json /sections/0/network/inputs: expected 4 (2 DOFs x 2 features), got 6");

  j = ConstantModel({0, 0, 0}, {0, 0, 0}, "normalised");
  j["motion_network"]["output_biases"][1] = "high";
  EXPECT_EQ(ClassifierFromJson(j, "m.json").message(),
            "m.json /motion_network/output_biases/1: expected a number, got a string");

  j = ConstantModel({0, 0, 0}, {0, 0, 0}, "normalised");
  j["probability_mode"] = "argmax";
  EXPECT_EQ(ClassifierFromJson(j, "m.json").message(),
            "m.json /probability_mode: expected \"normalised\" or \"softmax\", got \"argmax\"");

  j = ConstantModel({0, 0, 0}, {0, 0, 0}, "normalised");
  j["sections"][0]["scaling"]["scale"].erase(3);
  EXPECT_EQ(ClassifierFromJson(j, "m.json").message(),
            "m.json /sections/0/scaling/scale: expected 4 numbers, got 3");

  j = ConstantModel({0, 0, 0}, {0, 0, 0}, "normalised");
  j["spectrum"]["sample_count"] = 12;
  EXPECT_EQ(
      ClassifierFromJson(j, "m.json").message(),
      "m.json /spectrum: spectrum sample_count: expected a power of two in [2, 65536], got 12");

  j = ConstantModel({0, 0, 0}, {0, 0, 0}, "normalised");
  j["version"] = 2;
  EXPECT_EQ(ClassifierFromJson(j, "m.json").message(),
            "m.json /version: the model was written by a newer Kinevo (format version 2; this "
            "build reads up to 1)");
}

TEST(ClassifierFile, ClipWithTooFewChannelsIsAnErrorNotACrash) {
  auto classifier =
      ClassifierFromJson(ConstantModel({0, 0, 0}, {0, 0, 0}, "normalised"), "constant.json");
  ASSERT_TRUE(classifier.ok());
  auto c = classifier->Classify(StillClip(10, 1));
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.message(),
            "section \"legs\" uses DOF 1 but the clip has only 1 channels (is it the classifier's "
            "character?)");
  EXPECT_EQ(classifier->Classify(StillClip(0, 2)).message(), "the clip has no frames");
}

// --- training errors ---

TEST(ClassifierTraining, RejectsUnknownLabelsAndMismatchedClips) {
  auto classifier = MotionClassifier::Create(WalkerConfig());
  ASSERT_TRUE(classifier.ok());
  SyntheticMotions source(5);
  std::vector<LabelledMotion> examples = source.Set(1);
  examples[3].label = "moonwalk";
  auto report = classifier->Train(examples, FastTraining());
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.message(),
            "examples/3 (punch_0): label \"moonwalk\" is not one of the classifier's labels");
  EXPECT_FALSE(classifier->trained());

  examples = source.Set(1);
  examples[1].section_labels["tail"] = "walk";
  EXPECT_EQ(classifier->Train(examples, FastTraining()).message(),
            "examples/1 (run_0): section_labels names unknown section \"tail\"");

  examples = source.Set(1);
  examples[2].clip = StillClip(20, 4);
  EXPECT_EQ(classifier->Train(examples, FastTraining()).message(),
            "examples/2 (kick_0): section \"right_leg\" uses DOF 4 but the clip has only 4 "
            "channels (is it the classifier's character?)");

  EXPECT_EQ(classifier->Train({}, FastTraining()).message(), "classifier training: no examples");
  ClassifierTrainingOptions incremental = FastTraining();
  incremental.reinitialise = false;
  EXPECT_FALSE(classifier->Train(source.Set(1), incremental).ok());
  EXPECT_EQ(classifier->Classify(StillClip(10, 10)).message(), "classifier: not trained yet");
}

TEST(ClassifierTraining, CancellingLeavesTheClassifierAsItWas) {
  auto classifier = MotionClassifier::Create(WalkerConfig());
  ASSERT_TRUE(classifier.ok());
  const MotionClassifier before = *classifier;
  SyntheticMotions source(6);
  ClassifierTrainingOptions options = FastTraining();
  std::vector<std::string> seen;
  options.on_epoch = [&](std::string_view network, const EpochReport& r) {
    seen.push_back(std::string(network) + ":" + std::to_string(r.epoch));
    return !(network == "right_leg" && r.epoch == 2);
  };
  auto report = classifier->Train(source.Set(3), options);
  ASSERT_TRUE(report.ok()) << report.message();
  EXPECT_TRUE(report->cancelled);
  EXPECT_EQ(seen.back(), "right_leg:2");
  EXPECT_EQ(seen.front(), "left_leg:1");
  EXPECT_FALSE(classifier->trained());
  EXPECT_TRUE(*classifier == before);
}

TEST(ClassifierTraining, OneAndTwoThreadsTrainTheSameClassifierWithTheSameProgress) {
  SyntheticMotions source(8);
  const std::vector<LabelledMotion> examples = source.Set(4);
  ClassifierTrainingOptions options = FastTraining();
  options.network.max_epochs = 8;
  options.attempts = 3;
  auto run = [&](int threads, MotionClassifier* classifier, std::vector<std::string>* log) {
    options.thread_count = threads;
    options.on_epoch = [log](std::string_view network, const EpochReport& r) {
      char mse[32];
      std::snprintf(mse, sizeof(mse), "%a", r.train_mse);  // every bit
      log->push_back(std::string(network) + ":" + std::to_string(r.epoch) + ":" + mse);
      return true;
    };
    return classifier->Train(examples, options);
  };
  auto one = MotionClassifier::Create(WalkerConfig());
  auto two = MotionClassifier::Create(WalkerConfig());
  ASSERT_TRUE(one.ok() && two.ok());
  std::vector<std::string> one_log, two_log;
  auto one_report = run(1, &*one, &one_log);
  auto two_report = run(2, &*two, &two_log);
  ASSERT_TRUE(one_report.ok() && two_report.ok());
  EXPECT_TRUE(*one == *two);
  EXPECT_EQ(one_log, two_log);
  ASSERT_EQ(one_report->networks.size(), two_report->networks.size());
  for (size_t k = 0; k < one_report->networks.size(); ++k) {
    EXPECT_EQ(one_report->networks[k].first, two_report->networks[k].first);
    EXPECT_EQ(one_report->networks[k].second.epochs, two_report->networks[k].second.epochs);
    EXPECT_EQ(one_report->networks[k].second.train_mse, two_report->networks[k].second.train_mse);
  }
  // Grouped as a sequential run makes them: each network's attempts
  // together, the networks in order.
  ASSERT_FALSE(two_log.empty());
  EXPECT_TRUE(two_log.front().starts_with("left_leg:1:"));
  EXPECT_TRUE(two_log.back().starts_with("motion:"));
  int switches = 0;
  for (size_t e = 1; e < two_log.size(); ++e) {
    switches += two_log[e].substr(0, two_log[e].find(':')) !=
                two_log[e - 1].substr(0, two_log[e - 1].find(':'));
  }
  EXPECT_EQ(switches, 4);  // left_leg, right_leg, left_arm, right_arm, motion
}

TEST(ClassifierTraining, CancellingWithTwoThreadsLeavesTheClassifierAsItWas) {
  auto classifier = MotionClassifier::Create(WalkerConfig());
  ASSERT_TRUE(classifier.ok());
  const MotionClassifier before = *classifier;
  SyntheticMotions source(6);
  ClassifierTrainingOptions options = FastTraining();
  options.thread_count = 2;
  std::vector<std::string> seen;
  options.on_epoch = [&](std::string_view network, const EpochReport& r) {
    seen.push_back(std::string(network) + ":" + std::to_string(r.epoch));
    return !(network == "right_leg" && r.epoch == 2);
  };
  auto report = classifier->Train(source.Set(3), options);
  ASSERT_TRUE(report.ok()) << report.message();
  EXPECT_TRUE(report->cancelled);
  EXPECT_EQ(seen.back(), "right_leg:2");  // no call after the one that said stop
  EXPECT_EQ(seen.front(), "left_leg:1");
  EXPECT_FALSE(classifier->trained());
  EXPECT_TRUE(*classifier == before);
}

// --- the trained classifier ---

TEST_F(TrainedWalker, ReportsEveryNetworkInOrder) {
  ASSERT_EQ(report_->networks.size(), 5u);
  EXPECT_EQ(report_->networks[0].first, "left_leg");
  EXPECT_EQ(report_->networks[3].first, "right_arm");
  EXPECT_EQ(report_->networks[4].first, "motion");
  EXPECT_FALSE(report_->cancelled);
  for (const auto& [name, result] : report_->networks) {
    EXPECT_GE(result.epochs, 1) << name;
    EXPECT_LT(result.train_mse, 0.2) << name;
  }
}

TEST_F(TrainedWalker, HeldOutAccuracyIsAtLeastNinetyPercent) {
  auto matrix = Evaluate(*classifier_, *test_);
  ASSERT_TRUE(matrix.ok()) << matrix.message();
  EXPECT_EQ(matrix->total(), 100);
  EXPECT_GE(matrix->accuracy(), 0.9) << matrix->ToText();
  // Every class on its own too.
  for (size_t c = 0; c < matrix->labels.size(); ++c) {
    EXPECT_GE(matrix->counts[c][c], 17) << matrix->labels[c] << "\n" << matrix->ToText();
  }
}

TEST_F(TrainedWalker, ProbabilitiesSumToOneAndConstraintsAreComplementary) {
  for (int j : {0, 2, 7}) {  // a walk, a kick, a kick... of the held-out set
    auto c = classifier_->Classify((*test_)[j].clip);
    ASSERT_TRUE(c.ok());
    double sum = 0.0;
    for (double p : c->probabilities) sum += p;
    EXPECT_NEAR(sum, 1.0, 1e-12);
    for (const SectionClassification& s : c->sections) {
      double section_sum = 0.0;
      for (double p : s.probabilities) section_sum += p;
      EXPECT_NEAR(section_sum, 1.0, 1e-12);
    }
    auto is_kick = classifier_->ConstraintScore((*test_)[j].clip, {"kick", false, ""});
    auto not_kick = classifier_->ConstraintScore((*test_)[j].clip, {"kick", true, ""});
    ASSERT_TRUE(is_kick.ok() && not_kick.ok());
    EXPECT_NEAR(*is_kick + *not_kick, 1.0, 1e-12);
    if ((*test_)[j].label == "kick") {
      EXPECT_GT(*is_kick, 0.5);
    } else {
      EXPECT_LT(*is_kick, 0.5);
    }
  }
}

TEST_F(TrainedWalker, SaveThenLoadClassifiesIdentically) {
  const std::string path = TempPath("walker.json");
  ASSERT_TRUE(SaveClassifier(*classifier_, path).ok());
  auto loaded = LoadClassifier(path);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_TRUE(*loaded == *classifier_);
  for (int j = 0; j < 10; ++j) {
    auto a = classifier_->Classify((*test_)[j].clip);
    auto b = loaded->Classify((*test_)[j].clip);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a->probabilities, b->probabilities);
  }
}

TEST(ClassifierTraining, SameSeedTrainsTheSameClassifier) {
  SyntheticMotions source(8);
  const std::vector<LabelledMotion> examples = source.Set(4);
  ClassifierTrainingOptions options = FastTraining();
  options.network.max_epochs = 5;
  options.attempts = 2;
  auto a = MotionClassifier::Create(WalkerConfig());
  auto b = MotionClassifier::Create(WalkerConfig());
  auto c = MotionClassifier::Create(WalkerConfig());
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_TRUE(a->Train(examples, options).ok());
  ASSERT_TRUE(b->Train(examples, options).ok());
  options.seed += 1;
  ASSERT_TRUE(c->Train(examples, options).ok());
  EXPECT_TRUE(*a == *b);
  EXPECT_FALSE(*a == *c);
}

TEST_F(TrainedWalker, IncrementalRetrainingKeepsScalingAndContinues) {
  MotionClassifier retrained = *classifier_;
  SyntheticMotions more(303);
  std::vector<LabelledMotion> examples = *train_;
  for (LabelledMotion& m : more.Set(4)) examples.push_back(std::move(m));
  ClassifierTrainingOptions options = FastTraining();
  options.reinitialise = false;
  options.network.max_epochs = 5;
  auto report = retrained.Train(examples, options);
  ASSERT_TRUE(report.ok()) << report.message();
  for (int s = 0; s < 4; ++s) {
    EXPECT_TRUE(retrained.section_scaling(s) == classifier_->section_scaling(s));
  }
  auto matrix = Evaluate(retrained, *test_);
  ASSERT_TRUE(matrix.ok());
  EXPECT_GE(matrix->accuracy(), 0.9) << matrix->ToText();
}

}  // namespace
}  // namespace kinevo::learn
