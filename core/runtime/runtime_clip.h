// RuntimeClip: an editable core::Clip converted for playback, as
// ozz-animation's Animation: every joint's local rotation as a unit
// quaternion (rest rotation and Euler DOFs composed when the clip is built,
// never per frame) and its local translation, stored SoA (four joints per
// group) with one key per frame at the clip's rate. Made only by
// RuntimeClipBuilder, which validates once; read-only afterwards, so
// SamplingJob checks nothing but sizes.
//
// Keys: key f holds the pose core::Bake samples at t_f = min(f / rate,
// duration), so at a frame time the runtime pose equals the editable one to
// float rounding (tests/core/runtime: 1e-5 rad / 1e-5 m on every bundled
// clip and CMU capture). Between frames SamplingJob interpolates the keys
// (nlerp of quaternions, lerp of translations) where the editable path
// evaluates the curves; docs/RUNTIME.md gives that error.
//
// Adaptive keys (RuntimeClipOptions::max_error_between_keys > 0): a frame
// interval whose nlerp strays from the editable curves (a fast eased kick
// moves a knee 0.8 rad in one 30 fps frame) is split into 2, 4, 8 or 16
// equal sub-intervals until every joint's local rotation and translation,
// at the midpoint and quarter points of every key interval, lies within the
// bound. Frames keep their keys, so the frame-time equivalence holds; the
// job still finds a time's two keys without a search (frame index, then
// sub-key index).
//
// Quantized clips store each quaternion component as int16 (q * 32767) and
// each translation axis as uint16 over the joint's range in the clip.
// Per-sample error bounds, stated by the clip (rotation_error_bound(),
// translation_error_bound()) and asserted by the tests.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/runtime/soa_transform.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

class RuntimeClip {
 public:
  // The empty clip (no keys), for containers that need a default.
  RuntimeClip() = default;

  const std::string& name() const { return name_; }
  int JointCount() const { return joint_count_; }
  int GroupCount() const { return SoaGroupCount(joint_count_); }
  // Number of frames, >= 1 for a built clip; frame f is at FrameTime(f).
  int FrameCount() const { return frame_count_; }
  // Number of keys: FrameCount() plus the sub-frame keys of adaptive clips.
  int KeyCount() const { return first_key_.empty() ? frame_count_ : first_key_.back(); }
  // The key at frame f (f itself unless the clip is adaptive).
  int FrameKey(int f) const { return first_key_.empty() ? f : first_key_[static_cast<size_t>(f)]; }
  // Keys from frame f up to, not including, frame f + 1's: 1 for a key per
  // frame, up to kMaxSubdivision where an adaptive clip needed them.
  int Subdivision(int f) const {
    return first_key_.empty() || f + 1 >= frame_count_
               ? 1
               : first_key_[static_cast<size_t>(f) + 1] - first_key_[static_cast<size_t>(f)];
  }
  static constexpr int kMaxSubdivision = 16;
  // The largest local rotation (radians) and translation (metres) error
  // the builder measured between keys, at the midpoints and quarter points
  // of every key interval, against the editable clip; adaptive clips only
  // (0 otherwise). Above max_error_between_keys only where an interval
  // reached kMaxSubdivision: where a curve's slope jumps inside a frame
  // interval (a key off the frame grid between segments of different
  // speed) the error only halves with each split (the demo kick keeps
  // 0.02 rad over 1/16 of a frame), and a stepped curve's jump never goes.
  // The cap bounds the memory such intervals take.
  float rotation_error_between_keys() const { return rotation_error_between_keys_; }
  float translation_error_between_keys() const { return translation_error_between_keys_; }
  float frame_rate() const { return frame_rate_; }
  // Seconds, > 0.
  float duration() const { return duration_; }
  float FrameTime(int f) const {
    const float t = static_cast<float>(f / static_cast<double>(frame_rate_));
    return t < duration_ ? t : duration_;
  }
  bool quantized() const { return !quantized_keys_.empty(); }
  // Largest rotation error of one sampled local rotation against the float
  // keys, radians (0 for float clips).
  float rotation_error_bound() const { return rotation_error_bound_; }
  // Largest error of one sampled local translation against the float keys,
  // metres, over every joint and axis (0 for float clips).
  float translation_error_bound() const { return translation_error_bound_; }

  // Float keys: GroupCount() groups per key, key-major. Empty when quantized.
  std::span<const SoaTransform> Keys() const { return keys_; }
  // Key k in [0, KeyCount()) (FrameKey(f) for frame f's).
  std::span<const SoaTransform> Key(int k) const {
    return {keys_.data() + static_cast<size_t>(k) * static_cast<size_t>(GroupCount()),
            static_cast<size_t>(GroupCount())};
  }
  // Decodes quantized key k into out (GroupCount() groups). Quantized only.
  void DecodeKey(int k, std::span<SoaTransform> out) const;
  // Bytes of key data (for the docs' memory figures).
  size_t KeyBytes() const;

 private:
  friend class RuntimeClipBuilder;
  // One group of one quantized frame: quaternion components * 32767, and the
  // translation as a fraction of the joint's range * 65535.
  struct QuantizedGroup {
    int16_t q[4][4];
    uint16_t t[3][4];
  };
  std::string name_;
  int joint_count_ = 0;
  int frame_count_ = 0;
  float frame_rate_ = 30.0f;
  float duration_ = 1.0f;
  float rotation_error_bound_ = 0.0f;
  float translation_error_bound_ = 0.0f;
  float rotation_error_between_keys_ = 0.0f;
  float translation_error_between_keys_ = 0.0f;
  // Adaptive clips: frame f's key index, FrameCount() + 1 entries (the last
  // is KeyCount()); empty for a key per frame.
  std::vector<int> first_key_;
  std::vector<SoaTransform> keys_;
  std::vector<QuantizedGroup> quantized_keys_;
  // Per group and axis: t = t_min + code * t_step (quantized clips only).
  struct TranslationRange {
    float min[3][4];
    float step[3][4];
  };
  std::vector<TranslationRange> ranges_;
};

struct RuntimeClipOptions {
  // Store 16-bit keys (about half the memory) within the bounds above.
  bool quantize = false;
  // > 0: adaptive keys (above), within this many radians of local rotation
  // and metres of local translation between keys; 0: a key per frame.
  float max_error_between_keys = 0.0f;
};

class RuntimeClipBuilder {
 public:
  // Bound on frames x joints of one clip (about 460 MB of float keys), so a
  // clip with an absurd duration or rate is refused before anything is
  // allocated.
  static constexpr double kMaxJointKeys = 16.0 * 1024 * 1024;

  // Samples the clip's DOF channels at its frames (core::Bake) and converts
  // each frame's pose to local quaternions and translations. Fails, with a
  // message starting "runtime clip 'NAME': ", when the clip does not match
  // the skeleton (ValidateClip's message), its duration or rate is not
  // finite, it has more than kMaxJointKeys frame-joints, or a sampled DOF is
  // not finite (naming the channel and frame), or max_error_between_keys is
  // negative or not finite. Environment channels are not part of a runtime
  // clip.
  static Expected<RuntimeClip> Build(const Clip& clip, const Skeleton& skeleton,
                                     RuntimeClipOptions options = {});
};

}  // namespace kinevo::core
