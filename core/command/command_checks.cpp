#include "core/command/command_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kinevo::core::command_detail {

std::string Num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", static_cast<double>(v));
  return buf;
}

std::string Count(size_t n, const char* noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

bool Finite(float v) {
  return std::isfinite(v);
}
bool Finite(const glm::vec2& v) {
  return Finite(v.x) && Finite(v.y);
}
bool Finite(const glm::vec3& v) {
  return Finite(v.x) && Finite(v.y) && Finite(v.z);
}

bool FiniteKey(const Key& k) {
  return Finite(k.time) && Finite(k.value) && Finite(k.left_handle) && Finite(k.right_handle);
}

Status CheckClip(const Project& p, int clip) {
  if (clip < 0 || clip >= static_cast<int>(p.clips.size())) {
    return Status::Error("clip " + std::to_string(clip) + " does not exist (the project has " +
                         Count(p.clips.size(), "clip") + ")");
  }
  return Status::Ok();
}

Status CheckChannel(const Project& p, int clip, int channel) {
  if (Status s = CheckClip(p, clip); !s) return s;
  const Clip& c = p.clips[clip];
  if (channel < 0 || channel >= static_cast<int>(c.channels.size())) {
    return Status::Error("clip '" + c.name + "' has no channel " + std::to_string(channel) +
                         " (it has " + Count(c.channels.size(), "channel") + ")");
  }
  return Status::Ok();
}

Status CheckKey(const Project& p, int clip, int channel, int key) {
  if (Status s = CheckChannel(p, clip, channel); !s) return s;
  const Channel& ch = p.clips[clip].channels[channel];
  if (key < 0 || key >= ch.curve.KeyCount()) {
    return Status::Error("channel '" + ch.target + "' of clip '" + p.clips[clip].name +
                         "' has no key " + std::to_string(key) + " (it has " +
                         Count(static_cast<size_t>(ch.curve.KeyCount()), "key") + ")");
  }
  return Status::Ok();
}

Status CheckTrack(const Project& p, int track) {
  const auto& tracks = p.timeline.tracks;
  if (track < 0 || track >= static_cast<int>(tracks.size())) {
    return Status::Error("timeline track " + std::to_string(track) +
                         " does not exist (the timeline has " + Count(tracks.size(), "track") +
                         ")");
  }
  return Status::Ok();
}

Status CheckStrip(const Project& p, int track, int strip) {
  if (Status s = CheckTrack(p, track); !s) return s;
  const Track& t = p.timeline.tracks[track];
  if (strip < 0 || strip >= static_cast<int>(t.strips.size())) {
    return Status::Error("timeline track '" + t.name + "' has no strip " + std::to_string(strip) +
                         " (it has " + Count(t.strips.size(), "strip") + ")");
  }
  return Status::Ok();
}

Status CheckNewStrip(const Project& p, const ClipStrip& strip) {
  if (p.FindClip(strip.clip) < 0) return Status::Error("clip '" + strip.clip + "' does not exist");
  if (Status s = ValidateStrip(strip); !s) {
    return Status::Error("strip of clip '" + strip.clip + "': " + s.message());
  }
  return Status::Ok();
}

Status CheckClipNumbers(const std::string& name, float duration, float frame_rate) {
  Clip numbers;
  numbers.name = name;
  numbers.duration = duration;
  numbers.frame_rate = frame_rate;
  return ValidateClip(numbers, Skeleton());
}

Status CheckWeight(float weight) {
  if (!(weight >= 0.0f && weight <= 1.0f)) {
    return Status::Error("weight " + Num(weight) + " must lie in [0, 1]");
  }
  return Status::Ok();
}

Status CheckCurve(const Curve& curve) {
  if (curve.IsSampled()) return Status::Ok();  // finite and ordered by construction
  for (int i = 0; i < curve.KeyCount(); ++i) {
    if (!FiniteKey(curve.key(i)))
      return Status::Error("key " + std::to_string(i) + " is not finite");
    if (i > 0 && !(curve.key(i).time > curve.key(i - 1).time)) {
      return Status::Error("key " + std::to_string(i) + " at " + Num(curve.key(i).time) +
                           " s does not come after key " + std::to_string(i - 1));
    }
  }
  return Status::Ok();
}

int SortedInsertIndex(const std::vector<ClipStrip>& strips, float start) {
  const auto it = std::upper_bound(strips.begin(), strips.end(), start,
                                   [](float s, const ClipStrip& strip) { return s < strip.start; });
  return static_cast<int>(it - strips.begin());
}

Status Failed(const char* action, const Status& why) {
  return Status::Error(std::string(action) + ": " + why.message());
}

}  // namespace kinevo::core::command_detail
