// Synthetic periodic DIM input for the MoGen tests: a "gait" of a few
// channels, each a different mix of harmonics of one cycle (so the channels
// are related but not copies), sampled per step.
#pragma once

#include <cmath>
#include <vector>

#include "learn/mogen/generator.h"

namespace kinevo::learn::mogen::testing {

// Channel c at step t of a cycle `period` steps long.
inline float GaitValue(int c, double t, double period) {
  const double x = 2.0 * 3.14159265358979323846 * t / period;
  return static_cast<float>(0.6 * std::sin(x + 0.7 * c) + 0.25 * std::sin(2.0 * x + 1.3 * c) +
                            0.1 * std::cos(3.0 * x + 0.4 * c));
}

inline std::vector<float> GaitFrame(int channels, double t, double period) {
  std::vector<float> f(static_cast<size_t>(channels));
  for (int c = 0; c < channels; ++c) f[static_cast<size_t>(c)] = GaitValue(c, t, period);
  return f;
}

inline std::vector<DimChannel> Channels(int n, float tolerance = 1e-3f) {
  std::vector<DimChannel> channels;
  for (int c = 0; c < n; ++c) channels.push_back({"c" + std::to_string(c), tolerance});
  return channels;
}

}  // namespace kinevo::learn::mogen::testing
