// RuntimeSkeleton: the joint hierarchy as the runtime jobs read it (parents
// only, no DOFs or names' lookups), made once by RuntimeSkeletonBuilder from
// an editable core::Skeleton and read-only afterwards, as ozz-animation's
// SkeletonBuilder -> Skeleton. JointSubset: the joints a caller reads, closed
// over their ancestors, so LocalToModelJob can run FK on those alone.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/runtime/soa_transform.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

class RuntimeSkeleton {
 public:
  // The empty skeleton (no joints), for containers that need a default.
  RuntimeSkeleton() = default;

  int JointCount() const { return static_cast<int>(parents_.size()); }
  // SoaGroupCount(JointCount()): the SoaTransform groups of one pose.
  int GroupCount() const { return SoaGroupCount(JointCount()); }
  // Parent of every joint (-1 for a root); parents[i] < i always.
  std::span<const int16_t> Parents() const { return parents_; }
  const std::string& JointName(int joint) const { return names_[static_cast<size_t>(joint)]; }
  // The skeleton's default pose as local transforms, GroupCount() groups;
  // the unused lanes of the last group hold the identity.
  std::span<const SoaTransform> RestPose() const { return rest_pose_; }

 private:
  friend class RuntimeSkeletonBuilder;
  std::vector<int16_t> parents_;
  std::vector<std::string> names_;
  std::vector<SoaTransform> rest_pose_;
};

class RuntimeSkeletonBuilder {
 public:
  // The most joints a runtime skeleton holds: parents are 16-bit, and a
  // bound keeps a hostile file from sizing the jobs' buffers.
  static constexpr int kMaxJoints = 4096;

  // Converts a built skeleton (SkeletonBuilder already checked names,
  // parents and rest transforms). Fails when the skeleton is empty or has
  // more than kMaxJoints joints. Messages start "runtime skeleton: ".
  static Expected<RuntimeSkeleton> Build(const Skeleton& skeleton);
};

// A set of joints closed over parents: if a joint is in it, so is its parent.
// Made by JointSubset::Of; `joints()` is sorted ascending (parents first).
class JointSubset {
 public:
  JointSubset() = default;
  // The given joints and all their ancestors. Fails naming the index when a
  // joint is not in [0, skeleton.JointCount()).
  static Expected<JointSubset> Of(const RuntimeSkeleton& skeleton, std::span<const int> joints);
  // Every joint of the skeleton.
  static JointSubset All(const RuntimeSkeleton& skeleton);

  std::span<const int> joints() const { return joints_; }
  bool Contains(int joint) const {
    return joint >= 0 && static_cast<size_t>(joint) < member_.size() &&
           member_[static_cast<size_t>(joint)] != 0;
  }
  // Per SoA group, a 4-bit mask of the lanes in the subset (lane i = bit i).
  std::span<const uint8_t> GroupLanes() const { return group_lanes_; }
  int JointCountOfSkeleton() const { return static_cast<int>(member_.size()); }

 private:
  void Finish();
  std::vector<int> joints_;
  std::vector<uint8_t> member_;
  std::vector<uint8_t> group_lanes_;
};

}  // namespace kinevo::core
