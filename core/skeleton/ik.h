// Inverse kinematics on a Skeleton's DOFs: analytic two-bone, CCD and FABRIK.
// Each solver edits a pose q in place, touches only the DOFs of the joints in
// the chain, and keeps every DOF within its limits.
//
// A chain is a list of joint indices from the chain's base to its end
// effector, each the parent of the next (e.g. hip, knee, ankle).
#pragma once

#include <span>
#include <vector>

#include "core/base/status.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

struct IkResult {
  float error = 0.0f;   // distance from end effector to target after solving, metres
  int iterations = 0;   // iterations used (1 for the analytic solver)
  bool reached = false; // error <= tolerance
};

struct IkOptions {
  float tolerance = 1e-4f;  // metres
  int max_iterations = 64;
};

// Builds the chain from `base` down to `end_effector` (both joint indices);
// fails if end_effector is not a descendant of base.
Expected<std::vector<int>> IkChain(const Skeleton& skeleton, int base, int end_effector);

// Analytic two-bone IK for chain [root, mid, end] (e.g. hip, knee, ankle).
// `pole` (model space) chooses the bending plane. Uses the closed form for the
// mid joint's bend angle, then the law of cosines; then refines with a few CCD
// passes so that DOF limits and non-hinge joints are honoured.
IkResult SolveTwoBone(const Skeleton& skeleton, std::span<const int> chain,
                      const glm::vec3& target, const glm::vec3& pole, std::span<float> q,
                      const IkOptions& options = {});

// Cyclic coordinate descent over every rotational DOF in the chain.
IkResult SolveCcd(const Skeleton& skeleton, std::span<const int> chain, const glm::vec3& target,
                  std::span<float> q, const IkOptions& options = {});

// FABRIK: forward/backward reaching on joint positions, then the positions are
// converted back to the chain's DOFs (clamped) and refined with CCD.
IkResult SolveFabrik(const Skeleton& skeleton, std::span<const int> chain,
                     const glm::vec3& target, std::span<float> q, const IkOptions& options = {});

}  // namespace kinevo::core
