// Euler <-> quaternion conversion in all six orders (Blender's convention:
// order XYZ applies X first, q = qz * qy * qx), and angle unwrapping.
#include "core/math/euler.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/euler_angles.hpp>

namespace kinevo::core {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kHalfPi = 0.5f * kPi;

glm::mat3 Mat(const glm::quat& q) {
  return glm::mat3_cast(q);
}

float MaxDiff(const glm::mat3& a, const glm::mat3& b) {
  float m = 0.0f;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m = std::max(m, std::abs(a[c][r] - b[c][r]));
  return m;
}

// Rotation matrix of an order built from GLM's own per-axis matrices:
// R = R(axis 2) * R(axis 1) * R(axis 0).
glm::mat3 ReferenceMatrix(RotationOrder order, const glm::vec3& angles) {
  const std::array<int, 3> axes = RotationOrderAxes(order);
  glm::mat4 m(1.0f);
  for (int step = 2; step >= 0; --step) {
    glm::vec3 axis(0.0f);
    axis[axes[step]] = 1.0f;
    m = m * glm::rotate(glm::mat4(1.0f), angles[axes[step]], axis);
  }
  return glm::mat3(m);
}

void ExpectVecNear(const glm::vec3& a, const glm::vec3& b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(RotationOrder, NamesRoundTripAndParseIgnoresCase) {
  for (RotationOrder order : kAllRotationOrders) {
    const std::string_view name = RotationOrderName(order);
    ASSERT_EQ(name.size(), 3u);
    EXPECT_EQ(ParseRotationOrder(name), order);
    std::string lower(name);
    for (char& c : lower) c = static_cast<char>(std::tolower(c));
    EXPECT_EQ(ParseRotationOrder(lower), order);
  }
  EXPECT_EQ(ParseRotationOrder("XXY"), std::nullopt);
  EXPECT_EQ(ParseRotationOrder("XY"), std::nullopt);
  EXPECT_EQ(ParseRotationOrder("XYZW"), std::nullopt);
  EXPECT_EQ(ParseRotationOrder(""), std::nullopt);
}

TEST(RotationOrder, AxesFollowTheName) {
  EXPECT_EQ(RotationOrderAxes(RotationOrder::kXYZ), (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(RotationOrderAxes(RotationOrder::kXZY), (std::array<int, 3>{0, 2, 1}));
  EXPECT_EQ(RotationOrderAxes(RotationOrder::kYXZ), (std::array<int, 3>{1, 0, 2}));
  EXPECT_EQ(RotationOrderAxes(RotationOrder::kYZX), (std::array<int, 3>{1, 2, 0}));
  EXPECT_EQ(RotationOrderAxes(RotationOrder::kZXY), (std::array<int, 3>{2, 0, 1}));
  EXPECT_EQ(RotationOrderAxes(RotationOrder::kZYX), (std::array<int, 3>{2, 1, 0}));
}

TEST(EulerToQuat, SingleAxisIsTheHalfAngleQuaternion) {
  const float a = 0.7f;
  for (RotationOrder order : kAllRotationOrders) {
    for (int axis = 0; axis < 3; ++axis) {
      glm::vec3 angles(0.0f);
      angles[axis] = a;
      const glm::quat q = EulerToQuat(order, angles);
      EXPECT_NEAR(q.w, std::cos(a / 2), 1e-6f);
      EXPECT_NEAR(q.x, axis == 0 ? std::sin(a / 2) : 0.0f, 1e-6f);
      EXPECT_NEAR(q.y, axis == 1 ? std::sin(a / 2) : 0.0f, 1e-6f);
      EXPECT_NEAR(q.z, axis == 2 ? std::sin(a / 2) : 0.0f, 1e-6f);
    }
  }
}

TEST(EulerToQuat, XyzAppliesXFirst) {
  // X by 90 deg takes +Y to +Z; then Y by 90 deg takes +Z to +X.
  const glm::quat xyz = EulerToQuat(RotationOrder::kXYZ, {kHalfPi, kHalfPi, 0.0f});
  ExpectVecNear(xyz * glm::vec3(0, 1, 0), {1, 0, 0}, 1e-6f);
  // Applying Y first instead: +Y is unchanged by Y, then X takes it to +Z.
  const glm::quat yxz = EulerToQuat(RotationOrder::kYXZ, {kHalfPi, kHalfPi, 0.0f});
  ExpectVecNear(yxz * glm::vec3(0, 1, 0), {0, 0, 1}, 1e-6f);
  // ZYX: Z by 90 takes +X to +Y, Y leaves it, X by 90 takes +Y to +Z.
  const glm::quat zyx = EulerToQuat(RotationOrder::kZYX, {kHalfPi, kHalfPi, kHalfPi});
  ExpectVecNear(zyx * glm::vec3(1, 0, 0), {0, 0, 1}, 1e-6f);
  // XYZ with the same angles: X leaves +X, Y takes it to -Z, Z leaves -Z.
  const glm::quat xyz3 = EulerToQuat(RotationOrder::kXYZ, {kHalfPi, kHalfPi, kHalfPi});
  ExpectVecNear(xyz3 * glm::vec3(1, 0, 0), {0, 0, -1}, 1e-6f);
}

TEST(EulerToQuat, MatchesGlmEulerMatrices) {
  // glm::eulerAngleZYX(z, y, x) = Rz * Ry * Rx, i.e. Blender's XYZ.
  const glm::vec3 e(0.3f, -1.1f, 2.4f);
  EXPECT_LT(MaxDiff(Mat(EulerToQuat(RotationOrder::kXYZ, e)),
                    glm::mat3(glm::eulerAngleZYX(e.z, e.y, e.x))),
            1e-6f);
  EXPECT_LT(MaxDiff(Mat(EulerToQuat(RotationOrder::kZYX, e)),
                    glm::mat3(glm::eulerAngleXYZ(e.x, e.y, e.z))),
            1e-6f);
  EXPECT_LT(MaxDiff(Mat(EulerToQuat(RotationOrder::kYXZ, e)),
                    glm::mat3(glm::eulerAngleZXY(e.z, e.x, e.y))),
            1e-6f);
}

TEST(QuatToEuler, SingleAxisClosedForms) {
  for (RotationOrder order : kAllRotationOrders) {
    for (int axis = 0; axis < 3; ++axis) {
      for (float a : {-2.9f, -1.0f, 0.0f, 0.4f, 1.2f, 3.0f}) {
        glm::vec3 unit(0.0f);
        unit[axis] = 1.0f;
        const bool middle = RotationOrderAxes(order)[1] == axis;
        if (middle && std::abs(a) > kHalfPi) continue;  // another triple is canonical
        glm::vec3 expected(0.0f);
        expected[axis] = a;
        ExpectVecNear(QuatToEuler(order, glm::angleAxis(a, unit)), expected, 2e-6f);
      }
    }
  }
}

TEST(QuatToEuler, RoundTripsRandomAnglesInEveryOrder) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> angle(-kPi, kPi);
  for (RotationOrder order : kAllRotationOrders) {
    const std::array<int, 3> axes = RotationOrderAxes(order);
    float worst_matrix = 0.0f, worst_quat = 0.0f, worst_angle = 0.0f;
    for (int n = 0; n < 2000; ++n) {
      const glm::vec3 e(angle(rng), angle(rng), angle(rng));
      const glm::quat q = EulerToQuat(order, e);
      EXPECT_LT(MaxDiff(Mat(q), ReferenceMatrix(order, e)), 1e-5f);
      const glm::vec3 back = QuatToEuler(order, q);
      // Ranges: middle in [-pi/2, pi/2], the others in (-pi, pi].
      EXPECT_LE(std::abs(back[axes[1]]), kHalfPi + 1e-6f);
      EXPECT_LE(std::abs(back[axes[0]]), kPi + 1e-6f);
      EXPECT_LE(std::abs(back[axes[2]]), kPi + 1e-6f);
      const glm::quat q2 = EulerToQuat(order, back);
      worst_quat = std::max(worst_quat, 1.0f - std::abs(glm::dot(q, q2)));
      worst_matrix = std::max(worst_matrix, MaxDiff(Mat(q), Mat(q2)));
      // When the middle angle is already canonical the triple is unique.
      if (std::abs(e[axes[1]]) < kHalfPi - 0.1f) {
        for (int c = 0; c < 3; ++c) {
          worst_angle = std::max(worst_angle, std::abs(UnwrapAngle(back[c], e[c]) - e[c]));
        }
      }
    }
    EXPECT_LT(worst_matrix, 2e-6f) << RotationOrderName(order);
    EXPECT_LT(worst_quat, 1e-6f) << RotationOrderName(order);
    EXPECT_LT(worst_angle, 2e-5f) << RotationOrderName(order);
  }
}

TEST(QuatToEuler, NearAndAtGimbalLockStaysExact) {
  for (RotationOrder order : kAllRotationOrders) {
    const std::array<int, 3> axes = RotationOrderAxes(order);
    for (float offset : {0.0f, 1e-7f, 1e-6f, 1e-5f, 1e-4f, 1e-3f}) {
      for (float sign : {-1.0f, 1.0f}) {
        glm::vec3 e(0.0f);
        e[axes[0]] = 0.8f;
        e[axes[1]] = sign * (kHalfPi - offset);
        e[axes[2]] = -0.5f;
        const glm::quat q = EulerToQuat(order, e);
        const glm::vec3 back = QuatToEuler(order, q);
        EXPECT_LT(MaxDiff(Mat(q), Mat(EulerToQuat(order, back))), 3e-6f)
            << RotationOrderName(order) << " offset " << offset;
        EXPECT_NEAR(back[axes[1]], e[axes[1]], 2e-3f);
      }
    }
    // Exactly locked: the last axis is pinned to 0 (as Blender does) and the
    // first carries the combined rotation.
    glm::vec3 e(0.0f);
    e[axes[1]] = kHalfPi;
    e[axes[0]] = 0.3f;
    const glm::vec3 back = QuatToEuler(order, EulerToQuat(order, e));
    EXPECT_NEAR(back[axes[2]], 0.0f, 1e-6f) << RotationOrderName(order);
    EXPECT_NEAR(back[axes[0]], 0.3f, 1e-5f) << RotationOrderName(order);
  }
}

TEST(QuatToEulerNear, PicksTheTwinAndWrapClosestToPrevious) {
  const RotationOrder order = RotationOrder::kXYZ;
  const glm::vec3 e(0.4f, 2.0f, -0.3f);  // middle beyond pi/2: not canonical
  const glm::quat q = EulerToQuat(order, e);
  const glm::vec3 canonical = QuatToEuler(order, q);
  // The canonical twin is (a + pi, pi - b, c + pi) wrapped.
  EXPECT_NEAR(canonical.y, kPi - 2.0f, 1e-5f);
  ExpectVecNear(QuatToEulerNear(order, q, e), e, 2e-5f);
  ExpectVecNear(QuatToEulerNear(order, q, canonical), canonical, 2e-5f);
  // A previous value wound up by 2 pi on X and -4 pi on Z keeps the winding.
  const glm::vec3 wound = e + glm::vec3(2 * kPi, 0.0f, -4 * kPi);
  ExpectVecNear(QuatToEulerNear(order, q, wound), wound, 5e-5f);
}

TEST(QuatToEulerNear, LongRotatingSequenceIsContinuous) {
  // Each angle keeps turning (X and Z pass +-pi many times, Y passes +-pi/2
  // exactly at frames 100, 300, ...). The decoded curve must follow the
  // generating angles, never jumping by 2 pi or to the twin triple.
  for (RotationOrder order : kAllRotationOrders) {
    const std::array<int, 3> axes = RotationOrderAxes(order);
    const glm::vec3 step_by_step_axis(0.013f, kPi / 200.0f, -0.021f);
    glm::vec3 step(0.0f);
    step[axes[0]] = step_by_step_axis.x;
    step[axes[1]] = step_by_step_axis.y;
    step[axes[2]] = step_by_step_axis.z;
    const float step_norm = glm::length(step);
    glm::vec3 start(0.0f);
    start[axes[0]] = 2.9f;
    start[axes[2]] = -3.0f;
    glm::vec3 previous = start;
    float worst_jump = 0.0f, worst_follow = 0.0f, worst_rotation = 0.0f;
    for (int f = 1; f <= 1200; ++f) {
      const glm::vec3 truth = start + static_cast<float>(f) * step;
      const glm::quat q = EulerToQuat(order, truth);
      const glm::vec3 got = QuatToEulerNear(order, q, previous);
      worst_jump = std::max(worst_jump, glm::length(got - previous));
      worst_rotation = std::max(worst_rotation, MaxDiff(Mat(q), Mat(EulerToQuat(order, got))));
      if (std::abs(std::cos(truth[axes[1]])) > 0.05f) {
        worst_follow = std::max(worst_follow, glm::length(got - truth));
      }
      previous = got;
    }
    EXPECT_LT(worst_jump, 3.0f * step_norm) << RotationOrderName(order);
    EXPECT_LT(worst_follow, 1e-3f) << RotationOrderName(order);
    EXPECT_LT(worst_rotation, 1e-5f) << RotationOrderName(order);
  }
}

TEST(UnwrapAngle, ReturnsTheRepresentativeNearestTheReference) {
  EXPECT_NEAR(UnwrapAngle(0.1f, 2 * kPi), 0.1f + 2 * kPi, 1e-5f);
  EXPECT_NEAR(UnwrapAngle(3.0f, -3.0f), 3.0f - 2 * kPi, 1e-5f);
  EXPECT_NEAR(UnwrapAngle(-3.0f, 3.0f), -3.0f + 2 * kPi, 1e-5f);
  EXPECT_FLOAT_EQ(UnwrapAngle(0.5f, 0.5f), 0.5f);
  EXPECT_FLOAT_EQ(UnwrapAngle(0.5f, 0.0f), 0.5f);
  // (100 - 1) / (2 pi) = 15.76 -> 16 turns.
  EXPECT_NEAR(UnwrapAngle(1.0f, 100.0f), 1.0f + 32 * kPi, 1e-4f);
  EXPECT_NEAR(UnwrapAngle(1.0f + 20 * kPi, 1.0f), 1.0f, 1e-4f);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> any(-50.0f, 50.0f);
  for (int n = 0; n < 1000; ++n) {
    const float a = any(rng), ref = any(rng);
    const float u = UnwrapAngle(a, ref);
    EXPECT_LE(std::abs(u - ref), kPi + 1e-4f);
    EXPECT_NEAR(std::remainder(u - a, 2 * kPi), 0.0f, 1e-4f);
  }
}

}  // namespace
}  // namespace kinevo::core
