// Timeline model: tracks of clip strips for characters, played over a global
// time range in once / loop / ping-pong mode. Tracks run in parallel (each
// track animates its character independently; tracks on the same character
// blend by weight), and strips on a track play one after another with
// cross-fades where their blend regions overlap.
//
// Keys themselves live in clips; the dope sheet shows a strip's clip keys at
// their timeline times (StripToTimeline).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/clip/clip.h"

namespace kinevo::core {

enum class PlayMode { kOnce, kLoop, kPingPong };

struct ClipStrip {
  std::string clip;        // name of the clip played
  float start = 0.0f;      // timeline time at which the strip begins, seconds
  float offset = 0.0f;     // clip time shown at the strip's start (trim in), seconds
  float length = 1.0f;     // timeline seconds the strip lasts, > 0
  float speed = 1.0f;      // clip seconds per timeline second, > 0
  float blend_in = 0.0f;   // seconds of fade-in from the strip's start, >= 0
  float blend_out = 0.0f;  // seconds of fade-out before the strip's end, >= 0
  bool loop_clip = true;   // wrap clip time past its duration (else hold the last frame)
  bool operator==(const ClipStrip&) const = default;

  float End() const { return start + length; }
  // Weight in [0, 1] at timeline time t: 0 outside the closed range
  // [start, End()], ramps over blend_in / blend_out (smoothstep 3u^2 - 2u^3),
  // 1 in between. Where the ramps overlap (blend_in + blend_out > length) the
  // smaller one wins. A fade-out and a fade-in over the same interval sum to 1.
  float Weight(float t) const;
  // Clip-local time at timeline time t: offset + (t - start) * speed, then
  // with loop_clip wrapped by the clip duration (times past the end into
  // (0, duration], so a pass ending on the end shows the last frame; times
  // before 0 into [0, duration)), else held: clamped to [0, duration].
  // 0 when clip_duration <= 0.
  float ClipTime(float t, float clip_duration) const;
};

struct Track {
  std::string name;
  std::string character;  // the character this track animates
  float weight = 1.0f;    // mix weight against other tracks on the character, [0, 1]
  bool mute = false;
  std::vector<ClipStrip> strips;  // sorted by start
  bool operator==(const Track&) const = default;
};

struct Timeline {
  float start = 0.0f;  // seconds
  float end = 4.0f;    // seconds, > start
  float frame_rate = 30.0f;
  PlayMode mode = PlayMode::kLoop;
  std::vector<Track> tracks;
  bool operator==(const Timeline&) const = default;
};

// Maps an unbounded playback clock (seconds since play began at `start`) onto
// [start, end] by the play mode: once clamps to [start, end], loop wraps into
// [start, end), ping-pong goes forward then backward (a triangle wave of
// period 2 (end - start); a negative clock mirrors a positive one). An empty
// or inverted range returns start.
float MapPlayTime(float clock, float start, float end, PlayMode mode);

// Per-key durations <-> absolute times (the thesis's InterpolationSequence
// convention: each key stores the interval from the previous key).
// times[0] = origin + durations[0]; times[i] = times[i-1] + durations[i].
std::vector<float> DurationsToTimes(std::span<const float> durations, float origin = 0.0f);
// Inverse: durations[0] = times[0] - origin; durations[i] = times[i] - times[i-1].
// Both accumulate / subtract in double and round once per element: a round
// trip is exact when the values are exactly representable (dyadic times such
// as frame steps of 1/32 s) and within one float rounding per key otherwise;
// times never drift with the key count.
std::vector<float> TimesToDurations(std::span<const float> times, float origin = 0.0f);

// Checks one strip's numbers: all finite, length > 0, speed > 0, blends >= 0.
// The message names the offending field (callers prefix the strip's place).
Status ValidateStrip(const ClipStrip& strip);

// Timeline time of clip time `clip_time` within a strip's first pass.
float StripToTimeline(const ClipStrip& strip, float clip_time);

// Evaluates every unmuted track for `character` at timeline time t and blends
// the strips' poses by weight into q (size skeleton.DofCount()). Rotational
// DOFs blend linearly in angle (curves are unwrapped). Where no strip is
// active, q holds the skeleton's defaults. `clips` is the project's clip list.
// Each strip's weight is track.weight * strip.Weight(t); when the weights sum
// to 1 or more the blend is normalised by their sum, below 1 the remainder
// goes to the defaults (a lone fade-in starts from the rest pose). Strips
// naming a missing clip contribute nothing. At a hard cut (one strip ends
// with no blend-out exactly where the next begins) the next strip wins.
void EvaluateTimeline(const Timeline& timeline, std::span<const Clip> clips,
                      std::string_view character, const Skeleton& skeleton, float t,
                      std::span<float> q);

}  // namespace kinevo::core
