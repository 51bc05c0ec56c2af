#include "core/runtime/runtime_skeleton.h"

namespace kinevo::core {

Expected<RuntimeSkeleton> RuntimeSkeletonBuilder::Build(const Skeleton& skeleton) {
  const int n = skeleton.JointCount();
  if (n == 0) return Status::Error("runtime skeleton: the skeleton has no joints");
  if (n > kMaxJoints) {
    return Status::Error("runtime skeleton: " + std::to_string(n) + " joints; at most " +
                         std::to_string(kMaxJoints) + " are supported");
  }
  RuntimeSkeleton out;
  out.parents_.resize(static_cast<size_t>(n));
  out.names_.resize(static_cast<size_t>(n));
  out.rest_pose_.assign(static_cast<size_t>(SoaGroupCount(n)), SoaTransform{});
  for (SoaTransform& g : out.rest_pose_) {
    for (int lane = 0; lane < 4; ++lane) SetLane(g, lane, glm::quat(1, 0, 0, 0), glm::vec3(0));
  }
  const std::vector<float> rest = skeleton.DefaultPose();
  for (int j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joint(j);
    // Skeleton guarantees parent < index, which the jobs' single pass needs.
    out.parents_[static_cast<size_t>(j)] = static_cast<int16_t>(joint.parent);
    out.names_[static_cast<size_t>(j)] = joint.name;
    const Transform local = skeleton.LocalTransform(j, rest);
    SetLane(out.rest_pose_[static_cast<size_t>(j / 4)], j % 4, local.rotation, local.translation);
  }
  return out;
}

Expected<JointSubset> JointSubset::Of(const RuntimeSkeleton& skeleton,
                                      std::span<const int> joints) {
  JointSubset s;
  const int n = skeleton.JointCount();
  s.member_.assign(static_cast<size_t>(n), 0);
  for (const int j : joints) {
    if (j < 0 || j >= n) {
      return Status::Error("joint subset: joint index " + std::to_string(j) +
                           " is not a joint of the skeleton (it has " + std::to_string(n) +
                           " joints)");
    }
    // Walk up until an ancestor already in the set: each joint is visited once.
    for (int k = j; k >= 0 && s.member_[static_cast<size_t>(k)] == 0;
         k = skeleton.Parents()[static_cast<size_t>(k)]) {
      s.member_[static_cast<size_t>(k)] = 1;
    }
  }
  s.Finish();
  return s;
}

JointSubset JointSubset::All(const RuntimeSkeleton& skeleton) {
  JointSubset s;
  s.member_.assign(static_cast<size_t>(skeleton.JointCount()), 1);
  s.Finish();
  return s;
}

void JointSubset::Finish() {
  joints_.clear();
  group_lanes_.assign(static_cast<size_t>(SoaGroupCount(static_cast<int>(member_.size()))), 0);
  for (size_t j = 0; j < member_.size(); ++j) {
    if (member_[j] == 0) continue;
    joints_.push_back(static_cast<int>(j));
    group_lanes_[j / 4] = static_cast<uint8_t>(group_lanes_[j / 4] | (1u << (j % 4)));
  }
}

}  // namespace kinevo::core
