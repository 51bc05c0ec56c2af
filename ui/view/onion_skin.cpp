#include "ui/view/onion_skin.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace kinevo::ui {
namespace {

// Float slack when comparing times built from frame counts.
constexpr float kTimeSlack = 1e-4f;

float Alpha(const OnionSkinOptions& o, int rank, int count) {
  return o.opacity * (1.0f - static_cast<float>(rank - 1) / static_cast<float>(count));
}

bool Wanted(const core::Channel& channel, std::span<const std::string> dofs) {
  if (channel.kind != core::ChannelKind::kDof) return dofs.empty();
  return dofs.empty() || std::find(dofs.begin(), dofs.end(), channel.target) != dofs.end();
}

void AddClipKeys(const core::Clip& clip, std::span<const std::string> dofs,
                 std::vector<float>& out) {
  for (const core::Channel& channel : clip.channels) {
    if (!Wanted(channel, dofs)) continue;
    for (int k = 0; k < channel.curve.KeyCount(); ++k) {
      if (out.size() >= kMaxKeyTimes) return;
      out.push_back(channel.curve.KeyTime(k));
    }
  }
}

// The clip's keys as timeline times inside the strip: timeline time
// start + (k - offset + n * duration) / speed for every pass n of a looping
// strip, once for a held one.
void AddStripKeys(const core::ClipStrip& strip, const core::Clip& clip,
                  std::span<const std::string> dofs, std::vector<float>& out) {
  std::vector<float> keys;
  AddClipKeys(clip, dofs, keys);
  if (keys.empty() || !(strip.speed > 0.0f) || !(clip.duration > 0.0f)) return;
  // Clip time runs over [offset, offset + length * speed] in the strip.
  const double first = strip.offset, last = strip.offset + strip.length * strip.speed;
  const double period = clip.duration;
  const double n0 = strip.loop_clip ? std::floor(first / period) : 0.0;
  const double n1 = strip.loop_clip ? std::floor(last / period) : 0.0;
  for (double n = n0; n <= n1; n += 1.0) {
    for (float k : keys) {
      const double clip_time = k + n * period;
      if (clip_time < first - kTimeSlack || clip_time > last + kTimeSlack) continue;
      if (out.size() >= kMaxKeyTimes) return;
      out.push_back(static_cast<float>(strip.start + (clip_time - first) / strip.speed));
    }
  }
}

// Whether `source` moves its character at all: the clip it plays, or a
// timeline track of the character's with a strip.
bool Animates(const PoseSource& source) {
  if (source.clip != nullptr) return true;
  if (source.timeline == nullptr) return false;
  for (const core::Track& track : source.timeline->tracks) {
    if (!track.mute && track.character == source.character && !track.strips.empty()) return true;
  }
  return false;
}

}  // namespace

std::vector<GhostTime> OnionSkinTimes(const OnionSkinOptions& o, float time, const ViewRange& range,
                                      std::span<const float> key_times) {
  std::vector<GhostTime> out;
  const int before = std::clamp(o.before, 0, kMaxGhostsPerSide);
  const int after = std::clamp(o.after, 0, kMaxGhostsPerSide);
  if (!(range.frame_rate > 0.0f)) return out;
  const float lo = range.start - kTimeSlack, hi = range.end + kTimeSlack;
  if (o.keyed) {
    const float half_frame = 0.5f / range.frame_rate;
    // Keys inside the range, sorted: the candidates.
    const auto first = std::lower_bound(key_times.begin(), key_times.end(), lo);
    const auto last = std::upper_bound(key_times.begin(), key_times.end(), hi);
    const std::span<const float> keys(first, last);
    const size_t n = keys.size();
    if (n == 0) return out;
    // The latest keys before the playhead (nearest first), then, looping,
    // the range's last keys; the earliest after it, then the first ones.
    const size_t below = static_cast<size_t>(
        std::lower_bound(keys.begin(), keys.end(), time - half_frame) - keys.begin());
    const size_t above = static_cast<size_t>(
        std::upper_bound(keys.begin(), keys.end(), time + half_frame) - keys.begin());
    // Keys within half a frame of the playhead: [below, above).
    const size_t others = n - (above - below);
    const size_t reach_before = range.loop ? others : below;
    const size_t reach_after = range.loop ? others : n - above;
    for (int rank = 1; rank <= before && static_cast<size_t>(rank) <= reach_before; ++rank) {
      // below - rank, wrapping past 0 to the end (the playhead's own skipped).
      const size_t back = static_cast<size_t>(rank);
      const size_t k = back <= below ? below - back : n - (back - below);
      out.push_back({keys[k], rank, true, Alpha(o, rank, before)});
    }
    for (int rank = 1; rank <= after && static_cast<size_t>(rank) <= reach_after; ++rank) {
      const size_t ahead = static_cast<size_t>(rank) - 1;
      const size_t k = above + ahead < n ? above + ahead : ahead - (n - above);
      out.push_back({keys[k], rank, false, Alpha(o, rank, after)});
    }
    return out;
  }
  const int step = std::clamp(o.step, 1, kMaxGhostStep);
  const float length = range.end - range.start;
  const bool wrap = range.loop && length > 0.0f;
  // Looping, a time past an end comes back in from the other (fmod: a range
  // shorter than the ghosts' reach wraps more than once).
  auto wrapped = [&](float t) {
    if (!wrap || (t >= lo && t <= hi)) return t;
    float u = std::fmod(t - range.start, length);
    if (u < 0.0f) u += length;
    return range.start + u;
  };
  for (int rank = 1; rank <= before; ++rank) {
    const float t = wrapped(time - static_cast<float>(rank * step) / range.frame_rate);
    if (t < lo) break;
    out.push_back({std::clamp(t, range.start, range.end), rank, true, Alpha(o, rank, before)});
  }
  for (int rank = 1; rank <= after; ++rank) {
    const float t = wrapped(time + static_cast<float>(rank * step) / range.frame_rate);
    if (t > hi) break;
    out.push_back({std::clamp(t, range.start, range.end), rank, false, Alpha(o, rank, after)});
  }
  return out;
}

std::vector<float> SourceKeyTimes(const PoseSource& source, std::span<const std::string> dofs) {
  std::vector<float> out;
  if (source.clip != nullptr) {
    AddClipKeys(*source.clip, dofs, out);
  } else if (source.timeline != nullptr) {
    for (const core::Track& track : source.timeline->tracks) {
      if (track.mute || track.character != source.character) continue;
      for (const core::ClipStrip& strip : track.strips) {
        for (const core::Clip& clip : source.clips) {
          if (clip.name == strip.clip) AddStripKeys(strip, clip, dofs, out);
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end(),
                        [](float a, float b) { return std::abs(a - b) < kTimeSlack; }),
            out.end());
  return out;
}

void AddOnionSkin(const core::Project& project, const core::Clip* current_clip,
                  const ViewRange& range, float time, int selected_character,
                  const OnionSkinOptions& options, ViewportOverlays* overlays) {
  if (!options.enabled) return;
  const auto& chars = project.scene.characters;
  for (int c = 0; c < static_cast<int>(chars.size()); ++c) {
    if (options.selected_only && c != selected_character) continue;
    const core::Character& ch = chars[c];
    if (ch.node < 0 || !project.scene.nodes[ch.node].visible) continue;
    const PoseSource source = SourceFor(project, current_clip, c);
    if (!Animates(source)) continue;
    const std::vector<float> keys = options.keyed ? SourceKeyTimes(source) : std::vector<float>{};
    std::vector<GhostTime> times = OnionSkinTimes(options, time, range, keys);
    // Farthest first: the translucent ghosts then blend from the far ones
    // towards the near ones, as Blender stacks them.
    std::stable_sort(times.begin(), times.end(),
                     [](const GhostTime& a, const GhostTime& b) { return a.rank > b.rank; });
    for (auto it = times.begin(); it != times.end(); ++it) {
      Ghost ghost;
      ghost.character = c;
      EvaluateSource(ch.skeleton, source, it->time, ghost.pose);
      const glm::vec3 rgb = it->past ? options.past_color : options.future_color;
      ghost.color = glm::vec4(rgb, it->alpha);
      overlays->ghosts.push_back(std::move(ghost));
    }
  }
}

}  // namespace kinevo::ui
