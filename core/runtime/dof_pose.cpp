#include "core/runtime/dof_pose.h"

#include "core/runtime/local_to_model_job.h"
#include "core/runtime/simd.h"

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

void DofPoseConverter::ConvertJointFrames(int joint, const float* q, size_t q_stride, int frames,
                                          SoaTransform* locals, size_t locals_stride) const {
  using simd::F4;
  const JointSteps& s = joints_[static_cast<size_t>(joint)];
  const int group = joint / 4;
  const int lane = joint % 4;
  int f = 0;
  for (; f + 4 <= frames; f += 4) {
    const float* q0 = q + static_cast<size_t>(f) * q_stride;
    F4 w = simd::Splat(s.rest_rotation.w), x = simd::Splat(s.rest_rotation.x);
    F4 y = simd::Splat(s.rest_rotation.y), z = simd::Splat(s.rest_rotation.z);
    for (int i = 0; i < s.rotation_steps; ++i) {
      const int d = s.rotation_dof[static_cast<size_t>(i)];
      alignas(16) const float half[4] = {0.5f * q0[d], 0.5f * q0[q_stride + d],
                                         0.5f * q0[2 * q_stride + d], 0.5f * q0[3 * q_stride + d]};
      F4 sn, cs;
      simd::SinCos(simd::Load(half), &sn, &cs);
      // MulAxisRotation, four frames at once.
      F4 nw, nx, ny, nz;
      switch (s.rotation_axis[static_cast<size_t>(i)]) {
        case 0:
          nw = w * cs - x * sn, nx = w * sn + x * cs, ny = y * cs + z * sn, nz = z * cs - y * sn;
          break;
        case 1:
          nw = w * cs - y * sn, nx = x * cs - z * sn, ny = w * sn + y * cs, nz = z * cs + x * sn;
          break;
        default:
          nw = w * cs - z * sn, nx = x * cs + y * sn, ny = y * cs - x * sn, nz = w * sn + z * cs;
          break;
      }
      w = nw, x = nx, y = ny, z = nz;
    }
    alignas(16) float ow[4], ox[4], oy[4], oz[4];
    simd::Store(ow, w);
    simd::Store(ox, x);
    simd::Store(oy, y);
    simd::Store(oz, z);
    for (int k = 0; k < 4; ++k) {
      const float* qk = q0 + static_cast<size_t>(k) * q_stride;
      SoaTransform& g =
          locals[static_cast<size_t>(f + k) * locals_stride + static_cast<size_t>(group)];
      g.qw[lane] = ow[k];
      g.qx[lane] = ox[k];
      g.qy[lane] = oy[k];
      g.qz[lane] = oz[k];
      glm::vec3 t = s.rest_translation;
      for (int axis = 0; axis < 3; ++axis) {
        const int d = s.translation_dof[static_cast<size_t>(axis)];
        if (d >= 0) t[axis] += qk[d];
      }
      g.tx[lane] = t.x;
      g.ty[lane] = t.y;
      g.tz[lane] = t.z;
    }
  }
  for (; f < frames; ++f) {
    ConvertJoint(joint, q + static_cast<size_t>(f) * q_stride,
                 locals + static_cast<size_t>(f) * locals_stride);
  }
}

Expected<DofPoseFk> DofPoseFk::Build(const Skeleton& skeleton) {
  Expected<RuntimeSkeleton> runtime = RuntimeSkeletonBuilder::Build(skeleton);
  if (!runtime.ok()) return runtime.status();
  DofPoseFk fk;
  fk.skeleton_ = std::move(runtime).value();
  fk.converter_ = DofPoseConverter(skeleton);
  fk.locals_.assign(fk.skeleton_.RestPose().begin(), fk.skeleton_.RestPose().end());
  fk.dof_count_ = skeleton.DofCount();
  return fk;
}

bool DofPoseFk::Run(std::span<const float> q, std::span<glm::mat4> model,
                    const JointSubset* subset) {
  const int joints = skeleton_.JointCount();
  if (joints == 0 || q.size() < static_cast<size_t>(dof_count_) ||
      model.size() < static_cast<size_t>(joints)) {
    return false;
  }
  if (subset != nullptr) {
    if (subset->JointCountOfSkeleton() != joints) return false;
    for (const int j : subset->joints()) converter_.ConvertJoint(j, q.data(), locals_.data());
  } else {
    for (int j = 0; j < joints; ++j) converter_.ConvertJoint(j, q.data(), locals_.data());
  }
  return LocalToModelJob{&skeleton_, locals_, subset, model}.Run();
}

}  // namespace kinevo::core
