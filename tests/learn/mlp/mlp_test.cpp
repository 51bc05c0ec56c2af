#include "learn/mlp/mlp.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "learn/mlp/training.h"

#include "support/temp_dir.h"

namespace kinevo::learn {
namespace {

// XOR on {-1, 1}^2 with targets +-0.9 (reachable by tanh units).
TrainingSet Xor() {
  TrainingSet set;
  set.inputs.resize(2, 4);
  set.targets.resize(1, 4);
  set.inputs << -1, -1, 1, 1,  //
      -1, 1, -1, 1;
  set.targets << -0.9, 0.9, 0.9, -0.9;
  return set;
}

// t = 0.8 sin(pi x) on `count` points of [-1, 1].
TrainingSet Sine(int count, double offset = 0.0) {
  TrainingSet set;
  set.inputs.resize(1, count);
  set.targets.resize(1, count);
  for (int j = 0; j < count; ++j) {
    const double x = -1.0 + 2.0 * (j + offset) / (count - 1);
    set.inputs(0, j) = x;
    set.targets(0, j) = 0.8 * std::sin(std::numbers::pi * x);
  }
  return set;
}

TrainingSet RandomSet(int inputs, int outputs, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TrainingSet set;
  set.inputs.resize(inputs, count);
  set.targets.resize(outputs, count);
  for (Eigen::Index k = 0; k < set.inputs.size(); ++k) set.inputs.data()[k] = u(rng);
  for (Eigen::Index k = 0; k < set.targets.size(); ++k) set.targets.data()[k] = 0.9 * u(rng);
  return set;
}

std::string TempPath(const std::string& name) {
  return (kinevo::testing::TestTempDir("kinevo_mlp_test") / name).string();
}

// --- shape and initialisation ---

TEST(Mlp, ParameterCountAndLayout) {
  Mlp net(3, 4, 2);
  EXPECT_EQ(net.ParameterCount(), 4 * (3 + 1) + 2 * (4 + 1));
  Eigen::VectorXd p(net.ParameterCount());
  for (int k = 0; k < p.size(); ++k) p(k) = k;
  net.SetParameters(p);
  // W1 column-major (H x I), b1, W2 column-major (O x H), b2.
  EXPECT_EQ(net.hidden_weights()(1, 0), 1.0);
  EXPECT_EQ(net.hidden_weights()(0, 1), 4.0);
  EXPECT_EQ(net.hidden_biases()(0), 12.0);
  EXPECT_EQ(net.output_weights()(1, 0), 17.0);
  EXPECT_EQ(net.output_biases()(1), 25.0);
  EXPECT_EQ(net.Parameters(), p);
}

TEST(Mlp, ForwardIsTanhOfTanh) {
  // One input, one hidden unit, one output: y = tanh(w2 tanh(w1 x + b1) + b2).
  Mlp net(1, 1, 1);
  Eigen::VectorXd p(4);
  p << 0.5, -0.2, 1.5, 0.1;
  net.SetParameters(p);
  Eigen::VectorXd x(1);
  x << 0.8;
  const double want = std::tanh(1.5 * std::tanh(0.5 * 0.8 - 0.2) + 0.1);
  EXPECT_NEAR(net.Forward(x)(0), want, 1e-15);
  Eigen::MatrixXd batch(1, 2);
  batch << 0.8, 0.8;
  EXPECT_NEAR(net.ForwardBatch(batch)(0, 1), want, 1e-15);
}

TEST(Mlp, NguyenWidrowBetaIsPointSevenTimesHToTheOneOverI) {
  EXPECT_NEAR(Mlp(2, 4, 1).NguyenWidrowBeta(), 1.4, 1e-15);  // 0.7 * 4^(1/2)
  EXPECT_NEAR(Mlp(3, 8, 1).NguyenWidrowBeta(), 1.4, 1e-15);  // 0.7 * 8^(1/3)
  EXPECT_NEAR(Mlp(1, 5, 2).NguyenWidrowBeta(), 3.5, 1e-15);  // 0.7 * 5
  EXPECT_NEAR(Mlp(40, 10, 5).NguyenWidrowBeta(), 0.7 * std::pow(10.0, 1.0 / 40.0), 1e-15);
}

TEST(Mlp, NguyenWidrowScalesEveryHiddenUnitToBeta) {
  for (auto [i, h, o] : {std::tuple{2, 4, 1}, std::tuple{48, 12, 6}, std::tuple{1, 30, 3}}) {
    Mlp net(i, h, o);
    net.InitializeNguyenWidrow(7);
    const double beta = net.NguyenWidrowBeta();
    for (int u = 0; u < h; ++u) {
      EXPECT_NEAR(net.hidden_weights().row(u).norm(), beta, 1e-12) << "unit " << u;
      EXPECT_LE(std::abs(net.hidden_biases()(u)), beta);
    }
    EXPECT_LE(net.output_weights().cwiseAbs().maxCoeff(), 0.5);
    EXPECT_LE(net.output_biases().cwiseAbs().maxCoeff(), 0.5);
    // Not degenerate: biases spread over the range rather than sitting at 0.
    if (h >= 12) {
      EXPECT_GT(net.hidden_biases().cwiseAbs().maxCoeff(), 0.5 * beta);
    }
  }
}

TEST(Mlp, SameSeedGivesIdenticalWeightsAndAnotherSeedDoesNot) {
  Mlp a(5, 6, 2), b(5, 6, 2), c(5, 6, 2);
  a.InitializeNguyenWidrow(42);
  b.InitializeNguyenWidrow(42);
  c.InitializeNguyenWidrow(43);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
  // Training is deterministic too.
  const TrainingSet set = RandomSet(5, 2, 20, 3);
  TrainingOptions options;
  options.max_epochs = 20;
  options.validation_fraction = 0.25;
  options.split_seed = 9;
  ASSERT_TRUE(Train(&a, set, options).ok());
  ASSERT_TRUE(Train(&b, set, options).ok());
  EXPECT_TRUE(a == b);
}

// --- gradients ---

TEST(Mlp, BackpropGradientMatchesCentralDifferences) {
  Mlp net(4, 5, 3);
  net.InitializeNguyenWidrow(11);
  const TrainingSet set = RandomSet(4, 3, 7, 5);
  Eigen::VectorXd gradient;
  const double error = net.Gradient(set, &gradient);
  EXPECT_NEAR(error, net.Error(set), 1e-14);
  const Eigen::VectorXd p = net.Parameters();
  const double h = 1e-5;
  Mlp probe = net;
  for (int k = 0; k < p.size(); ++k) {
    Eigen::VectorXd q = p;
    q(k) += h;
    probe.SetParameters(q);
    const double plus = probe.Error(set);
    q(k) -= 2 * h;
    probe.SetParameters(q);
    const double minus = probe.Error(set);
    const double numeric = (plus - minus) / (2 * h);
    EXPECT_LE(std::abs(numeric - gradient(k)), 1e-5 * std::max(std::abs(gradient(k)), 1e-3))
        << "parameter " << k << ": backprop " << gradient(k) << ", numeric " << numeric;
  }
}

TEST(Mlp, JacobianMatchesCentralDifferencesAndGivesTheGradient) {
  Mlp net(3, 4, 2);
  net.InitializeNguyenWidrow(2);
  const TrainingSet set = RandomSet(3, 2, 5, 8);
  Eigen::MatrixXd jacobian;
  Eigen::VectorXd residuals;
  const double error = net.Jacobian(set, &jacobian, &residuals);
  ASSERT_EQ(jacobian.rows(), 10);
  ASSERT_EQ(jacobian.cols(), net.ParameterCount());
  EXPECT_NEAR(error, net.Error(set), 1e-14);
  // Residual row j O + o is y_o(x_j) - t_oj.
  const Eigen::MatrixXd y = net.ForwardBatch(set.inputs);
  EXPECT_NEAR(residuals(3), y(1, 1) - set.targets(1, 1), 1e-15);

  Eigen::VectorXd gradient;
  net.Gradient(set, &gradient);
  EXPECT_LE((jacobian.transpose() * residuals - gradient).norm(), 1e-12 * gradient.norm());

  const Eigen::VectorXd p = net.Parameters();
  const double h = 1e-5;
  Mlp probe = net;
  for (int k = 0; k < p.size(); ++k) {
    Eigen::VectorXd q = p;
    q(k) += h;
    probe.SetParameters(q);
    const Eigen::MatrixXd plus = probe.ForwardBatch(set.inputs);
    q(k) -= 2 * h;
    probe.SetParameters(q);
    const Eigen::MatrixXd minus = probe.ForwardBatch(set.inputs);
    for (int j = 0; j < set.size(); ++j) {
      for (int o = 0; o < 2; ++o) {
        const double numeric = (plus(o, j) - minus(o, j)) / (2 * h);
        const double analytic = jacobian(j * 2 + o, k);
        EXPECT_LE(std::abs(numeric - analytic), 1e-5 * std::max(std::abs(analytic), 1e-3))
            << "row " << j * 2 + o << " parameter " << k;
      }
    }
  }
}

TEST(Mlp, StructuredGaussNewtonEqualsJacobianTransposeJacobian) {
  // Shapes where the sample chunking (64) splits the set unevenly.
  for (auto [i, h, o, n] : {std::tuple{3, 4, 2, 5}, std::tuple{7, 5, 3, 150},
                            std::tuple{1, 2, 1, 1}, std::tuple{20, 6, 5, 70}}) {
    Mlp net(i, h, o);
    net.InitializeNguyenWidrow(static_cast<uint64_t>(n));
    const TrainingSet set = RandomSet(i, o, n, static_cast<unsigned>(i + h));
    Eigen::MatrixXd jacobian, jtj;
    Eigen::VectorXd residuals, jtr, gradient;
    net.Jacobian(set, &jacobian, &residuals);
    const double error = net.GaussNewton(set, &jtj, &jtr);
    net.Gradient(set, &gradient);
    const Eigen::MatrixXd dense = jacobian.transpose() * jacobian;
    EXPECT_NEAR(error, net.Error(set), 1e-14);
    EXPECT_LE((jtj - dense).norm(), 1e-12 * dense.norm()) << i << " " << h << " " << o << " " << n;
    EXPECT_LE((jtr - gradient).norm(), 1e-14 * (1.0 + gradient.norm()));
  }
}

// The batched passes against the sum of one-sample passes: the matrix
// products must sum exactly what the old per-sample backpropagation summed.
TEST(Mlp, BatchedGradientEqualsTheSumOfPerSampleGradients) {
  Mlp net(24, 8, 5);
  net.InitializeNguyenWidrow(3);
  const TrainingSet set = RandomSet(24, 5, 150, 9);
  Eigen::VectorXd batched;
  const double error = net.Gradient(set, &batched);
  Eigen::VectorXd summed = Eigen::VectorXd::Zero(net.ParameterCount()), one;
  double summed_error = 0.0;
  for (int j = 0; j < set.size(); ++j) {
    summed_error += net.Gradient(set.Subset({j}), &one);
    summed += one;
  }
  EXPECT_NEAR(error, summed_error, 1e-12 * summed_error);
  EXPECT_LE((batched - summed).cwiseAbs().maxCoeff(), 1e-12 * summed.cwiseAbs().maxCoeff());
  EXPECT_GT(summed.norm(), 1.0);  // not a trivially zero gradient
}

TEST(Mlp, FloatGradientMatchesTheDoubleGradientAndCentralDifferences) {
  Mlp net(24, 8, 5);
  net.InitializeNguyenWidrow(3);
  const TrainingSet set = RandomSet(24, 5, 150, 9);
  Eigen::VectorXd exact, single;
  MlpFloatWorkspace workspace;
  const double error = net.Gradient(set, &exact);
  const double single_error =
      net.GradientFloat(set.inputs.cast<float>(), set.targets.cast<float>(), &single, &workspace);
  EXPECT_NEAR(single_error, error, 1e-5 * error);
  const double scale = exact.cwiseAbs().maxCoeff();
  EXPECT_LE((single - exact).cwiseAbs().maxCoeff(), 1e-5 * scale);
  // And against central differences of the double error, parameter by
  // parameter, on a subset of the parameters of each block.
  const Eigen::VectorXd p = net.Parameters();
  Mlp probe = net;
  const double h = 1e-5;
  for (int k = 0; k < p.size(); k += 7) {
    Eigen::VectorXd q = p;
    q(k) += h;
    probe.SetParameters(q);
    const double plus = probe.Error(set);
    q(k) -= 2 * h;
    probe.SetParameters(q);
    const double minus = probe.Error(set);
    const double numeric = (plus - minus) / (2 * h);
    EXPECT_LE(std::abs(numeric - single(k)), 1e-5 * scale)
        << "parameter " << k << ": float backprop " << single(k) << ", numeric " << numeric;
  }
  // A second call reuses the buffers and gives the same numbers.
  Eigen::VectorXd again;
  net.GradientFloat(set.inputs.cast<float>(), set.targets.cast<float>(), &again, &workspace);
  EXPECT_EQ(again, single);
}

TEST(Mlp, WorkspaceReuseGivesTheSameGaussNewtonAsAFreshOne) {
  Mlp small(3, 4, 2), large(30, 6, 5);
  small.InitializeNguyenWidrow(1);
  large.InitializeNguyenWidrow(2);
  const TrainingSet small_set = RandomSet(3, 2, 10, 1), large_set = RandomSet(30, 5, 130, 2);
  MlpWorkspace workspace;
  Eigen::MatrixXd jtj, fresh_jtj;
  Eigen::VectorXd gradient, fresh_gradient;
  // Large then small then large: buffers shrink and grow between calls.
  for (const auto& [net, set] : {std::pair{&large, &large_set}, std::pair{&small, &small_set},
                                 std::pair{&large, &large_set}}) {
    const double error = net->GaussNewton(*set, &jtj, &gradient, &workspace);
    const double fresh = net->GaussNewton(*set, &fresh_jtj, &fresh_gradient);
    EXPECT_EQ(error, fresh);
    EXPECT_EQ(jtj, fresh_jtj);
    EXPECT_EQ(gradient, fresh_gradient);
  }
}

// --- training ---

TEST(Training, RejectsBadOptionsAndMismatchedSets) {
  Mlp net(2, 3, 1);
  net.InitializeNguyenWidrow(1);
  TrainingOptions options;
  options.max_epochs = 0;
  auto result = Train(&net, Xor(), options);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.message(), "training options max_epochs: expected >= 1");

  options = {};
  options.algorithm = TrainingAlgorithm::kGradientDescentMomentum;
  options.momentum = 1.0;
  EXPECT_EQ(Train(&net, Xor(), options).message(), "training options momentum: expected in [0, 1)");

  options = {};
  Mlp wrong(3, 3, 1);
  EXPECT_EQ(Train(&wrong, Xor(), options).message(),
            "training set: samples have 2 inputs, the network expects 3");
  EXPECT_EQ(Train(&net, TrainingSet{}, options).message(), "training set: no samples");

  TrainingSet nan = Xor();
  nan.inputs(0, 0) = std::nan("");
  EXPECT_EQ(Train(&net, nan, options).message(), "training set: contains a NaN or infinite value");

  options.max_lm_parameters = 10;
  EXPECT_EQ(Train(&net, Xor(), options).message(),
            "training: the network has 13 parameters, above Levenberg-Marquardt's limit of 10 "
            "(J^T J grows with its square); use fewer hidden units or gradient descent");

  EXPECT_FALSE(ParseTrainingAlgorithm("adam").ok());
  EXPECT_EQ(*ParseTrainingAlgorithm("levenberg_marquardt"), TrainingAlgorithm::kLevenbergMarquardt);
}

TEST(Training, LevenbergMarquardtDecreasesMonotonicallyAndSolvesXor) {
  Mlp net(2, 4, 1);
  net.InitializeNguyenWidrow(3);
  const TrainingSet set = Xor();
  std::vector<double> losses = {net.MeanSquaredError(set)};
  TrainingOptions options;
  options.max_epochs = 100;
  options.goal_mse = 1e-6;
  options.on_epoch = [&](const EpochReport& r) {
    EXPECT_EQ(r.epoch, static_cast<int>(losses.size()));
    EXPECT_TRUE(std::isnan(r.validation_mse));
    EXPECT_GT(r.mu, 0.0);
    losses.push_back(r.train_mse);
    return true;
  };
  auto result = Train(&net, set, options);
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_EQ(result->reason, StopReason::kGoalReached);
  for (size_t e = 1; e < losses.size(); ++e) EXPECT_LT(losses[e], losses[e - 1]) << "epoch " << e;
  EXPECT_LT(result->train_mse, 1e-3);
  EXPECT_EQ(result->train_mse, losses.back());
  EXPECT_NEAR(result->train_mse, net.MeanSquaredError(set), 1e-15);
  // Every XOR corner is classified with the right sign and close to +-0.9.
  const Eigen::MatrixXd y = net.ForwardBatch(set.inputs);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(y(0, j), set.targets(0, j), 0.05);
}

TEST(Training, LevenbergMarquardtFitsASine) {
  Mlp net(1, 6, 1);
  net.InitializeNguyenWidrow(1);
  const TrainingSet set = Sine(21);
  double previous = net.MeanSquaredError(set);
  TrainingOptions options;
  options.max_epochs = 200;
  options.goal_mse = 1e-5;
  options.on_epoch = [&](const EpochReport& r) {
    EXPECT_LT(r.train_mse, previous);
    previous = r.train_mse;
    return true;
  };
  auto result = Train(&net, set, options);
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_LT(result->train_mse, 1e-3);
  // It generalises between the training points.
  EXPECT_LT(net.MeanSquaredError(Sine(21, 0.5)), 1e-3);
}

TEST(Training, GradientDescentStepIsMomentumUpdateOfSummedGradient) {
  // Two epochs by hand: v1 = -lr g(p0), p1 = p0 + v1;
  // v2 = m v1 - lr g(p1), p2 = p1 + v2.
  Mlp net(2, 3, 1);
  net.InitializeNguyenWidrow(4);
  const TrainingSet set = Xor();
  const double lr = 0.05, m = 0.8;
  Mlp manual = net;
  Eigen::VectorXd g;
  const Eigen::VectorXd p0 = manual.Parameters();
  manual.Gradient(set, &g);
  const Eigen::VectorXd v1 = -lr * g;
  const Eigen::VectorXd p1 = p0 + v1;
  manual.SetParameters(p1);
  manual.Gradient(set, &g);
  const Eigen::VectorXd p2 = p1 + (m * v1 - lr * g);

  TrainingOptions options;
  options.algorithm = TrainingAlgorithm::kGradientDescentMomentum;
  options.learning_rate = lr;
  options.momentum = m;
  options.single_precision = false;  // the hand computation above is in double
  options.max_epochs = 2;
  auto result = Train(&net, set, options);
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_EQ(result->epochs, 2);
  EXPECT_EQ(result->reason, StopReason::kMaxEpochs);
  EXPECT_LE((net.Parameters() - p2).norm(), 1e-14);
}

TEST(Training, GradientDescentWithMomentumLowersTheError) {
  Mlp net(1, 6, 1);
  net.InitializeNguyenWidrow(5);
  const TrainingSet set = Sine(21);
  const double initial = net.MeanSquaredError(set);
  TrainingOptions options;
  options.algorithm = TrainingAlgorithm::kGradientDescentMomentum;
  options.learning_rate = 0.01;
  options.momentum = 0.9;
  options.max_epochs = 3000;
  std::vector<double> losses;
  options.on_epoch = [&](const EpochReport& r) {
    losses.push_back(r.train_mse);
    EXPECT_EQ(r.mu, 0.0);
    return true;
  };
  auto result = Train(&net, set, options);
  ASSERT_TRUE(result.ok()) << result.message();
  ASSERT_EQ(losses.size(), 3000u);
  // Momentum may overshoot locally; over windows of 100 epochs the error
  // falls, and in the end by far.
  for (size_t e = 100; e < losses.size(); e += 100) EXPECT_LT(losses[e], losses[e - 100]) << e;
  EXPECT_LT(result->train_mse, 0.02 * initial);
  EXPECT_LT(result->train_mse, 5e-3);
}

TEST(Training, MiniBatchesUpdateAfterEachBatchInTheSetsOrder) {
  // XOR's 4 samples in batches of 3: samples {0, 1, 2} then {3}, momentum
  // carried across the updates; batch_size 1 is incremental training.
  for (const int batch : {1, 3}) {
    Mlp net(2, 3, 1);
    net.InitializeNguyenWidrow(4);
    const TrainingSet set = Xor();
    const double lr = 0.05, m = 0.8;
    Mlp manual = net;
    Eigen::VectorXd v = Eigen::VectorXd::Zero(net.ParameterCount()), g;
    for (int epoch = 0; epoch < 2; ++epoch) {
      for (int start = 0; start < set.size(); start += batch) {
        std::vector<int> columns;
        for (int j = start; j < std::min(start + batch, set.size()); ++j) columns.push_back(j);
        manual.Gradient(set.Subset(columns), &g);
        v = m * v - lr * g;
        manual.SetParameters(manual.Parameters() + v);
      }
    }
    TrainingOptions options;
    options.algorithm = TrainingAlgorithm::kGradientDescentMomentum;
    options.learning_rate = lr;
    options.momentum = m;
    options.batch_size = batch;
    options.single_precision = false;
    options.max_epochs = 2;
    auto result = Train(&net, set, options);
    ASSERT_TRUE(result.ok()) << result.message();
    EXPECT_EQ(result->epochs, 2);
    EXPECT_LE((net.Parameters() - manual.Parameters()).norm(), 1e-14) << batch;
    EXPECT_DOUBLE_EQ(result->train_mse, manual.MeanSquaredError(set)) << batch;
  }
  TrainingOptions bad;
  bad.algorithm = TrainingAlgorithm::kGradientDescentMomentum;
  bad.batch_size = -1;
  EXPECT_EQ(bad.Validate().message(), "training options batch_size: expected >= 0");
}

TEST(Training, SinglePrecisionGradientDescentFollowsTheDoublePath) {
  // Same start, same set: the float passes change the trajectory only in
  // the last digits, so the errors after 200 epochs agree closely.
  Mlp start(1, 6, 1);
  start.InitializeNguyenWidrow(5);
  const TrainingSet set = Sine(21);
  TrainingOptions options;
  options.algorithm = TrainingAlgorithm::kGradientDescentMomentum;
  options.learning_rate = 0.01;
  options.momentum = 0.9;
  options.max_epochs = 200;
  Mlp single = start, exact = start;
  options.single_precision = true;
  auto a = Train(&single, set, options);
  options.single_precision = false;
  auto b = Train(&exact, set, options);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->epochs, 200);
  EXPECT_LT(b->train_mse, 0.5 * start.MeanSquaredError(set));
  EXPECT_NEAR(a->train_mse, b->train_mse, 1e-3 * b->train_mse);
  EXPECT_LE((single.Parameters() - exact.Parameters()).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Training, CallbackReturningFalseCancels) {
  Mlp net(1, 6, 1);
  net.InitializeNguyenWidrow(5);
  TrainingOptions options;
  options.max_epochs = 100;
  int calls = 0;
  options.on_epoch = [&](const EpochReport&) { return ++calls < 3; };
  auto result = Train(&net, Sine(21), options);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(result->epochs, 3);
  EXPECT_EQ(result->reason, StopReason::kCancelled);
}

TEST(Training, EarlyStoppingRestoresTheBestValidationWeights) {
  // Noisy targets and a large network: the training error keeps falling
  // while the validation error turns up.
  TrainingSet set = Sine(30);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.2);
  for (int j = 0; j < set.size(); ++j) set.targets(0, j) += noise(rng);
  Mlp net(1, 20, 1);
  net.InitializeNguyenWidrow(8);
  TrainingOptions options;
  options.max_epochs = 500;
  options.validation_fraction = 0.3;
  options.max_validation_failures = 5;
  options.split_seed = 4;
  std::vector<EpochReport> reports;
  options.on_epoch = [&](const EpochReport& r) {
    reports.push_back(r);
    return true;
  };
  auto result = Train(&net, set, options);
  ASSERT_TRUE(result.ok()) << result.message();
  EXPECT_EQ(result->reason, StopReason::kValidationStop);
  EXPECT_EQ(result->epochs - result->best_epoch, 5);
  ASSERT_GE(result->best_epoch, 1);
  const EpochReport& best = reports[result->best_epoch - 1];
  EXPECT_EQ(result->validation_mse, best.validation_mse);
  EXPECT_EQ(result->train_mse, best.train_mse);  // the best epoch's weights are back
  for (const EpochReport& r : reports) EXPECT_GE(r.validation_mse, best.validation_mse);
}

TEST(Training, IncrementalRetrainingContinuesFromCurrentWeights) {
  Mlp net(1, 6, 1);
  net.InitializeNguyenWidrow(5);
  TrainingSet set = Sine(11);
  TrainingOptions options;
  options.max_epochs = 200;
  options.goal_mse = 1e-5;
  ASSERT_TRUE(Train(&net, set, options).ok());
  const double fitted = net.MeanSquaredError(set);
  ASSERT_LE(fitted, 1e-5);

  // Training again on the same set with a goal already met changes nothing:
  // Train never reinitialises.
  const Mlp before = net;
  auto again = Train(&net, set, options);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->epochs, 0);
  EXPECT_TRUE(net == before);

  // The user labels more samples: append and retrain; the first epoch starts
  // from the fitted weights, so its error is already below a fresh network's.
  set.Append(Sine(10, 0.5));
  EXPECT_EQ(set.size(), 21);
  Mlp fresh(1, 6, 1);
  fresh.InitializeNguyenWidrow(5);
  const double fresh_mse = fresh.MeanSquaredError(set);
  double first = -1.0;
  options.on_epoch = [&](const EpochReport& r) {
    if (r.epoch == 1) first = r.train_mse;
    return true;
  };
  auto retrained = Train(&net, set, options);
  ASSERT_TRUE(retrained.ok());
  EXPECT_LT(first, 0.01 * fresh_mse);
  EXPECT_LT(retrained->train_mse, 1e-4);
}

// --- save / load ---

TEST(MlpFile, SaveThenLoadGivesIdenticalOutputs) {
  Mlp net(4, 5, 3);
  net.InitializeNguyenWidrow(99);
  ASSERT_TRUE(Train(&net, RandomSet(4, 3, 12, 2), TrainingOptions{}).ok());
  const std::string path = TempPath("roundtrip.json");
  ASSERT_TRUE(SaveMlp(net, path).ok());
  auto loaded = LoadMlp(path);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_TRUE(*loaded == net);
  const TrainingSet probe = RandomSet(4, 3, 9, 77);
  EXPECT_EQ(loaded->ForwardBatch(probe.inputs), net.ForwardBatch(probe.inputs));
}

class DamagedMlpFile : public ::testing::Test {
 protected:
  // Saves a valid 2-3-1 network, applies `damage` to its JSON, writes it
  // back and returns the load error.
  std::string LoadDamaged(const std::function<void(nlohmann::json&)>& damage) {
    Mlp net(2, 3, 1);
    net.InitializeNguyenWidrow(1);
    nlohmann::json j = MlpToJson(net);
    damage(j);
    path_ = TempPath("damaged.json");
    std::ofstream(path_) << j.dump();
    auto loaded = LoadMlp(path_);
    EXPECT_FALSE(loaded.ok());
    return loaded.ok() ? std::string() : loaded.message();
  }
  std::string path_;
};

TEST_F(DamagedMlpFile, StringInsteadOfWeightNamesTheJsonPath) {
  const std::string message =
      LoadDamaged([](nlohmann::json& j) { j["hidden_weights"][1][0] = "x"; });
  EXPECT_EQ(message, path_ + " /hidden_weights/1/0: expected a number, got a string");
}

TEST_F(DamagedMlpFile, ShortRowNamesTheRow) {
  const std::string message =
      LoadDamaged([](nlohmann::json& j) { j["output_weights"][0].erase(2); });
  EXPECT_EQ(message, path_ + " /output_weights/0: expected 3 numbers, got 2");
}

TEST_F(DamagedMlpFile, MissingMember) {
  const std::string message = LoadDamaged([](nlohmann::json& j) { j.erase("hidden_biases"); });
  EXPECT_EQ(message, path_ + " /: missing member \"hidden_biases\"");
}

TEST_F(DamagedMlpFile, NewerVersion) {
  const std::string message = LoadDamaged([](nlohmann::json& j) { j["version"] = 7; });
  EXPECT_EQ(message, path_ +
                         " /version: the model was written by a newer Kinevo (format version 7; "
                         "this build reads up to 1)");
}

TEST_F(DamagedMlpFile, WrongFormat) {
  const std::string message = LoadDamaged([](nlohmann::json& j) { j["format"] = "fann"; });
  EXPECT_EQ(message, path_ + " /format: expected \"kinevo-mlp\", got \"fann\"");
}

// Found by classifier_fuzz: the header's sizes (up to 2^20 each) were
// allocated as a matrix before the rows were checked, so a few kilobytes of
// empty rows asked for 4000 x 2^20 doubles (32 GB).
TEST_F(DamagedMlpFile, HugeHeaderWithEmptyRowsFailsBeforeAllocating) {
  nlohmann::json j = {{"format", "kinevo-mlp"},
                      {"version", 1},
                      {"activation", "tanh"},
                      {"inputs", 1 << 20},
                      {"hidden", 4000},
                      {"outputs", 1},
                      {"hidden_weights", nlohmann::json::array()}};
  for (int r = 0; r < 4000; ++r) j["hidden_weights"].push_back(nlohmann::json::array());
  auto loaded = MlpFromJson(j, "huge.json");
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.message(), "huge.json /hidden_weights/0: expected 1048576 numbers, got 0");
}

TEST(MlpFile, TruncatedJsonIsReportedWithTheFileName) {
  const std::string path = TempPath("truncated.json");
  std::ofstream(path) << "{\"format\": \"kinevo-mlp\", \"version\": 1, \"inputs\": [";
  auto loaded = LoadMlp(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.message().rfind(path + ": not valid JSON (byte ", 0), 0u) << loaded.message();
}

TEST(MlpFile, MissingFileFails) {
  EXPECT_FALSE(LoadMlp(TempPath("does_not_exist.json")).ok());
}

}  // namespace
}  // namespace kinevo::learn
