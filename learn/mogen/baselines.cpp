#include "learn/mogen/baselines.h"

#include <algorithm>
#include <cassert>

namespace kinevo::learn::mogen {

BaselineCompleter::BaselineCompleter(int channels, int capacity)
    : channels_(channels), capacity_(std::max(2, capacity)) {
  assert(channels > 0);
  ring_.assign(static_cast<size_t>(capacity_) * static_cast<size_t>(channels_), 0.0f);
  user_.assign(static_cast<size_t>(channels_), 0.0f);
  driven_.assign(static_cast<size_t>(channels_), 0);
  frame_.assign(static_cast<size_t>(channels_), 0.0f);
}

void BaselineCompleter::Observe(std::span<const float> frame, std::span<const uint8_t> driven) {
  assert(frame.size() == user_.size() && driven.size() == driven_.size());
  std::copy(frame.begin(), frame.end(), user_.begin());
  std::copy(driven.begin(), driven.end(), driven_.begin());
  observed_ = true;
}

const float* BaselineCompleter::HistoryBack(int64_t back) const {
  if (back < 0 || back >= size_) return nullptr;
  const int64_t slot = ((head_ - 1 - back) % capacity_ + capacity_) % capacity_;
  return ring_.data() + static_cast<size_t>(slot) * static_cast<size_t>(channels_);
}

int64_t BaselineCompleter::View::Size() const {
  return self->size_ + static_cast<int64_t>(tail.size()) / self->channels_;
}

const float* BaselineCompleter::View::Back(int64_t back) const {
  const int64_t imagined = static_cast<int64_t>(tail.size()) / self->channels_;
  if (back < imagined) {
    return tail.data() +
           static_cast<size_t>(imagined - 1 - back) * static_cast<size_t>(self->channels_);
  }
  return self->HistoryBack(back - imagined);
}

std::span<const float> BaselineCompleter::Step() {
  if (!observed_) std::fill(driven_.begin(), driven_.end(), 0);
  for (size_t i = 0; i < frame_.size(); ++i) frame_[i] = driven_[i] != 0 ? user_[i] : 0.0f;
  // Every channel driven (training): nothing to continue.
  const bool all_driven =
      std::all_of(driven_.begin(), driven_.end(), [](uint8_t d) { return d != 0; });
  if (size_ > 0 && !all_driven) Continue(View{this, {}}, driven_, frame_);
  std::copy(frame_.begin(), frame_.end(),
            ring_.begin() + static_cast<std::ptrdiff_t>(head_ * channels_));
  head_ = (head_ + 1) % capacity_;
  size_ = std::min<int64_t>(size_ + 1, capacity_);
  ++steps_;
  observed_ = false;
  return frame_;
}

std::vector<float> BaselineCompleter::Predict(int n) const {
  std::vector<float> out;
  if (n <= 0 || size_ == 0) return out;
  const size_t c = static_cast<size_t>(channels_);
  out.assign(static_cast<size_t>(n) * c, 0.0f);
  const std::vector<uint8_t> none(c, 0);
  for (int k = 0; k < n; ++k) {
    std::span<float> frame(out.data() + static_cast<size_t>(k) * c, c);
    Continue(View{this, std::span<const float>(out.data(), static_cast<size_t>(k) * c)}, none,
             frame);
  }
  return out;
}

void HoldCompleter::Continue(const View& view, std::span<const uint8_t> driven,
                             std::span<float> out) const {
  const float* last = view.Back(0);
  for (size_t i = 0; i < out.size(); ++i) {
    if (driven[i] == 0) out[i] = last[i];
  }
}

void LinearCompleter::Continue(const View& view, std::span<const uint8_t> driven,
                               std::span<float> out) const {
  const float* last = view.Back(0);
  const float* before = view.Size() > 1 ? view.Back(1) : last;
  for (size_t i = 0; i < out.size(); ++i) {
    if (driven[i] == 0) out[i] = 2.0f * last[i] - before[i];
  }
}

NearestCompleter::NearestCompleter(int channels, const NearestSettings& settings)
    : BaselineCompleter(channels, settings.capacity), settings_(settings) {
  settings_.window = std::max(1, settings_.window);
  settings_.neighbours = std::max(1, settings_.neighbours);
}

void NearestCompleter::Continue(const View& view, std::span<const uint8_t> driven,
                                std::span<float> out) const {
  const size_t n = out.size();
  std::vector<size_t> features;
  for (size_t i = 0; i < n; ++i) {
    if (driven[i] != 0) features.push_back(i);
  }
  if (features.empty() || features.size() == n) {
    features.resize(n);
    for (size_t i = 0; i < n; ++i) features[i] = i;
  }
  const int64_t window = settings_.window;
  const int64_t size = view.Size();
  // The query is the window ending at the newest frame (back = 0); a
  // candidate window ends at `back` >= window + 1 (so it does not overlap
  // the query) and continues with frame back - 1.
  struct Match {
    double distance;
    int64_t back;
  };
  std::vector<Match> best;
  const size_t k = static_cast<size_t>(settings_.neighbours);
  for (int64_t back = window + 1; back + window - 1 < size; ++back) {
    double d = 0.0;
    for (int64_t j = 0; j < window; ++j) {
      const float* q = view.Back(j);
      const float* c = view.Back(back + j);
      for (const size_t i : features) {
        const double e = static_cast<double>(q[i]) - c[i];
        d += e * e;
      }
      if (best.size() == k && d >= best.back().distance) break;
    }
    if (best.size() == k && d >= best.back().distance) continue;
    best.push_back({d, back});
    std::sort(best.begin(), best.end(), [](const Match& a, const Match& b) {
      return a.distance != b.distance ? a.distance < b.distance : a.back < b.back;
    });
    if (best.size() > k) best.pop_back();
  }
  const float* last = view.Back(0);
  if (best.empty()) {  // too little history: hold
    for (size_t i = 0; i < n; ++i) {
      if (driven[i] == 0) out[i] = last[i];
    }
    return;
  }
  double total = 0.0;
  std::vector<double> sum(n, 0.0);
  for (const Match& m : best) {
    const double w = 1.0 / (m.distance + 1e-6);
    const float* next = view.Back(m.back - 1);
    for (size_t i = 0; i < n; ++i) sum[i] += w * next[i];
    total += w;
  }
  for (size_t i = 0; i < n; ++i) {
    if (driven[i] == 0) out[i] = static_cast<float>(sum[i] / total);
  }
}

}  // namespace kinevo::learn::mogen
