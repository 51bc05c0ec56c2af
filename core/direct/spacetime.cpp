#include "core/direct/spacetime.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SparseCore>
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
  for (size_t i = 0; i < rows.size(); ++i)
    for (const SpaceTimeRow::Term& t : rows[i].terms)
      if (t.frame < 0 || t.frame >= frames || t.channel < 0 || t.channel >= channels ||
          !std::isfinite(t.coefficient))
        return std::string(what) + " " + std::to_string(i) + ": a term at frame " +
               std::to_string(t.frame) + ", channel " + std::to_string(t.channel) +
               " is outside the problem (" + std::to_string(frames) + " frames x " +
               std::to_string(channels) + " channels) or not finite";
  return {};
}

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
  // The objective's matrix M (d' M d): the change weights on the diagonal
  // plus lambda D'D, D the second difference along frames of each channel
  // (rows f-1, f, f+1 with 1, -2, 1). M is banded: 5 frames wide.
  std::vector<Eigen::Triplet<double>> objective;
  objective.reserve(static_cast<size_t>(n) * 5);
  for (int f = 0; f < p.frames; ++f)
    for (int c = 0; c < C; ++c)
      objective.emplace_back(f * C + c, f * C + c,
                             p.change_weight.empty() ? 1.0 : p.change_weight[c]);
  if (p.smoothness > 0.0f)
    for (int f = 1; f + 1 < p.frames; ++f) {
      const int idx[3] = {f - 1, f, f + 1};
      const double coef[3] = {1.0, -2.0, 1.0};
      for (int c = 0; c < C; ++c)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            objective.emplace_back(idx[i] * C + c, idx[j] * C + c,
                                   p.smoothness * coef[i] * coef[j]);
    }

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
  for (int round = 0; round < std::max(1, p.max_active_rounds) && !active.empty(); ++round) {
    const int m = static_cast<int>(active.size());
    std::vector<Eigen::Triplet<double>> kkt = objective;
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
