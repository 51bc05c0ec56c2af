#include "learn/mogen/pose_channels.h"

#include <algorithm>
#include <cmath>

namespace kinevo::learn::mogen {

PoseChannels ChannelsFor(const core::Skeleton& skeleton) {
  PoseChannels layout;
  for (int d = 0; d < skeleton.DofCount(); ++d) {
    const core::Dof& dof = skeleton.dof(d);
    const bool rotation = core::IsRotation(dof.kind);
    const bool velocity =
        dof.joint == 0 && !rotation &&
        (dof.kind == core::DofKind::kTranslateX || dof.kind == core::DofKind::kTranslateZ);
    DimChannel c;
    c.name = velocity ? dof.name + "/step" : dof.name;
    c.tolerance = rotation ? 0.5f * 3.14159265f / 180.0f : (velocity ? 5e-4f : 5e-3f);
    layout.channels.push_back(std::move(c));
    layout.velocity.push_back(velocity ? 1 : 0);
    layout.rotation.push_back(rotation ? 1 : 0);
  }
  return layout;
}

core::Status CheckChannels(const PoseChannels& expected, const std::vector<DimChannel>& memory) {
  if (memory.size() != expected.channels.size()) {
    return core::Status::Error("the memory has " + std::to_string(memory.size()) +
                               " channels, the character " +
                               std::to_string(expected.channels.size()));
  }
  for (size_t i = 0; i < memory.size(); ++i) {
    if (memory[i].name != expected.channels[i].name) {
      return core::Status::Error("channel " + std::to_string(i) + " is \"" + memory[i].name +
                                 "\", the character's is \"" + expected.channels[i].name + "\"");
    }
  }
  return core::Status::Ok();
}

std::vector<float> DimFrames(const PoseChannels& layout, const core::BakedClip& clip, double step) {
  const int frames = clip.frame_count();
  const size_t n = static_cast<size_t>(layout.size());
  std::vector<float> out;
  if (frames == 0 || n == 0 || static_cast<size_t>(clip.dof_count()) < n) return out;
  const double duration = (frames - 1) / static_cast<double>(clip.frame_rate());
  const int count = static_cast<int>(std::floor(duration / step + 1e-9)) + 1;
  out.resize(static_cast<size_t>(count) * n);
  std::vector<float> previous(n, 0.0f);
  for (int k = 0; k < count; ++k) {
    const double f = std::min(k * step * clip.frame_rate(), static_cast<double>(frames - 1));
    const int f0 = static_cast<int>(std::floor(f));
    const int f1 = std::min(f0 + 1, frames - 1);
    const float a = static_cast<float>(f - f0);
    for (size_t i = 0; i < n; ++i) {
      const float v =
          clip.at(f0, static_cast<int>(i)) * (1.0f - a) + clip.at(f1, static_cast<int>(i)) * a;
      out[static_cast<size_t>(k) * n + i] =
          layout.velocity[i] != 0 ? (k == 0 ? 0.0f : v - previous[i]) : v;
      previous[i] = v;
    }
  }
  return out;
}

std::vector<float> PosesFromDim(const PoseChannels& layout, std::span<const float> frames,
                                std::span<const float> start) {
  const size_t n = static_cast<size_t>(layout.size());
  std::vector<float> poses(frames.size());
  std::vector<float> position(start.begin(), start.end());
  position.resize(n, 0.0f);
  for (size_t k = 0; k * n < frames.size(); ++k) {
    for (size_t i = 0; i < n; ++i) {
      const float v = frames[k * n + i];
      if (layout.velocity[i] != 0) {
        position[i] += v;
        poses[k * n + i] = position[i];
      } else {
        poses[k * n + i] = v;
      }
    }
  }
  return poses;
}

core::Expected<std::vector<uint8_t>> DrivenMask(const core::Skeleton& skeleton,
                                                const std::vector<std::string>& names) {
  std::vector<uint8_t> mask(static_cast<size_t>(skeleton.DofCount()), 0);
  for (const std::string& name : names) {
    if (const int j = skeleton.FindJoint(name); j >= 0) {
      for (int d = 0; d < skeleton.DofCount(); ++d) {
        if (skeleton.dof(d).joint == j) mask[static_cast<size_t>(d)] = 1;
      }
    } else if (const int d = skeleton.FindDof(name); d >= 0) {
      mask[static_cast<size_t>(d)] = 1;
    } else {
      return core::Status::Error("\"" + name + "\" is neither a joint nor a DOF of the character");
    }
  }
  return mask;
}

core::Clip ClipFromPoses(const core::Skeleton& skeleton, std::span<const float> poses, double step,
                         const std::string& name, const std::string& character) {
  const size_t n = static_cast<size_t>(skeleton.DofCount());
  const size_t frames = n == 0 ? 0 : poses.size() / n;
  core::Clip clip;
  clip.name = name;
  clip.character = character;
  clip.frame_rate = static_cast<float>(1.0 / step);
  clip.duration = static_cast<float>(std::max<double>(step, (frames - 1) * step));
  for (size_t d = 0; d < n; ++d) {
    core::Channel& channel = clip.GetOrAddChannel(skeleton.dof(static_cast<int>(d)).name);
    for (size_t f = 0; f < frames; ++f) {
      channel.curve.InsertKey(core::MakeKey(static_cast<float>(f * step), poses[f * n + d],
                                            core::Interpolation::kLinear));
    }
  }
  return clip;
}

}  // namespace kinevo::learn::mogen
