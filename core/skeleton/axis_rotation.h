// The single-axis quaternion product FK and the runtime's pose conversion
// share, so both compose a joint's Euler DOFs with the same operations (and
// the runtime's results equal the editable path's to the bit).
#pragma once

#include <cmath>

#include <glm/gtc/quaternion.hpp>

namespace kinevo::core {

// r * (cos(angle/2), sin(angle/2) * e_axis), axis 0 / 1 / 2 = X / Y / Z, in
// closed form (one sincosf).
inline glm::quat MulAxisRotation(const glm::quat& r, int axis, float angle) {
  float s, c;
  ::sincosf(0.5f * angle, &s, &c);
  switch (axis) {
    case 0:
      return glm::quat(r.w * c - r.x * s, r.w * s + r.x * c, r.y * c + r.z * s, r.z * c - r.y * s);
    case 1:
      return glm::quat(r.w * c - r.y * s, r.x * c - r.z * s, r.w * s + r.y * c, r.z * c + r.x * s);
    default:
      return glm::quat(r.w * c - r.z * s, r.x * c + r.y * s, r.y * c - r.x * s, r.w * s + r.z * c);
  }
}

}  // namespace kinevo::core
