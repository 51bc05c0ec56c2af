// The MoGen generator as the pose pipeline's stage 4 (ui/pose/pose_pipeline.h):
// released DOFs are completed by a trained learn::mogen::Generator.
//
// PoseCompleter::Complete must keep no state between calls (a step is
// previewed before it is committed), so each call starts from a copy of the
// trained memory, replays the last `context` committed steps of the
// pipeline's history into it with every DOF driven (so its recent frames
// are exactly what was shown), then steps once with the DOFs that are not
// released driven and takes the released ones from the result. The output
// therefore depends only on the memory, the recent history and the inputs:
// the same calls give the same poses. A step costs context + 1 generator
// steps and a copy of the memory.
//
// Headless: core and learn only.
#pragma once

#include <memory>

#include "learn/mogen/generator.h"
#include "learn/mogen/pose_channels.h"
#include "ui/pose/pose_pipeline.h"

namespace kinevo::ui {

class MogenCompleter final : public PoseCompleter {
 public:
  // `trained` was made for `skeleton`'s channels (learn::mogen::ChannelsFor;
  // asserted by count). context >= 1 steps are replayed per call.
  MogenCompleter(std::shared_ptr<const learn::mogen::Generator> trained,
                 const core::Skeleton& skeleton, int context = 6);

  void Complete(std::span<const PoseStep> history, std::span<const uint8_t> driven,
                std::span<const uint8_t> released, double time,
                std::span<float> pose) const override;

 private:
  std::shared_ptr<const learn::mogen::Generator> trained_;
  learn::mogen::PoseChannels layout_;
  int context_;
};

}  // namespace kinevo::ui
