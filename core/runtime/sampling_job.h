// SamplingJob: one pose of a RuntimeClip at a time, as local SoA transforms
// (ozz-animation's SamplingJob). SamplingContext: what a playing instance
// remembers between calls.
//
//   core::SamplingContext context;            // one per playing instance
//   core::SamplingJob job{&clip, &context, t, locals};
//   if (!job.Validate()) ...;                 // sizes only: the clip is valid by construction
//   job.Run();
#pragma once

#include <span>
#include <vector>

#include "core/runtime/runtime_clip.h"

namespace kinevo::core {

// A time maps to its two keys in O(1) with no search (its frame, then, in an
// adaptive clip, the sub-key within it). What playback repeats is decoding
// quantized keys: the context keeps the last two decoded keys, so playing
// forward decodes each key once (when the playhead moves past a key the old
// "next" key becomes the current one). Bound to one clip at a time; sampling another clip through
// it resets it. Not shared between threads.
class SamplingContext {
 public:
  SamplingContext() = default;
  // Forgets the cached keys (call after the clip it sampled is destroyed and
  // another is built at the same address).
  void Invalidate() {
    clip_ = nullptr;
    frame_[0] = frame_[1] = -1;
  }
  // Number of keys decoded since the context was made (for tests and
  // benchmarks that check playback decodes each key once).
  long long decoded_frames() const { return decoded_frames_; }

 private:
  friend struct SamplingJob;
  // Makes the decoded keys k0 and k1 available; returns pointers to them.
  void Prepare(const RuntimeClip& clip, int f0, int f1, const SoaTransform** k0,
               const SoaTransform** k1);
  void Decode(const RuntimeClip& clip, int slot, int f);

  const RuntimeClip* clip_ = nullptr;
  int frame_[2] = {-1, -1};
  std::vector<SoaTransform> decoded_[2];
  long long decoded_frames_ = 0;
};

struct SamplingJob {
  // The clip to sample; not owned, must outlive Run().
  const RuntimeClip* clip = nullptr;
  // Playback state; needed for quantized clips, optional (may be null) for
  // float ones.
  SamplingContext* context = nullptr;
  // Seconds; clamped to [0, clip->duration()] (a looping caller wraps it
  // first). A time within 1e-4 frame of a key time samples that key exactly.
  float time = 0.0f;
  // Receives clip->GroupCount() groups of local transforms.
  std::span<SoaTransform> output;

  // True when clip is set and built, time is finite, output holds at least
  // GroupCount() groups, and a quantized clip has a context.
  bool Validate() const;
  // Samples; returns false (writing nothing) when Validate() fails. At a key
  // time the output is that key; between keys quaternions are nlerped (the
  // builder keeps consecutive keys in one hemisphere) and translations
  // lerped.
  bool Run() const;
};

}  // namespace kinevo::core
