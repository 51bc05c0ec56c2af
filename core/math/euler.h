// Euler angles <-> quaternions for all six rotation orders, and angle
// unwrapping so that curves built from rotations stay continuous.
//
// Convention (Blender's): order XYZ means the rotation about X is applied
// first, then Y, then Z, about the fixed parent axes, i.e. q = qz * qy * qx.
// Angles are radians.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace kinevo::core {

enum class RotationOrder { kXYZ, kXZY, kYXZ, kYZX, kZXY, kZYX };

inline constexpr std::array<RotationOrder, 6> kAllRotationOrders = {
    RotationOrder::kXYZ, RotationOrder::kXZY, RotationOrder::kYXZ,
    RotationOrder::kYZX, RotationOrder::kZXY, RotationOrder::kZYX};

// "XYZ" ... "ZYX".
std::string_view RotationOrderName(RotationOrder order);
// Parses "XYZ" ... "ZYX" (case-insensitive); nullopt for anything else.
std::optional<RotationOrder> ParseRotationOrder(std::string_view name);
// The axis (0 = X, 1 = Y, 2 = Z) applied at step 0, 1, 2 of the order.
std::array<int, 3> RotationOrderAxes(RotationOrder order);

// angles = (about X, about Y, about Z) in radians, whatever the order.
glm::quat EulerToQuat(RotationOrder order, const glm::vec3& angles);
// One Euler triple that reproduces q in the given order; the middle angle is in
// [-pi/2, pi/2], the others in (-pi, pi].
glm::vec3 QuatToEuler(RotationOrder order, const glm::quat& q);
// Like QuatToEuler, but among the equivalent triples (the 2-fold Euler
// ambiguity and 2*pi wraps) returns the one closest to `previous`, so
// successive frames of a rotation curve never jump by 2*pi.
glm::vec3 QuatToEulerNear(RotationOrder order, const glm::quat& q, const glm::vec3& previous);

// The angle equal to `angle` modulo 2*pi that is closest to `reference`.
float UnwrapAngle(float angle, float reference);

}  // namespace kinevo::core
