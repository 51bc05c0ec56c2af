// Long captures labelled over time: `kinevo-cli classify --segments` and the
// timeline's label track ("0.0–3.2 s walk, 3.2–4.1 s kick ...").
//
// Method:
//   1. Windows of `window` seconds start every `hop` seconds (the last one
//      ends at the clip's end, so the tail is covered); a clip shorter than
//      a window is one window. Each window is classified whole
//      (MotionClassifier::Classify), giving p_w(c) per label c.
//   2. The clip is cut into slots of `hop` seconds; slot k's probabilities
//      are the mean of p_w over the windows that cover the slot's middle, so
//      every instant is judged by every window that saw it.
//   3. Neighbouring slots with the same best label merge into one segment;
//      its probability is the mean over its slots of that label's
//      probability. Segments shorter than `min_segment` seconds are merged,
//      shortest (then least sure) first, into the neighbour whose label is
//      more probable over them (a blip of one slot between two walks is not
//      a kick).
// A boundary is therefore found to within a window: a window that straddles
// a change is judged on its mixed content.
#pragma once

#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "learn/classifier/motion_classifier.h"

namespace kinevo::learn {

struct SegmentOptions {
  double window = 2.0;       // seconds per classified window, > 0
  double hop = 0.25;         // seconds between window starts (the slot size), > 0
  double min_segment = 0.5;  // seconds; shorter segments merge into a neighbour (0: keep all)

  // Fails naming the field.
  core::Status Validate() const;
};

// One classified window.
struct WindowLabel {
  double start = 0.0, end = 0.0;      // seconds
  std::vector<double> probabilities;  // per label, sums to 1
};

// A time range with one label.
struct LabelSegment {
  double start = 0.0;        // seconds, from the clip's first frame
  double end = 0.0;          // seconds, > start
  int label = -1;            // index into the classifier's labels
  std::string name;          // labels[label]
  double probability = 0.0;  // mean probability of the label over the range

  bool operator==(const LabelSegment&) const = default;
};

struct Segmentation {
  std::vector<WindowLabel> windows;
  // Ordered, contiguous, covering 0 .. the clip's duration.
  std::vector<LabelSegment> segments;
};

// Steps 2-3 alone, from classified windows (for tests and for callers that
// classify windows themselves): `duration` is the clip's length in seconds,
// `labels` the classifier's.
core::Expected<std::vector<LabelSegment>> MergeWindows(const std::vector<WindowLabel>& windows,
                                                       double duration,
                                                       const std::vector<std::string>& labels,
                                                       const SegmentOptions& options);

// The whole method on a baked clip that `classifier` reads (its DOFs: a
// capture retargeted onto the classifier's character). Requires a trained
// classifier.
core::Expected<Segmentation> SegmentMotion(const MotionClassifier& classifier,
                                           const core::BakedClip& clip,
                                           const SegmentOptions& options = {});

// "0.00–3.20 s walk (0.91), 3.20–4.10 s kick (0.77)": one line per segment.
std::string FormatSegments(const std::vector<LabelSegment>& segments);

}  // namespace kinevo::learn
