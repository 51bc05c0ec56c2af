#include "core/direct/kalman.h"

#include <array>
#include <vector>

namespace kinevo::core::direct {

namespace {

// 2x2 symmetric covariances and 2-vectors in doubles: a minute's frames at
// 30 Hz accumulate no visible rounding.
struct Cov {
  double a = 0, b = 0, d = 0;  // [a b; b d]
};
struct Vec {
  double v = 0, r = 0;  // value, rate
};

}  // namespace

void SmoothConstantVelocity(std::span<float> values, const KalmanSettings& s) {
  const int n = static_cast<int>(values.size());
  if (n < 2 || !(s.dt > 0.0f) || !(s.accel_noise > 0.0f) || !(s.measure_noise > 0.0f)) return;
  const double dt = s.dt, q = s.accel_noise, r = s.measure_noise;
  const Cov Q{q * dt * dt * dt / 3.0, q * dt * dt / 2.0, q * dt};
  // Predict: x' = F x, P' = F P F' + Q with F = [1 dt; 0 1].
  auto predict_x = [&](Vec x) { return Vec{x.v + dt * x.r, x.r}; };
  auto predict_p = [&](Cov p) {
    return Cov{p.a + 2.0 * dt * p.b + dt * dt * p.d + Q.a, p.b + dt * p.d + Q.b, p.d + Q.d};
  };
  std::vector<Vec> xf(n), xp(n);  // filtered, predicted
  std::vector<Cov> pf(n), pp(n);
  // Start from the first value at rest, its rate unknown (a wide variance).
  xp[0] = {values[0], 0.0};
  pp[0] = {r, 0.0, 1e4};
  for (int f = 0; f < n; ++f) {
    if (f > 0) xp[f] = predict_x(xf[f - 1]), pp[f] = predict_p(pf[f - 1]);
    // Update with z = values[f], H = [1 0]: K = P H' / (H P H' + r).
    const Cov& p = pp[f];
    const double sinv = 1.0 / (p.a + r);
    const double k0 = p.a * sinv, k1 = p.b * sinv;
    const double innov = values[f] - xp[f].v;
    xf[f] = {xp[f].v + k0 * innov, xp[f].r + k1 * innov};
    pf[f] = {(1.0 - k0) * p.a, (1.0 - k0) * p.b, p.d - k1 * p.b};
  }
  // RTS: x_s(f) = x_f(f) + G (x_s(f+1) - x_p(f+1)), G = P_f F' P_p(f+1)^-1.
  Vec xs = xf[n - 1];
  Cov ps = pf[n - 1];
  values[n - 1] = static_cast<float>(xs.v);
  for (int f = n - 2; f >= 0; --f) {
    const Cov& p = pf[f];
    const Cov& pn = pp[f + 1];
    // P_f F' = [a + dt b, b; b + dt d, d]
    const double m00 = p.a + dt * p.b, m01 = p.b, m10 = p.b + dt * p.d, m11 = p.d;
    const double det = pn.a * pn.d - pn.b * pn.b;
    if (!(det > 0.0)) {
      xs = xf[f], ps = pf[f];
      values[f] = static_cast<float>(xs.v);
      continue;
    }
    const double i00 = pn.d / det, i01 = -pn.b / det, i11 = pn.a / det;
    const double g00 = m00 * i00 + m01 * i01, g01 = m00 * i01 + m01 * i11;
    const double g10 = m10 * i00 + m11 * i01, g11 = m10 * i01 + m11 * i11;
    const double dv = xs.v - xp[f + 1].v, dr = xs.r - xp[f + 1].r;
    const Vec next{xf[f].v + g00 * dv + g01 * dr, xf[f].r + g10 * dv + g11 * dr};
    // P_s = P_f + G (P_s(f+1) - P_p(f+1)) G'
    const double e00 = ps.a - pn.a, e01 = ps.b - pn.b, e11 = ps.d - pn.d;
    const double h00 = g00 * e00 + g01 * e01, h01 = g00 * e01 + g01 * e11;
    const double h10 = g10 * e00 + g11 * e01, h11 = g10 * e01 + g11 * e11;
    ps = {p.a + h00 * g00 + h01 * g01, p.b + h00 * g10 + h01 * g11, p.d + h10 * g10 + h11 * g11};
    xs = next;
    values[f] = static_cast<float>(xs.v);
  }
}

}  // namespace kinevo::core::direct
