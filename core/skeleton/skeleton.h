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
//
// A Skeleton is made by SkeletonBuilder (core/skeleton/skeleton_builder.h),
// which validates once; afterwards it is read-only.
#pragma once

#include <array>
#include <span>
#include <string>
#include <utility>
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

class SkeletonBuilder;

// The runtime skeleton: read-only once made. Only SkeletonBuilder::Build()
// makes a non-empty one, after validating it, so code that holds a Skeleton
// (FK, IK, sampling, the GA and MoGen inner loops) may assume every name is
// unique, parents precede children, and every DOF's default lies within its
// limits. To change limits, defaults or the rest pose, start a builder from
// the skeleton (SkeletonBuilder(skeleton)) and build a new one.
class Skeleton {
 public:
  // The empty skeleton ("no joints"), for containers that need a default;
  // it is the only invalid value a Skeleton can hold, and Validate() says so.
  Skeleton() = default;

  // Ok for every built skeleton; fails only for the default-constructed empty
  // one ("skeleton has no joints; add at least a root joint"). O(1).
  Status Validate() const;
  bool empty() const { return joints_.empty(); }

  int JointCount() const { return static_cast<int>(joints_.size()); }
  int DofCount() const { return static_cast<int>(dofs_.size()); }
  const std::vector<Joint>& Joints() const { return joints_; }
  const std::vector<Dof>& Dofs() const { return dofs_; }
  const Joint& joint(int i) const { return joints_[i]; }
  const Dof& dof(int i) const { return dofs_[i]; }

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
  friend class SkeletonBuilder;
  Skeleton(std::vector<Joint> joints, std::vector<Dof> dofs)
      : joints_(std::move(joints)), dofs_(std::move(dofs)) {}

  std::vector<Joint> joints_;
  std::vector<Dof> dofs_;
};

}  // namespace kinevo::core
