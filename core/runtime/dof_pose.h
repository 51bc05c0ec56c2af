// DofPoseConverter: from the editable skeleton's DOF pose q (radians,
// metres; Skeleton::Dofs() order) to the runtime's SoA local transforms, for
// callers that produce poses DOF by DOF (the GA's genomes, later MoGen and
// IK) and then run LocalToModelJob. Each joint's Euler steps are resolved
// once, when the converter is made, so converting a joint is its sincosf
// calls and quaternion products only; the products are
// Skeleton::LocalTransform's (core/skeleton/axis_rotation.h), so the result
// equals it to the bit.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>

#include "core/base/status.h"
#include "core/runtime/runtime_skeleton.h"
#include "core/runtime/soa_transform.h"
#include "core/skeleton/axis_rotation.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

class DofPoseConverter {
 public:
  DofPoseConverter() = default;
  // The skeleton is only read here; the converter keeps what it needs.
  explicit DofPoseConverter(const Skeleton& skeleton);

  int JointCount() const { return static_cast<int>(joints_.size()); }

  // Writes joint `joint`'s local transform for pose q (at least the
  // skeleton's DofCount() values) into its lane of `locals` (the pose's
  // SoaGroupCount(JointCount()) groups).
  void ConvertJoint(int joint, const float* q, SoaTransform* locals) const {
    const JointSteps& s = joints_[static_cast<size_t>(joint)];
    glm::quat r = s.rest_rotation;
    for (int i = 0; i < s.rotation_steps; ++i) {
      r = MulAxisRotation(r, s.rotation_axis[static_cast<size_t>(i)],
                          q[s.rotation_dof[static_cast<size_t>(i)]]);
    }
    glm::vec3 t = s.rest_translation;
    for (int axis = 0; axis < 3; ++axis) {
      const int d = s.translation_dof[static_cast<size_t>(axis)];
      if (d >= 0) t[axis] += q[d];
    }
    SetLane(locals[joint / 4], joint % 4, r, t);
  }

  // The same for `frames` consecutive poses: frame i's pose starts at
  // q + i * q_stride and its groups at locals + i * locals_stride. Four
  // frames at a time in SIMD (simd::SinCos), so the result equals
  // ConvertJoint to within 2e-7 per quaternion component rather than to the
  // bit; the GA's evaluator runs it on the joints a genome moves.
  void ConvertJointFrames(int joint, const float* q, size_t q_stride, int frames,
                          SoaTransform* locals, size_t locals_stride) const;

 private:
  struct JointSteps {
    glm::quat rest_rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 rest_translation{0.0f};
    // The rotational DOFs in multiplication order (outermost Euler axis first).
    int rotation_steps = 0;
    std::array<int, 3> rotation_axis{};
    std::array<int, 3> rotation_dof{};
    std::array<int, 3> translation_dof{-1, -1, -1};
  };
  std::vector<JointSteps> joints_;
};

// Model matrices of a DOF pose on the runtime path: DofPoseConverter for
// every joint, then LocalToModelJob. For consumers that hold DOF poses
// rather than clips (MoGen's completed poses, the pose pipeline's output the
// viewport draws). Equal to Skeleton::Forward of the same pose within float
// rounding (tests/core/runtime/dof_pose_test.cpp: 1e-5 rad / 1e-5 m on every
// frame of the bundled clips). Holds its own scratch, so Run is not const:
// one per thread.
class DofPoseFk {
 public:
  DofPoseFk() = default;
  // Fails as RuntimeSkeletonBuilder::Build does (an empty skeleton, too many
  // joints).
  static Expected<DofPoseFk> Build(const Skeleton& skeleton);

  int JointCount() const { return skeleton_.JointCount(); }
  int DofCount() const { return dof_count_; }
  const RuntimeSkeleton& skeleton() const { return skeleton_; }

  // model[j] = joint j's model matrix for pose q (DofCount() values);
  // `model` holds at least JointCount() matrices. With a subset (made for
  // skeleton()) only its joints are written. Returns false, writing nothing,
  // when a size is short or the object is default-made.
  bool Run(std::span<const float> q, std::span<glm::mat4> model,
           const JointSubset* subset = nullptr);

 private:
  RuntimeSkeleton skeleton_;
  DofPoseConverter converter_;
  std::vector<SoaTransform> locals_;  // GroupCount() groups; padding lanes hold the identity
  int dof_count_ = 0;
};

}  // namespace kinevo::core
