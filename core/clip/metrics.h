// The procedural-animation thesis's measures of motion (Kiss, §3) for a
// channel or a clip: Deviation D, Repetition R, Control C, Performance P and
// Feel F. D, R and C are pure functions of the clip (deterministic); P is a
// measured time and varies from run to run; F is the animator's own rating
// (Clip::feel), only reported.
#pragma once

#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/clip/clip.h"

namespace kinevo::core {

// D of one channel, in [0, 1]. Over each segment between keys i and i+1 the
// expected motion is the line l(t) from key i's value a to key i+1's value b
// (the thesis's §3.1 and §5.2); the segment's deviation is
//   D_i = (1 / dt) * integral over the segment of |f(t) - l(t)| dt / |b - a|,
// f being the channel (keys, then modifiers), so that a segment eased by e
// has exactly D_i = integral_0^1 |s - e(s)| ds (EasingDeviation). Where
// |b - a| is below 1e-6 the scale is the range of the key values, else 1
// unit. Before the first key and after the last (within [0, duration]) the
// expected motion holds the end key's value. D is the time-weighted mean of
// the parts, clamped to 1. A channel without keys expects a constant 0.
// Integrates by the midpoint rule with 256 samples per part (error below
// 1e-5 for the easing families).
double ChannelDeviation(const Channel& channel, float frame_rate, float duration);

// Repetition as the autocorrelation of the channel sampled at every frame
// over [0, duration], mean removed:
//   r(k) = (sum_i x_i x_{i+k} / (N - k)) / (sum_i x_i^2 / N),  1 <= k <= N / 2.
// period: among the peaks of r after r first drops below 0, the first one
// within 90 % of the highest (so the fundamental, not a multiple), in
// seconds (0 when there is none); strength: r at that lag, clamped to
// [0, 1]. When no peak lies within N / 2 (the clip holds fewer than two
// periods), lags up to 2N / 3 are searched for one full period followed by
// at least half of the next: the first true local peak of r past N / 2 with
// r >= 0.8 (a short overlap, so only a strong likeness counts). A constant
// channel repeats at every lag: period 0, strength 1.
struct Repetition {
  double period = 0.0;    // seconds
  double strength = 0.0;  // 0..1
};
Repetition ChannelRepetition(const Channel& channel, float frame_rate, float duration);

// Control: how many numbers steer the channel. Each key has 2 (time,
// value), plus 1 for a named easing, plus 2 per handle of a bezier key whose
// type the animator sets (free or aligned; auto and vector handles are
// computed); plus every unmuted modifier's parameters
// (ModifierParameterCount).
int ChannelControl(const Channel& channel);

struct ChannelMetrics {
  std::string target;
  double deviation = 0.0;
  Repetition repetition;
  int control = 0;
};

struct ClipMetrics {
  std::string clip;
  // Means over the animated channels (IsAnimated): D plainly; R's strength
  // weighted by each channel's variance (a still channel says little about
  // a cycle), R's period that of the most varying channel. C is the sum.
  double deviation = 0.0;
  Repetition repetition;
  int control = 0;
  // P: measured nanoseconds to sample every channel of the clip for one
  // frame (keys and modifiers), the median of 5 timed passes over all
  // frames; 0 when not measured.
  double ns_per_frame = 0.0;
  int feel = 0;                          // Clip::feel: 1..5, 0 = not rated
  std::vector<ChannelMetrics> channels;  // the animated ones, in clip order
};

// Measures a clip. Fails (with the clip's name) on a clip whose duration or
// frame rate is not > 0 or whose modifiers are invalid.
Expected<ClipMetrics> MeasureClip(const Clip& clip, bool measure_performance = true);

}  // namespace kinevo::core
