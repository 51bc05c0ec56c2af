#include "core/direct/path.h"

#include <algorithm>
#include <cmath>

namespace kinevo::core::direct {

GroundPath::GroundPath(std::span<const PathPoint> input, int rounding) {
  std::vector<glm::vec2> pts;
  for (const PathPoint& p : input) pts.push_back(p.xz);
  // Arc length of the animator's points, for the timed stretches.
  std::vector<float> raw(pts.size(), 0.0f);
  for (size_t i = 1; i < pts.size(); ++i) raw[i] = raw[i - 1] + glm::distance(pts[i - 1], pts[i]);
  for (int pass = 0; pass < rounding && pts.size() > 2; ++pass) {
    std::vector<glm::vec2> cut{pts.front()};
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
      const glm::vec2 a = pts[i], b = pts[i + 1];
      if (i > 0) cut.push_back(0.75f * a + 0.25f * b);
      if (i + 2 < pts.size()) cut.push_back(0.25f * a + 0.75f * b);
    }
    cut.push_back(pts.back());
    pts = std::move(cut);
  }
  points_ = std::move(pts);
  cumulative_.assign(points_.size(), 0.0f);
  for (size_t i = 1; i < points_.size(); ++i)
    cumulative_[i] = cumulative_[i - 1] + glm::distance(points_[i - 1], points_[i]);
  const float scale = raw.back() > 0.0f ? Length() / raw.back() : 1.0f;
  int last = -1;
  for (size_t i = 0; i < input.size(); ++i) {
    if (input[i].time < 0.0f) continue;
    if (last >= 0) {
      const float s0 = raw[last] * scale, s1 = raw[i] * scale;
      timed_.push_back({s0, s1, (s1 - s0) / (input[i].time - input[last].time)});
    }
    last = static_cast<int>(i);
  }
}

glm::vec2 GroundPath::Position(float s) const {
  if (points_.empty()) return glm::vec2(0.0f);
  if (s <= 0.0f) return points_.front();
  if (s >= Length()) return points_.back();
  const size_t i =
      std::upper_bound(cumulative_.begin(), cumulative_.end(), s) - cumulative_.begin();
  const float seg = cumulative_[i] - cumulative_[i - 1];
  const float u = seg > 0.0f ? (s - cumulative_[i - 1]) / seg : 0.0f;
  return glm::mix(points_[i - 1], points_[i], u);
}

glm::vec2 GroundPath::Tangent(float s, float window) const {
  const float a = std::clamp(s - window, 0.0f, Length());
  const float b = std::clamp(s + window, 0.0f, Length());
  glm::vec2 d = Position(b) - Position(a);
  if (glm::length(d) < 1e-6f) d = points_.back() - points_.front();
  if (glm::length(d) < 1e-6f) return {0.0f, 1.0f};
  return glm::normalize(d);
}

float GroundPath::DesiredSpeed(float s, float fallback) const {
  for (const Timed& t : timed_)
    if (s >= t.s0 && s < t.s1) return t.speed;
  return fallback;
}

float GroundPath::FirstApproach(glm::vec2 p, float radius) const {
  float best_s = 0.0f, best_d = 1e30f;
  const float step = 0.02f;
  for (float s = 0.0f; s <= Length() + 1e-4f; s += step) {
    const float d = glm::distance(Position(s), p);
    if (d <= radius) return s;
    if (d < best_d) best_d = d, best_s = s;
  }
  return best_s;
}

std::vector<glm::vec2> GroundPath::Intervals(const DirectProp& prop, float margin) const {
  std::vector<glm::vec2> out;
  const float step = 0.02f;
  bool inside = false;
  for (float s = 0.0f; s <= Length() + step; s += step) {
    const float sc = std::min(s, Length());
    const bool in = prop.Contains(Position(sc), margin);
    if (in && !inside) out.push_back({sc, sc});
    if (in) out.back().y = sc;
    inside = in;
  }
  return out;
}

}  // namespace kinevo::core::direct
