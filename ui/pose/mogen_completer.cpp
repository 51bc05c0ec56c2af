#include "ui/pose/mogen_completer.h"

#include <algorithm>
#include <cassert>

namespace kinevo::ui {

MogenCompleter::MogenCompleter(std::shared_ptr<const learn::mogen::Generator> trained,
                               const core::Skeleton& skeleton, int context)
    : trained_(std::move(trained)),
      layout_(learn::mogen::ChannelsFor(skeleton)),
      context_(std::max(1, context)) {
  assert(trained_ && trained_->channel_count() == layout_.size());
}

void MogenCompleter::Complete(std::span<const PoseStep> history, std::span<const uint8_t> driven,
                              std::span<const uint8_t> released, double time,
                              std::span<float> pose) const {
  (void)driven;
  (void)time;
  const size_t n = static_cast<size_t>(layout_.size());
  if (history.empty() || pose.size() != n || history.back().pose.size() != n) return;
  learn::mogen::Generator g = *trained_;
  const std::vector<uint8_t> all(n, 1);
  std::vector<float> frame(n);
  // DIM values of a pose: velocity channels are the change from `before`.
  const auto to_dim = [&](std::span<const float> p, std::span<const float> before) {
    for (size_t i = 0; i < n; ++i) {
      frame[i] = layout_.velocity[i] != 0 ? (before.empty() ? 0.0f : p[i] - before[i]) : p[i];
    }
  };
  const size_t first = history.size() > static_cast<size_t>(context_)
                           ? history.size() - static_cast<size_t>(context_)
                           : 0;
  for (size_t k = first; k < history.size(); ++k) {
    if (history[k].pose.size() != n) return;
    to_dim(history[k].pose,
           k > 0 ? std::span<const float>(history[k - 1].pose) : std::span<const float>());
    g.Observe(frame, all);
    g.Step();
  }
  std::vector<uint8_t> mask(n);
  for (size_t i = 0; i < n; ++i) mask[i] = released[i] != 0 ? 0 : 1;
  const std::span<const float> last = history.back().pose;
  to_dim(pose, last);
  g.Observe(frame, mask);
  const std::span<const float> out = g.Step();
  for (size_t i = 0; i < n; ++i) {
    if (released[i] == 0) continue;
    pose[i] = layout_.velocity[i] != 0 ? last[i] + out[i] : out[i];
  }
}

}  // namespace kinevo::ui
