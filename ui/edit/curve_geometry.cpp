#include "ui/edit/curve_geometry.h"

#include <algorithm>
#include <cmath>

namespace kinevo::ui {

glm::vec2 CurveView::ToScreen(float t, float v) const {
  return {lo.x + (t - t0) / (t1 - t0) * (hi.x - lo.x), hi.y - (v - v0) / (v1 - v0) * (hi.y - lo.y)};
}

glm::vec2 CurveView::FromScreen(glm::vec2 p) const {
  return {t0 + (p.x - lo.x) / (hi.x - lo.x) * (t1 - t0),
          v0 + (hi.y - p.y) / (hi.y - lo.y) * (v1 - v0)};
}

void CurveView::ZoomTime(float factor, float about_x) {
  const float t = FromScreen({about_x, lo.y}).x;
  t0 = t - (t - t0) / factor;
  t1 = t + (t1 - t) / factor;
}

void CurveView::ZoomValue(float factor, float about_y) {
  const float v = FromScreen({lo.x, about_y}).y;
  v0 = v - (v - v0) / factor;
  v1 = v + (v1 - v) / factor;
}

void CurveView::Pan(glm::vec2 pixels) {
  const float dt = pixels.x / PixelsPerSecond(), dv = pixels.y / PixelsPerValue();
  t0 -= dt;
  t1 -= dt;
  v0 += dv;
  v1 += dv;
}

CurveRange FitCurves(std::span<const ShownCurve> curves, float t0, float t1, float value) {
  float tmin = 1e30f, tmax = -1e30f;
  for (const ShownCurve& c : curves) {
    if (c.curve == nullptr || c.curve->empty()) continue;
    tmin = std::min(tmin, c.curve->StartTime());
    tmax = std::max(tmax, c.curve->EndTime());
  }
  CurveRange r;
  if (tmax - tmin > 1e-4f) {
    const float pad = 0.08f * (tmax - tmin);
    r.t0 = tmin - pad;
    r.t1 = tmax + pad;
  } else {
    r.t0 = t0;
    r.t1 = std::max(t1, t0 + 1e-2f);
  }
  float lo = 1e30f, hi = -1e30f;
  for (const ShownCurve& c : curves) {
    if (c.curve == nullptr || c.curve->empty()) continue;
    for (const core::Key& k : c.curve->keys()) {
      lo = std::min(lo, k.value * c.scale);
      hi = std::max(hi, k.value * c.scale);
    }
    // Between the keys: bezier overshoot, back / elastic easings.
    const float a = c.curve->StartTime(), b = c.curve->EndTime();
    for (int i = 0; i <= 128 && b > a; ++i) {
      const float v = c.curve->Evaluate(a + (b - a) * i / 128.0f) * c.scale;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (lo > hi) lo = hi = value;
  if (hi - lo < 1e-4f) {
    r.v0 = lo - 1.0f;
    r.v1 = hi + 1.0f;
  } else {
    const float pad = 0.08f * (hi - lo);
    r.v0 = lo - pad;
    r.v1 = hi + pad;
  }
  return r;
}

double NiceStep(double min_step) {
  if (!(min_step > 0.0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(min_step)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= min_step * (1.0 - 1e-9)) return m * p;
  }
  return 10.0 * p;
}

bool HandleShown(const core::Curve& c, int k, bool left) {
  if (left) return k > 0 && c.key(k - 1).interpolation == core::Interpolation::kBezier;
  return k + 1 < c.KeyCount() && c.key(k).interpolation == core::Interpolation::kBezier;
}

bool ContainsKey(std::span<const core::KeyRef> refs, core::KeyRef r) {
  return std::find(refs.begin(), refs.end(), r) != refs.end();
}

float Distance2(glm::vec2 a, glm::vec2 b) {
  const glm::vec2 d = a - b;
  return d.x * d.x + d.y * d.y;
}

CurveHit HitTest(const CurveView& view, std::span<const ShownCurve> curves,
                 std::span<const core::KeyRef> with_handles, glm::vec2 p, float radius) {
  CurveHit best;
  float best_d2 = radius * radius;
  auto consider = [&](glm::vec2 q, CurvePart part, core::KeyRef ref) {
    const float d2 = Distance2(p, q);
    const bool handle = part != CurvePart::kKey;
    if (d2 < best_d2 || (d2 == best_d2 && handle && best.part == CurvePart::kKey)) {
      best_d2 = d2;
      best = {part, ref};
    }
  };
  // Only keys within the radius in time, and one more each side: a handle
  // stays inside its key's segments, so no other key's handle can be near p.
  const float t_a = view.FromScreen({p.x - radius, 0}).x,
              t_b = view.FromScreen({p.x + radius, 0}).x;
  const float t0 = std::min(t_a, t_b), t1 = std::max(t_a, t_b);
  for (const ShownCurve& c : curves) {
    if (c.curve == nullptr) continue;
    const auto& keys = c.curve->keys();
    const int first =
        static_cast<int>(std::lower_bound(keys.begin(), keys.end(), t0,
                                          [](const core::Key& k, float t) { return k.time < t; }) -
                         keys.begin());
    const int last =
        static_cast<int>(std::upper_bound(keys.begin(), keys.end(), t1,
                                          [](float t, const core::Key& k) { return t < k.time; }) -
                         keys.begin());
    for (int k = std::max(first - 1, 0); k < std::min(last + 1, c.curve->KeyCount()); ++k) {
      const core::Key& key = c.curve->key(k);
      const core::KeyRef ref{c.channel, k};
      consider(view.ToScreen(key.time, key.value * c.scale), CurvePart::kKey, ref);
      if (!ContainsKey(with_handles, ref)) continue;
      if (HandleShown(*c.curve, k, true)) {
        consider(view.ToScreen(key.left_handle.x, key.left_handle.y * c.scale),
                 CurvePart::kLeftHandle, ref);
      }
      if (HandleShown(*c.curve, k, false)) {
        consider(view.ToScreen(key.right_handle.x, key.right_handle.y * c.scale),
                 CurvePart::kRightHandle, ref);
      }
    }
  }
  return best;
}

std::vector<core::KeyRef> KeysInBox(const CurveView& view, std::span<const ShownCurve> curves,
                                    glm::vec2 a, glm::vec2 b) {
  const glm::vec2 lo(std::min(a.x, b.x), std::min(a.y, b.y));
  const glm::vec2 hi(std::max(a.x, b.x), std::max(a.y, b.y));
  std::vector<core::KeyRef> out;
  for (const ShownCurve& c : curves) {
    if (c.curve == nullptr) continue;
    for (int k = 0; k < c.curve->KeyCount(); ++k) {
      const glm::vec2 q = view.ToScreen(c.curve->key(k).time, c.curve->key(k).value * c.scale);
      if (q.x >= lo.x && q.x <= hi.x && q.y >= lo.y && q.y <= hi.y) out.push_back({c.channel, k});
    }
  }
  return out;
}

}  // namespace kinevo::ui
