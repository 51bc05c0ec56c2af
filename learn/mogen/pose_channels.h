// A character's poses as DIM channels (DESIGN §6: D = E ∪ C), for the CLI,
// the evaluation and the editor's completer.
//
// One channel per DOF, in DOF order, except the root's horizontal
// translations (the first joint's X and Z), which become their change per
// step ("hips.tx/step"): the paper (§4.1) feeds the root's velocities to the
// generator, and a walk's position never recurs, so as values they would
// never match anything. The vertical translation and every rotation stay
// values. Tolerances: 0.5 degree for rotations, 5 mm for translations,
// 0.5 mm per step for velocities.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"
#include "learn/mogen/generator.h"

namespace kinevo::learn::mogen {

struct PoseChannels {
  std::vector<DimChannel> channels;  // one per DOF, named after it
  std::vector<uint8_t> velocity;     // 1: the DOF's change per step
  std::vector<uint8_t> rotation;     // 1: a rotational DOF (radians)

  int size() const { return static_cast<int>(channels.size()); }
};

PoseChannels ChannelsFor(const core::Skeleton& skeleton);

// Fails, naming the first difference, when a memory's channels are not
// this skeleton's ("channel 3 is \"l_knee.rx\", the character's DOF 3 is
// \"l_hip.rx\"").
core::Status CheckChannels(const PoseChannels& expected, const std::vector<DimChannel>& memory);

// The clip resampled every `step` seconds (linear between its frames) as
// DIM frames, frame-major; the first frame's velocities are 0.
std::vector<float> DimFrames(const PoseChannels& layout, const core::BakedClip& clip, double step);
inline int DimFrameCount(const PoseChannels& layout, std::span<const float> frames) {
  return layout.size() == 0 ? 0 : static_cast<int>(frames.size()) / layout.size();
}

// Poses (DOF values, frame-major) from DIM frames: velocity channels are
// summed from `start` (the pose before the first frame).
std::vector<float> PosesFromDim(const PoseChannels& layout, std::span<const float> frames,
                                std::span<const float> start);

// 1 for every channel whose DOF moves one of the named joints, or is named
// itself ("hips", "r_elbow", "l_knee.rx"). Fails naming the first name that
// is neither a joint nor a DOF of the skeleton.
core::Expected<std::vector<uint8_t>> DrivenMask(const core::Skeleton& skeleton,
                                                const std::vector<std::string>& names);

// A clip with a linear key per frame on every DOF, at `step` seconds apart.
core::Clip ClipFromPoses(const core::Skeleton& skeleton, std::span<const float> poses, double step,
                         const std::string& name, const std::string& character);

}  // namespace kinevo::learn::mogen
