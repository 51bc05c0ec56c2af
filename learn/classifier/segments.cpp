#include "learn/classifier/segments.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kinevo::learn {
namespace {

struct Run {
  size_t first = 0, last = 0;  // slots, inclusive
  int label = -1;
};

std::vector<Run> Runs(const std::vector<int>& slot_label) {
  std::vector<Run> runs;
  for (size_t k = 0; k < slot_label.size(); ++k) {
    if (runs.empty() || runs.back().label != slot_label[k]) {
      runs.push_back({k, k, slot_label[k]});
    } else {
      runs.back().last = k;
    }
  }
  return runs;
}

}  // namespace

core::Status SegmentOptions::Validate() const {
  if (!(window > 0.0) || !std::isfinite(window))
    return core::Status::Error("segments: window must be > 0 seconds");
  if (!(hop > 0.0) || !std::isfinite(hop))
    return core::Status::Error("segments: hop must be > 0 seconds");
  if (!(min_segment >= 0.0) || !std::isfinite(min_segment))
    return core::Status::Error("segments: min_segment must be >= 0 seconds");
  return core::Status::Ok();
}

core::Expected<std::vector<LabelSegment>> MergeWindows(const std::vector<WindowLabel>& windows,
                                                       double duration,
                                                       const std::vector<std::string>& labels,
                                                       const SegmentOptions& options) {
  if (core::Status s = options.Validate(); !s.ok()) return s;
  if (windows.empty()) return core::Status::Error("segments: no classified window");
  if (!(duration > 0.0) || !std::isfinite(duration))
    return core::Status::Error("segments: the motion lasts no time");
  const size_t label_count = labels.size();
  for (const WindowLabel& w : windows) {
    if (w.probabilities.size() != label_count) {
      return core::Status::Error("segments: a window has " +
                                 std::to_string(w.probabilities.size()) + " probabilities for " +
                                 std::to_string(label_count) + " labels");
    }
  }
  // Bounded: a 10-hour capture at the default hop is 144,000 slots.
  const double slots_d = std::ceil(duration / options.hop - 1e-9);
  if (slots_d > 10'000'000.0) return core::Status::Error("segments: hop too small for the motion");
  const size_t slots = std::max<size_t>(1, static_cast<size_t>(slots_d));

  // Step 2: each slot's mean over the windows covering its middle.
  std::vector<std::vector<double>> p(slots, std::vector<double>(label_count, 0.0));
  std::vector<int> slot_label(slots, 0);
  size_t first_window = 0;  // windows are ordered by start
  for (size_t k = 0; k < slots; ++k) {
    const double a = static_cast<double>(k) * options.hop;
    const double b = std::min(duration, a + options.hop);
    const double middle = 0.5 * (a + b);
    while (first_window < windows.size() && windows[first_window].end < middle) ++first_window;
    int covering = 0;
    for (size_t w = first_window; w < windows.size() && windows[w].start <= middle; ++w) {
      if (windows[w].end < middle) continue;
      for (size_t c = 0; c < label_count; ++c) p[k][c] += windows[w].probabilities[c];
      ++covering;
    }
    if (covering == 0) {  // gaps cannot happen with SegmentMotion's windows; be safe
      size_t nearest = 0;
      double best = INFINITY;
      for (size_t w = 0; w < windows.size(); ++w) {
        const double d = std::abs(0.5 * (windows[w].start + windows[w].end) - middle);
        if (d < best) best = d, nearest = w;
      }
      p[k] = windows[nearest].probabilities;
      covering = 1;
    }
    for (double& v : p[k]) v /= covering;
    slot_label[k] = static_cast<int>(std::max_element(p[k].begin(), p[k].end()) - p[k].begin());
  }
  auto slot_start = [&](size_t k) { return static_cast<double>(k) * options.hop; };
  auto slot_end = [&](size_t k) { return std::min(duration, slot_start(k) + options.hop); };
  auto mean = [&](const Run& r, int label) {
    double sum = 0.0;
    for (size_t k = r.first; k <= r.last; ++k) sum += p[k][static_cast<size_t>(label)];
    return sum / static_cast<double>(r.last - r.first + 1);
  };

  // Step 3: merge short runs into the likelier neighbour, shortest first.
  while (options.min_segment > 0.0) {
    std::vector<Run> runs = Runs(slot_label);
    if (runs.size() < 2) break;
    size_t shortest = 0;
    double length = INFINITY;
    double confidence = INFINITY;  // ties go to the run its own label is least sure of
    for (size_t r = 0; r < runs.size(); ++r) {
      const double l = slot_end(runs[r].last) - slot_start(runs[r].first);
      const double c = mean(runs[r], runs[r].label);
      if (l < length - 1e-9 || (l < length + 1e-9 && c < confidence)) {
        length = l, shortest = r, confidence = c;
      }
    }
    if (length >= options.min_segment) break;
    const Run& r = runs[shortest];
    int into = -1;
    if (shortest == 0) {
      into = runs[1].label;
    } else if (shortest + 1 == runs.size()) {
      into = runs[shortest - 1].label;
    } else {
      const int left = runs[shortest - 1].label, right = runs[shortest + 1].label;
      into = mean(r, left) >= mean(r, right) ? left : right;
    }
    for (size_t k = r.first; k <= r.last; ++k) slot_label[k] = into;
  }

  std::vector<LabelSegment> out;
  for (const Run& r : Runs(slot_label)) {
    LabelSegment s;
    s.start = slot_start(r.first);
    s.end = slot_end(r.last);
    s.label = r.label;
    s.name = labels[static_cast<size_t>(r.label)];
    s.probability = mean(r, r.label);
    out.push_back(std::move(s));
  }
  return out;
}

core::Expected<Segmentation> SegmentMotion(const MotionClassifier& classifier,
                                           const core::BakedClip& clip,
                                           const SegmentOptions& options) {
  if (core::Status s = options.Validate(); !s.ok()) return s;
  if (!classifier.trained()) return core::Status::Error("segments: the classifier is not trained");
  const int frames = clip.frame_count();
  if (frames < 2) return core::Status::Error("segments: the motion has fewer than 2 frames");
  const double rate = clip.frame_rate();
  const double duration = (frames - 1) / rate;
  const int window_frames =
      std::clamp(static_cast<int>(std::lround(options.window * rate)), 1, frames - 1);
  const int hop_frames = std::max(1, static_cast<int>(std::lround(options.hop * rate)));
  std::vector<int> starts;
  for (int s = 0; s + window_frames <= frames - 1; s += hop_frames) starts.push_back(s);
  if (starts.empty() || starts.back() + window_frames < frames - 1)
    starts.push_back(frames - 1 - window_frames);  // the tail's own window

  Segmentation out;
  out.windows.reserve(starts.size());
  const int channels = clip.channel_count();
  const std::vector<float>& values = clip.values();
  for (int s : starts) {
    const auto begin = values.begin() + static_cast<ptrdiff_t>(s) * channels;
    auto window = clip.WithValues(
        std::vector<float>(begin, begin + static_cast<ptrdiff_t>(window_frames + 1) * channels));
    if (!window.ok()) return window.status();
    auto result = classifier.Classify(*window);
    if (!result.ok()) return result.status();
    out.windows.push_back({s / rate, (s + window_frames) / rate, std::move(result->probabilities)});
  }
  auto segments = MergeWindows(out.windows, duration, classifier.labels(), options);
  if (!segments.ok()) return segments.status();
  out.segments = std::move(segments).value();
  return out;
}

std::string FormatSegments(const std::vector<LabelSegment>& segments) {
  std::string out;
  char buf[160];
  for (const LabelSegment& s : segments) {
    std::snprintf(buf, sizeof(buf), "%.2f\xE2\x80\x93%.2f s %s (%.2f)\n", s.start, s.end,
                  s.name.c_str(), s.probability);
    out += buf;
  }
  return out;
}

}  // namespace kinevo::learn
