// The timeline's label track: what the project's classifier
// (extensions["classifier"]) recognises over the current clip, as time
// ranges with a label and a probability each (learn/classifier/segments.h),
// drawn under the dope sheet's ruler when the track is on.
//
// Headless: the timeline panel calls Update every frame and draws
// segments(); the work is redone only when the clip, the classifier's text
// or the undo revision changed (a 60 s capture takes ~20 ms, so on an edit
// it is done on the UI thread, once).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/project/project.h"
#include "learn/classifier/segments.h"

namespace kinevo::ui {

class LabelTrack {
 public:
  // Shown in the timeline (the panel's toggle).
  bool visible = false;

  // Recomputes the segments of clip `clip` (an index into project.clips, or
  // -1 for none) when it, the classifier's text or `revision` changed.
  void Update(const core::Project& project, int clip, uint64_t revision);

  // Ordered, contiguous over the clip; empty with a status() saying why.
  const std::vector<learn::LabelSegment>& segments() const { return segments_; }
  // "" when there are segments; else what is missing ("no trained
  // classifier in the project (Learn > Classifier...)", "clip kick: ...").
  const std::string& status() const { return status_; }
  // How many times the segments were computed (tests check the cache).
  int computations() const { return computations_; }

 private:
  int clip_ = -2;
  uint64_t revision_ = 0;
  std::string classifier_text_;
  std::vector<learn::LabelSegment> segments_;
  std::string status_;
  int computations_ = 0;
};

}  // namespace kinevo::ui
