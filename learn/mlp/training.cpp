#include "learn/mlp/training.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "core/base/random.h"

namespace kinevo::learn {

const char* TrainingAlgorithmName(TrainingAlgorithm algorithm) {
  switch (algorithm) {
    case TrainingAlgorithm::kLevenbergMarquardt:
      return "levenberg_marquardt";
    case TrainingAlgorithm::kGradientDescentMomentum:
      return "gradient_descent_momentum";
  }
  return "unknown";
}

core::Expected<TrainingAlgorithm> ParseTrainingAlgorithm(std::string_view name) {
  if (name == "levenberg_marquardt") return TrainingAlgorithm::kLevenbergMarquardt;
  if (name == "gradient_descent_momentum") return TrainingAlgorithm::kGradientDescentMomentum;
  return core::Status::Error("unknown training algorithm \"" + std::string(name) +
                             "\" (expected levenberg_marquardt or gradient_descent_momentum)");
}

const char* StopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::kGoalReached:
      return "goal reached";
    case StopReason::kMaxEpochs:
      return "maximum epochs";
    case StopReason::kValidationStop:
      return "validation error stopped improving";
    case StopReason::kMuLimit:
      return "no step lowers the error (mu at its limit)";
    case StopReason::kMinGradient:
      return "gradient below its minimum";
    case StopReason::kCancelled:
      return "cancelled";
    case StopReason::kDiverged:
      return "diverged (the error became infinite; lower the learning rate)";
  }
  return "unknown";
}

core::Status TrainingOptions::Validate() const {
  auto fail = [](const std::string& what) {
    return core::Status::Error("training options " + what);
  };
  if (max_epochs < 1) return fail("max_epochs: expected >= 1");
  if (!(goal_mse >= 0.0)) return fail("goal_mse: expected >= 0");
  if (!(min_gradient >= 0.0)) return fail("min_gradient: expected >= 0");
  if (algorithm == TrainingAlgorithm::kGradientDescentMomentum) {
    if (!(learning_rate > 0.0) || !std::isfinite(learning_rate)) {
      return fail("learning_rate: expected > 0");
    }
    if (!(momentum >= 0.0 && momentum < 1.0)) return fail("momentum: expected in [0, 1)");
    if (batch_size < 0) return fail("batch_size: expected >= 0");
  } else {
    if (!(mu > 0.0)) return fail("mu: expected > 0");
    if (!(mu_increase_factor > 1.0)) return fail("mu_increase_factor: expected > 1");
    if (!(mu_decrease_factor > 1.0)) return fail("mu_decrease_factor: expected > 1");
    if (!(mu_max > mu)) return fail("mu_max: expected > mu");
    if (max_lm_parameters < 1) return fail("max_lm_parameters: expected >= 1");
  }
  if (!(validation_fraction >= 0.0 && validation_fraction < 1.0)) {
    return fail("validation_fraction: expected in [0, 1)");
  }
  if (max_validation_failures < 1) return fail("max_validation_failures: expected >= 1");
  return core::Status::Ok();
}

namespace {

// Levenberg-Marquardt's damping and its P x P buffers, kept across epochs:
// reallocating them for every trial step costs more than the solve on small
// networks (and much more under AddressSanitizer).
struct LevenbergMarquardtState {
  double mu = 0.0;
  Eigen::MatrixXd normal;    // J^T J
  Eigen::MatrixXd damped;    // J^T J + mu I
  Eigen::VectorXd gradient;  // J^T r = dE/dp
  Eigen::VectorXd start, delta;
  Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> cholesky;
  MlpWorkspace workspace;
};

// Gradient descent's velocity and the gradient at the current weights: the
// pass that computes the error after a step also computes the next step's
// gradient, so an epoch is one forward and one backward pass over the set.
struct GradientDescentState {
  Eigen::VectorXd velocity;
  Eigen::VectorXd gradient;  // dE/dp at the current weights, when valid
  Eigen::VectorXd parameters;
  bool gradient_valid = false;
  MlpWorkspace workspace;
  // The set in float, cast once per Train call (single_precision).
  Eigen::MatrixXf inputs, targets;
  MlpFloatWorkspace float_workspace;

  double ComputeGradient(const Mlp& net, const TrainingSet& train, const TrainingOptions& options) {
    if (!options.single_precision) return net.Gradient(train, &gradient, &workspace);
    if (inputs.cols() != train.inputs.cols()) {
      inputs = train.inputs.cast<float>();
      targets = train.targets.cast<float>();
    }
    return net.GradientFloat(inputs, targets, &gradient, &float_workspace);
  }
};

enum class StepOutcome { kStepped, kMuLimit, kMinGradient };

// On kStepped, *stepped_error is E of the new weights.
StepOutcome LevenbergMarquardtEpoch(Mlp* net, const TrainingSet& train,
                                    const TrainingOptions& options, LevenbergMarquardtState* state,
                                    double* stepped_error) {
  const double error = net->GaussNewton(train, &state->normal, &state->gradient, &state->workspace);
  if (state->gradient.norm() < options.min_gradient) return StepOutcome::kMinGradient;
  state->start = net->Parameters();

  while (true) {
    state->damped = state->normal;
    state->damped.diagonal().array() += state->mu;
    // J^T J + mu I is positive definite for mu > 0: Cholesky applies.
    state->cholesky.compute(state->damped);
    if (state->cholesky.info() == Eigen::Success) {
      state->delta = state->cholesky.solve(-state->gradient);
      net->SetParameters(state->start + state->delta);
      const double trial = net->Error(train);
      if (std::isfinite(trial) && trial < error) {
        *stepped_error = trial;
        state->mu = std::max(state->mu / options.mu_decrease_factor, 1e-20);
        return StepOutcome::kStepped;
      }
    }
    state->mu *= options.mu_increase_factor;
    if (state->mu > options.mu_max) {
      net->SetParameters(state->start);
      return StepOutcome::kMuLimit;
    }
  }
}

StepOutcome GradientDescentEpoch(Mlp* net, const TrainingSet& train, const TrainingOptions& options,
                                 GradientDescentState* state, double* stepped_error) {
  if (!state->gradient_valid) state->ComputeGradient(*net, train, options);
  if (state->gradient.norm() < options.min_gradient) return StepOutcome::kMinGradient;
  const int n = train.size();
  if (options.batch_size > 0 && options.batch_size < n) {
    // One update per mini-batch of consecutive samples; the gradient of
    // the first mini-batch is computed at the epoch's starting weights.
    if (options.single_precision && state->inputs.cols() != n) {
      state->inputs = train.inputs.cast<float>();
      state->targets = train.targets.cast<float>();
    }
    for (int start = 0; start < n; start += options.batch_size) {
      const int count = std::min(options.batch_size, n - start);
      if (options.single_precision) {
        net->GradientFloat(state->inputs.middleCols(start, count),
                           state->targets.middleCols(start, count), &state->gradient,
                           &state->float_workspace);
      } else {
        TrainingSet batch{train.inputs.middleCols(start, count),
                          train.targets.middleCols(start, count)};
        net->Gradient(batch, &state->gradient, &state->workspace);
      }
      state->velocity =
          options.momentum * state->velocity - options.learning_rate * state->gradient;
      state->parameters = net->Parameters();
      state->parameters += state->velocity;
      net->SetParameters(state->parameters);
    }
  } else {
    state->velocity = options.momentum * state->velocity - options.learning_rate * state->gradient;
    state->parameters = net->Parameters();
    state->parameters += state->velocity;
    net->SetParameters(state->parameters);
  }
  // The error at the new weights, and the whole set's gradient there (the
  // next epoch's step, or its min_gradient test).
  *stepped_error = state->ComputeGradient(*net, train, options);
  state->gradient_valid = true;
  return StepOutcome::kStepped;
}

core::Status CheckSet(const Mlp& net, const TrainingSet& set) {
  if (set.size() == 0) return core::Status::Error("training set: no samples");
  if (set.inputs.rows() != net.input_count()) {
    return core::Status::Error("training set: samples have " + std::to_string(set.inputs.rows()) +
                               " inputs, the network expects " + std::to_string(net.input_count()));
  }
  if (set.targets.rows() != net.output_count()) {
    return core::Status::Error("training set: targets have " + std::to_string(set.targets.rows()) +
                               " outputs, the network has " + std::to_string(net.output_count()));
  }
  if (set.targets.cols() != set.inputs.cols()) {
    return core::Status::Error("training set: " + std::to_string(set.inputs.cols()) +
                               " inputs but " + std::to_string(set.targets.cols()) + " targets");
  }
  if (!set.inputs.allFinite() || !set.targets.allFinite()) {
    return core::Status::Error("training set: contains a NaN or infinite value");
  }
  return core::Status::Ok();
}

}  // namespace

core::Expected<TrainingResult> Train(Mlp* net, const TrainingSet& set,
                                     const TrainingOptions& options) {
  if (core::Status s = options.Validate(); !s.ok()) return s;
  if (core::Status s = CheckSet(*net, set); !s.ok()) return s;
  if (options.algorithm == TrainingAlgorithm::kLevenbergMarquardt &&
      net->ParameterCount() > options.max_lm_parameters) {
    return core::Status::Error(
        "training: the network has " + std::to_string(net->ParameterCount()) +
        " parameters, above Levenberg-Marquardt's limit of " +
        std::to_string(options.max_lm_parameters) +
        " (J^T J grows with its square); use fewer hidden units or gradient descent");
  }

  // The validation split: a seeded shuffle of the sample indices.
  TrainingSet train, validation;
  const bool split = options.validation_fraction > 0.0;
  if (split) {
    const int n = set.size();
    if (n < 2) {
      return core::Status::Error("training: a validation split needs at least 2 samples, got " +
                                 std::to_string(n));
    }
    int validation_count = static_cast<int>(std::lround(options.validation_fraction * n));
    validation_count = std::clamp(validation_count, 1, n - 1);
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    core::Rng rng(options.split_seed);
    rng.Shuffle(&order);
    std::vector<int> train_columns(order.begin() + validation_count, order.end());
    std::vector<int> validation_columns(order.begin(), order.begin() + validation_count);
    std::sort(train_columns.begin(), train_columns.end());
    std::sort(validation_columns.begin(), validation_columns.end());
    train = set.Subset(train_columns);
    validation = set.Subset(validation_columns);
  }
  const TrainingSet& fit = split ? train : set;

  TrainingResult result;
  double train_mse = net->MeanSquaredError(fit);
  double best_validation = split ? net->MeanSquaredError(validation) : 0.0;
  Eigen::VectorXd best_parameters = net->Parameters();
  int failures = 0;
  LevenbergMarquardtState lm;
  lm.mu = options.mu;
  GradientDescentState gd;
  gd.velocity = Eigen::VectorXd::Zero(net->ParameterCount());

  result.reason = StopReason::kMaxEpochs;
  if (train_mse <= options.goal_mse) {
    result.reason = StopReason::kGoalReached;
  } else {
    for (int epoch = 1; epoch <= options.max_epochs; ++epoch) {
      const Eigen::VectorXd before = net->Parameters();
      double stepped_error = 0.0;
      const StepOutcome outcome =
          options.algorithm == TrainingAlgorithm::kLevenbergMarquardt
              ? LevenbergMarquardtEpoch(net, fit, options, &lm, &stepped_error)
              : GradientDescentEpoch(net, fit, options, &gd, &stepped_error);
      if (outcome == StepOutcome::kMuLimit) {
        result.reason = StopReason::kMuLimit;
        break;
      }
      if (outcome == StepOutcome::kMinGradient) {
        result.reason = StopReason::kMinGradient;
        break;
      }
      // The same number MeanSquaredError(fit) would give: both epochs end
      // with a forward pass over fit at the new weights.
      const double stepped_mse =
          2.0 * stepped_error / (static_cast<double>(fit.size()) * net->output_count());
      if (!std::isfinite(stepped_mse)) {
        net->SetParameters(before);
        result.reason = StopReason::kDiverged;
        break;
      }
      result.epochs = epoch;
      train_mse = stepped_mse;

      EpochReport report;
      report.epoch = epoch;
      report.train_mse = train_mse;
      report.mu = options.algorithm == TrainingAlgorithm::kLevenbergMarquardt ? lm.mu : 0.0;
      bool stop_validation = false;
      if (split) {
        report.validation_mse = net->MeanSquaredError(validation);
        if (report.validation_mse < best_validation) {
          best_validation = report.validation_mse;
          best_parameters = net->Parameters();
          result.best_epoch = epoch;
          failures = 0;
        } else if (++failures >= options.max_validation_failures) {
          stop_validation = true;
        }
      }
      if (options.on_epoch && !options.on_epoch(report)) {
        result.reason = StopReason::kCancelled;
        break;
      }
      if (stop_validation) {
        result.reason = StopReason::kValidationStop;
        break;
      }
      if (train_mse <= options.goal_mse) {
        result.reason = StopReason::kGoalReached;
        break;
      }
    }
  }

  if (split) {
    // Early stopping keeps the weights that generalised best.
    net->SetParameters(best_parameters);
    result.train_mse = net->MeanSquaredError(fit);
    result.validation_mse = best_validation;
  } else {
    result.best_epoch = result.epochs;
    result.train_mse = train_mse;
  }
  return result;
}

}  // namespace kinevo::learn
