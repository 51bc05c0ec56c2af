// Training the recogniser's MLP to a fixed error, Kinevo beside FANN
// (libfann-dev, float), same topology, same data, same machine.
//
// Problem: the left-leg section of the synthetic walker motions used by the
// classifier tests — 24 inputs (3 DOFs x 8 real Fourier bins, scaled to
// [-1, 1]), 8 tanh hidden units, 5 tanh outputs (walk, run, kick, punch,
// jump; targets +-0.9), 150 samples. Each iteration trains from the same
// initial state until the training MSE (ours: mean of (y - t)^2 over
// samples and outputs) is <= kTargetMse or the epoch budget runs out.
// Counters: epochs used, the final MSE, and reached (1 when the target was
// met).
//
// FANN is set to match: FANN_SIGMOID_SYMMETRIC with steepness 1 is exactly
// tanh; its weights start from fann_init_weights (its Nguyen-Widrow). FANN
// halves the error of symmetric units before squaring, so its reported MSE
// is ours / 4; the stop test below converts.
#include <cstdlib>
#include <vector>

#include <benchmark/benchmark.h>
#include <fann.h>

#include "learn/classifier/motion_classifier.h"
#include "learn/mlp/training.h"
#include "tests/learn/synthetic_motions.h"

namespace {

using namespace kinevo::learn;

constexpr double kTargetMse = 0.01;
constexpr int kHidden = 8;
// On the gradient summed over a mini-batch of 10.
constexpr double kMiniBatchRate = 0.005;

const TrainingSet& Problem() {
  static const TrainingSet set = [] {
    testing::SyntheticMotions source(7);
    const std::vector<LabelledMotion> motions = source.Set(30);
    const Section leg = testing::WalkerSections()[0];
    auto transform = SpectrumTransform::Create(SpectrumOptions{});
    const int n = static_cast<int>(motions.size());
    Eigen::MatrixXd features(24, n);
    Eigen::MatrixXd targets = Eigen::MatrixXd::Constant(5, n, -0.9);
    for (int j = 0; j < n; ++j) {
      const std::vector<float> f = SectionFeatures(motions[j].clip, leg, *transform);
      for (int i = 0; i < 24; ++i) features(i, j) = f[i];
      for (int c = 0; c < 5; ++c) {
        if (kStandardLabels[c] == motions[j].label) targets(c, j) = 0.9;
      }
    }
    return TrainingSet{FeatureScaling::Fit(features).ApplyBatch(features), targets};
  }();
  return set;
}

void KinevoTrain(benchmark::State& state, TrainingOptions options) {
  const TrainingSet& set = Problem();
  Mlp initial(24, kHidden, 5);
  initial.InitializeNguyenWidrow(1);
  options.goal_mse = kTargetMse;
  TrainingResult last;
  for (auto _ : state) {
    Mlp net = initial;
    auto result = Train(&net, set, options);
    if (!result.ok()) {
      state.SkipWithError(result.message().c_str());
      return;
    }
    last = *result;
    benchmark::DoNotOptimize(net.Parameters().data());
  }
  state.counters["epochs"] = last.epochs;
  state.counters["mse"] = last.train_mse;
  state.counters["reached"] = last.train_mse <= kTargetMse ? 1 : 0;
}

void BM_KinevoLevenbergMarquardt(benchmark::State& state) {
  TrainingOptions options;
  options.algorithm = TrainingAlgorithm::kLevenbergMarquardt;
  options.max_epochs = 1000;
  KinevoTrain(state, options);
}

// Batch gradient descent (one update per epoch, the gradient summed over
// the 150 samples), forward and backward passes in float (the default).
void BM_KinevoGradientDescentMomentum(benchmark::State& state) {
  TrainingOptions options;
  options.algorithm = TrainingAlgorithm::kGradientDescentMomentum;
  options.learning_rate = 0.002;  // on the gradient summed over 150 samples
  options.momentum = 0.9;
  options.max_epochs = 20000;
  KinevoTrain(state, options);
}

// The same in double precision (Mlp::Gradient), as before issue 14.
void BM_KinevoGradientDescentMomentumDouble(benchmark::State& state) {
  TrainingOptions options;
  options.algorithm = TrainingAlgorithm::kGradientDescentMomentum;
  options.learning_rate = 0.002;
  options.momentum = 0.9;
  options.max_epochs = 20000;
  options.single_precision = false;
  KinevoTrain(state, options);
}

// Incremental: an update after every sample, FANN_TRAIN_INCREMENTAL's
// schedule and FANN's settings below (learning rate 0.01, momentum 0.9).
void BM_KinevoIncrementalMomentum(benchmark::State& state) {
  TrainingOptions options;
  options.algorithm = TrainingAlgorithm::kGradientDescentMomentum;
  options.learning_rate = 0.01;
  options.momentum = 0.9;
  options.batch_size = 1;
  options.max_epochs = 20000;
  KinevoTrain(state, options);
}

// Mini-batches of 10 consecutive samples (15 updates an epoch), each a pair
// of matrix products per layer.
void BM_KinevoMiniBatchMomentum(benchmark::State& state) {
  TrainingOptions options;
  options.algorithm = TrainingAlgorithm::kGradientDescentMomentum;
  options.learning_rate = kMiniBatchRate;
  options.momentum = 0.9;
  options.batch_size = 10;
  options.max_epochs = 20000;
  KinevoTrain(state, options);
}

void FannTrain(benchmark::State& state, fann_train_enum algorithm, int max_epochs) {
  const TrainingSet& set = Problem();
  const int n = set.size();
  fann_train_data* data = fann_create_train(n, 24, 5);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < 24; ++i) data->input[j][i] = static_cast<fann_type>(set.inputs(i, j));
    for (int c = 0; c < 5; ++c) data->output[j][c] = static_cast<fann_type>(set.targets(c, j));
  }
  fann* initial = fann_create_standard(3, 24, kHidden, 5);
  fann_set_activation_function_hidden(initial, FANN_SIGMOID_SYMMETRIC);
  fann_set_activation_function_output(initial, FANN_SIGMOID_SYMMETRIC);
  fann_set_activation_steepness_hidden(initial, 1.0f);
  fann_set_activation_steepness_output(initial, 1.0f);
  std::srand(1);  // fann_init_weights draws from rand()
  fann_init_weights(initial, data);

  int epochs = 0;
  double mse = 0.0;
  for (auto _ : state) {
    fann* net = fann_copy(initial);
    // Set after the copy: FANN 2.2's fann_copy resets the training algorithm.
    fann_set_training_algorithm(net, algorithm);
    if (algorithm == FANN_TRAIN_INCREMENTAL) {
      fann_set_learning_rate(net, 0.01f);
      fann_set_learning_momentum(net, 0.9f);
    }
    epochs = 0;
    mse = 4.0 * fann_test_data(net, data);
    while (mse > kTargetMse && epochs < max_epochs) {
      fann_train_epoch(net, data);
      ++epochs;
      // fann_train_epoch's MSE is of the weights before its batch update;
      // test the weights it produced.
      mse = 4.0 * fann_test_data(net, data);
    }
    benchmark::DoNotOptimize(net);
    fann_destroy(net);
  }
  state.counters["epochs"] = epochs;
  state.counters["mse"] = mse;
  state.counters["reached"] = mse <= kTargetMse ? 1 : 0;
  fann_destroy(initial);
  fann_destroy_train(data);
}

void BM_FannRprop(benchmark::State& state) {
  FannTrain(state, FANN_TRAIN_RPROP, 20000);
}
void BM_FannIncrementalMomentum(benchmark::State& state) {
  FannTrain(state, FANN_TRAIN_INCREMENTAL, 20000);
}

BENCHMARK(BM_KinevoLevenbergMarquardt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KinevoGradientDescentMomentum)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KinevoGradientDescentMomentumDouble)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KinevoIncrementalMomentum)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KinevoMiniBatchMomentum)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FannRprop)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FannIncrementalMomentum)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
