// The interface every motion completer of learn/mogen shares: the MoGen
// generator (generator.h) and its baselines (baselines.h), so the CLI, the
// accuracy evaluation and the editor switch between them freely.
//
// A completer works in the DIM space D = E ∪ C (DESIGN §6): N scalar
// channels (character DOFs, environment dimensions) sampled at a fixed step
// ΔT. Each step the caller may Observe() the user's values, then Step()
// commits the frame at Tc + ΔT: a channel the user drives at that step takes
// the user's value exactly (the override always wins), every other channel
// takes the completer's own value. Predict(n) imagines the next n frames
// with no channel driven (the paper's imagery loop) without committing
// anything, for the draw-ahead ghost.
//
// Completers are deterministic: the same calls give the same frames, bit for
// bit. They are not thread-safe; use one per thread.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace kinevo::learn::mogen {

class Completer {
 public:
  virtual ~Completer() = default;

  // N, fixed at construction.
  virtual int channel_count() const = 0;
  // "mogen", "hold", "linear", "nearest".
  virtual std::string_view name() const = 0;

  // The user's values for the next step: frame[i] is used where driven[i]
  // is 1 and ignored elsewhere. Both spans have channel_count() entries
  // (asserted). Without an Observe() since the last Step(), no channel is
  // driven (autopilot).
  virtual void Observe(std::span<const float> frame, std::span<const uint8_t> driven) = 0;
  // Commits the frame at Tc + ΔT and returns it (channel_count() values).
  // The very first step has no history: undriven channels are 0 there.
  virtual std::span<const float> Step() = 0;
  // The next n frames (n * channel_count() values, frame-major) with no
  // input, starting from the committed history; commits nothing. Empty
  // before the first Step(). The first frame is exactly what Step() would
  // commit with no input. Later frames may be a cheaper imagery than n
  // Steps: the generator replays the simulations its last step selected
  // instead of re-deciding on every imagined frame (30 decisions cost 30
  // steps, too slow for a ghost drawn every frame; generator.h), the
  // baselines do run their step n times.
  virtual std::vector<float> Predict(int n) const = 0;
  // Steps committed so far.
  virtual int64_t step_count() const = 0;
};

}  // namespace kinevo::learn::mogen
