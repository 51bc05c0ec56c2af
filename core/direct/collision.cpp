#include "core/direct/collision.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kinevo::core::direct {

BodyShape BodyShape::For(const Skeleton& skeleton, float limb_radius, float trunk_radius,
                         int head) {
  BodyShape shape;
  const std::vector<glm::mat4> rest = skeleton.Forward(skeleton.DefaultPose());
  if (head < 0) {
    float top = -1e30f;
    for (int j = 0; j < skeleton.JointCount(); ++j)
      if (rest[j][3].y > top) top = rest[j][3].y, head = j;
  }
  std::vector<char> trunk(skeleton.JointCount(), 0);
  for (int j = head; j >= 0; j = skeleton.joint(j).parent) trunk[j] = 1;
  for (int j = 0; j < skeleton.JointCount(); ++j) {
    const int p = skeleton.joint(j).parent;
    if (p < 0) continue;
    if (glm::distance(glm::vec3(rest[j][3]), glm::vec3(rest[p][3])) < 0.02f) continue;
    shape.child.push_back(j);
    shape.parent_of.push_back(p);
    shape.radius.push_back(trunk[j] ? trunk_radius : limb_radius);
  }
  return shape;
}

float SegmentDistance(glm::vec3 p0, glm::vec3 p1, glm::vec3 q0, glm::vec3 q1) {
  // Closest points of two segments (Ericson, Real-Time Collision Detection
  // §5.1.9), clamping both parameters to [0, 1].
  const glm::vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const float a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  float s = 0.0f, t = 0.0f;
  constexpr float kEps = 1e-12f;
  if (a <= kEps && e <= kEps) return glm::length(r);
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0f, 1.0f);
  } else {
    const float c = glm::dot(d1, r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0f, 1.0f);
    } else {
      const float b = glm::dot(d1, d2);
      const float denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0f, 1.0f) : 0.0f;
      t = (b * s + f) / e;
      if (t < 0.0f) {
        t = 0.0f;
        s = std::clamp(-c / a, 0.0f, 1.0f);
      } else if (t > 1.0f) {
        t = 1.0f;
        s = std::clamp((b - c) / a, 0.0f, 1.0f);
      }
    }
  }
  return glm::distance(p0 + d1 * s, q0 + d2 * t);
}

ContactTest TestContact(const BodyShape& shape_a, const BodyPose& a, const BodyShape& shape_b,
                        const BodyPose& b, float d_max) {
  ContactTest out;
  const glm::vec3 ra = a.joints[shape_a.root], rb = b.joints[shape_b.root];
  out.roots_close = glm::distance(glm::vec2(ra.x, ra.z), glm::vec2(rb.x, rb.z)) < d_max;
  if (!out.roots_close) {
    out.gap = std::numeric_limits<float>::infinity();
    return out;
  }
  float gap = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < shape_a.child.size(); ++i) {
    const glm::vec3 p0 = a.joints[shape_a.child[i]];
    const glm::vec3 p1 = a.joints[shape_a.parent_of[i]];
    for (size_t k = 0; k < shape_b.child.size(); ++k) {
      const glm::vec3 q0 = b.joints[shape_b.child[k]];
      const glm::vec3 q1 = b.joints[shape_b.parent_of[k]];
      const float g = SegmentDistance(p0, p1, q0, q1) - shape_a.radius[i] - shape_b.radius[k];
      gap = std::min(gap, g);
    }
  }
  out.gap = gap;
  out.touching = gap < 0.0f;
  return out;
}

}  // namespace kinevo::core::direct
