// Rigid transforms with scale, on GLM. Units: metres and radians.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace kinevo::core {

// Translation, rotation, scale (TRS), applied to a point as T * R * S * p.
struct Transform {
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // unit quaternion, w first
  glm::vec3 scale{1.0f};

  static Transform Identity() { return Transform{}; }
  // The 4x4 matrix T * R * S.
  glm::mat4 ToMatrix() const;
  // Applies this transform to a point.
  glm::vec3 TransformPoint(const glm::vec3& p) const;
};

// parent * child: the child expressed in the parent's space. Exact for uniform
// scale; non-uniform scale with rotation is approximated as in glTF's TRS.
Transform Compose(const Transform& parent, const Transform& child);
// The inverse of a transform with uniform (or unit) scale.
Transform Inverse(const Transform& t);

}  // namespace kinevo::core
