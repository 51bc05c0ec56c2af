// Mlp: the paper's recogniser (§3.2.2) — a feed-forward network with one
// hidden layer, tan-sigmoid (tanh) units and biases on both layers:
//
//   h = tanh(W1 x + b1),   y = tanh(W2 h + b2)
//
// with I inputs, H hidden units and O outputs. (The paper's text says "all
// except the last layers have biases"; we keep an output bias, which costs
// O parameters and lets an output sit off zero without saturating the
// hidden layer.) Linear algebra in double precision with Eigen.
//
// Parameters p are flattened as [W1 (column-major, H x I), b1 (H),
// W2 (column-major, O x H), b2 (O)]; Parameters(), Gradient() and Jacobian()
// all use this order.
//
// The error of a training set of n samples is E = 1/2 sum_j sum_o
// (y_oj - t_oj)^2 — summed, so batch gradients are the sum of per-sample
// gradients as in the paper; reports use the mean squared error
// MSE = 2E / (n O).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "core/base/status.h"

namespace kinevo::learn {

// Samples as columns: column j of inputs is sample j's input, column j of
// targets the outputs wanted for it (targets within (-1, 1) for tanh units).
struct TrainingSet {
  Eigen::MatrixXd inputs;   // I x n
  Eigen::MatrixXd targets;  // O x n

  int size() const { return static_cast<int>(inputs.cols()); }
  // Appends other's samples (same I and O, or this set empty): how
  // incremental retraining grows the set as the user labels more motions.
  void Append(const TrainingSet& other);
  // The samples with the given column indices, in that order.
  TrainingSet Subset(const std::vector<int>& columns) const;
};

// Scratch matrices for Gradient() and GaussNewton(), kept by the caller
// across epochs so that training allocates nothing once the buffers have
// grown to the set's size (on a 120-6-5 section network the Gauss-Newton
// scratch is ~3 MB; allocating it per epoch cost page faults worth a fifth
// of the training's time). Not shared between threads: one per training.
struct MlpWorkspace {
  Eigen::MatrixXd h, y, r, d, dh;           // forward pass: H x n, O x n
  Eigen::MatrixXd delta_out, delta_hidden;  // backward pass
  Eigen::MatrixXd m, x2, g2, b, gj;         // Gauss-Newton W1 block
  Eigen::MatrixXd v, u, vv, uv;             // Gauss-Newton output blocks
  Eigen::VectorXd xt, g;
};

// The same scratch in single precision, with the network's weights cast
// once per call (see Mlp::GradientFloat).
struct MlpFloatWorkspace {
  Eigen::MatrixXf w1, w2, h, y, r, delta_out, delta_hidden, g1, g2;
  Eigen::VectorXf b1, b2;
};

class Mlp {
 public:
  // An empty network (0 x 0 x 0).
  Mlp() = default;
  // All weights and biases zero; call InitializeNguyenWidrow before training.
  // Requires inputs, hidden, outputs >= 1.
  Mlp(int inputs, int hidden, int outputs);

  int input_count() const { return static_cast<int>(w1_.cols()); }
  int hidden_count() const { return static_cast<int>(w1_.rows()); }
  int output_count() const { return static_cast<int>(w2_.rows()); }
  // H (I + 1) + O (H + 1).
  int ParameterCount() const;

  // Nguyen-Widrow (1990) for inputs scaled to [-1, 1]: each hidden unit's
  // weight vector is drawn uniformly in [-1, 1]^I and scaled to norm
  // beta = 0.7 H^(1/I); hidden biases are uniform in [-beta, beta], so the
  // units' active regions (where tanh is near linear) spread evenly over the
  // input cube. Output weights and biases are uniform in [-0.5, 0.5], as in
  // the paper. Deterministic for a seed on every platform (core::Rng: its
  // mappings are ours, not std::uniform_real_distribution's).
  void InitializeNguyenWidrow(uint64_t seed);
  // beta = 0.7 H^(1/I) for this network's shape.
  double NguyenWidrowBeta() const;

  // Outputs for one input (size I), or for a batch (I x n -> O x n).
  Eigen::VectorXd Forward(const Eigen::VectorXd& x) const;
  Eigen::MatrixXd ForwardBatch(const Eigen::MatrixXd& inputs) const;

  // E = 1/2 sum (y - t)^2 over the set (see the file comment).
  double Error(const TrainingSet& set) const;
  // 2E / (n O); 0 for an empty set.
  double MeanSquaredError(const TrainingSet& set) const;
  // Backpropagation: returns E and sets *gradient = dE/dp summed over the
  // set (size ParameterCount()).
  // The whole set is one pair of matrix products per layer (forward and
  // backward), so the sum over samples is done by the products.
  // `workspace` may be null (then a temporary one is used).
  double Gradient(const TrainingSet& set, Eigen::VectorXd* gradient,
                  MlpWorkspace* workspace = nullptr) const;
  // Gradient() in single precision over a set given as floats (I x n inputs,
  // O x n targets, cast once by the caller): the weights are cast to float,
  // the forward and backward products and tanh run in float (Eigen
  // vectorises float tanh, not double's, and a float packet holds twice the
  // numbers), and the gradient is returned in double. Agrees with Gradient()
  // to float precision (relative ~1e-6 on the training sets here); E is
  // summed in double from the float residuals. inputs and targets may be
  // column blocks (mini-batches) of a larger set.
  double GradientFloat(const Eigen::Ref<const Eigen::MatrixXf>& inputs,
                       const Eigen::Ref<const Eigen::MatrixXf>& targets, Eigen::VectorXd* gradient,
                       MlpFloatWorkspace* workspace) const;
  // The Jacobian of the residuals r = y - t (n O rows, sample-major: row
  // j O + o) with respect to p, and the residuals themselves. Returns E.
  double Jacobian(const TrainingSet& set, Eigen::MatrixXd* jacobian,
                  Eigen::VectorXd* residuals) const;

  // The Gauss-Newton matrix J^T J of the residuals (P x P) and the gradient
  // J^T r = dE/dp, without forming J. Returns E. Same result as Jacobian()
  // then J^T J, but exploits the layer structure: a residual's W1 part is
  // x~ (x) g (x~ = [x; 1], g = dy_o/dz) and its W2 part touches only output
  // o, so the W1 block is sum_j (x~ x~^T) (x) G_j with G_j = sum_o g g^T —
  // one product of (I+1)^2 x n by n x H^2 instead of n O rows of P^2.
  double GaussNewton(const TrainingSet& set, Eigen::MatrixXd* jtj, Eigen::VectorXd* gradient,
                     MlpWorkspace* workspace = nullptr) const;

  Eigen::VectorXd Parameters() const;
  // p.size() must be ParameterCount().
  void SetParameters(const Eigen::VectorXd& p);

  const Eigen::MatrixXd& hidden_weights() const { return w1_; }  // H x I
  const Eigen::VectorXd& hidden_biases() const { return b1_; }   // H
  const Eigen::MatrixXd& output_weights() const { return w2_; }  // O x H
  const Eigen::VectorXd& output_biases() const { return b2_; }   // O

  bool operator==(const Mlp& other) const;

 private:
  Eigen::MatrixXd w1_;
  Eigen::VectorXd b1_;
  Eigen::MatrixXd w2_;
  Eigen::VectorXd b2_;
};

// --- save / load: versioned JSON ---
//
//   {"format": "kinevo-mlp", "version": 1, "activation": "tanh",
//    "inputs": I, "hidden": H, "outputs": O,
//    "hidden_weights": [[...I numbers...] x H], "hidden_biases": [...H...],
//    "output_weights": [[...H numbers...] x O], "output_biases": [...O...]}
//
// Numbers are written in their shortest round-trip form, so load(save(net)) gives
// bit-identical outputs.
inline constexpr int kMlpFormatVersion = 1;

nlohmann::json MlpToJson(const Mlp& net);
// Reads a network from a JSON value found at `path` (a JSON pointer, "" for
// the root) of `source` (a file name); errors name both.
core::Expected<Mlp> MlpFromJson(const nlohmann::json& value, std::string_view source,
                                std::string_view path = "");
core::Status SaveMlp(const Mlp& net, const std::string& file);
core::Expected<Mlp> LoadMlp(const std::string& file);

}  // namespace kinevo::learn
