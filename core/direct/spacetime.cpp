#include "core/direct/spacetime.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SparseCore>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

namespace kinevo::core::direct {

namespace {

// Active rows get -kRegularise on the KKT's lower diagonal: three rows that
// meet on one frame's two ground channels (both feet's reach and a keep-out)
// are linearly dependent, and a plain KKT matrix would then be singular. At
// 1e-9 the rows are met to far below a millimetre.
constexpr double kRegularise = 1e-9;
constexpr double kFeasible = 1e-6;  // a row is violated beyond this (metres)

double Residual(const SpaceTimeRow& row, const Eigen::VectorXd& d, int channels) {
  double s = 0.0;
  for (const SpaceTimeRow::Term& t : row.terms)
    s += t.coefficient * d[static_cast<Eigen::Index>(t.frame) * channels + t.channel];
  return s - row.value;
}

std::string CheckRows(const std::vector<SpaceTimeRow>& rows, const char* what, int frames,
                      int channels) {
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].terms.empty() || !std::isfinite(rows[i].value))
      return std::string(what) + " " + std::to_string(i) +
             ": has no terms or a value that is not finite";
    for (const SpaceTimeRow::Term& t : rows[i].terms)
      if (t.frame < 0 || t.frame >= frames || t.channel < 0 || t.channel >= channels ||
          !std::isfinite(t.coefficient))
        return std::string(what) + " " + std::to_string(i) + ": a term at frame " +
               std::to_string(t.frame) + ", channel " + std::to_string(t.channel) +
               " is outside the problem (" + std::to_string(frames) + " frames x " +
               std::to_string(channels) + " channels) or not finite";
  }
  return {};
}

// M_c = w I + lambda D'D for one channel, restricted to the frames [first,
// first + count) of an F-frame problem, as its Cholesky factor L (M = L L')
// with two subdiagonals: the objective has no coupling between channels and
// is 5-banded along the frames, so a factor is O(count) and a solve too.
struct BandedCholesky {
  std::vector<double> l0, l1, l2;  // L(i, i), L(i + 1, i), L(i + 2, i)

  bool Factor(int frames, int first, int count, double w, double lambda) {
    // D's row r (1 <= r <= F - 2) has 1, -2, 1 at frames r - 1, r, r + 1.
    auto row = [&](int r) { return r >= 1 && r + 1 < frames; };
    l0.assign(count, 0.0), l1.assign(count, 0.0), l2.assign(count, 0.0);
    for (int i = 0; i < count; ++i) {
      const int g = first + i;
      const double m0 =
          w + lambda * ((row(g - 1) ? 1.0 : 0.0) + (row(g) ? 4.0 : 0.0) + (row(g + 1) ? 1.0 : 0.0));
      const double m1 = -2.0 * lambda * ((row(g) ? 1.0 : 0.0) + (row(g + 1) ? 1.0 : 0.0));
      const double m2 = row(g + 1) ? lambda : 0.0;
      double diag = m0;
      if (i >= 1) diag -= l1[i - 1] * l1[i - 1];
      if (i >= 2) diag -= l2[i - 2] * l2[i - 2];
      if (!(diag > 0.0)) return false;
      l0[i] = std::sqrt(diag);
      if (i + 1 < count) {
        double v = m1;
        if (i >= 1) v -= l2[i - 1] * l1[i - 1];
        l1[i] = v / l0[i];
      }
      if (i + 2 < count) l2[i] = m2 / l0[i];
    }
    return true;
  }
  // x := M^-1 x, x strided by `stride` from `x0`.
  void Solve(double* x0, int stride) const {
    const int n = static_cast<int>(l0.size());
    auto x = [&](int i) -> double& { return x0[static_cast<size_t>(i) * stride]; };
    for (int i = 0; i < n; ++i) {
      double v = x(i);
      if (i >= 1) v -= l1[i - 1] * x(i - 1);
      if (i >= 2) v -= l2[i - 2] * x(i - 2);
      x(i) = v / l0[i];
    }
    for (int i = n - 1; i >= 0; --i) {
      double v = x(i);
      if (i + 1 < n) v -= l1[i] * x(i + 1);
      if (i + 2 < n) v -= l2[i] * x(i + 2);
      x(i) = v / l0[i];
    }
  }
};

// One active row's column M^-1 a', kept on the frames [first, first +
// count) around the row's own: M^-1 decays by e every ~sqrt(2) lambda^(1/4)
// frames, so past `Window` frames on either side its entries are below
// 1e-10 of the largest and are dropped (the solve is exact to that).
struct Column {
  int first = 0, count = 0;
  std::vector<double> y;  // count x channels
};
int Window(float lambda) {
  return 8 + static_cast<int>(
                 std::ceil(24.0 * std::sqrt(2.0) * std::pow(std::max(1.0f, lambda), 0.25)));
}

// The objective's matrix M as triplets, for the sparse KKT path.
void ObjectiveTriplets(const SpaceTimeProblem& p, std::vector<Eigen::Triplet<double>>* objective) {
  const int n = p.frames * p.channels;
  const int C = p.channels;
  // M (d' M d): the change weights on the diagonal
  // plus lambda D'D, D the second difference along frames of each channel
  // (rows f-1, f, f+1 with 1, -2, 1). M is banded: 5 frames wide.
  objective->reserve(static_cast<size_t>(n) * 5);
  for (int f = 0; f < p.frames; ++f)
    for (int c = 0; c < C; ++c)
      objective->emplace_back(f * C + c, f * C + c,
                              p.change_weight.empty() ? 1.0 : p.change_weight[c]);
  if (p.smoothness > 0.0f)
    for (int f = 1; f + 1 < p.frames; ++f) {
      const int idx[3] = {f - 1, f, f + 1};
      const double coef[3] = {1.0, -2.0, 1.0};
      for (int c = 0; c < C; ++c)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            objective->emplace_back(idx[i] * C + c, idx[j] * C + c,
                                    p.smoothness * coef[i] * coef[j]);
    }
}

// Active rows times unknowns held as dense columns of M^-1 A' at most: past
// it the sparse KKT system is factored instead.
constexpr long long kSchurLimit = 4ll << 20;  // doubles (32 MiB)

}  // namespace

Expected<SpaceTimeSolution> SolveSpaceTime(const SpaceTimeProblem& p) {
  const std::string where = "space-time solve";
  if (p.frames < 1 || p.channels < 1)
    return Status::Error(where + ": needs at least one frame and one channel");
  if (static_cast<long long>(p.frames) * p.channels > SpaceTimeProblem::kMaxUnknowns)
    return Status::Error(where + ": " + std::to_string(p.frames) + " frames x " +
                         std::to_string(p.channels) + " channels is over " +
                         std::to_string(SpaceTimeProblem::kMaxUnknowns) + " unknowns");
  if (p.equalities.size() + p.inequalities.size() > SpaceTimeProblem::kMaxRows)
    return Status::Error(where + ": over " + std::to_string(SpaceTimeProblem::kMaxRows) +
                         " constraints");
  if (!p.change_weight.empty() && static_cast<int>(p.change_weight.size()) != p.channels)
    return Status::Error(where + ": " + std::to_string(p.change_weight.size()) +
                         " change weights for " + std::to_string(p.channels) + " channels");
  for (float w : p.change_weight)
    if (!(w > 0.0f) || !std::isfinite(w))
      return Status::Error(where + ": a change weight is not positive");
  if (!(p.smoothness >= 0.0f) || !std::isfinite(p.smoothness))
    return Status::Error(where + ": the smoothness weight is negative");
  if (std::string e = CheckRows(p.equalities, "equality", p.frames, p.channels); !e.empty())
    return Status::Error(where + ": " + e);
  if (std::string e = CheckRows(p.inequalities, "inequality", p.frames, p.channels); !e.empty())
    return Status::Error(where + ": " + e);

  const int n = p.frames * p.channels;
  const int C = p.channels;
  std::vector<const SpaceTimeRow*> active;
  for (const SpaceTimeRow& r : p.equalities) active.push_back(&r);
  std::vector<char> is_active(p.inequalities.size(), 0);
  SpaceTimeSolution out;
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  // With no constraint at all the minimum is d = 0 (M is positive definite).
  auto violated = [&] {
    int added = 0;
    for (size_t i = 0; i < p.inequalities.size(); ++i)
      if (!is_active[i] && Residual(p.inequalities[i], d, C) > kFeasible) {
        is_active[i] = 1;
        active.push_back(&p.inequalities[i]);
        ++added;
      }
    return added;
  };
  violated();
  // The Schur complement: d = M^-1 A' nu with (A M^-1 A' + eps I) nu = b.
  // M is factored once per channel; each active row's column y = M^-1 a'
  // is computed once and kept across active-set rounds, so a round costs
  // the new rows' solves and one dense factor of the (small) m x m system.
  bool schur = !p.sparse_kkt;
  const int window = Window(p.smoothness);
  std::vector<Column> columns;
  for (int round = 0; schur && round < std::max(1, p.max_active_rounds) && !active.empty();
       ++round) {
    const int m = static_cast<int>(active.size());
    if (static_cast<long long>(m) * std::min(n, (2 * window + 8) * C) > kSchurLimit) {
      schur = false;
      break;
    }
    for (int i = static_cast<int>(columns.size()); i < m && schur; ++i) {
      int lo = p.frames, hi = -1;
      for (const SpaceTimeRow::Term& t : active[i]->terms)
        lo = std::min(lo, t.frame), hi = std::max(hi, t.frame);
      Column col;
      col.first = std::max(0, lo - window);
      col.count = std::min(p.frames - 1, hi + window) - col.first + 1;
      col.y.assign(static_cast<size_t>(col.count) * C, 0.0);
      std::vector<char> used(C, 0);
      for (const SpaceTimeRow::Term& t : active[i]->terms) {
        col.y[static_cast<size_t>(t.frame - col.first) * C + t.channel] += t.coefficient;
        used[t.channel] = 1;
      }
      // Channels of one weight share the window's factor.
      BandedCholesky factor;
      double factored = -1.0;
      for (int c = 0; c < C && schur; ++c) {
        if (!used[c]) continue;
        const double w = p.change_weight.empty() ? 1.0 : p.change_weight[c];
        if (w != factored)
          schur = factor.Factor(p.frames, col.first, col.count, w, p.smoothness), factored = w;
        if (schur) factor.Solve(col.y.data() + c, C);
      }
      columns.push_back(std::move(col));
    }
    if (!schur) break;
    // S = A M^-1 A' + eps I: sparse, rows far apart do not meet.
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::VectorXd b(m);
    for (int i = 0; i < m; ++i) {
      b[i] = active[i]->value;
      for (int j = 0; j < m; ++j) {
        const Column& col = columns[j];
        double v = 0.0;
        bool meet = false;
        for (const SpaceTimeRow::Term& t : active[i]->terms) {
          if (t.frame < col.first || t.frame >= col.first + col.count) continue;
          v += t.coefficient * col.y[static_cast<size_t>(t.frame - col.first) * C + t.channel];
          meet = true;
        }
        if (i == j) v += kRegularise;
        if (meet || i == j) entries.emplace_back(i, j, v);
      }
    }
    Eigen::SparseMatrix<double> S(m, m);
    S.setFromTriplets(entries.begin(), entries.end());
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(S);
    if (ldlt.info() != Eigen::Success)
      return Status::Error(where + ": the constraints contradict each other (singular system)");
    const Eigen::VectorXd nu = ldlt.solve(b);
    if (!nu.allFinite())
      return Status::Error(where + ": the constraints contradict each other (no solution)");
    d.setZero();
    for (int j = 0; j < m; ++j) {
      const Column& col = columns[j];
      for (int k = 0; k < col.count * C; ++k)
        d[static_cast<Eigen::Index>(col.first) * C + k] += nu[j] * col.y[k];
    }
    ++out.rounds;
    if (violated() == 0) break;
  }
  // Too many active rows to keep their columns (or a factor failed): the
  // sparse KKT system [M A'; A -eps I] [d; mu] = [0; b] instead.
  for (int round = 0; !schur && round < std::max(1, p.max_active_rounds) && !active.empty();
       ++round) {
    const int m = static_cast<int>(active.size());
    std::vector<Eigen::Triplet<double>> kkt;
    ObjectiveTriplets(p, &kkt);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + m);
    for (int i = 0; i < m; ++i) {
      for (const SpaceTimeRow::Term& t : active[i]->terms) {
        const int col = t.frame * C + t.channel;
        kkt.emplace_back(n + i, col, t.coefficient);
        kkt.emplace_back(col, n + i, t.coefficient);
      }
      kkt.emplace_back(n + i, n + i, -kRegularise);
      rhs[n + i] = active[i]->value;
    }
    Eigen::SparseMatrix<double> K(n + m, n + m);
    K.setFromTriplets(kkt.begin(), kkt.end());
    K.makeCompressed();
    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
    lu.compute(K);
    if (lu.info() != Eigen::Success)
      return Status::Error(where + ": the constraints contradict each other (singular system)");
    const Eigen::VectorXd x = lu.solve(rhs);
    if (lu.info() != Eigen::Success || !x.allFinite())
      return Status::Error(where + ": the constraints contradict each other (no solution)");
    d = x.head(n);
    ++out.rounds;
    if (violated() == 0) break;
  }
  out.displacement.resize(n);
  for (int i = 0; i < n; ++i) out.displacement[i] = static_cast<float>(d[i]);
  out.active = static_cast<int>(std::count(is_active.begin(), is_active.end(), 1));
  double worst = 0.0;
  for (const SpaceTimeRow& r : p.equalities) worst = std::max(worst, std::abs(Residual(r, d, C)));
  for (const SpaceTimeRow& r : p.inequalities) worst = std::max(worst, Residual(r, d, C));
  out.worst_violation = static_cast<float>(worst);
  return out;
}

}  // namespace kinevo::core::direct
