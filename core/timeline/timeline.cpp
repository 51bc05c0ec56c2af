#include "core/timeline/timeline.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>

namespace kinevo::core {
namespace {

// A number as messages show it ("0.5", not "0.500000").
std::string Num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", static_cast<double>(v));
  return buf;
}

// 3u^2 - 2u^3 for u clamped to [0, 1]: zero slope at both ends, so a strip
// fades in and out without a kink in the blended motion.
float Smoothstep(float u) {
  u = std::clamp(u, 0.0f, 1.0f);
  return u * u * (3.0f - 2.0f * u);
}

// x modulo m in [0, m), for m > 0 and any sign of x. In double so that long
// playback clocks keep their sub-frame precision.
double PositiveMod(double x, double m) {
  double r = std::fmod(x, m);
  if (r < 0.0) r += m;
  if (r >= m) r = 0.0;  // -tiny + m can round up to m
  return r;
}

}  // namespace

float ClipStrip::Weight(float t) const {
  if (!(length > 0.0f) || t < start || t > End()) return 0.0f;
  float w = 1.0f;
  if (blend_in > 0.0f) w = std::min(w, Smoothstep((t - start) / blend_in));
  if (blend_out > 0.0f) w = std::min(w, Smoothstep((End() - t) / blend_out));
  return w;
}

float ClipStrip::ClipTime(float t, float clip_duration) const {
  const double local =
      static_cast<double>(offset) + (static_cast<double>(t) - static_cast<double>(start)) * speed;
  if (!(clip_duration > 0.0f)) return 0.0f;
  const double d = clip_duration;
  if (!loop_clip) return static_cast<float>(std::clamp(local, 0.0, d));
  if (local >= 0.0 && local <= d) return static_cast<float>(local);
  if (local > d) {
    // Past the end: wrap into (0, d], so a pass ending exactly on a multiple
    // of the duration shows the clip's last frame, not its first.
    const double r = PositiveMod(local, d);
    return static_cast<float>(r == 0.0 ? d : r);
  }
  return static_cast<float>(PositiveMod(local, d));
}

float MapPlayTime(float clock, float start, float end, PlayMode mode) {
  const double range = static_cast<double>(end) - static_cast<double>(start);
  if (!(range > 0.0)) return start;  // an empty (or inverted) range holds its start
  const double c = clock;
  double local = 0.0;
  switch (mode) {
    case PlayMode::kOnce:
      local = std::clamp(c, 0.0, range);
      break;
    case PlayMode::kLoop:
      local = PositiveMod(c, range);
      break;
    case PlayMode::kPingPong: {
      // A triangle wave of period 2 * range: forward over [0, range], back
      // over [range, 2 range]. A negative clock mirrors a positive one.
      const double p = PositiveMod(c, 2.0 * range);
      local = p <= range ? p : 2.0 * range - p;
      break;
    }
  }
  return static_cast<float>(std::min(static_cast<double>(start) + local, static_cast<double>(end)));
}

std::vector<float> DurationsToTimes(std::span<const float> durations, float origin) {
  // Accumulated in double and rounded once per key, so times do not drift
  // with the key count and TimesToDurations recovers the durations.
  std::vector<float> times(durations.size());
  double t = origin;
  for (size_t i = 0; i < durations.size(); ++i) {
    t += durations[i];
    times[i] = static_cast<float>(t);
  }
  return times;
}

std::vector<float> TimesToDurations(std::span<const float> times, float origin) {
  // The difference of two floats is exact in double; one rounding to float.
  std::vector<float> durations(times.size());
  double previous = origin;
  for (size_t i = 0; i < times.size(); ++i) {
    durations[i] = static_cast<float>(static_cast<double>(times[i]) - previous);
    previous = times[i];
  }
  return durations;
}

Status ValidateStrip(const ClipStrip& strip) {
  const bool finite = std::isfinite(strip.start) && std::isfinite(strip.offset) &&
                      std::isfinite(strip.length) && std::isfinite(strip.speed) &&
                      std::isfinite(strip.blend_in) && std::isfinite(strip.blend_out);
  if (!finite) return Status::Error("a strip value is not finite");
  if (!(strip.length > 0.0f)) {
    return Status::Error("length " + Num(strip.length) + " must be > 0");
  }
  if (!(strip.speed > 0.0f)) {
    return Status::Error("speed " + Num(strip.speed) + " must be > 0");
  }
  if (strip.blend_in < 0.0f || strip.blend_out < 0.0f) {
    return Status::Error("blend in / out (" + Num(strip.blend_in) + ", " + Num(strip.blend_out) +
                         ") must be >= 0");
  }
  return Status::Ok();
}

float StripToTimeline(const ClipStrip& strip, float clip_time) {
  return strip.start + (clip_time - strip.offset) / strip.speed;
}

void EvaluateTimeline(const Timeline& timeline, std::span<const Clip> clips,
                      std::string_view character, const Skeleton& skeleton, float t,
                      std::span<float> q) {
  const int dof_count = skeleton.DofCount();
  assert(static_cast<int>(q.size()) == dof_count);
  const std::vector<float> defaults = skeleton.DefaultPose();

  std::vector<double> sum(dof_count, 0.0);
  std::vector<float> pose(dof_count);
  double total_weight = 0.0;

  for (const Track& track : timeline.tracks) {
    if (track.mute || track.character != character || !(track.weight > 0.0f)) continue;
    for (size_t s = 0; s < track.strips.size(); ++s) {
      const ClipStrip& strip = track.strips[s];
      const float strip_weight = strip.Weight(t);
      if (!(strip_weight > 0.0f)) continue;
      // A hard cut: strips are active on their closed range [start, end], so
      // where one ends without a blend-out exactly where the next begins, the
      // ending strip hands over to the one that is active past t.
      if (t >= strip.End()) {
        bool handed_over = false;
        for (size_t o = 0; o < track.strips.size() && !handed_over; ++o) {
          const ClipStrip& other = track.strips[o];
          handed_over = o != s && t >= other.start && t < other.End() && other.Weight(t) > 0.0f;
        }
        if (handed_over) continue;
      }
      const Clip* clip = nullptr;
      for (const Clip& c : clips) {
        if (c.name == strip.clip) {
          clip = &c;
          break;
        }
      }
      if (clip == nullptr)
        continue;  // a dangling strip plays nothing (Project::Validate reports it)

      const std::vector<int> dof_channel = ResolveDofChannels(*clip, skeleton);
      SamplePose(*clip, dof_channel, skeleton, strip.ClipTime(t, clip->duration), pose);
      const double w = static_cast<double>(track.weight) * strip_weight;
      for (int i = 0; i < dof_count; ++i) sum[i] += w * pose[i];
      total_weight += w;
    }
  }

  // Weights summing to 1 or more are normalised (a cross-fade is a weighted
  // average). Below 1, the remainder goes to the rest pose, so a lone strip
  // fading in starts from the defaults; with nothing active q is the defaults.
  if (total_weight >= 1.0) {
    for (int i = 0; i < dof_count; ++i) q[i] = static_cast<float>(sum[i] / total_weight);
  } else {
    const double rest = 1.0 - total_weight;
    for (int i = 0; i < dof_count; ++i) q[i] = static_cast<float>(sum[i] + rest * defaults[i]);
  }
}

}  // namespace kinevo::core
