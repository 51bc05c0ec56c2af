// The solving layer's space-time pass (paper 002, "Solving"): a displacement
// d(f, c) on `channels` motion channels over `frames` frames, added to a
// fitted motion, found as the constrained least-squares problem
//
//   minimise   sum_f,c  w_c d(f,c)^2                        (change from the fit)
//            + lambda sum_f,c (d(f+1,c) - 2 d(f,c) + d(f-1,c))^2   (smoothness)
//   subject to a_i . d  = b_i   (equalities: a path point's time, a pinned end)
//              a_j . d <= b_j   (inequalities: a foot's reach, a keep-out)
//
// solved exactly (the Schur complement of the KKT system on the constraint
// rows, M factored once as a banded Cholesky; or Eigen's SparseLU on the
// whole sparse KKT system when the rows are too many) with an active
// set: the violated inequalities join the equalities until none is violated
// (or `max_active_rounds` is spent). The caller linearises its nonlinear
// constraints (reach, distance) about the current motion and calls again.
// Deterministic: no randomness, a fixed order of rows.
#pragma once

#include <string>
#include <vector>

#include "core/base/status.h"

namespace kinevo::core::direct {

// One linear row: sum over terms of coefficient x d(frame, channel).
struct SpaceTimeRow {
  struct Term {
    int frame = 0;
    int channel = 0;
    float coefficient = 0.0f;
  };
  std::vector<Term> terms;
  float value = 0.0f;  // b
};

struct SpaceTimeProblem {
  int frames = 0;    // >= 1
  int channels = 0;  // >= 1
  // w_c per channel (> 0; empty = 1 for every channel).
  std::vector<float> change_weight;
  float smoothness = 0.0f;  // lambda >= 0
  std::vector<SpaceTimeRow> equalities;
  std::vector<SpaceTimeRow> inequalities;  // a . d <= b
  int max_active_rounds = 8;
  // Solve the sparse KKT system directly (SparseLU) rather than the Schur
  // complement on the active rows with a banded factor of M (the default,
  // and the fallback when the active rows are too many): the same answer.
  bool sparse_kkt = false;
  // Unknowns frames x channels and rows are bounded before anything is
  // allocated: a problem above either is refused.
  static constexpr int kMaxUnknowns = 200000;
  static constexpr int kMaxRows = 200000;
};

struct SpaceTimeSolution {
  std::vector<float> displacement;  // frames x channels, d(f, c) at [f * channels + c]
  int active = 0;                   // inequalities held as equalities at the end
  int rounds = 0;                   // KKT solves
  float worst_violation = 0.0f;     // max over rows of the residual (0 when all met)
};

// Fails (with the reason) on a malformed problem (a term outside the frames
// or channels, a non-positive weight, sizes over the bounds) or a singular
// system (contradictory equalities).
Expected<SpaceTimeSolution> SolveSpaceTime(const SpaceTimeProblem& problem);

}  // namespace kinevo::core::direct
