// A character's path on the ground as the solver walks it: the animator's
// polyline with its corners rounded (Chaikin corner cutting, the "filter of
// motion trajectory" of paper 002's rectification: a character turns over a
// stride rather than on the spot), parametrised by arc length s.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "core/direct/direct_scene.h"

namespace kinevo::core::direct {

class GroundPath {
 public:
  GroundPath() = default;
  // `points` has at least two distinct points. `rounding` corner-cutting
  // passes (each cuts every corner at 1/4 and 3/4 of its segments; the ends
  // stay where they are).
  explicit GroundPath(std::span<const PathPoint> points, int rounding = 3);

  float Length() const { return cumulative_.empty() ? 0.0f : cumulative_.back(); }
  // The point at arc length s, clamped to [0, Length()].
  glm::vec2 Position(float s) const;
  // The unit direction of travel at s (averaged over +-window metres so a
  // heading never flips at a vertex).
  glm::vec2 Tangent(float s, float window = 0.25f) const;
  // The walking speed the animator's timed points ask for at s (m/s), or
  // `fallback` outside timed stretches.
  float DesiredSpeed(float s, float fallback) const;
  // The smallest s at which the path comes within `radius` of p, or the s
  // of its closest point when it never does.
  float FirstApproach(glm::vec2 p, float radius) const;
  // The [enter, exit] arc-length intervals inside `prop` grown by `margin`,
  // sampled every 2 cm.
  std::vector<glm::vec2> Intervals(const DirectProp& prop, float margin) const;

  const std::vector<glm::vec2>& points() const { return points_; }

 private:
  std::vector<glm::vec2> points_;
  std::vector<float> cumulative_;
  // Timed stretches: [s0, s1) walked at speed.
  struct Timed {
    float s0, s1, speed;
  };
  std::vector<Timed> timed_;
};

}  // namespace kinevo::core::direct
