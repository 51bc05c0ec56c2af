// Training an Mlp in batch (DESIGN §4, the paper §3.2.2): Levenberg-Marquardt
// and gradient descent with momentum, early stopping on a validation split,
// progress per epoch with cancellation, and incremental retraining (Train
// always continues from the network's current weights, so retraining after
// the user labels more motions is TrainingSet::Append then Train again).
//
// Levenberg-Marquardt: with residuals r = y - t and J = dr/dp over the whole
// set, each epoch solves
//   (J^T J + mu I) delta = -J^T r
// and accepts p + delta only if it lowers the error E; on acceptance mu is
// divided by mu_decrease_factor, on rejection multiplied by
// mu_increase_factor and the step retried. So the training error never
// increases from one epoch to the next. Memory is O(P^2) for P parameters,
// hence max_lm_parameters.
//
// Gradient descent with momentum: v <- momentum v - learning_rate dE/dp,
// p <- p + v, with dE/dp summed over the set (or over each mini-batch of
// batch_size samples, one update per mini-batch).
//
// Deterministic: the validation split uses `split_seed`; nothing else is
// random (initialisation is the caller's, Mlp::InitializeNguyenWidrow).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>

#include "core/base/status.h"
#include "learn/mlp/mlp.h"

namespace kinevo::learn {

enum class TrainingAlgorithm { kLevenbergMarquardt, kGradientDescentMomentum };

// "levenberg_marquardt", "gradient_descent_momentum".
const char* TrainingAlgorithmName(TrainingAlgorithm algorithm);
core::Expected<TrainingAlgorithm> ParseTrainingAlgorithm(std::string_view name);

struct EpochReport {
  int epoch = 0;           // 1-based
  double train_mse = 0.0;  // after this epoch's update, on the training part
  double validation_mse = std::numeric_limits<double>::quiet_NaN();  // NaN without a split
  double mu = 0.0;  // LM damping after the epoch (0 for gradient descent)
};

// Called after every epoch; return false to stop training (cancellation).
// Runs on the training thread.
using EpochCallback = std::function<bool(const EpochReport&)>;

struct TrainingOptions {
  TrainingAlgorithm algorithm = TrainingAlgorithm::kLevenbergMarquardt;
  int max_epochs = 200;   // >= 1
  double goal_mse = 0.0;  // stop once the training MSE is <= goal_mse
  // Stop when |dE/dp| falls below this (MATLAB trainlm's min_grad): the fit
  // is as good as it gets, and LM would only raise mu to its limit.
  double min_gradient = 1e-7;

  // Gradient descent with momentum.
  double learning_rate = 0.01;  // > 0, applied to the summed gradient
  double momentum = 0.9;        // in [0, 1)
  // Gradient descent's forward and backward passes in single precision
  // (Mlp::GradientFloat; the weights and velocity stay double): 2-3x
  // faster per epoch, gradients equal to ~1e-6 relative. false: double, as
  // Mlp::Gradient. (Levenberg-Marquardt is always double: its Cholesky
  // solve needs it.)
  bool single_precision = true;
  // Samples per weight update: 0 (or >= the set's size) = the whole set, one
  // update per epoch (batch training, the paper's); 1 = incremental training
  // (FANN_TRAIN_INCREMENTAL: an update after every sample); in between,
  // mini-batches of consecutive samples in the set's order, the gradient
  // summed over the mini-batch. Deterministic: no shuffling. >= 0.
  int batch_size = 0;

  // Levenberg-Marquardt.
  double mu = 1e-3;                  // initial damping, > 0
  double mu_increase_factor = 10.0;  // > 1
  double mu_decrease_factor = 10.0;  // > 1
  double mu_max = 1e10;              // stop when mu would exceed it
  int max_lm_parameters = 5000;      // refuse larger networks (J^T J is P x P doubles)

  // Early stopping: this fraction of the samples (chosen with split_seed) is
  // held out; training stops after max_validation_failures consecutive epochs
  // without a new best validation MSE, and the weights of the best epoch are
  // restored. 0 disables the split.
  double validation_fraction = 0.0;  // in [0, 1)
  int max_validation_failures = 6;   // >= 1
  uint64_t split_seed = 1;

  EpochCallback on_epoch;

  // Fails with a message naming the bad field.
  core::Status Validate() const;
};

enum class StopReason {
  kGoalReached,
  kMaxEpochs,
  kValidationStop,  // early stopping
  kMuLimit,         // LM could not find a step that lowers the error
  kMinGradient,
  kCancelled,  // the callback returned false
  kDiverged,   // the error overflowed; the last finite weights are kept
};
const char* StopReasonName(StopReason reason);

struct TrainingResult {
  int epochs = 0;      // epochs run
  int best_epoch = 0;  // epoch whose weights the network holds (0 = the initial weights)
  double train_mse = 0.0;
  double validation_mse = std::numeric_limits<double>::quiet_NaN();
  StopReason reason = StopReason::kMaxEpochs;
};

// Trains *net in place, from its current weights. Fails (leaving *net
// untouched) on invalid options, an empty set, a set whose shape does not
// match the network, or an LM network above max_lm_parameters.
core::Expected<TrainingResult> Train(Mlp* net, const TrainingSet& set,
                                     const TrainingOptions& options);

}  // namespace kinevo::learn
