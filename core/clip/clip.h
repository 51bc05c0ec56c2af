// Clip: the editable motion — a named set of curves over a skeleton's DOFs and
// over environment channels (target position, box height, a behaviour
// command...), so that the seed's DIM space D = E ∪ C is one list of scalar
// channels. BakedClip: the same motion sampled into one flat frame-major
// array that FK, features, fitness and rendering read (as in ozz-animation,
// editable and baked data are separate types and the baker validates once).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/curve/curve.h"
#include "core/curve/modifier.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

enum class ChannelKind { kDof, kEnvironment };

struct Channel {
  // For kDof: the DOF's name in the skeleton ("l_knee.rx"). For kEnvironment:
  // the channel's own name ("box.height").
  std::string target;
  ChannelKind kind = ChannelKind::kDof;
  Curve curve;
  // Applied over the keys in order (core/curve/modifier.h); empty for a
  // plain keyed channel. Everything that samples the channel sees the result.
  std::vector<Modifier> modifiers;

  bool operator==(const Channel&) const = default;
};

// The channel's value at t: its keys, then its modifier stack (the stepped
// modifier counts frames at `frame_rate`).
inline float EvaluateChannel(const Channel& channel, float frame_rate, float t) {
  return channel.modifiers.empty()
             ? channel.curve.Evaluate(t)
             : EvaluateModified(channel.curve, channel.modifiers, frame_rate, t);
}
// True when the channel drives its target: it has keys or modifiers. A DOF
// channel that does not holds the DOF's default.
inline bool IsAnimated(const Channel& channel) {
  return !channel.curve.empty() || !channel.modifiers.empty();
}

struct Clip {
  std::string name;          // unique in a project
  std::string character;     // name of the character whose skeleton the DOF channels address
  float duration = 1.0f;     // seconds, > 0; the clip plays over [0, duration]
  float frame_rate = 30.0f;  // frames per second, > 0
  bool loop = false;         // the motion is a cycle: frame 0 follows the last frame
  // The motion class the animator gave the clip ("kick", "walk") for
  // training the project's classifier (session/learning); "" = unlabelled.
  std::string label;
  // The animator's own rating of how the motion feels, 1..5 (the thesis's
  // Feel, §3.4); 0 = not rated.
  int feel = 0;
  std::vector<Channel> channels;

  // Index of the channel with this target and kind, -1 if absent.
  int FindChannel(std::string_view target, ChannelKind kind = ChannelKind::kDof) const;
  // Returns the channel for target, adding an empty one if absent.
  Channel& GetOrAddChannel(std::string_view target, ChannelKind kind = ChannelKind::kDof);
  // Number of frames sampled by Bake: floor(duration * frame_rate + 0.5) + 1
  // (both ends included), so a 1 s clip at 30 fps has 31 frames.
  int FrameCount() const;

  bool operator==(const Clip&) const = default;
};

// Checks the clip against its skeleton: positive duration and rate, unique
// channel targets, and every DOF channel names a DOF of the skeleton.
Status ValidateClip(const Clip& clip, const Skeleton& skeleton);

// Frame-major samples: frame f's channels are values()[f * channel_count() ...].
// Channels 0 .. dof_count()-1 are the skeleton's DOFs in DOF-index order (a
// DOF the clip does not animate holds its default); the clip's environment
// channels follow in clip order.
//
// Read-only runtime data, as ozz-animation's Animation: only Bake (from a
// Clip) and FromFrames (from samples made directly: a capture, a dataset, an
// augmentation) make one, and both validate, so readers may assume
// values().size() == frame_count() * channel_count(), every value finite and
// frame_rate() > 0. The default-constructed clip is empty (no frames, no
// channels), for containers that need a default.
class BakedClip {
 public:
  BakedClip() = default;

  // A clip of `values.size() / channel_count` frames, where channel_count =
  // dof_count + environment_names.size(). Fails, leaving nothing half made,
  // unless frame_rate is finite and > 0, 0 <= dof_count, there is at least one
  // channel and one frame, values fill whole frames, and every value is
  // finite. Messages start "baked clip: " for the caller to prefix its place.
  static Expected<BakedClip> FromFrames(float frame_rate, int dof_count,
                                        std::vector<std::string> environment_names,
                                        std::vector<float> values);
  // The same channels and rate with new samples (any whole number of
  // frames), checked as FromFrames checks them: for producers that transform
  // a clip (time warps, mirroring, windows).
  Expected<BakedClip> WithValues(std::vector<float> values) const;
  // Overwrites one channel's samples in place (samples.size() ==
  // frame_count(), every value finite), for the GA's candidate buffer, which
  // rewrites its evolved DOFs once per genome. On a bad input it returns the
  // error and changes nothing.
  Status SetChannel(int channel, std::span<const float> samples);

  int frame_count() const { return frame_count_; }
  int dof_count() const { return dof_count_; }
  // dof_count() + environment_names().size().
  int channel_count() const { return channel_count_; }
  // Frames per second, > 0; frame f is at f / frame_rate() seconds.
  float frame_rate() const { return frame_rate_; }
  const std::vector<std::string>& environment_names() const { return environment_names_; }
  // frame_count() * channel_count() values, frame-major.
  const std::vector<float>& values() const { return values_; }

  std::span<const float> Frame(int f) const {
    return {values_.data() + static_cast<size_t>(f) * channel_count_,
            static_cast<size_t>(channel_count_)};
  }
  std::span<const float> Pose(int f) const { return Frame(f).first(dof_count_); }
  float at(int frame, int channel) const {
    return values_[static_cast<size_t>(frame) * channel_count_ + channel];
  }

 private:
  friend Expected<BakedClip> Bake(const Clip& clip, const Skeleton& skeleton);

  int frame_count_ = 0;
  int dof_count_ = 0;
  int channel_count_ = 0;
  float frame_rate_ = 30.0f;
  std::vector<std::string> environment_names_;
  std::vector<float> values_;
};

// Samples every channel at frames t_f = min(f / frame_rate, duration) with
// CurveCursor (sequential, O(1) amortised per sample). Fails with the same
// messages as ValidateClip.
Expected<BakedClip> Bake(const Clip& clip, const Skeleton& skeleton);

// Samples one pose at time t into q (size skeleton.DofCount()): defaults for
// DOFs the clip does not animate. `dof_channel[i]` maps each channel to its DOF
// index or -1 (from ResolveDofChannels) so repeated sampling does no lookups.
std::vector<int> ResolveDofChannels(const Clip& clip, const Skeleton& skeleton);
void SamplePose(const Clip& clip, std::span<const int> dof_channel, const Skeleton& skeleton,
                float t, std::span<float> q);

}  // namespace kinevo::core
