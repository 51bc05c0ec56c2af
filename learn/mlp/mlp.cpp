#include "learn/mlp/mlp.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/base/atomic_file.h"
#include "core/base/random.h"
#include "learn/io/json_cursor.h"

namespace kinevo::learn {

// --- TrainingSet ---

void TrainingSet::Append(const TrainingSet& other) {
  if (other.size() == 0) return;
  if (size() == 0) {
    *this = other;
    return;
  }
  assert(other.inputs.rows() == inputs.rows() && other.targets.rows() == targets.rows());
  const Eigen::Index n = inputs.cols();
  inputs.conservativeResize(Eigen::NoChange, n + other.inputs.cols());
  targets.conservativeResize(Eigen::NoChange, n + other.targets.cols());
  inputs.rightCols(other.inputs.cols()) = other.inputs;
  targets.rightCols(other.targets.cols()) = other.targets;
}

TrainingSet TrainingSet::Subset(const std::vector<int>& columns) const {
  TrainingSet out;
  out.inputs.resize(inputs.rows(), static_cast<Eigen::Index>(columns.size()));
  out.targets.resize(targets.rows(), static_cast<Eigen::Index>(columns.size()));
  for (size_t j = 0; j < columns.size(); ++j) {
    out.inputs.col(static_cast<Eigen::Index>(j)) = inputs.col(columns[j]);
    out.targets.col(static_cast<Eigen::Index>(j)) = targets.col(columns[j]);
  }
  return out;
}

// --- Mlp ---

Mlp::Mlp(int inputs, int hidden, int outputs)
    : w1_(Eigen::MatrixXd::Zero(hidden, inputs)),
      b1_(Eigen::VectorXd::Zero(hidden)),
      w2_(Eigen::MatrixXd::Zero(outputs, hidden)),
      b2_(Eigen::VectorXd::Zero(outputs)) {
  assert(inputs >= 1 && hidden >= 1 && outputs >= 1);
}

int Mlp::ParameterCount() const {
  return static_cast<int>(w1_.size() + b1_.size() + w2_.size() + b2_.size());
}

double Mlp::NguyenWidrowBeta() const {
  if (input_count() == 0) return 0.0;
  return 0.7 * std::pow(static_cast<double>(hidden_count()), 1.0 / input_count());
}

void Mlp::InitializeNguyenWidrow(uint64_t seed) {
  core::Rng rng(seed);
  const double beta = NguyenWidrowBeta();
  for (Eigen::Index h = 0; h < w1_.rows(); ++h) {
    double norm = 0.0;
    // A zero vector has no direction; redraw (probability ~0).
    while (norm < 1e-12) {
      for (Eigen::Index i = 0; i < w1_.cols(); ++i) w1_(h, i) = rng.Uniform(-1.0, 1.0);
      norm = w1_.row(h).norm();
    }
    w1_.row(h) *= beta / norm;
  }
  for (Eigen::Index h = 0; h < b1_.size(); ++h) b1_(h) = rng.Uniform(-beta, beta);
  for (Eigen::Index k = 0; k < w2_.size(); ++k) w2_.data()[k] = rng.Uniform(-0.5, 0.5);
  for (Eigen::Index o = 0; o < b2_.size(); ++o) b2_(o) = rng.Uniform(-0.5, 0.5);
}

Eigen::VectorXd Mlp::Forward(const Eigen::VectorXd& x) const {
  assert(x.size() == input_count());
  const Eigen::VectorXd h = (w1_ * x + b1_).array().tanh().matrix();
  return (w2_ * h + b2_).array().tanh().matrix();
}

Eigen::MatrixXd Mlp::ForwardBatch(const Eigen::MatrixXd& inputs) const {
  assert(inputs.rows() == input_count());
  Eigen::MatrixXd h = w1_ * inputs;
  h.colwise() += b1_;
  h = h.array().tanh().matrix();
  Eigen::MatrixXd y = w2_ * h;
  y.colwise() += b2_;
  return y.array().tanh().matrix();
}

double Mlp::Error(const TrainingSet& set) const {
  if (set.size() == 0) return 0.0;
  return 0.5 * (ForwardBatch(set.inputs) - set.targets).squaredNorm();
}

double Mlp::MeanSquaredError(const TrainingSet& set) const {
  if (set.size() == 0 || output_count() == 0) return 0.0;
  return 2.0 * Error(set) / (static_cast<double>(set.size()) * output_count());
}

double Mlp::Gradient(const TrainingSet& set, Eigen::VectorXd* gradient,
                     MlpWorkspace* workspace) const {
  assert(set.inputs.rows() == input_count() && set.targets.rows() == output_count());
  MlpWorkspace local;
  MlpWorkspace& w = workspace != nullptr ? *workspace : local;
  const int hn = hidden_count(), in = input_count(), on = output_count();
  gradient->resize(ParameterCount());
  if (set.size() == 0) {
    gradient->setZero();
    return 0.0;
  }

  w.h.noalias() = w1_ * set.inputs;
  w.h.colwise() += b1_;
  w.h = w.h.array().tanh();
  w.y.noalias() = w2_ * w.h;
  w.y.colwise() += b2_;
  w.y = w.y.array().tanh();
  w.r = w.y - set.targets;

  // dE/da (output pre-activation) = r (1 - y^2); dE/dz (hidden) = (W2^T
  // delta_out)(1 - h^2); weight gradients are the deltas times the layer
  // inputs, summed over samples by the matrix products.
  w.delta_out = w.r.array() * (1.0 - w.y.array().square());
  w.delta_hidden.noalias() = w2_.transpose() * w.delta_out;
  w.delta_hidden.array() *= 1.0 - w.h.array().square();

  double* g = gradient->data();
  Eigen::Map<Eigen::MatrixXd>(g, hn, in).noalias() = w.delta_hidden * set.inputs.transpose();
  g += static_cast<ptrdiff_t>(hn) * in;
  Eigen::Map<Eigen::VectorXd>(g, hn) = w.delta_hidden.rowwise().sum();
  g += hn;
  Eigen::Map<Eigen::MatrixXd>(g, on, hn).noalias() = w.delta_out * w.h.transpose();
  g += static_cast<ptrdiff_t>(on) * hn;
  Eigen::Map<Eigen::VectorXd>(g, on) = w.delta_out.rowwise().sum();
  return 0.5 * w.r.squaredNorm();
}

double Mlp::GradientFloat(const Eigen::Ref<const Eigen::MatrixXf>& inputs,
                          const Eigen::Ref<const Eigen::MatrixXf>& targets,
                          Eigen::VectorXd* gradient, MlpFloatWorkspace* workspace) const {
  assert(inputs.rows() == input_count() && targets.rows() == output_count());
  assert(inputs.cols() == targets.cols());
  MlpFloatWorkspace& w = *workspace;
  const int hn = hidden_count(), in = input_count(), on = output_count();
  gradient->resize(ParameterCount());
  if (inputs.cols() == 0) {
    gradient->setZero();
    return 0.0;
  }
  w.w1 = w1_.cast<float>();
  w.b1 = b1_.cast<float>();
  w.w2 = w2_.cast<float>();
  w.b2 = b2_.cast<float>();

  w.h.noalias() = w.w1 * inputs;
  w.h.colwise() += w.b1;
  w.h = w.h.array().tanh();
  w.y.noalias() = w.w2 * w.h;
  w.y.colwise() += w.b2;
  w.y = w.y.array().tanh();
  w.r = w.y - targets;
  w.delta_out = w.r.array() * (1.0f - w.y.array().square());
  w.delta_hidden.noalias() = w.w2.transpose() * w.delta_out;
  w.delta_hidden.array() *= 1.0f - w.h.array().square();
  w.g1.noalias() = w.delta_hidden * inputs.transpose();
  w.g2.noalias() = w.delta_out * w.h.transpose();

  double* g = gradient->data();
  Eigen::Map<Eigen::MatrixXd>(g, hn, in) = w.g1.cast<double>();
  g += static_cast<ptrdiff_t>(hn) * in;
  Eigen::Map<Eigen::VectorXd>(g, hn) = w.delta_hidden.rowwise().sum().cast<double>();
  g += hn;
  Eigen::Map<Eigen::MatrixXd>(g, on, hn) = w.g2.cast<double>();
  g += static_cast<ptrdiff_t>(on) * hn;
  Eigen::Map<Eigen::VectorXd>(g, on) = w.delta_out.rowwise().sum().cast<double>();
  return 0.5 * w.r.cast<double>().squaredNorm();
}

double Mlp::Jacobian(const TrainingSet& set, Eigen::MatrixXd* jacobian,
                     Eigen::VectorXd* residuals) const {
  assert(set.inputs.rows() == input_count() && set.targets.rows() == output_count());
  const int hn = hidden_count(), in = input_count(), on = output_count();
  const int n = set.size();
  // Built transposed (one contiguous column per residual), then transposed
  // once: the per-residual writes stay sequential in memory.
  Eigen::MatrixXd jt(ParameterCount(), static_cast<Eigen::Index>(n) * on);
  residuals->resize(static_cast<Eigen::Index>(n) * on);
  const ptrdiff_t off_b1 = static_cast<ptrdiff_t>(hn) * in;
  const ptrdiff_t off_w2 = off_b1 + hn;
  const ptrdiff_t off_b2 = off_w2 + static_cast<ptrdiff_t>(on) * hn;

  Eigen::VectorXd h(hn), y(on), dh(hn), g(hn);
  for (int j = 0; j < n; ++j) {
    const auto x = set.inputs.col(j);
    h = (w1_ * x + b1_).array().tanh().matrix();
    y = (w2_ * h + b2_).array().tanh().matrix();
    dh = (1.0 - h.array().square()).matrix();
    for (int o = 0; o < on; ++o) {
      const Eigen::Index row = static_cast<Eigen::Index>(j) * on + o;
      (*residuals)(row) = y(o) - set.targets(o, j);
      const double d = 1.0 - y(o) * y(o);  // dy_o / da_o
      double* col = jt.col(row).data();
      // dy_o / dz_h = d W2(o, h) (1 - h_h^2); dy_o / dW1(h, i) = that times x_i.
      g = d * (w2_.row(o).transpose().array() * dh.array()).matrix();
      Eigen::Map<Eigen::MatrixXd>(col, hn, in) = g * x.transpose();
      Eigen::Map<Eigen::VectorXd>(col + off_b1, hn) = g;
      // dy_o / dW2(o', h) = d h_h when o' == o, else 0 (column-major O x H).
      Eigen::Map<Eigen::MatrixXd> w2_block(col + off_w2, on, hn);
      w2_block.setZero();
      w2_block.row(o) = d * h.transpose();
      Eigen::Map<Eigen::VectorXd> b2_block(col + off_b2, on);
      b2_block.setZero();
      b2_block(o) = d;
    }
  }
  *jacobian = jt.transpose();
  return 0.5 * residuals->squaredNorm();
}

double Mlp::GaussNewton(const TrainingSet& set, Eigen::MatrixXd* jtj, Eigen::VectorXd* gradient,
                        MlpWorkspace* workspace) const {
  assert(set.inputs.rows() == input_count() && set.targets.rows() == output_count());
  MlpWorkspace local;
  MlpWorkspace& w = workspace != nullptr ? *workspace : local;
  const Eigen::Index hn = hidden_count(), in = input_count(), on = output_count();
  const Eigen::Index xn = in + 1, hx = hn + 1;  // with the bias input 1
  const Eigen::Index p_count = ParameterCount();
  const Eigen::Index hidden_params = hn * xn;  // W1 then b1 = the H x (I+1) matrix [W1 b1]
  // Gradient() leaves the forward pass in w.h and w.y.
  const double error = Gradient(set, gradient, &w);
  jtj->setZero(p_count, p_count);
  const int n = set.size();
  if (n == 0) return error;

  w.d = 1.0 - w.y.array().square();   // dy/da, O x n
  w.dh = 1.0 - w.h.array().square();  // dh/dz, H x n
  const Eigen::MatrixXd& h = w.h;
  const Eigen::MatrixXd& d = w.d;
  const Eigen::MatrixXd& dh = w.dh;

  // W1 block, in chunks of samples to bound memory: M = X2 G2^T with
  // X2(:, j) = the upper triangle of x~ x~^T and G2(:, j) that of G_j (both
  // symmetric, so the triangles carry everything and the product is
  // (I+1)(I+2)/2 x H(H+1)/2 instead of (I+1)^2 x H^2: 3.4x fewer
  // multiplications on a 120-6 section network); then
  // A[h + i H, h' + i' H] = M[pair(i, i'), pair(h, h')] and its three
  // mirror images.
  constexpr int kChunk = 64;
  const Eigen::Index xpairs = xn * (xn + 1) / 2, hpairs = hn * (hn + 1) / 2;
  w.m.setZero(xpairs, hpairs);
  w.x2.resize(xpairs, kChunk);
  w.g2.resize(hpairs, kChunk);
  w.xt.resize(xn);
  w.b.resize(on, hn);
  w.gj.resize(hn, hn);
  for (int start = 0; start < n; start += kChunk) {
    const int count = std::min(kChunk, n - start);
    for (int c = 0; c < count; ++c) {
      const int j = start + c;
      w.xt.head(in) = set.inputs.col(j);
      w.xt(in) = 1.0;
      double* xc = w.x2.col(c).data();
      for (Eigen::Index i2 = 0; i2 < xn; ++i2) {
        const double x_i2 = w.xt(i2);
        for (Eigen::Index i = 0; i <= i2; ++i) *xc++ = w.xt(i) * x_i2;
      }
      // g_o = d_o (W2(o, :)^T .* dh), so G = B^T B with B = diag(d) W2 diag(dh).
      w.b.noalias() = (d.col(j).asDiagonal() * w2_) * dh.col(j).asDiagonal();
      w.gj.noalias() = w.b.transpose() * w.b;
      double* gc = w.g2.col(c).data();
      for (Eigen::Index h2 = 0; h2 < hn; ++h2) {
        for (Eigen::Index h1 = 0; h1 <= h2; ++h1) *gc++ = w.gj(h1, h2);
      }
    }
    w.m.noalias() += w.x2.leftCols(count) * w.g2.leftCols(count).transpose();
  }
  Eigen::Index xp = 0;
  for (Eigen::Index i2 = 0; i2 < xn; ++i2) {
    for (Eigen::Index i = 0; i <= i2; ++i, ++xp) {
      Eigen::Index hp = 0;
      for (Eigen::Index h2 = 0; h2 < hn; ++h2) {
        for (Eigen::Index h1 = 0; h1 <= h2; ++h1, ++hp) {
          const double value = w.m(xp, hp);
          (*jtj)(h1 + i * hn, h2 + i2 * hn) = value;
          (*jtj)(h2 + i * hn, h1 + i2 * hn) = value;
          (*jtj)(h1 + i2 * hn, h2 + i * hn) = value;
          (*jtj)(h2 + i2 * hn, h1 + i * hn) = value;
        }
      }
    }
  }

  // Output rows touch only output o's weights [W2(o, :) b2(o)], at
  // hidden_params + o + k O for k in [0, H]: per output o, the W2 block is
  // V_o V_o^T and the cross block U_o V_o^T, with V_o(:, j) = d_o h~_j and
  // U_o(:, j) = x~_j (x) g_o.
  w.v.resize(hx, n);
  w.u.resize(hidden_params, n);
  w.g.resize(hn);
  for (Eigen::Index o = 0; o < on; ++o) {
    for (int j = 0; j < n; ++j) {
      w.v.col(j).head(hn) = d(o, j) * h.col(j);
      w.v(hn, j) = d(o, j);
      w.g = d(o, j) * (w2_.row(o).transpose().array() * dh.col(j).array());
      for (Eigen::Index i = 0; i < xn; ++i) {
        const double xi = i < in ? set.inputs(i, j) : 1.0;
        w.u.col(j).segment(i * hn, hn) = xi * w.g;
      }
    }
    w.vv.noalias() = w.v * w.v.transpose();
    w.uv.noalias() = w.u * w.v.transpose();
    for (Eigen::Index k = 0; k < hx; ++k) {
      const Eigen::Index col = hidden_params + o + k * on;
      jtj->col(col).head(hidden_params) = w.uv.col(k);
      jtj->row(col).head(hidden_params) = w.uv.col(k).transpose();
      for (Eigen::Index k2 = 0; k2 < hx; ++k2) {
        (*jtj)(hidden_params + o + k2 * on, col) = w.vv(k2, k);
      }
    }
  }
  return error;
}

Eigen::VectorXd Mlp::Parameters() const {
  Eigen::VectorXd p(ParameterCount());
  double* d = p.data();
  d = std::copy(w1_.data(), w1_.data() + w1_.size(), d);
  d = std::copy(b1_.data(), b1_.data() + b1_.size(), d);
  d = std::copy(w2_.data(), w2_.data() + w2_.size(), d);
  std::copy(b2_.data(), b2_.data() + b2_.size(), d);
  return p;
}

void Mlp::SetParameters(const Eigen::VectorXd& p) {
  assert(p.size() == ParameterCount());
  const double* s = p.data();
  std::copy(s, s + w1_.size(), w1_.data());
  s += w1_.size();
  std::copy(s, s + b1_.size(), b1_.data());
  s += b1_.size();
  std::copy(s, s + w2_.size(), w2_.data());
  s += w2_.size();
  std::copy(s, s + b2_.size(), b2_.data());
}

bool Mlp::operator==(const Mlp& other) const {
  return w1_.rows() == other.w1_.rows() && w1_.cols() == other.w1_.cols() &&
         w2_.rows() == other.w2_.rows() && w1_ == other.w1_ && b1_ == other.b1_ &&
         w2_ == other.w2_ && b2_ == other.b2_;
}

// --- JSON ---

namespace {

nlohmann::json MatrixToJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

core::Status ReadMatrix(const core::JsonCursor& parent, std::string_view key, Eigen::Index rows,
                        Eigen::Index cols, Eigen::MatrixXd* out) {
  auto array = parent.Member(key);
  if (!array.ok()) return array.status();
  if (core::Status s = array->ExpectArray(); !s.ok()) return s;
  if (static_cast<Eigen::Index>(array->size()) != rows) {
    return array->Error("expected " + std::to_string(rows) + " rows, got " +
                        std::to_string(array->size()));
  }
  // Every row's length is checked before the matrix is allocated: rows and
  // cols come from the header (up to 2^20 each), so rows x cols doubles could
  // be terabytes that the file does not hold.
  for (Eigen::Index r = 0; r < rows; ++r) {
    const core::JsonCursor row = array->Element(static_cast<size_t>(r));
    if (core::Status s = row.ExpectArray(); !s.ok()) return s;
    if (static_cast<Eigen::Index>(row.size()) != cols) {
      return row.Error("expected " + std::to_string(cols) + " numbers, got " +
                       std::to_string(row.size()));
    }
  }
  out->resize(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const core::JsonCursor row = array->Element(static_cast<size_t>(r));
    for (Eigen::Index c = 0; c < cols; ++c) {
      auto v = row.Element(static_cast<size_t>(c)).Number();
      if (!v.ok()) return v.status();
      (*out)(r, c) = *v;
    }
  }
  return core::Status::Ok();
}

}  // namespace

nlohmann::json MlpToJson(const Mlp& net) {
  nlohmann::json j;
  j["format"] = "kinevo-mlp";
  j["version"] = kMlpFormatVersion;
  j["activation"] = "tanh";
  j["inputs"] = net.input_count();
  j["hidden"] = net.hidden_count();
  j["outputs"] = net.output_count();
  j["hidden_weights"] = MatrixToJson(net.hidden_weights());
  j["hidden_biases"] = VectorToJson(net.hidden_biases());
  j["output_weights"] = MatrixToJson(net.output_weights());
  j["output_biases"] = VectorToJson(net.output_biases());
  return j;
}

core::Expected<Mlp> MlpFromJson(const nlohmann::json& value, std::string_view source,
                                std::string_view path) {
  const core::JsonCursor root(value, std::string(source), std::string(path));
  if (core::Status s = root.ExpectObject(); !s.ok()) return s;
  auto format = root.StringAt("format");
  if (!format.ok()) return format.status();
  if (*format != "kinevo-mlp") {
    return root.Member("format")->Error("expected \"kinevo-mlp\", got \"" + *format + "\"");
  }
  auto version = root.IntegerAt("version", 1, INT32_MAX);
  if (!version.ok()) return version.status();
  if (*version > kMlpFormatVersion) {
    return root.Member("version")->Error(
        "the model was written by a newer Kinevo (format version " + std::to_string(*version) +
        "; this build reads up to " + std::to_string(kMlpFormatVersion) + ")");
  }
  auto activation = root.StringAt("activation");
  if (!activation.ok()) return activation.status();
  if (*activation != "tanh") {
    return root.Member("activation")->Error("expected \"tanh\", got \"" + *activation + "\"");
  }
  constexpr int64_t kMaxUnits = 1 << 20;
  auto inputs = root.IntegerAt("inputs", 1, kMaxUnits);
  if (!inputs.ok()) return inputs.status();
  auto hidden = root.IntegerAt("hidden", 1, kMaxUnits);
  if (!hidden.ok()) return hidden.status();
  auto outputs = root.IntegerAt("outputs", 1, kMaxUnits);
  if (!outputs.ok()) return outputs.status();

  Eigen::MatrixXd w1, w2;
  Eigen::VectorXd b1, b2;
  if (core::Status s = ReadMatrix(root, "hidden_weights", *hidden, *inputs, &w1); !s.ok()) return s;
  if (core::Status s = ReadVector(root, "hidden_biases", *hidden, &b1); !s.ok()) return s;
  if (core::Status s = ReadMatrix(root, "output_weights", *outputs, *hidden, &w2); !s.ok())
    return s;
  if (core::Status s = ReadVector(root, "output_biases", *outputs, &b2); !s.ok()) return s;

  Mlp net(static_cast<int>(*inputs), static_cast<int>(*hidden), static_cast<int>(*outputs));
  Eigen::VectorXd p(net.ParameterCount());
  p << Eigen::Map<const Eigen::VectorXd>(w1.data(), w1.size()), b1,
      Eigen::Map<const Eigen::VectorXd>(w2.data(), w2.size()), b2;
  net.SetParameters(p);
  return net;
}

core::Status SaveMlp(const Mlp& net, const std::string& file) {
  return core::WriteFileAtomic(file, MlpToJson(net).dump(1) + "\n", /*keep_backup=*/true);
}

core::Expected<Mlp> LoadMlp(const std::string& file) {
  auto text = core::ReadFile(file);
  if (!text.ok()) return text.status();
  auto json = core::ParseJson(*text, file);
  if (!json.ok()) return json.status();
  return MlpFromJson(*json, file, "");
}

}  // namespace kinevo::learn
