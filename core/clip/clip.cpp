// Clip: channel lookup, validation, and baking into frame-major samples.
//
// A DOF channel whose curve has no keys animates nothing: Bake and SamplePose
// leave that DOF at its default, as if the channel were absent. An empty
// environment channel samples as 0 (an empty Curve's value).
#include "core/clip/clip.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "core/curve/modifier_cursor.h"

namespace kinevo::core {
namespace {

// More frames than this is a mistake (a duration typed in frames, a rate in
// milliseconds), not a motion: at 120 fps it is over two hours.
constexpr double kMaxFrames = 1'000'000.0;

std::string Quoted(std::string_view s) {
  std::string out = "\"";
  out += s;
  out += '"';
  return out;
}

std::string ClipPlace(const Clip& clip) {
  return "clip " + Quoted(clip.name);
}

std::string ChannelPlace(const Clip& clip, int c) {
  return ClipPlace(clip) + " channel " + std::to_string(c) + " (" +
         Quoted(clip.channels[c].target) + ")";
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

bool Finite(float v) {
  return std::isfinite(v);
}

Status ValidateCurve(const Clip& clip, int c) {
  const Curve& curve = clip.channels[c].curve;
  // A sampled curve's values are finite and its times strictly increasing by
  // construction; checking its keys one by one would work out every key's
  // handles (seconds on an hour of capture).
  for (int k = 0; !curve.IsSampled() && k < curve.KeyCount(); ++k) {
    const Key& key = curve.key(k);
    if (!Finite(key.time) || !Finite(key.value) || !Finite(key.left_handle.x) ||
        !Finite(key.left_handle.y) || !Finite(key.right_handle.x) || !Finite(key.right_handle.y)) {
      return Status::Error(ChannelPlace(clip, c) + ": key " + std::to_string(k) +
                           " has a time, value or handle that is not a finite number");
    }
    if (k > 0 && !(key.time > curve.key(k - 1).time)) {
      return Status::Error(ChannelPlace(clip, c) + ": key " + std::to_string(k) + " at " +
                           Number(key.time) + " s is not after key " + std::to_string(k - 1) +
                           " at " + Number(curve.key(k - 1).time) + " s");
    }
  }
  const std::vector<Modifier>& stack = clip.channels[c].modifiers;
  if (stack.size() > static_cast<size_t>(kMaxModifiers)) {
    return Status::Error(ChannelPlace(clip, c) + ": " + std::to_string(stack.size()) +
                         " modifiers exceed the limit of " + std::to_string(kMaxModifiers));
  }
  for (size_t m = 0; m < stack.size(); ++m) {
    if (std::string problem = ModifierProblem(stack[m]); !problem.empty()) {
      return Status::Error(ChannelPlace(clip, c) + ": modifier " + std::to_string(m) + " (" +
                           std::string(ModifierKindName(stack[m])) + "): " + problem);
    }
  }
  return Status::Ok();
}

}  // namespace

int Clip::FindChannel(std::string_view target, ChannelKind kind) const {
  for (size_t i = 0; i < channels.size(); ++i) {
    if (channels[i].kind == kind && channels[i].target == target) return static_cast<int>(i);
  }
  return -1;
}

Channel& Clip::GetOrAddChannel(std::string_view target, ChannelKind kind) {
  const int i = FindChannel(target, kind);
  if (i >= 0) return channels[i];
  Channel& c = channels.emplace_back();
  c.target = std::string(target);
  c.kind = kind;
  return c;
}

int Clip::FrameCount() const {
  const double frames = static_cast<double>(duration) * frame_rate;
  // Invalid clips (ValidateClip rejects them) still get a usable count.
  if (!(frames > 0.0)) return 1;
  if (frames > kMaxFrames) return static_cast<int>(kMaxFrames) + 1;
  return static_cast<int>(std::floor(frames + 0.5)) + 1;
}

Status ValidateClip(const Clip& clip, const Skeleton& skeleton) {
  if (!(clip.duration > 0.0f) || !Finite(clip.duration)) {
    return Status::Error(ClipPlace(clip) + ": duration must be a positive number of seconds, got " +
                         Number(clip.duration));
  }
  if (!(clip.frame_rate > 0.0f) || !Finite(clip.frame_rate)) {
    return Status::Error(ClipPlace(clip) + ": frame rate must be a positive number, got " +
                         Number(clip.frame_rate));
  }
  if (static_cast<double>(clip.duration) * clip.frame_rate > kMaxFrames) {
    return Status::Error(ClipPlace(clip) + ": " + Number(clip.duration) + " s at " +
                         Number(clip.frame_rate) + " fps is more than " +
                         std::to_string(static_cast<int>(kMaxFrames)) +
                         " frames; check the duration and frame rate units");
  }
  const int n = static_cast<int>(clip.channels.size());
  for (int c = 0; c < n; ++c) {
    const Channel& ch = clip.channels[c];
    if (ch.target.empty()) {
      return Status::Error(ClipPlace(clip) + " channel " + std::to_string(c) +
                           ": the target name is empty");
    }
    // Quadratic, but clips have tens of channels and this runs once per bake.
    for (int e = 0; e < c; ++e) {
      if (clip.channels[e].kind == ch.kind && clip.channels[e].target == ch.target) {
        return Status::Error(ChannelPlace(clip, c) + ": duplicate target; channel " +
                             std::to_string(e) + " already animates it");
      }
    }
    if (ch.kind == ChannelKind::kDof && skeleton.FindDof(ch.target) < 0) {
      return Status::Error(ChannelPlace(clip, c) + ": no such DOF in skeleton of " +
                           Quoted(clip.character));
    }
    if (Status s = ValidateCurve(clip, c); !s.ok()) return s;
  }
  return Status::Ok();
}

std::vector<int> ResolveDofChannels(const Clip& clip, const Skeleton& skeleton) {
  std::vector<int> dof_channel(clip.channels.size(), -1);
  for (size_t c = 0; c < clip.channels.size(); ++c) {
    if (clip.channels[c].kind == ChannelKind::kDof) {
      dof_channel[c] = skeleton.FindDof(clip.channels[c].target);
    }
  }
  return dof_channel;
}

void SamplePose(const Clip& clip, std::span<const int> dof_channel, const Skeleton& skeleton,
                float t, std::span<float> q) {
  assert(dof_channel.size() == clip.channels.size());
  assert(q.size() == static_cast<size_t>(skeleton.DofCount()));
  const std::vector<Dof>& dofs = skeleton.Dofs();
  for (size_t i = 0; i < dofs.size(); ++i) q[i] = dofs[i].default_value;
  for (size_t c = 0; c < dof_channel.size(); ++c) {
    const int dof = dof_channel[c];
    const Channel& channel = clip.channels[c];
    if (dof >= 0 && IsAnimated(channel)) q[dof] = EvaluateChannel(channel, clip.frame_rate, t);
  }
}

Expected<BakedClip> BakedClip::FromFrames(float frame_rate, int dof_count,
                                          std::vector<std::string> environment_names,
                                          std::vector<float> values) {
  if (!(frame_rate > 0.0f) || !std::isfinite(frame_rate)) {
    return Status::Error("baked clip: frame rate " + Number(frame_rate) + " must be > 0");
  }
  if (dof_count < 0) {
    return Status::Error("baked clip: DOF count " + std::to_string(dof_count) + " is negative");
  }
  const size_t channels = static_cast<size_t>(dof_count) + environment_names.size();
  if (channels == 0) return Status::Error("baked clip: expected at least one channel");
  if (values.empty() || values.size() % channels != 0) {
    return Status::Error("baked clip: " + std::to_string(values.size()) +
                         " values do not fill a whole number of frames (at least one) of " +
                         std::to_string(channels) + " channels");
  }
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return Status::Error("baked clip: frame " + std::to_string(i / channels) + " channel " +
                           std::to_string(i % channels) + " is not a finite number");
    }
  }
  BakedClip clip;
  clip.frame_count_ = static_cast<int>(values.size() / channels);
  clip.dof_count_ = dof_count;
  clip.channel_count_ = static_cast<int>(channels);
  clip.frame_rate_ = frame_rate;
  clip.environment_names_ = std::move(environment_names);
  clip.values_ = std::move(values);
  return clip;
}

Expected<BakedClip> BakedClip::WithValues(std::vector<float> values) const {
  return FromFrames(frame_rate_, dof_count_, environment_names_, std::move(values));
}

Status BakedClip::SetChannel(int channel, std::span<const float> samples) {
  if (channel < 0 || channel >= channel_count_) {
    return Status::Error("baked clip: channel " + std::to_string(channel) + " is not one of its " +
                         std::to_string(channel_count_) + " channels");
  }
  if (samples.size() != static_cast<size_t>(frame_count_)) {
    return Status::Error("baked clip: expected " + std::to_string(frame_count_) +
                         " samples for channel " + std::to_string(channel) + ", got " +
                         std::to_string(samples.size()));
  }
  // One pass the compiler vectorises (an exponent of all ones is an
  // infinity or a NaN); the frame is looked for only when one is there. The
  // GA calls this for every evolved DOF of every genome.
  uint32_t non_finite = 0;
  for (const float v : samples) {
    non_finite |= static_cast<uint32_t>((std::bit_cast<uint32_t>(v) & 0x7f800000u) == 0x7f800000u);
  }
  for (size_t f = 0; non_finite != 0 && f < samples.size(); ++f) {
    if (!std::isfinite(samples[f])) {
      return Status::Error("baked clip: frame " + std::to_string(f) + " channel " +
                           std::to_string(channel) + " is not a finite number");
    }
  }
  float* column = values_.data() + channel;
  const size_t stride = static_cast<size_t>(channel_count_);
  for (size_t f = 0; f < samples.size(); ++f) column[f * stride] = samples[f];
  return Status::Ok();
}

Expected<BakedClip> Bake(const Clip& clip, const Skeleton& skeleton) {
  if (Status s = ValidateClip(clip, skeleton); !s.ok()) return s;

  BakedClip baked;
  baked.frame_count_ = clip.FrameCount();
  baked.dof_count_ = skeleton.DofCount();
  baked.frame_rate_ = clip.frame_rate;

  // Resolve every channel to its column once; the sampling loop below does no
  // lookups and no allocation.
  struct Source {
    int column;
    const Channel* channel;
  };
  std::vector<Source> sources;
  sources.reserve(clip.channels.size());
  for (const Channel& ch : clip.channels) {
    if (ch.kind == ChannelKind::kDof) {
      if (IsAnimated(ch)) sources.push_back({skeleton.FindDof(ch.target), &ch});
    } else {
      const int column = baked.dof_count_ + static_cast<int>(baked.environment_names_.size());
      baked.environment_names_.push_back(ch.target);
      sources.push_back({column, &ch});
    }
  }
  baked.channel_count_ = baked.dof_count_ + static_cast<int>(baked.environment_names_.size());
  // Writing each frame's columns in ascending order keeps the stores sequential.
  std::sort(sources.begin(), sources.end(),
            [](const Source& a, const Source& b) { return a.column < b.column; });
  // Plain keyed channels sample with a cursor; modified ones with a
  // ModifierCursor's batch (the stack's set-up done once, results within 1e-6
  // of EvaluateChannel).
  std::vector<CurveCursor> cursors;
  std::vector<int> columns;
  std::vector<ModifierCursor> modified;
  std::vector<int> modified_columns;
  cursors.reserve(sources.size());
  columns.reserve(sources.size());
  for (const Source& s : sources) {
    if (s.channel->modifiers.empty()) {
      cursors.emplace_back(s.channel->curve);
      columns.push_back(s.column);
    } else {
      modified.emplace_back(s.channel->curve, s.channel->modifiers, clip.frame_rate);
      modified_columns.push_back(s.column);
    }
  }

  // Defaults: the rest pose for DOFs, 0 for environment channels.
  std::vector<float> defaults(baked.channel_count_, 0.0f);
  for (int i = 0; i < baked.dof_count_; ++i) defaults[i] = skeleton.dof(i).default_value;

  const size_t cc = static_cast<size_t>(baked.channel_count_);
  baked.values_.resize(static_cast<size_t>(baked.frame_count_) * cc);
  const double rate = clip.frame_rate;
  const float duration = clip.duration;
  const size_t source_count = cursors.size();
  std::vector<float> times(static_cast<size_t>(baked.frame_count_));
  for (int f = 0; f < baked.frame_count_; ++f) {
    float* row = baked.values_.data() + static_cast<size_t>(f) * cc;
    if (cc > 0) std::memcpy(row, defaults.data(), cc * sizeof(float));
    const float t = std::min(static_cast<float>(f / rate), duration);
    times[f] = t;
    for (size_t k = 0; k < source_count; ++k) row[columns[k]] = cursors[k].Evaluate(t);
  }
  // A modified channel's frames in one batch (one pass per modifier), then
  // scattered into its column.
  std::vector<float> column(times.size());
  for (size_t k = 0; k < modified.size(); ++k) {
    modified[k].Evaluate(times, column);
    float* out = baked.values_.data() + modified_columns[k];
    for (size_t f = 0; f < column.size(); ++f) out[f * cc] = column[f];
  }
  return baked;
}

}  // namespace kinevo::core
