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
  // next_stop[i]: the first sample at or after i that must be kept (n - 1 at
  // the latest); a segment may not pass over one. Precomputed, so that finding
  // a segment's end is O(1), not a scan to the next kept sample.
  std::vector<int> next_stop(n, n - 1);
  if (!keep.empty()) {
    for (int i = n - 2; i >= 0; --i) next_stop[i] = keep[i] ? i : next_stop[i + 1];
  }
  int a = 0;
  while (a < n - 1) {
    const int end = next_stop[a + 1];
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

std::vector<int> ReduceLinearSamples(std::span<const float> times,
                                     std::span<const glm::vec3> values, float tolerance,
                                     std::span<const char> keep) {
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
    // The part of qb orthogonal to qa has length sin(theta): one atan2 gives
    // the angle, exact also for tiny angles (where acos is not).
    const glm::dquat w = qb - ab * qa;
    const double s = std::sqrt(glm::dot(w, w));
    const double theta = std::atan2(s, ab);
    if (s < 1e-9) {
      for (int k = a + 1; k < b; ++k) {
        const double u = Param(times, a, b, k);
        const glm::dquat r = glm::normalize(qa * (1.0 - u) + qb * u);
        if (std::abs(glm::dot(r, glm::dquat(values[k]))) < min_dot) return false;
      }
      return true;
    }
    // slerp(u) = sin((1-u) theta)/s qa + sin(u theta)/s qb = cos(phi) qa + sin(phi) e2
    // with phi = u theta and e2 the unit vector of qb orthogonal to qa. phi
    // advances by delta = theta / (b - a) per sample on a uniform grid (cos and
    // sin by rotation); the residual r of a non-uniform time is first order,
    // cos(phi + r) ~ cos(phi) - r sin(phi), exact to r^2 ~ 1e-14.
    const glm::dquat e2 = w * (1.0 / s);
    const double delta = theta / (b - a);
    const double cd = std::cos(delta), sd = std::sin(delta);
    double c = 1.0, sn = 0.0;  // cos and sin of (k - a) delta
    for (int k = a + 1; k < b; ++k) {
      const double c1 = c * cd - sn * sd;
      sn = sn * cd + c * sd;
      c = c1;
      const double phi = Param(times, a, b, k) * theta;
      const double r = phi - (k - a) * delta;
      double cp = c - r * sn, sp = sn + r * c;
      if (std::abs(r) > 1e-5) {  // off the grid (a shortened last frame): no shortcut
        cp = std::cos(phi);
        sp = std::sin(phi);
      }
      const glm::dquat q(values[k]);
      const double d = cp * glm::dot(qa, q) + sp * glm::dot(e2, q);
      if (std::abs(d) < min_dot) return false;
    }
    return true;
  };
  return Reduce(static_cast<int>(values.size()), keep, fits);
}

GltfSlerpSegment::GltfSlerpSegment(const glm::quat& a, const glm::quat& b) : qa_(a), qb_(b) {
  double d = glm::dot(qa_, qb_);
  if (d < 0.0) {
    qb_ = -qb_;
    d = -d;
  }
  lerp_ = d > 1.0 - 1e-12;
  if (!lerp_) {
    theta_ = std::acos(d);
    s_ = std::sin(theta_);
  }
}

glm::quat GltfSlerpSegment::At(float u) const {
  glm::dquat r;
  if (lerp_) {
    r = qa_ * (1.0 - u) + qb_ * static_cast<double>(u);
  } else {
    r = (std::sin((1.0 - u) * theta_) / s_) * qa_ + (std::sin(u * theta_) / s_) * qb_;
  }
  return glm::quat(glm::normalize(r));
}

glm::quat GltfSlerp(const glm::quat& a, const glm::quat& b, float u) {
  return GltfSlerpSegment(a, b).At(u);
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
