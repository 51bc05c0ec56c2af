#include "core/math/transform.h"

#include <glm/gtc/matrix_transform.hpp>

namespace kinevo::core {

glm::mat4 Transform::ToMatrix() const {
  const glm::mat3 r = glm::mat3_cast(rotation);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(r[0] * scale.x, 0.0f);
  m[1] = glm::vec4(r[1] * scale.y, 0.0f);
  m[2] = glm::vec4(r[2] * scale.z, 0.0f);
  m[3] = glm::vec4(translation, 1.0f);
  return m;
}

glm::vec3 Transform::TransformPoint(const glm::vec3& p) const {
  return translation + rotation * (scale * p);
}

Transform Compose(const Transform& parent, const Transform& child) {
  // (Tp Rp Sp)(Tc Rc Sc) = T(tp + Rp Sp tc) (Rp Rc) (Sp Sc), exact when Sp
  // commutes with Rc, i.e. when Sp is uniform.
  Transform out;
  out.translation = parent.TransformPoint(child.translation);
  out.rotation = parent.rotation * child.rotation;
  out.scale = parent.scale * child.scale;
  return out;
}

Transform Inverse(const Transform& t) {
  // (T R S)^-1 = S^-1 R^-1 T^-1 = T(-S^-1 R^-1 t) R^-1 S^-1 for uniform S.
  Transform out;
  out.rotation = glm::conjugate(t.rotation);
  out.scale = 1.0f / t.scale;
  out.translation = -(out.scale * (out.rotation * t.translation));
  return out;
}

}  // namespace kinevo::core
