// Test helpers: where a character's body parts are for a pose, by FK.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "core/skeleton/skeleton.h"

namespace kinevo::assets::testing {

inline glm::vec3 JointPosition(const core::Skeleton& s, std::span<const glm::mat4> global,
                               std::string_view joint) {
  const int j = s.FindJoint(joint);
  return j < 0 ? glm::vec3(NAN) : glm::vec3(global[j][3]);
}

// The lowest point of a foot's sole: the heel, the toe tip and (when the foot
// has a toe joint) the ball under it. `side` is "l_" or "r_".
inline float LowestSole(const core::Skeleton& s, std::span<const glm::mat4> global,
                        std::string_view side, float sole_below_toe) {
  const std::string p(side);
  float lowest =
      std::min(JointPosition(s, global, p + "heel").y, JointPosition(s, global, p + "toe_tip").y);
  const int toe = s.FindJoint(p + "toe");
  if (toe >= 0) {
    const glm::vec3 ball = glm::vec3(global[toe] * glm::vec4(0.0f, -sole_below_toe, 0.0f, 1.0f));
    lowest = std::min(lowest, ball.y);
  }
  return lowest;
}

// Pearson correlation of two equally long series.
inline double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t n = a.size();
  double ma = 0, mb = 0;
  for (size_t i = 0; i < n; ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

}  // namespace kinevo::assets::testing
