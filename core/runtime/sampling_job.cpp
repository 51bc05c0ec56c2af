#include "core/runtime/sampling_job.h"

#include <algorithm>
#include <cmath>

#include "core/runtime/simd.h"

namespace kinevo::core {

void SamplingContext::Decode(const RuntimeClip& clip, int slot, int f) {
  decoded_[slot].resize(static_cast<size_t>(clip.GroupCount()));
  clip.DecodeKey(f, decoded_[slot]);
  frame_[slot] = f;
  ++decoded_frames_;
}

void SamplingContext::Prepare(const RuntimeClip& clip, int f0, int f1, const SoaTransform** k0,
                              const SoaTransform** k1) {
  if (clip_ != &clip) {
    Invalidate();
    clip_ = &clip;
  }
  int s0 = frame_[0] == f0 ? 0 : (frame_[1] == f0 ? 1 : -1);
  if (s0 < 0) {
    // Playing forward: the slot that does not hold f1 takes f0.
    s0 = frame_[1] == f1 ? 0 : (frame_[0] == f1 ? 1 : 0);
    Decode(clip, s0, f0);
  }
  const int s1 = f1 == f0 ? s0 : 1 - s0;
  if (frame_[s1] != f1) Decode(clip, s1, f1);
  *k0 = decoded_[s0].data();
  *k1 = decoded_[s1].data();
}

bool SamplingJob::Validate() const {
  if (clip == nullptr || clip->FrameCount() == 0) return false;
  if (!std::isfinite(time)) return false;
  if (output.size() < static_cast<size_t>(clip->GroupCount())) return false;
  if (clip->quantized() && context == nullptr) return false;
  return true;
}

bool SamplingJob::Run() const {
  if (!Validate()) return false;
  const RuntimeClip& c = *clip;
  const int last = c.FrameCount() - 1;
  const float t = std::clamp(time, 0.0f, c.duration());
  double p = static_cast<double>(t) * c.frame_rate();
  const double nearest = std::round(p);
  if (std::abs(p - nearest) < 1e-4) p = nearest;
  const int f0 = std::min(static_cast<int>(std::floor(p)), last);
  int key = c.FrameKey(f0);
  float alpha = 0.0f;
  if (f0 < last) {
    const float t0 = c.FrameTime(f0);
    const float t1 = c.FrameTime(f0 + 1);
    alpha = p == static_cast<double>(f0) ? 0.0f : std::clamp((t - t0) / (t1 - t0), 0.0f, 1.0f);
    // An adaptive clip's frame interval holds `parts` equal key intervals.
    const int parts = c.Subdivision(f0);
    if (parts > 1 && alpha > 0.0f) {
      const float u = alpha * static_cast<float>(parts);
      const int i = std::min(static_cast<int>(u), parts - 1);
      key += i;
      alpha = std::clamp(u - static_cast<float>(i), 0.0f, 1.0f);
    }
  }
  const SoaTransform* k0;
  const SoaTransform* k1;
  if (c.quantized()) {
    context->Prepare(c, key, alpha == 0.0f ? key : key + 1, &k0, &k1);
  } else {
    k0 = c.Key(key).data();
    k1 = alpha == 0.0f ? k0 : c.Key(key + 1).data();
  }
  const size_t groups = static_cast<size_t>(c.GroupCount());
  SoaTransform* out = output.data();
  if (alpha == 0.0f) {
    std::copy(k0, k0 + groups, out);
    return true;
  }
  using simd::F4;
  using simd::Load;
  using simd::Store;
  const F4 a = simd::Splat(alpha);
  for (size_t g = 0; g < groups; ++g) {
    const SoaTransform& x = k0[g];
    const SoaTransform& y = k1[g];
    const F4 qx = Load(x.qx) + (Load(y.qx) - Load(x.qx)) * a;
    const F4 qy = Load(x.qy) + (Load(y.qy) - Load(x.qy)) * a;
    const F4 qz = Load(x.qz) + (Load(y.qz) - Load(x.qz)) * a;
    const F4 qw = Load(x.qw) + (Load(y.qw) - Load(x.qw)) * a;
    // Consecutive keys share a hemisphere, so the blend is never near zero.
    const F4 inv = simd::Splat(1.0f) / simd::Sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
    SoaTransform& o = out[g];
    Store(o.qx, qx * inv);
    Store(o.qy, qy * inv);
    Store(o.qz, qz * inv);
    Store(o.qw, qw * inv);
    Store(o.tx, Load(x.tx) + (Load(y.tx) - Load(x.tx)) * a);
    Store(o.ty, Load(x.ty) + (Load(y.ty) - Load(x.ty)) * a);
    Store(o.tz, Load(x.tz) + (Load(y.tz) - Load(x.tz)) * a);
  }
  return true;
}

}  // namespace kinevo::core
