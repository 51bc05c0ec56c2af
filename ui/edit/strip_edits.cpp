#include "ui/edit/strip_edits.h"

#include <algorithm>
#include <cmath>

namespace kinevo::ui {
namespace {

float Snap(float t, float rate) {
  return rate > 0.0f ? static_cast<float>(std::round(static_cast<double>(t) * rate)) / rate : t;
}

}  // namespace

core::ClipStrip DragStrip(const core::ClipStrip& original, StripPart part, float dt,
                          float snap_rate) {
  core::ClipStrip s = original;
  const float min_length = 1.0f / (snap_rate > 0.0f ? snap_rate : 30.0f);
  const float end = original.End();
  switch (part) {
    case StripPart::kBody:
      s.start = Snap(original.start + dt, snap_rate);
      break;
    case StripPart::kTrimIn: {
      // The earliest start shows clip time 0; the latest keeps a frame.
      const float earliest = original.start - original.offset / original.speed;
      float start = std::clamp(Snap(original.start + dt, snap_rate), earliest, end - min_length);
      s.start = start;
      s.length = end - start;
      s.offset = std::max(0.0f, original.offset + (start - original.start) * original.speed);
      break;
    }
    case StripPart::kTrimOut: {
      const float new_end = std::max(Snap(end + dt, snap_rate), original.start + min_length);
      s.length = new_end - original.start;
      break;
    }
    case StripPart::kBlendIn: {
      const float boundary = Snap(original.start + original.blend_in + dt, snap_rate);
      s.blend_in = boundary - original.start;
      break;
    }
    case StripPart::kBlendOut: {
      const float boundary = Snap(end - original.blend_out + dt, snap_rate);
      s.blend_out = end - boundary;
      break;
    }
  }
  s.length = std::max(s.length, min_length);
  // Trimming shortens the blends with the strip; a blend handle stops at the other blend.
  if (part == StripPart::kBlendIn) {
    s.blend_in = std::clamp(s.blend_in, 0.0f, std::max(s.length - s.blend_out, 0.0f));
  } else if (part == StripPart::kBlendOut) {
    s.blend_out = std::clamp(s.blend_out, 0.0f, std::max(s.length - s.blend_in, 0.0f));
  } else {
    s.blend_in = std::clamp(s.blend_in, 0.0f, s.length);
    s.blend_out = std::clamp(s.blend_out, 0.0f, s.length - s.blend_in);
  }
  return s;
}

core::ClipStrip MakeStrip(const std::string& clip, float clip_duration, float start) {
  core::ClipStrip s;
  s.clip = clip;
  s.start = start;
  s.offset = 0.0f;
  s.length = clip_duration > 0.0f ? clip_duration : 1.0f;
  s.speed = 1.0f;
  s.loop_clip = true;
  return s;
}

}  // namespace kinevo::ui
