// SkeletonBuilder: joints added and edited here, validated once by Build().
#include "core/skeleton/skeleton_builder.h"

#include <cassert>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

namespace kinevo::core {
namespace {

std::string Quoted(const std::string& s) {
  return "'" + s + "'";
}

std::string JointLabel(const Joint& joint, int index) {
  return "joint " + std::to_string(index) + " " + Quoted(joint.name);
}

std::string DofLabel(const Dof& dof, int index) {
  return "DOF " + std::to_string(index) + " " + Quoted(dof.name);
}

std::string Num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", static_cast<double>(v));
  return buf;
}

// Every rule a Skeleton promises its readers; the messages are the ones
// Skeleton::Validate gave before the builder existed, word for word.
Status Check(const std::vector<Joint>& joints, const std::vector<Dof>& dofs) {
  if (joints.empty()) return Skeleton().Validate();  // one wording for "no joints"
  const int joint_count = static_cast<int>(joints.size());
  const int dof_count = static_cast<int>(dofs.size());
  for (int i = 0; i < joint_count; ++i) {
    const Joint& joint = joints[i];
    if (joint.name.empty()) {
      return Status::Error("joint " + std::to_string(i) + " has an empty name");
    }
    for (int other = 0; other < i; ++other) {
      if (joints[other].name == joint.name) {
        return Status::Error(JointLabel(joint, i) + ": name already used by joint " +
                             std::to_string(other));
      }
    }
    if (i == 0 && joint.parent != -1) {
      return Status::Error(JointLabel(joint, i) +
                           ": the first joint must be the root (parent -1), got parent " +
                           std::to_string(joint.parent));
    }
    if (i > 0 && (joint.parent < 0 || joint.parent >= i)) {
      return Status::Error(JointLabel(joint, i) + ": parent " + std::to_string(joint.parent) +
                           " must be an earlier joint (0.." + std::to_string(i - 1) +
                           "); only joint 0 may be a root");
    }
    for (int axis = 0; axis < 3; ++axis) {
      if (!std::isfinite(joint.rest_translation[axis])) {
        return Status::Error(JointLabel(joint, i) + ": rest translation is not finite");
      }
    }
    const float n = glm::length(joint.rest_rotation);
    if (!std::isfinite(n) || std::abs(n - 1.0f) > 1e-3f) {
      return Status::Error(JointLabel(joint, i) +
                           ": rest rotation is not a unit quaternion (length " + Num(n) + ")");
    }
    for (int axis = 0; axis < 3; ++axis) {
      for (int pass = 0; pass < 2; ++pass) {
        const int d = pass == 0 ? joint.rotation_dof[axis] : joint.translation_dof[axis];
        if (d == -1) continue;
        if (d < 0 || d >= dof_count || dofs[d].joint != i || DofAxis(dofs[d].kind) != axis ||
            IsRotation(dofs[d].kind) != (pass == 0)) {
          return Status::Error(JointLabel(joint, i) + ": DOF slot " +
                               (pass == 0 ? std::string("r") : std::string("t")) + "xyz"[axis] +
                               " points at DOF " + std::to_string(d) +
                               ", which does not belong to this joint and axis");
        }
      }
    }
  }
  for (int d = 0; d < dof_count; ++d) {
    const Dof& dof = dofs[d];
    if (dof.joint < 0 || dof.joint >= joint_count) {
      return Status::Error(DofLabel(dof, d) + ": joint index " + std::to_string(dof.joint) +
                           " is out of range");
    }
    const Joint& joint = joints[dof.joint];
    for (int other = d + 1; other < dof_count; ++other) {
      if (dofs[other].joint == dof.joint && dofs[other].kind == dof.kind) {
        return Status::Error(JointLabel(joint, dof.joint) + " has DOF kind '" +
                             DofKindSuffix(dof.kind) + "' twice (DOFs " + std::to_string(d) +
                             " and " + std::to_string(other) +
                             "); a joint may have each DOF kind at most once");
      }
    }
    for (int other = 0; other < d; ++other) {
      if (dofs[other].name == dof.name) {
        return Status::Error(DofLabel(dof, d) + ": name already used by DOF " +
                             std::to_string(other));
      }
    }
    const auto& slot = IsRotation(dof.kind) ? joint.rotation_dof : joint.translation_dof;
    if (slot[DofAxis(dof.kind)] != d) {
      return Status::Error(DofLabel(dof, d) + ": " + JointLabel(joint, dof.joint) +
                           " does not list it (a joint may have each DOF kind at most once)");
    }
    if (!std::isfinite(dof.min) || !std::isfinite(dof.max) || !std::isfinite(dof.default_value)) {
      return Status::Error(DofLabel(dof, d) + ": limits and default must be finite numbers");
    }
    if (dof.min > dof.max) {
      return Status::Error(DofLabel(dof, d) + ": min " + Num(dof.min) + " is greater than max " +
                           Num(dof.max));
    }
    if (dof.default_value < dof.min || dof.default_value > dof.max) {
      return Status::Error(DofLabel(dof, d) + ": default " + Num(dof.default_value) +
                           " lies outside its limits [" + Num(dof.min) + ", " + Num(dof.max) + "]");
    }
  }
  return Status::Ok();
}

}  // namespace

SkeletonBuilder::SkeletonBuilder(const Skeleton& skeleton)
    : joints_(skeleton.Joints()), dofs_(skeleton.Dofs()) {}

int SkeletonBuilder::AddJoint(std::string name, int parent, const glm::vec3& rest_translation,
                              const glm::quat& rest_rotation, RotationOrder order,
                              std::initializer_list<DofSpec> dofs) {
  return AddJoint(std::move(name), parent, rest_translation, rest_rotation, order,
                  std::vector<DofSpec>(dofs));
}

int SkeletonBuilder::AddJoint(std::string name, int parent, const glm::vec3& rest_translation,
                              const glm::quat& rest_rotation, RotationOrder order,
                              const std::vector<DofSpec>& dofs) {
  const int index = JointCount();
  Joint joint;
  joint.name = std::move(name);
  joint.parent = parent;
  joint.rest_translation = rest_translation;
  joint.rest_rotation = rest_rotation;
  joint.order = order;
  for (const DofSpec& spec : dofs) {
    Dof dof;
    dof.name = joint.name + "." + DofKindSuffix(spec.kind);
    dof.joint = index;
    dof.kind = spec.kind;
    dof.min = spec.min;
    dof.max = spec.max;
    dof.default_value = spec.default_value;
    // A repeated kind overwrites the slot; Build() reports it by name.
    auto& slot = IsRotation(spec.kind) ? joint.rotation_dof : joint.translation_dof;
    slot[DofAxis(spec.kind)] = DofCount();
    dofs_.push_back(std::move(dof));
  }
  joints_.push_back(std::move(joint));
  return index;
}

const Joint& SkeletonBuilder::joint(int i) const {
  assert(i >= 0 && i < JointCount());
  return joints_[i];
}

const Dof& SkeletonBuilder::dof(int i) const {
  assert(i >= 0 && i < DofCount());
  return dofs_[i];
}

void SkeletonBuilder::SetJointName(int joint, std::string name) {
  assert(joint >= 0 && joint < JointCount());
  joints_[joint].name = std::move(name);
}

void SkeletonBuilder::SetRestTransform(int joint, const glm::vec3& rest_translation,
                                       const glm::quat& rest_rotation) {
  assert(joint >= 0 && joint < JointCount());
  joints_[joint].rest_translation = rest_translation;
  joints_[joint].rest_rotation = rest_rotation;
}

void SkeletonBuilder::SetRotationOrder(int joint, RotationOrder order) {
  assert(joint >= 0 && joint < JointCount());
  joints_[joint].order = order;
}

void SkeletonBuilder::SetDofName(int dof, std::string name) {
  assert(dof >= 0 && dof < DofCount());
  dofs_[dof].name = std::move(name);
}

void SkeletonBuilder::SetDofLimits(int dof, float min, float max) {
  assert(dof >= 0 && dof < DofCount());
  dofs_[dof].min = min;
  dofs_[dof].max = max;
}

void SkeletonBuilder::SetDofDefault(int dof, float default_value) {
  assert(dof >= 0 && dof < DofCount());
  dofs_[dof].default_value = default_value;
}

Expected<Skeleton> SkeletonBuilder::Build() const {
  if (Status s = Check(joints_, dofs_); !s.ok()) return s;
  return Skeleton(joints_, dofs_);
}

}  // namespace kinevo::core
