// Building runtime clips: bake, convert each frame's DOFs to local
// quaternions with Skeleton::LocalTransform (the same closed-form products
// FK uses, so the keys equal the editable path's rotations to rounding), keep
// consecutive quaternions in one hemisphere so nlerp takes the short way,
// then optionally quantize.
#include "core/runtime/runtime_clip.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace kinevo::core {
namespace {

constexpr float kQuatScale = 32767.0f;
constexpr float kTranslationCodes = 65535.0f;

float* TranslationAxis(SoaTransform& g, int axis) {
  return axis == 0 ? g.tx : (axis == 1 ? g.ty : g.tz);
}
const float* TranslationAxis(const SoaTransform& g, int axis) {
  return axis == 0 ? g.tx : (axis == 1 ? g.ty : g.tz);
}

}  // namespace

size_t RuntimeClip::KeyBytes() const {
  return keys_.size() * sizeof(SoaTransform) + quantized_keys_.size() * sizeof(QuantizedGroup) +
         ranges_.size() * sizeof(TranslationRange);
}

void RuntimeClip::DecodeKey(int f, std::span<SoaTransform> out) const {
  const size_t groups = static_cast<size_t>(GroupCount());
  const QuantizedGroup* in = quantized_keys_.data() + static_cast<size_t>(f) * groups;
  constexpr float kInvQuat = 1.0f / kQuatScale;
  for (size_t g = 0; g < groups; ++g) {
    SoaTransform& o = out[g];
    const TranslationRange& r = ranges_[g];
    for (int lane = 0; lane < 4; ++lane) {
      o.qx[lane] = static_cast<float>(in[g].q[0][lane]) * kInvQuat;
      o.qy[lane] = static_cast<float>(in[g].q[1][lane]) * kInvQuat;
      o.qz[lane] = static_cast<float>(in[g].q[2][lane]) * kInvQuat;
      o.qw[lane] = static_cast<float>(in[g].q[3][lane]) * kInvQuat;
      o.tx[lane] = r.min[0][lane] + static_cast<float>(in[g].t[0][lane]) * r.step[0][lane];
      o.ty[lane] = r.min[1][lane] + static_cast<float>(in[g].t[1][lane]) * r.step[1][lane];
      o.tz[lane] = r.min[2][lane] + static_cast<float>(in[g].t[2][lane]) * r.step[2][lane];
    }
  }
}

Expected<RuntimeClip> RuntimeClipBuilder::Build(const Clip& clip, const Skeleton& skeleton,
                                                RuntimeClipOptions options) {
  const std::string where = "runtime clip '" + clip.name + "': ";
  if (!std::isfinite(clip.duration) || !std::isfinite(clip.frame_rate)) {
    return Status::Error(where + "duration and frame rate must be finite");
  }
  if (Status s = ValidateClip(clip, skeleton); !s.ok()) return Status::Error(where + s.message());
  if (skeleton.JointCount() == 0) return Status::Error(where + "the skeleton has no joints");
  // Bound before Bake allocates: frames ~ duration * rate.
  const double frames_estimate = static_cast<double>(clip.duration) * clip.frame_rate + 2.0;
  if (frames_estimate * skeleton.JointCount() > kMaxJointKeys) {
    return Status::Error(
        where + "about " + std::to_string(static_cast<long long>(frames_estimate)) + " frames x " +
        std::to_string(skeleton.JointCount()) + " joints is more than the runtime's limit of " +
        std::to_string(static_cast<long long>(kMaxJointKeys)) + " joint keys");
  }
  Expected<BakedClip> baked = Bake(clip, skeleton);
  if (!baked.ok()) return Status::Error(where + baked.message());

  RuntimeClip out;
  out.name_ = clip.name;
  out.joint_count_ = skeleton.JointCount();
  out.frame_count_ = baked->frame_count();
  out.frame_rate_ = clip.frame_rate;
  out.duration_ = clip.duration;
  const int joints = out.joint_count_;
  const size_t groups = static_cast<size_t>(out.GroupCount());
  const int frames = out.frame_count_;

  for (int f = 0; f < frames; ++f) {
    for (int d = 0; d < skeleton.DofCount(); ++d) {
      if (!std::isfinite(baked->at(f, d))) {
        return Status::Error(where + "channel '" + skeleton.dof(d).name + "' frame " +
                             std::to_string(f) + ": the sampled value is not finite");
      }
    }
  }

  std::vector<SoaTransform> keys(static_cast<size_t>(frames) * groups);
  for (int f = 0; f < frames; ++f) {
    const std::span<const float> pose = baked->Pose(f);
    SoaTransform* frame = keys.data() + static_cast<size_t>(f) * groups;
    for (size_t g = 0; g < groups; ++g) {
      // Padding lanes hold the identity so the jobs may process them freely.
      for (int lane = 0; lane < 4; ++lane) SetLane(frame[g], lane, glm::quat(1, 0, 0, 0), {});
    }
    for (int j = 0; j < joints; ++j) {
      const Transform local = skeleton.LocalTransform(j, pose);
      glm::quat q = local.rotation;
      if (f > 0) {
        // q and -q are the same rotation; keep the one next to the previous key.
        const glm::quat prev = LaneQuat(keys[static_cast<size_t>(f - 1) * groups + j / 4], j % 4);
        if (glm::dot(prev, q) < 0.0f) q = -q;
      }
      SetLane(frame[j / 4], j % 4, q, local.translation);
    }
  }

  if (!options.quantize) {
    out.keys_ = std::move(keys);
    return out;
  }

  // Translation ranges per joint and axis.
  out.ranges_.assign(groups, RuntimeClip::TranslationRange{});
  float max_step = 0.0f;
  float max_abs = 0.0f;
  for (size_t g = 0; g < groups; ++g) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int lane = 0; lane < 4; ++lane) {
        float lo = FLT_MAX, hi = -FLT_MAX;
        for (int f = 0; f < frames; ++f) {
          const float v = TranslationAxis(keys[static_cast<size_t>(f) * groups + g], axis)[lane];
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
        const float step = (hi - lo) / kTranslationCodes;
        out.ranges_[g].min[axis][lane] = lo;
        out.ranges_[g].step[axis][lane] = step;
        max_step = std::max(max_step, step);
        max_abs = std::max({max_abs, std::abs(lo), std::abs(hi)});
      }
    }
  }
  out.quantized_keys_.resize(keys.size());
  for (size_t k = 0; k < keys.size(); ++k) {
    const SoaTransform& in = keys[k];
    RuntimeClip::QuantizedGroup& q = out.quantized_keys_[k];
    const RuntimeClip::TranslationRange& r = out.ranges_[k % groups];
    for (int lane = 0; lane < 4; ++lane) {
      const float c[4] = {in.qx[lane], in.qy[lane], in.qz[lane], in.qw[lane]};
      for (int i = 0; i < 4; ++i) {
        q.q[i][lane] =
            static_cast<int16_t>(std::lround(std::clamp(c[i], -1.0f, 1.0f) * kQuatScale));
      }
      for (int axis = 0; axis < 3; ++axis) {
        const float step = r.step[axis][lane];
        const float v = TranslationAxis(in, axis)[lane];
        const float code = step > 0.0f ? std::round((v - r.min[axis][lane]) / step) : 0.0f;
        q.t[axis][lane] = static_cast<uint16_t>(std::clamp(code, 0.0f, kTranslationCodes));
      }
    }
  }
  // Rotation bound: each component rounds by at most 0.5 / 32767, so a key
  // moves by |dq| <= 1 / 32767; nlerp divides by the length of the blend,
  // smallest halfway between the two most distant consecutive keys (c), and
  // the angle of a unit-quaternion error e is at most 2 asin(e).
  float c = 1.0f;
  for (int f = 0; f + 1 < frames; ++f) {
    for (int j = 0; j < joints; ++j) {
      const size_t g = static_cast<size_t>(j / 4);
      const glm::quat a = LaneQuat(keys[static_cast<size_t>(f) * groups + g], j % 4);
      const glm::quat b = LaneQuat(keys[static_cast<size_t>(f + 1) * groups + g], j % 4);
      c = std::min(c, glm::length(0.5f * (a + b)));
    }
  }
  const float dq = 1.0f / kQuatScale / std::max(c, 1e-3f);
  out.rotation_error_bound_ = 2.0f * std::asin(std::min(1.0f, dq)) + 1e-6f;
  // Translation bound: half a code step per axis, sqrt(3) of it for the
  // vector, plus the float rounding of min + code * step.
  out.translation_error_bound_ = 0.5f * max_step * std::sqrt(3.0f) + 4.0f * FLT_EPSILON * max_abs;
  return out;
}

}  // namespace kinevo::core
