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

}  // namespace kinevo::core
