#include "core/runtime/dof_pose.h"

namespace kinevo::core {

DofPoseConverter::DofPoseConverter(const Skeleton& skeleton) {
  joints_.resize(static_cast<size_t>(skeleton.JointCount()));
  for (int j = 0; j < skeleton.JointCount(); ++j) {
    const Joint& joint = skeleton.joint(j);
    JointSteps& s = joints_[static_cast<size_t>(j)];
    s.rest_rotation = joint.rest_rotation;
    s.rest_translation = joint.rest_translation;
    s.translation_dof = joint.translation_dof;
    // As Skeleton::LocalTransform: q = rest * q_k * q_j * q_i, multiplied on
    // the right, the order's last axis first.
    const std::array<int, 3> axes = RotationOrderAxes(joint.order);
    for (int step = 2; step >= 0; --step) {
      const int axis = axes[static_cast<size_t>(step)];
      const int d = joint.rotation_dof[static_cast<size_t>(axis)];
      if (d < 0) continue;
      s.rotation_axis[static_cast<size_t>(s.rotation_steps)] = axis;
      s.rotation_dof[static_cast<size_t>(s.rotation_steps)] = d;
      ++s.rotation_steps;
    }
  }
}

}  // namespace kinevo::core
