// Building runtime clips: bake, convert each frame's DOFs to local
// quaternions with Skeleton::LocalTransform (the same closed-form products
// FK uses, so the keys equal the editable path's rotations to rounding), keep
// consecutive quaternions in one hemisphere so nlerp takes the short way,
// then optionally quantize.
#include "core/runtime/runtime_clip.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include <glm/gtc/quaternion.hpp>

#include "core/base/status_try.h"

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

// One key from a DOF pose: each joint's local rotation (kept in the
// hemisphere of the previous key's, when there is one) and translation;
// the padding lanes hold the identity so the jobs may process them freely.
void AppendKey(const Skeleton& skeleton, std::span<const float> pose, const SoaTransform* previous,
               SoaTransform* key) {
  const int joints = skeleton.JointCount();
  const int groups = SoaGroupCount(joints);
  for (int g = 0; g < groups; ++g) {
    for (int lane = 0; lane < 4; ++lane) SetLane(key[g], lane, glm::quat(1, 0, 0, 0), {});
  }
  for (int j = 0; j < joints; ++j) {
    const Transform local = skeleton.LocalTransform(j, pose);
    glm::quat q = local.rotation;
    // q and -q are the same rotation; keep the one next to the previous key.
    if (previous != nullptr && glm::dot(LaneQuat(previous[j / 4], j % 4), q) < 0.0f) q = -q;
    SetLane(key[j / 4], j % 4, q, local.translation);
  }
}

// The angle between two unit quaternions, in double so that errors far
// below a float's acos resolution near 1 (7e-4 rad) still register.
double RotationAngle(const glm::quat& a, const glm::quat& b) {
  const glm::dquat d = glm::conjugate(glm::dquat(a)) * glm::dquat(b);
  return 2.0 * std::atan2(glm::length(glm::dvec3(d.x, d.y, d.z)), std::abs(d.w));
}

struct AdaptiveKeys {
  std::vector<SoaTransform> keys;
  std::vector<int> first_key;
  float rotation_error = 0.0f;
  float translation_error = 0.0f;
};

// Splits each frame interval into 1, 2, 4, 8 or 16 equal parts, the fewest
// whose keys nlerp (as SamplingJob does) to within `bound` of the editable
// clip's local transforms at the midpoint and quarter points of every part.
Expected<AdaptiveKeys> BuildAdaptiveKeys(const Clip& clip, const Skeleton& skeleton,
                                         const BakedClip& baked, float bound,
                                         const std::string& where) {
  const int frames = baked.frame_count();
  const int joints = skeleton.JointCount();
  const size_t groups = static_cast<size_t>(SoaGroupCount(joints));
  const std::vector<int> dof_channel = ResolveDofChannels(clip, skeleton);
  std::vector<float> q(static_cast<size_t>(skeleton.DofCount()));
  auto sample = [&](float t) -> Status {
    SamplePose(clip, dof_channel, skeleton, t, q);
    for (int d = 0; d < skeleton.DofCount(); ++d) {
      if (!std::isfinite(q[static_cast<size_t>(d)])) {
        return Status::Error(where + "channel '" + skeleton.dof(d).name + "' at " +
                             std::to_string(t) + " s: the sampled value is not finite");
      }
    }
    return Status::Ok();
  };
  auto frame_time = [&](int f) {
    return std::min(static_cast<float>(f / static_cast<double>(clip.frame_rate)), clip.duration);
  };
  AdaptiveKeys out;
  out.first_key.reserve(static_cast<size_t>(frames) + 1);
  std::vector<SoaTransform> sub;  // the candidate keys of one interval, both ends included
  std::vector<SoaTransform> probe(groups);
  for (int f = 0; f < frames; ++f) {
    out.first_key.push_back(static_cast<int>(out.keys.size() / groups));
    const size_t at = out.keys.size();
    out.keys.resize(at + groups);
    AppendKey(skeleton, baked.Pose(f), f > 0 ? out.keys.data() + at - groups : nullptr,
              out.keys.data() + at);
    if (f + 1 == frames) break;
    const float t0 = frame_time(f), t1 = frame_time(f + 1);
    for (int parts = 1;; parts *= 2) {
      sub.assign(out.keys.begin() + static_cast<std::ptrdiff_t>(at), out.keys.end());
      sub.resize(static_cast<size_t>(parts + 1) * groups);
      for (int i = 1; i <= parts; ++i) {
        SoaTransform* key = sub.data() + static_cast<size_t>(i) * groups;
        if (i == parts) {
          AppendKey(skeleton, baked.Pose(f + 1), key - groups, key);
        } else {
          KINEVO_TRY(sample(t0 + (t1 - t0) * static_cast<float>(i) / static_cast<float>(parts)));
          AppendKey(skeleton, q, key - groups, key);
        }
      }
      double rotation = 0.0, translation = 0.0;
      for (int i = 0; i < parts; ++i) {
        for (const float u : {0.25f, 0.5f, 0.75f}) {
          KINEVO_TRY(
              sample(t0 + (t1 - t0) * (static_cast<float>(i) + u) / static_cast<float>(parts)));
          AppendKey(skeleton, q, nullptr, probe.data());
          for (int j = 0; j < joints; ++j) {
            const SoaTransform& a = sub[static_cast<size_t>(i) * groups + j / 4];
            const SoaTransform& b = sub[static_cast<size_t>(i + 1) * groups + j / 4];
            const glm::quat qa = LaneQuat(a, j % 4), qb = LaneQuat(b, j % 4);
            const glm::quat blend = glm::normalize(qa + (qb - qa) * u);
            const glm::vec3 ta(a.tx[j % 4], a.ty[j % 4], a.tz[j % 4]);
            const glm::vec3 tb(b.tx[j % 4], b.ty[j % 4], b.tz[j % 4]);
            const SoaTransform& e = probe[static_cast<size_t>(j / 4)];
            const glm::vec3 te(e.tx[j % 4], e.ty[j % 4], e.tz[j % 4]);
            rotation = std::max(rotation, RotationAngle(blend, LaneQuat(e, j % 4)));
            translation =
                std::max(translation, static_cast<double>(glm::length(ta + (tb - ta) * u - te)));
          }
        }
      }
      if ((rotation <= bound && translation <= bound) || parts == RuntimeClip::kMaxSubdivision) {
        out.rotation_error = std::max(out.rotation_error, static_cast<float>(rotation));
        out.translation_error = std::max(out.translation_error, static_cast<float>(translation));
        // The interval's inner keys; frame f + 1's key is appended next.
        out.keys.insert(out.keys.end(), sub.begin() + static_cast<std::ptrdiff_t>(groups),
                        sub.end() - static_cast<std::ptrdiff_t>(groups));
        break;
      }
    }
    if (static_cast<double>(out.keys.size() / groups) * joints >
        RuntimeClipBuilder::kMaxJointKeys) {
      return Status::Error(
          where + "adaptive keys up to frame " + std::to_string(f) +
          " are more than the runtime's limit of " +
          std::to_string(static_cast<long long>(RuntimeClipBuilder::kMaxJointKeys)) +
          " joint keys");
    }
  }
  out.first_key.push_back(static_cast<int>(out.keys.size() / groups));
  return out;
}

}  // namespace

size_t RuntimeClip::KeyBytes() const {
  return keys_.size() * sizeof(SoaTransform) + quantized_keys_.size() * sizeof(QuantizedGroup) +
         ranges_.size() * sizeof(TranslationRange) + first_key_.size() * sizeof(int);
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

  if (!(options.max_error_between_keys >= 0.0f) || !std::isfinite(options.max_error_between_keys)) {
    return Status::Error(where + "the error bound between keys must be finite and >= 0");
  }
  std::vector<SoaTransform> keys;
  if (options.max_error_between_keys > 0.0f) {
    Expected<AdaptiveKeys> adaptive =
        BuildAdaptiveKeys(clip, skeleton, *baked, options.max_error_between_keys, where);
    if (!adaptive.ok()) return adaptive.status();
    keys = std::move(adaptive->keys);
    out.first_key_ = std::move(adaptive->first_key);
    out.rotation_error_between_keys_ = adaptive->rotation_error;
    out.translation_error_between_keys_ = adaptive->translation_error;
  } else {
    keys.resize(static_cast<size_t>(frames) * groups);
    for (int f = 0; f < frames; ++f) {
      AppendKey(skeleton, baked->Pose(f), f > 0 ? keys.data() + (f - 1) * groups : nullptr,
                keys.data() + static_cast<size_t>(f) * groups);
    }
  }
  const int key_count = static_cast<int>(keys.size() / groups);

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
        for (int k = 0; k < key_count; ++k) {
          const float v = TranslationAxis(keys[static_cast<size_t>(k) * groups + g], axis)[lane];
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
  for (int k = 0; k + 1 < key_count; ++k) {
    for (int j = 0; j < joints; ++j) {
      const size_t g = static_cast<size_t>(j / 4);
      const glm::quat a = LaneQuat(keys[static_cast<size_t>(k) * groups + g], j % 4);
      const glm::quat b = LaneQuat(keys[static_cast<size_t>(k + 1) * groups + g], j % 4);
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
