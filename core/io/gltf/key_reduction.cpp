#include "core/io/gltf/key_reduction.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace kinevo::core {
namespace {

// Furthest b in (a, end] with fits(a, b); fits(a, a + 1) is always true.
template <typename Fits>
int FurthestFit(int a, int end, const Fits& fits) {
  if (a + 1 >= end) return end;
  int good = a + 1;
  int bad = -1;
  int step = 2;
  while (true) {
    const int probe = a + step;
    if (probe >= end) {
      if (fits(a, end)) return end;
      bad = end;
      break;
    }
    if (!fits(a, probe)) {
      bad = probe;
      break;
    }
    good = probe;
    step *= 2;
  }
  while (bad - good > 1) {
    const int mid = good + (bad - good) / 2;
    if (fits(a, mid)) {
      good = mid;
    } else {
      bad = mid;
    }
  }
  return good;
}

template <typename Fits>
std::vector<int> Reduce(int n, std::span<const char> keep, const Fits& fits) {
  std::vector<int> out;
  if (n <= 0) return out;
  out.push_back(0);
  int a = 0;
  while (a < n - 1) {
    // The segment may not pass over a sample that must be kept.
    int end = a + 1;
    while (end < n - 1 && (keep.empty() || !keep[end])) ++end;
    const int b = FurthestFit(a, end, fits);
    out.push_back(b);
    a = b;
  }
  return out;
}

double Param(std::span<const float> times, int a, int b, int k) {
  return (static_cast<double>(times[k]) - times[a]) / (static_cast<double>(times[b]) - times[a]);
}

}  // namespace

std::vector<int> ReduceLinearSamples(std::span<const float> times, std::span<const glm::vec3> values,
                                     float tolerance, std::span<const char> keep) {
  assert(times.size() == values.size());
  const double tol2 = static_cast<double>(tolerance) * tolerance;
  auto fits = [&](int a, int b) {
    const glm::dvec3 pa(values[a]);
    const glm::dvec3 pb(values[b]);
    for (int k = a + 1; k < b; ++k) {
      const double u = Param(times, a, b, k);
      const glm::dvec3 d = pa + (pb - pa) * u - glm::dvec3(values[k]);
      if (glm::dot(d, d) > tol2) return false;
    }
    return true;
  };
  return Reduce(static_cast<int>(values.size()), keep, fits);
}

std::vector<int> ReduceScalarSamples(std::span<const float> times, std::span<const float> values,
                                     float tolerance, std::span<const char> keep) {
  assert(times.size() == values.size());
  auto fits = [&](int a, int b) {
    const double va = values[a];
    const double vb = values[b];
    for (int k = a + 1; k < b; ++k) {
      const double u = Param(times, a, b, k);
      if (std::abs(va + (vb - va) * u - values[k]) > tolerance) return false;
    }
    return true;
  };
  return Reduce(static_cast<int>(values.size()), keep, fits);
}

std::vector<int> ReduceSlerpSamples(std::span<const float> times, std::span<const glm::quat> values,
                                    float tolerance, std::span<const char> keep) {
  assert(times.size() == values.size());
  // angle(p, q) = 2 acos(|p . q|) <= tol  <=>  |p . q| >= cos(tol / 2).
  const double min_dot = std::cos(0.5 * static_cast<double>(tolerance));
  auto fits = [&](int a, int b) {
    const glm::dquat qa(values[a]);
    const glm::dquat qb(values[b]);
    const double ab = glm::dot(qa, qb);
    if (ab < 0.0) return false;
    const double theta = std::acos(std::min(1.0, ab));
    const double s = std::sin(theta);
    for (int k = a + 1; k < b; ++k) {
      const double u = Param(times, a, b, k);
      glm::dquat r;
      if (s < 1e-9) {
        r = glm::normalize(qa * (1.0 - u) + qb * u);
      } else {
        r = (std::sin((1.0 - u) * theta) / s) * qa + (std::sin(u * theta) / s) * qb;
      }
      if (std::abs(glm::dot(r, glm::dquat(values[k]))) < min_dot) return false;
    }
    return true;
  };
  return Reduce(static_cast<int>(values.size()), keep, fits);
}

glm::quat GltfSlerp(const glm::quat& a, const glm::quat& b, float u) {
  const glm::dquat qa(a);
  glm::dquat qb(b);
  double d = glm::dot(qa, qb);
  if (d < 0.0) {
    qb = -qb;
    d = -d;
  }
  glm::dquat r;
  if (d > 1.0 - 1e-12) {
    r = qa * (1.0 - u) + qb * static_cast<double>(u);
  } else {
    const double theta = std::acos(d);
    const double s = std::sin(theta);
    r = (std::sin((1.0 - u) * theta) / s) * qa + (std::sin(u * theta) / s) * qb;
  }
  return glm::quat(glm::normalize(r));
}

float GltfCubicSpline(float v0, float b0, float a1, float v1, float dt, float u) {
  const double t = u;
  const double t2 = t * t;
  const double t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1;
  const double h10 = t3 - 2 * t2 + t;
  const double h01 = -2 * t3 + 3 * t2;
  const double h11 = t3 - t2;
  return static_cast<float>(h00 * v0 + h10 * dt * b0 + h01 * v1 + h11 * dt * a1);
}

}  // namespace kinevo::core
