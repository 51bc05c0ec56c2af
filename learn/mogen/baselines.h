// The baselines MoGen is measured against (DESIGN §6, docs/MOGEN.md), in the
// same Completer interface so that the CLI, the evaluation and the editor
// switch between them and the generator:
//   hold     an undriven channel keeps its last value.
//   linear   an undriven channel continues its last step's velocity.
//   nearest  motion matching over the same history: the last `window`
//            frames of the channels the user drives (all channels in
//            autopilot) are compared with every earlier window, and the
//            undriven channels continue the k best matches' next frames,
//            weighted by 1 / (distance + epsilon).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "learn/mogen/completer.h"

namespace kinevo::learn::mogen {

// What the three baselines share: the committed frames (a bounded ring),
// the user's input, and the Observe/Step/Predict bookkeeping. Subclasses say
// how an undriven channel continues.
class BaselineCompleter : public Completer {
 public:
  // `capacity`: frames of history kept (>= 2; the oldest are forgotten).
  BaselineCompleter(int channels, int capacity);

  int channel_count() const override { return channels_; }
  void Observe(std::span<const float> frame, std::span<const uint8_t> driven) override;
  std::span<const float> Step() override;
  std::vector<float> Predict(int n) const override;
  int64_t step_count() const override { return steps_; }

 protected:
  // Frame `back` steps before the newest of `tail` after the committed
  // history (back = 0: the newest); nullptr when older than the history.
  struct View {
    const BaselineCompleter* self;
    std::span<const float> tail;  // imagined frames after the history, oldest first
    int64_t Size() const;         // frames reachable
    const float* Back(int64_t back) const;
  };
  // Fills the undriven channels of `out` (driven ones already hold the user's
  // values) from the frames seen through `view`.
  virtual void Continue(const View& view, std::span<const uint8_t> driven,
                        std::span<float> out) const = 0;

  const float* HistoryBack(int64_t back) const;  // committed frame `back` before the newest
  int64_t history_size() const { return size_; }

 private:
  int channels_;
  int capacity_;
  std::vector<float> ring_;  // capacity_ frames
  int64_t size_ = 0;         // frames held
  int64_t head_ = 0;         // slot of the next frame
  int64_t steps_ = 0;
  std::vector<float> user_;
  std::vector<uint8_t> driven_;
  bool observed_ = false;
  std::vector<float> frame_;
};

class HoldCompleter final : public BaselineCompleter {
 public:
  HoldCompleter(int channels, int capacity = 2) : BaselineCompleter(channels, capacity) {}
  std::string_view name() const override { return "hold"; }

 protected:
  void Continue(const View& view, std::span<const uint8_t> driven,
                std::span<float> out) const override;
};

class LinearCompleter final : public BaselineCompleter {
 public:
  LinearCompleter(int channels, int capacity = 2) : BaselineCompleter(channels, capacity) {}
  std::string_view name() const override { return "linear"; }

 protected:
  void Continue(const View& view, std::span<const uint8_t> driven,
                std::span<float> out) const override;
};

struct NearestSettings {
  int window = 8;         // frames per feature window, >= 1
  int neighbours = 3;     // k, >= 1
  int capacity = 36'000;  // frames searched (20 min at 30 Hz), >= 2
};

class NearestCompleter final : public BaselineCompleter {
 public:
  NearestCompleter(int channels, const NearestSettings& settings = {});
  std::string_view name() const override { return "nearest"; }

 protected:
  void Continue(const View& view, std::span<const uint8_t> driven,
                std::span<float> out) const override;

 private:
  NearestSettings settings_;
};

}  // namespace kinevo::learn::mogen
