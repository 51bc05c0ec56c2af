// LocalToModelJob: forward kinematics over SoA local transforms (ozz-animation's
// LocalToModelJob). Quaternions become rotation matrices four joints at a
// time (core/runtime/simd.h), then each joint's matrix is its parent's times
// its local one, parents first. With a JointSubset only the subset's joints
// (closed over their ancestors) are computed, for callers that read a few:
// the GA's fitness terms, a foot IK chain.
//
// The result equals core::Skeleton::Forward of the same pose to float
// rounding: the same quaternion-to-matrix formula and the same affine
// product, in the same order.
#pragma once

#include <span>

#include <glm/mat4x4.hpp>

#include "core/runtime/runtime_skeleton.h"
#include "core/runtime/soa_transform.h"

namespace kinevo::core {

struct LocalToModelJob {
  // The hierarchy; not owned, must outlive Run().
  const RuntimeSkeleton* skeleton = nullptr;
  // frames x skeleton->GroupCount() groups of local transforms, frame-major
  // (a SamplingJob's output per frame).
  std::span<const SoaTransform> input;
  // Joints to compute, or null for all. Must be made for this skeleton.
  const JointSubset* subset = nullptr;
  // Receives frames x skeleton->JointCount() model-space matrices,
  // frame-major; entries of joints outside the subset are left untouched.
  std::span<glm::mat4> output;
  // Consecutive poses to run, >= 1. From four on, four frames of one joint
  // go through the SIMD lanes together (no transposes on the way in, one
  // set per joint on the way out): the same products in the same order as
  // one frame at a time, so the matrices are equal, except that the bottom
  // row is written as exactly (0, 0, 0, 1) where the per-frame path may
  // leave a -0 (the GA bakes a genome's frames in one run).
  int frames = 1;

  // True when skeleton is set and non-empty, frames >= 1, input and output
  // hold that many poses and the subset (if any) has the skeleton's joint
  // count.
  bool Validate() const;
  // Runs FK; returns false (writing nothing) when Validate() fails.
  bool Run() const;
};

}  // namespace kinevo::core
