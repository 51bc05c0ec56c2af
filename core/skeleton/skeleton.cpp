// Skeleton queries and forward kinematics (building and validation live in
// skeleton_builder.cpp).
//
// FK per joint (parents first):
//   local  = T(rest_translation + t) * R(rest_rotation * q_k(c) * q_j(b) * q_i(a))
//   global = global[parent] * local
// where (i, j, k) are the joint's Euler axes in application order and a, b, c
// its rotational DOF values (0 for a locked axis). The hot path multiplies
// single-axis quaternions in closed form (one sincosf per DOF), converts the
// quaternion to a 3x3 matrix once, and composes affine 3x4 blocks.
#include "core/skeleton/skeleton.h"

#include "core/skeleton/axis_rotation.h"

#include <cassert>
#include <cmath>

namespace kinevo::core {
namespace {

constexpr std::array<std::array<int, 3>, 6> kOrderAxes = {{
    {0, 1, 2},  // XYZ
    {0, 2, 1},  // XZY
    {1, 0, 2},  // YXZ
    {1, 2, 0},  // YZX
    {2, 0, 1},  // ZXY
    {2, 1, 0},  // ZYX
}};

inline glm::quat LocalRotation(const Joint& joint, const float* q) {
  const std::array<int, 3>& axes = kOrderAxes[static_cast<int>(joint.order)];
  glm::quat r = joint.rest_rotation;
  // q = rest * q_k * q_j * q_i: multiply on the right, outermost axis first.
  for (int step = 2; step >= 0; --step) {
    const int axis = axes[step];
    const int d = joint.rotation_dof[axis];
    if (d >= 0) r = MulAxisRotation(r, axis, q[d]);
  }
  return r;
}

inline glm::vec3 LocalTranslation(const Joint& joint, const float* q) {
  glm::vec3 t = joint.rest_translation;
  for (int axis = 0; axis < 3; ++axis) {
    const int d = joint.translation_dof[axis];
    if (d >= 0) t[axis] += q[d];
  }
  return t;
}

}  // namespace

const char* DofKindSuffix(DofKind kind) {
  switch (kind) {
    case DofKind::kRotateX:
      return "rx";
    case DofKind::kRotateY:
      return "ry";
    case DofKind::kRotateZ:
      return "rz";
    case DofKind::kTranslateX:
      return "tx";
    case DofKind::kTranslateY:
      return "ty";
    case DofKind::kTranslateZ:
      return "tz";
  }
  return "rx";
}

bool IsRotation(DofKind kind) {
  return kind == DofKind::kRotateX || kind == DofKind::kRotateY || kind == DofKind::kRotateZ;
}

int DofAxis(DofKind kind) {
  switch (kind) {
    case DofKind::kRotateX:
    case DofKind::kTranslateX:
      return 0;
    case DofKind::kRotateY:
    case DofKind::kTranslateY:
      return 1;
    case DofKind::kRotateZ:
    case DofKind::kTranslateZ:
      return 2;
  }
  return 0;
}

Status Skeleton::Validate() const {
  if (joints_.empty()) return Status::Error("skeleton has no joints; add at least a root joint");
  return Status::Ok();
}

int Skeleton::FindJoint(std::string_view name) const {
  for (int i = 0; i < JointCount(); ++i) {
    if (joints_[i].name == name) return i;
  }
  return -1;
}

int Skeleton::FindDof(std::string_view name) const {
  for (int i = 0; i < DofCount(); ++i) {
    if (dofs_[i].name == name) return i;
  }
  return -1;
}

std::vector<int> Skeleton::Children(int joint) const {
  std::vector<int> out;
  for (int i = 0; i < JointCount(); ++i) {
    if (joints_[i].parent == joint && i != joint) out.push_back(i);
  }
  return out;
}

std::vector<float> Skeleton::DefaultPose() const {
  std::vector<float> q(dofs_.size());
  for (size_t i = 0; i < dofs_.size(); ++i) q[i] = dofs_[i].default_value;
  return q;
}

Transform Skeleton::LocalTransform(int joint, std::span<const float> q) const {
  assert(joint >= 0 && joint < JointCount());
  assert(q.size() >= dofs_.size());
  const Joint& j = joints_[joint];
  Transform t;
  t.translation = LocalTranslation(j, q.data());
  t.rotation = LocalRotation(j, q.data());
  return t;
}

void Skeleton::Forward(std::span<const float> q, std::span<glm::mat4> global) const {
  assert(q.size() >= dofs_.size());
  assert(global.size() >= joints_.size());
  const float* qd = q.data();
  glm::mat4* g = global.data();
  const size_t n = joints_.size();
  for (size_t index = 0; index < n; ++index) {
    const Joint& joint = joints_[index];
    const glm::mat3 r = glm::mat3_cast(LocalRotation(joint, qd));
    const glm::vec3 t = LocalTranslation(joint, qd);
    glm::mat4& out = g[index];
    if (joint.parent < 0) {
      out[0] = glm::vec4(r[0], 0.0f);
      out[1] = glm::vec4(r[1], 0.0f);
      out[2] = glm::vec4(r[2], 0.0f);
      out[3] = glm::vec4(t, 1.0f);
    } else {
      // Affine product: the parent's columns have w = 0 (axes) and w = 1
      // (origin), so the bottom row stays (0, 0, 0, 1) without extra work.
      const glm::mat4& p = g[joint.parent];
      out[0] = p[0] * r[0][0] + p[1] * r[0][1] + p[2] * r[0][2];
      out[1] = p[0] * r[1][0] + p[1] * r[1][1] + p[2] * r[1][2];
      out[2] = p[0] * r[2][0] + p[1] * r[2][1] + p[2] * r[2][2];
      out[3] = p[0] * t.x + p[1] * t.y + p[2] * t.z + p[3];
    }
  }
}

std::vector<glm::mat4> Skeleton::Forward(std::span<const float> q) const {
  std::vector<glm::mat4> global(joints_.size());
  Forward(q, global);
  return global;
}

}  // namespace kinevo::core
