// Inverse kinematics on a Skeleton's DOFs: analytic two-bone, CCD and FABRIK.
// Each solver edits a pose q in place, touches only the DOFs of the joints in
// the chain, and keeps every DOF within its limits.
//
// A chain is a list of joint indices from the chain's base to its end
// effector, each the parent of the next (e.g. hip, knee, ankle).
//
// Precisely: the solvers move the end effector's origin onto the target
// (position only, no orientation). They write only the rotational DOFs of
// chain[0 .. n-2] (the end effector's own rotation cannot move its origin;
// translational DOFs are the caller's), first clamping those into [min, max],
// and every value they write lies in [min, max]. All other entries of q are
// left bit-for-bit unchanged. Results are deterministic for given options.
// A chain that does not come from IkChain, or q of the wrong size, is a
// programmer error (asserts; in release the solver returns error = +inf and
// leaves q alone). docs/KINEMATICS.md describes the methods.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/base/status.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

struct IkResult {
  float error = 0.0f;    // distance from end effector to target after solving, metres
  int iterations = 0;    // CCD sweeps + FABRIK passes over all attempts; the analytic step counts 1
  bool reached = false;  // error <= tolerance
};

struct IkOptions {
  float tolerance = 1e-4f;  // metres
  int max_iterations = 64;  // iterations (CCD sweeps / FABRIK passes) per attempt
  // Joint limits give CCD local minima. When an attempt stalls short of a
  // target that is within the chain's reach, up to `restarts` more attempts
  // start from pseudo-random in-limit poses of the chain (drawn from `seed`,
  // so the result is deterministic); the best pose found is kept. 0 disables.
  int restarts = 16;
  uint32_t seed = 1;
  // After each CCD sweep, one damped least-squares (Levenberg-Marquardt) step
  // on the chain's DOFs, clamped to limits: CCD converges linearly and slowly
  // near stretched or tightly limited poses; this finishes the solve. Set
  // false for textbook CCD / FABRIK (e.g. to compare the methods).
  bool polish = true;
};

// Builds the chain from `base` down to `end_effector` (both joint indices);
// fails if end_effector is not a descendant of base.
Expected<std::vector<int>> IkChain(const Skeleton& skeleton, int base, int end_effector);

// Analytic two-bone IK for chain [root, mid, end] (e.g. hip, knee, ankle).
// `pole` (model space) chooses the bending plane. Uses the closed form for the
// mid joint's bend angle, then the law of cosines; then refines with a few CCD
// passes so that DOF limits and non-hinge joints are honoured.
IkResult SolveTwoBone(const Skeleton& skeleton, std::span<const int> chain, const glm::vec3& target,
                      const glm::vec3& pole, std::span<float> q, const IkOptions& options = {});

// Cyclic coordinate descent over every rotational DOF in the chain.
IkResult SolveCcd(const Skeleton& skeleton, std::span<const int> chain, const glm::vec3& target,
                  std::span<float> q, const IkOptions& options = {});

// FABRIK: forward/backward reaching on joint positions, then the positions are
// converted back to the chain's DOFs (clamped) and refined with CCD.
IkResult SolveFabrik(const Skeleton& skeleton, std::span<const int> chain, const glm::vec3& target,
                     std::span<float> q, const IkOptions& options = {});

}  // namespace kinevo::core
