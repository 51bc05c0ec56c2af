// Skeleton: joints, their degrees of freedom (DOFs), and forward kinematics.
//
// A joint has a parent (or none for the root), a rest transform relative to
// its parent, and 0-3 rotational DOFs applied in the joint's Euler order on
// top of the rest rotation. The root may also carry 3 translational DOFs that
// add to its rest translation. Every DOF has a global index (its position in
// Dofs()), so a pose is a flat array q of DofCount() floats: radians for
// rotations, metres for translations.
//
// Joints are stored parents-first (a joint's parent index is always smaller
// than its own), so one forward pass computes every global transform.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/math/euler.h"
#include "core/math/transform.h"

namespace kinevo::core {

enum class DofKind { kRotateX, kRotateY, kRotateZ, kTranslateX, kTranslateY, kTranslateZ };

// "rx" "ry" "rz" "tx" "ty" "tz".
const char* DofKindSuffix(DofKind kind);
bool IsRotation(DofKind kind);
// 0, 1, 2 for the X, Y, Z variants of either kind.
int DofAxis(DofKind kind);

struct Dof {
  std::string name;  // "<joint>.<suffix>", e.g. "l_knee.rx"; unique in the skeleton
  int joint = -1;    // index of the joint this DOF moves
  DofKind kind = DofKind::kRotateX;
  float min = -3.14159265f;    // lower limit (radians or metres); min <= max
  float max = 3.14159265f;     // upper limit
  float default_value = 0.0f;  // value in the rest pose; within [min, max]

  float Clamp(float v) const { return v < min ? min : (v > max ? max : v); }
};

struct Joint {
  std::string name;  // unique in the skeleton
  int parent = -1;   // index of the parent joint, -1 for the root; always < own index
  glm::vec3 rest_translation{0.0f};                 // offset from the parent, metres
  glm::quat rest_rotation{1.0f, 0.0f, 0.0f, 0.0f};  // orientation at rest, relative to the parent
  RotationOrder order = RotationOrder::kXYZ;        // order the rotational DOFs apply in
  // Global DOF index of the rotation about X, Y, Z (-1 when that axis is locked).
  std::array<int, 3> rotation_dof{-1, -1, -1};
  // Global DOF index of the translation along X, Y, Z (-1 when locked); root only in practice.
  std::array<int, 3> translation_dof{-1, -1, -1};
};

// Describes one DOF when building a skeleton.
struct DofSpec {
  DofKind kind = DofKind::kRotateX;
  float min = -3.14159265f;
  float max = 3.14159265f;
  float default_value = 0.0f;
};

class Skeleton {
 public:
  Skeleton() = default;

  // Appends a joint and its DOFs; returns the new joint's index. `parent` must
  // be an existing joint or -1 (only for the first joint). DOF names are made
  // from the joint name and the kind. Call Validate() once building is done.
  int AddJoint(std::string name, int parent, const glm::vec3& rest_translation,
               const glm::quat& rest_rotation, RotationOrder order,
               std::initializer_list<DofSpec> dofs);
  // Same, from a vector (for loaders).
  int AddJoint(std::string name, int parent, const glm::vec3& rest_translation,
               const glm::quat& rest_rotation, RotationOrder order,
               const std::vector<DofSpec>& dofs);

  // Checks names are unique and non-empty, parents precede children, limits
  // are ordered and defaults lie within them. Error text names the joint/DOF.
  Status Validate() const;

  int JointCount() const { return static_cast<int>(joints_.size()); }
  int DofCount() const { return static_cast<int>(dofs_.size()); }
  const std::vector<Joint>& Joints() const { return joints_; }
  const std::vector<Dof>& Dofs() const { return dofs_; }
  const Joint& joint(int i) const { return joints_[i]; }
  const Dof& dof(int i) const { return dofs_[i]; }
  // Mutable access for editors (limits, defaults, rest pose). Changing the
  // structure (parents, DOF kinds) is not allowed through these.
  Joint& mutable_joint(int i) { return joints_[i]; }
  Dof& mutable_dof(int i) { return dofs_[i]; }

  // Index by name, -1 if absent. O(n).
  int FindJoint(std::string_view name) const;
  int FindDof(std::string_view name) const;
  // Indices of the joint's children, in index order.
  std::vector<int> Children(int joint) const;

  // The rest pose: every DOF at its default value.
  std::vector<float> DefaultPose() const;

  // The local transform of `joint` for pose q (size DofCount()).
  Transform LocalTransform(int joint, std::span<const float> q) const;
  // Forward kinematics: the model-space matrix of every joint for pose q.
  // `q` has DofCount() values; `global` must have JointCount() entries.
  void Forward(std::span<const float> q, std::span<glm::mat4> global) const;
  // Convenience: allocates the result.
  std::vector<glm::mat4> Forward(std::span<const float> q) const;

 private:
  std::vector<Joint> joints_;
  std::vector<Dof> dofs_;
};

}  // namespace kinevo::core
