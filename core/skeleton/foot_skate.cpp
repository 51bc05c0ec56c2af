#include "core/skeleton/foot_skate.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

namespace kinevo::core {

Expected<FootSkate> MeasureFootSkate(const Skeleton& skeleton, const BakedClip& clip,
                                     std::string_view foot_joint, float contact_height) {
  const int joint = skeleton.FindJoint(foot_joint);
  if (joint < 0) return Status::Error("foot skate: no joint '" + std::string(foot_joint) + "'");
  if (clip.frame_count() < 2) return Status::Error("foot skate: the clip has fewer than 2 frames");
  if (clip.dof_count() < skeleton.DofCount())
    return Status::Error("foot skate: the clip has fewer DOFs than the skeleton");
  const int frames = clip.frame_count();
  std::vector<glm::vec3> foot(static_cast<size_t>(frames));
  std::vector<glm::mat4> global(static_cast<size_t>(skeleton.JointCount()));
  for (int f = 0; f < frames; ++f) {
    skeleton.Forward(
        std::span<const float>(clip.values().data() + static_cast<size_t>(f) * clip.channel_count(),
                               static_cast<size_t>(skeleton.DofCount())),
        global);
    foot[static_cast<size_t>(f)] = glm::vec3(global[static_cast<size_t>(joint)][3]);
  }
  float lowest = foot[0].y;
  for (const glm::vec3& p : foot) lowest = std::min(lowest, p.y);
  double slide = 0.0;
  int pairs = 0;
  for (int f = 1; f < frames; ++f) {
    const glm::vec3& a = foot[static_cast<size_t>(f - 1)];
    const glm::vec3& b = foot[static_cast<size_t>(f)];
    if (a.y > lowest + contact_height || b.y > lowest + contact_height) continue;
    slide += std::hypot(b.x - a.x, b.z - a.z);
    ++pairs;
  }
  FootSkate out;
  out.contact_fraction = static_cast<double>(pairs) / (frames - 1);
  out.speed = pairs > 0 ? slide / pairs * clip.frame_rate() : 0.0;
  return out;
}

}  // namespace kinevo::core
