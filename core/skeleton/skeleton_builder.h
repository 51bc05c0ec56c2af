// SkeletonBuilder: the editable side of a skeleton, as ozz-animation's
// RawSkeleton + SkeletonBuilder. Loaders, characters and editors add joints
// and change limits, defaults and the rest pose here; Build() validates once
// and returns the read-only Skeleton that FK, IK, sampling, the GA and MoGen
// use without checking again.
//
// It lives beside skeleton.h rather than inside it so that code that only
// reads skeletons (FK, panels, fitness) never sees the editing surface, and
// skeleton.cpp stays the hot FK path.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

// Describes one DOF when building a skeleton.
struct DofSpec {
  DofKind kind = DofKind::kRotateX;
  float min = -3.14159265f;
  float max = 3.14159265f;
  float default_value = 0.0f;
};

class SkeletonBuilder {
 public:
  // An empty builder; add the root joint first.
  SkeletonBuilder() = default;
  // Starts from an existing skeleton: same joints, DOFs, names and indices.
  explicit SkeletonBuilder(const Skeleton& skeleton);

  // Appends a joint and its DOFs; returns the new joint's index. `parent`
  // should be an earlier joint, or -1 for the first joint; it is taken on
  // trust here and checked by Build(). DOF names are "<joint>.<suffix>" and
  // DOF indices continue from DofCount() in list order.
  int AddJoint(std::string name, int parent, const glm::vec3& rest_translation,
               const glm::quat& rest_rotation, RotationOrder order,
               std::initializer_list<DofSpec> dofs);
  // Same, from a vector (for loaders).
  int AddJoint(std::string name, int parent, const glm::vec3& rest_translation,
               const glm::quat& rest_rotation, RotationOrder order,
               const std::vector<DofSpec>& dofs);

  // What has been added so far, for loaders that look up a joint's DOF
  // indices while building. Indices must be in range (asserts).
  int JointCount() const { return static_cast<int>(joints_.size()); }
  int DofCount() const { return static_cast<int>(dofs_.size()); }
  const Joint& joint(int i) const;
  const Dof& dof(int i) const;

  // Edits that keep the structure (parents, DOF kinds and indices). Values
  // are stored as given; Build() reports a bad one by joint / DOF name.
  // Renaming a joint leaves its DOFs' names as they were.
  void SetJointName(int joint, std::string name);
  void SetRestTransform(int joint, const glm::vec3& rest_translation,
                        const glm::quat& rest_rotation);
  void SetRotationOrder(int joint, RotationOrder order);
  void SetDofName(int dof, std::string name);
  void SetDofLimits(int dof, float min, float max);
  void SetDofDefault(int dof, float default_value);

  // Checks names are unique and non-empty, parents precede children, rest
  // transforms are finite (rotations unit quaternions), each joint has each
  // DOF kind at most once, limits are ordered and defaults lie within them.
  // The error text names the joint or DOF ("DOF 1 'arm.rz': min 1 is greater
  // than max -1"); loaders prefix their file and place. The builder is left
  // as it was, so a caller may fix a value and build again.
  Expected<Skeleton> Build() const;

 private:
  std::vector<Joint> joints_;
  std::vector<Dof> dofs_;
};

}  // namespace kinevo::core
