#include "assets/motions/clip_builder.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace kinevo::assets {
namespace {

constexpr float kSameTime = 1e-5f;

core::Key ToKey(float time, float value, const Segment& segment) {
  if (segment.interpolation == core::Interpolation::kEasing) {
    return core::MakeEasedKey(time, value, segment.easing);
  }
  return core::MakeKey(time, value, segment.interpolation);
}

}  // namespace

core::Curve MakeCurve(std::vector<std::pair<float, float>> times_values,
                      std::vector<Segment> segments, float cycle_duration) {
  assert(times_values.size() == segments.size());
  std::vector<core::Key> keys;
  keys.reserve(times_values.size() + 1);
  for (size_t i = 0; i < times_values.size(); ++i) {
    keys.push_back(ToKey(times_values[i].first, times_values[i].second, segments[i]));
  }
  std::stable_sort(keys.begin(), keys.end(),
                   [](const core::Key& a, const core::Key& b) { return a.time < b.time; });
  const bool cycle = cycle_duration > 0.0f && !keys.empty();
  if (cycle) {
    // The cycle starts at 0: a channel first keyed later holds its first value
    // from 0 (the loop then closes on that value).
    if (keys.front().time > kSameTime) {
      core::Key start = keys.front();
      start.time = 0.0f;
      keys.insert(keys.begin(), start);
    }
    // Drop keys at or past the period, then close with a copy of key 0.
    while (keys.size() > 1 && keys.back().time > cycle_duration - kSameTime) keys.pop_back();
    core::Key end = keys.front();
    end.time = cycle_duration;
    keys.push_back(end);
  }
  core::Curve curve(std::move(keys));
  // Under cycle extrapolation the auto-clamped handles of the end keys see
  // their neighbours across the wrap, so both ends get the same slope.
  if (cycle) curve.set_extrapolation(core::Extrapolation::kCycle);
  return curve;
}

ClipBuilder::ClipBuilder(std::string name, std::string character, const core::Skeleton& skeleton,
                         float duration, bool loop, float frame_rate)
    : name_(std::move(name)),
      character_(std::move(character)),
      skeleton_(skeleton),
      duration_(duration),
      loop_(loop),
      frame_rate_(frame_rate) {
  assert(duration > 0.0f && frame_rate > 0.0f);
}

void ClipBuilder::Key(std::string_view dof, float time, float value, Segment segment) {
  auto it = std::find_if(channels_.begin(), channels_.end(),
                         [&](const PendingChannel& c) { return c.target == dof; });
  if (it == channels_.end()) {
    channels_.push_back({std::string(dof), {}});
    it = channels_.end() - 1;
  }
  for (PendingKey& key : it->keys) {
    if (std::abs(key.time - time) < kSameTime) {
      key = {time, value, segment};
      return;
    }
  }
  it->keys.push_back({time, value, segment});
}

void ClipBuilder::KeyIfPresent(std::string_view dof, float time, float value, Segment segment) {
  if (Has(dof)) Key(dof, time, value, segment);
}

void ClipBuilder::Pose(float time, std::initializer_list<std::pair<std::string_view, float>> values,
                       Segment segment) {
  for (const auto& [dof, value] : values) Key(dof, time, value, segment);
}

core::Curve ClipBuilder::BuildCurve(const PendingChannel& pending) const {
  std::vector<std::pair<float, float>> times_values;
  std::vector<Segment> segments;
  for (const PendingKey& key : pending.keys) {
    times_values.emplace_back(key.time, key.value);
    segments.push_back(key.segment);
  }
  return MakeCurve(std::move(times_values), std::move(segments), loop_ ? duration_ : 0.0f);
}

float ClipBuilder::Evaluate(std::string_view dof, float time) const {
  for (const PendingChannel& pending : channels_) {
    if (pending.target == dof) return BuildCurve(pending).Evaluate(time);
  }
  return 0.0f;
}

core::Clip ClipBuilder::Build() const {
  core::Clip clip;
  clip.name = name_;
  clip.character = character_;
  clip.duration = duration_;
  clip.frame_rate = frame_rate_;
  clip.loop = loop_;
  for (const PendingChannel& pending : channels_) {
    core::Channel channel;
    channel.target = pending.target;
    channel.kind = core::ChannelKind::kDof;
    channel.curve = BuildCurve(pending);
    clip.channels.push_back(std::move(channel));
  }
  return clip;
}

}  // namespace kinevo::assets
