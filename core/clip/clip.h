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
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

enum class ChannelKind { kDof, kEnvironment };

struct Channel {
  // For kDof: the DOF's name in the skeleton ("l_knee.rx"). For kEnvironment:
  // the channel's own name ("box.height").
  std::string target;
  ChannelKind kind = ChannelKind::kDof;
  Curve curve;

  bool operator==(const Channel&) const = default;
};

struct Clip {
  std::string name;          // unique in a project
  std::string character;     // name of the character whose skeleton the DOF channels address
  float duration = 1.0f;     // seconds, > 0; the clip plays over [0, duration]
  float frame_rate = 30.0f;  // frames per second, > 0
  bool loop = false;         // the motion is a cycle: frame 0 follows the last frame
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

// Frame-major samples: frame f's channels are values[f * channel_count ...].
// Channels 0 .. dof_count-1 are the skeleton's DOFs in DOF-index order (a DOF
// the clip does not animate holds its default); the clip's environment
// channels follow in clip order.
struct BakedClip {
  int frame_count = 0;
  int dof_count = 0;
  int channel_count = 0;  // dof_count + number of environment channels
  float frame_rate = 30.0f;
  std::vector<std::string> environment_names;
  std::vector<float> values;  // frame_count * channel_count

  std::span<const float> Frame(int f) const {
    return {values.data() + static_cast<size_t>(f) * channel_count,
            static_cast<size_t>(channel_count)};
  }
  std::span<const float> Pose(int f) const { return Frame(f).first(dof_count); }
  float at(int frame, int channel) const {
    return values[static_cast<size_t>(frame) * channel_count + channel];
  }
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
