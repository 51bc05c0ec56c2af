// ClipBuilder: keys a clip the way an animator does — pose by pose, one value
// per DOF at a time — and closes cycles.
//
// Each key's interpolation governs the segment that leaves it (as in
// core::Curve): bezier with auto-clamped handles by default, or a named easing
// where a segment should snap (a punch's extension) or follow a physical law
// (quad easing is exactly a ballistic arc).
//
// For a looping clip, Build() makes every channel a seamless cycle: it adds a
// key at `duration` equal to the key at 0 (or forces it equal), sets the
// curves' extrapolation to kCycle, and gives the first and last keys free
// handles whose slope is computed across the wrap (Catmull-Rom, clamped flat
// when the key is an extreme of the cycle), so the velocity is continuous
// where the cycle closes, not only the value.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/clip/clip.h"
#include "core/curve/curve.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::assets {

// How the segment leaving a key interpolates.
struct Segment {
  core::Interpolation interpolation = core::Interpolation::kBezier;
  core::Easing easing{};

  static Segment Bezier() { return {}; }
  static Segment Linear() { return {core::Interpolation::kLinear, {}}; }
  static Segment Eased(core::EasingFamily family, core::EasingMode mode) {
    return {core::Interpolation::kEasing, {family, mode}};
  }
};

class ClipBuilder {
 public:
  // `skeleton` is the character's (kept by reference; it must outlive the
  // builder). frame_rate is the clip's sampling rate.
  ClipBuilder(std::string name, std::string character, const core::Skeleton& skeleton,
              float duration, bool loop, float frame_rate = 30.0f);

  // Keys `value` on DOF `dof` (its full name, "l_knee.rx") at `time`. A second
  // key at the same time replaces the first. A DOF the skeleton lacks is still
  // keyed (ValidateClip will name it); use KeyIfPresent for optional parts.
  void Key(std::string_view dof, float time, float value, Segment segment = {});
  // Same, but skips DOFs the skeleton does not have (the walker has no spine).
  void KeyIfPresent(std::string_view dof, float time, float value, Segment segment = {});
  // Keys several DOFs at one time.
  void Pose(float time, std::initializer_list<std::pair<std::string_view, float>> values,
            Segment segment = {});

  bool Has(std::string_view dof) const { return skeleton_.FindDof(dof) >= 0; }
  const core::Skeleton& skeleton() const { return skeleton_; }
  float duration() const { return duration_; }

  // The value the keys so far give `dof` at `time` (0 when it has no keys):
  // what the animator sees when scrubbing to a breakdown.
  float Evaluate(std::string_view dof, float time) const;

  // The finished clip; channels in the order they were first keyed.
  core::Clip Build() const;

 private:
  struct PendingKey {
    float time;
    float value;
    Segment segment;
  };
  struct PendingChannel {
    std::string target;
    std::vector<PendingKey> keys;
  };

  core::Curve BuildCurve(const PendingChannel& channel) const;

  std::string name_;
  std::string character_;
  const core::Skeleton& skeleton_;
  float duration_;
  bool loop_;
  float frame_rate_;
  std::vector<PendingChannel> channels_;
};

// Builds one curve from (time, value, segment) keys; with `cycle_duration` > 0
// closes it as a seamless cycle over [0, cycle_duration] (see above).
core::Curve MakeCurve(std::vector<std::pair<float, float>> times_values,
                      std::vector<Segment> segments, float cycle_duration);

}  // namespace kinevo::assets
