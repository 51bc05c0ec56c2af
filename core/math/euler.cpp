// Euler <-> quaternion conversion.
//
// Notation: an order applies rotations about axes i, j, k (in that sequence,
// about the fixed parent axes), so the rotation matrix is
//   R = R_k(c) * R_j(b) * R_i(a),
// with a, b, c the angles about axes i, j, k. s = +1 when (i, j, k) is an even
// permutation of (X, Y, Z) (XYZ, YZX, ZXY) and -1 otherwise. Reading R's
// entries (row, column):
//   R[k][i] = -s sin b,   column i = (cos b cos c, s cos b sin c) on (i, j),
//   row j of R_k(c)^T R = row j of R_i(a) = (cos a, -s sin a) on (j, k).
// c comes from column i (untouched by R_i(a)); a is then read from R with
// R_k(c) factored out, so that an inaccurate c near gimbal lock (cos b ~ 0) is
// compensated by a and the triple still reproduces R to working precision.
#include "core/math/euler.h"

#include <cctype>
#include <cmath>

namespace kinevo::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
// Below this cos(b) the first and last axes coincide; c is then pinned
// (to 0, or to the previous value for QuatToEulerNear) and a carries the
// whole rotation about the shared axis.
constexpr double kGimbalCos = 1e-6;

struct OrderAxes {
  int i, j, k;
  double s;
};

OrderAxes AxesOf(RotationOrder order) {
  const std::array<int, 3> a = RotationOrderAxes(order);
  const bool even = (a[1] - a[0] + 3) % 3 == 1;
  return {a[0], a[1], a[2], even ? 1.0 : -1.0};
}

using Mat3d = std::array<std::array<double, 3>, 3>;  // [row][column]

Mat3d ToMatrix(const glm::quat& qf) {
  double w = qf.w, x = qf.x, y = qf.y, z = qf.z;
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  if (n > 0.0) {
    w /= n;
    x /= n;
    y /= n;
    z /= n;
  } else {
    w = 1.0;
  }
  Mat3d r;
  r[0] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)};
  r[1] = {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)};
  r[2] = {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)};
  return r;
}

double WrapPi(double v) {
  // Into (-pi, pi].
  v = std::remainder(v, kTwoPi);
  if (v <= -kPi) v += kTwoPi;
  return v;
}

// Returns (a, b, c) in step order. `pinned_c` is used for c in gimbal lock.
std::array<double, 3> Decompose(const Mat3d& r, const OrderAxes& o, double pinned_c) {
  const int i = o.i, j = o.j, k = o.k;
  const double s = o.s;
  const double cos_b = std::hypot(r[i][i], r[j][i]);
  const double b = std::atan2(-s * r[k][i], cos_b);
  const double c = cos_b > kGimbalCos ? std::atan2(s * r[j][i], r[i][i]) : pinned_c;
  const double cc = std::cos(c), sc = std::sin(c);
  const double m_jk = cc * r[j][k] - s * sc * r[i][k];
  const double m_jj = cc * r[j][j] - s * sc * r[i][j];
  const double a = std::atan2(-s * m_jk, m_jj);
  return {a, b, c};
}

glm::quat AxisQuat(int axis, float angle) {
  const float h = 0.5f * angle;
  const float s = std::sin(h);
  const float c = std::cos(h);
  if (axis == 0) return glm::quat(c, s, 0.0f, 0.0f);
  if (axis == 1) return glm::quat(c, 0.0f, s, 0.0f);
  return glm::quat(c, 0.0f, 0.0f, s);
}

}  // namespace

std::string_view RotationOrderName(RotationOrder order) {
  switch (order) {
    case RotationOrder::kXYZ:
      return "XYZ";
    case RotationOrder::kXZY:
      return "XZY";
    case RotationOrder::kYXZ:
      return "YXZ";
    case RotationOrder::kYZX:
      return "YZX";
    case RotationOrder::kZXY:
      return "ZXY";
    case RotationOrder::kZYX:
      return "ZYX";
  }
  return "XYZ";
}

std::optional<RotationOrder> ParseRotationOrder(std::string_view name) {
  if (name.size() != 3) return std::nullopt;
  for (RotationOrder order : kAllRotationOrders) {
    const std::string_view n = RotationOrderName(order);
    bool same = true;
    for (int c = 0; c < 3; ++c) {
      if (std::toupper(static_cast<unsigned char>(name[c])) != n[c]) same = false;
    }
    if (same) return order;
  }
  return std::nullopt;
}

std::array<int, 3> RotationOrderAxes(RotationOrder order) {
  switch (order) {
    case RotationOrder::kXYZ:
      return {0, 1, 2};
    case RotationOrder::kXZY:
      return {0, 2, 1};
    case RotationOrder::kYXZ:
      return {1, 0, 2};
    case RotationOrder::kYZX:
      return {1, 2, 0};
    case RotationOrder::kZXY:
      return {2, 0, 1};
    case RotationOrder::kZYX:
      return {2, 1, 0};
  }
  return {0, 1, 2};
}

glm::quat EulerToQuat(RotationOrder order, const glm::vec3& angles) {
  const std::array<int, 3> axes = RotationOrderAxes(order);
  return AxisQuat(axes[2], angles[axes[2]]) * AxisQuat(axes[1], angles[axes[1]]) *
         AxisQuat(axes[0], angles[axes[0]]);
}

glm::vec3 QuatToEuler(RotationOrder order, const glm::quat& q) {
  const OrderAxes o = AxesOf(order);
  const std::array<double, 3> abc = Decompose(ToMatrix(q), o, 0.0);
  glm::vec3 out;
  out[o.i] = static_cast<float>(WrapPi(abc[0]));
  out[o.j] = static_cast<float>(abc[1]);
  out[o.k] = static_cast<float>(WrapPi(abc[2]));
  return out;
}

glm::vec3 QuatToEulerNear(RotationOrder order, const glm::quat& q, const glm::vec3& previous) {
  const OrderAxes o = AxesOf(order);
  const std::array<double, 3> prev = {previous[o.i], previous[o.j], previous[o.k]};
  const std::array<double, 3> abc = Decompose(ToMatrix(q), o, prev[2]);
  // R_k(c + pi) R_j(pi - b) R_i(a + pi) = R_k(c) R_j(b) R_i(a) for every order
  // (a half turn about k, then about j, is a half turn about i), so these are
  // the two families; each member is then unwrapped onto `previous`.
  const std::array<std::array<double, 3>, 2> candidates = {
      std::array<double, 3>{abc[0], abc[1], abc[2]},
      std::array<double, 3>{abc[0] + kPi, kPi - abc[1], abc[2] + kPi}};
  std::array<double, 3> best{};
  double best_distance = INFINITY;
  for (const auto& cand : candidates) {
    std::array<double, 3> u;
    double distance = 0.0;
    for (int n = 0; n < 3; ++n) {
      u[n] = cand[n] + kTwoPi * std::round((prev[n] - cand[n]) / kTwoPi);
      distance += (u[n] - prev[n]) * (u[n] - prev[n]);
    }
    if (distance < best_distance) {
      best_distance = distance;
      best = u;
    }
  }
  glm::vec3 out;
  out[o.i] = static_cast<float>(best[0]);
  out[o.j] = static_cast<float>(best[1]);
  out[o.k] = static_cast<float>(best[2]);
  return out;
}

float UnwrapAngle(float angle, float reference) {
  const double a = angle;
  return static_cast<float>(a + kTwoPi * std::round((static_cast<double>(reference) - a) / kTwoPi));
}

}  // namespace kinevo::core
