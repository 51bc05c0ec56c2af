// glTF export. Section index:
//   1. Binary buffer and accessors
//   2. Curve shape analysis (which channels glTF can write exactly)
//   3. Channel keys: exact STEP / LINEAR plans, resampling, the DOF-space check
//   4. Document assembly: nodes, skin, figure mesh, animations, extras
//   5. Files: GLB container, data URIs, ExportGltf
#include "core/io/gltf/gltf_export.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "core/clip/modifier_bake.h"
#include "core/io/gltf/figure_mesh.h"
#include "core/io/gltf/key_reduction.h"
#include "core/base/atomic_file.h"
#include "core/base/base64.h"
#include "core/project/project_io.h"

namespace kinevo::core {
namespace {

using Json = nlohmann::ordered_json;

constexpr int kFloat = 5126;
constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

// ---------------------------------------------------------------------------
// 1. Binary buffer and accessors

class BinWriter {
 public:
  // Appends a 4-byte aligned buffer view; target 0 writes none.
  int AddView(const void* data, size_t bytes, int target) {
    while (bin_.size() % 4 != 0) bin_.push_back('\0');
    Json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
    if (target != 0) view["target"] = target;
    bin_.append(static_cast<const char*>(data), bytes);
    views_.push_back(std::move(view));
    return static_cast<int>(views_.size()) - 1;
  }

  int AddAccessor(int view, int component_type, size_t count, const char* type, Json min = nullptr,
                  Json max = nullptr) {
    Json a = {
        {"bufferView", view}, {"componentType", component_type}, {"count", count}, {"type", type}};
    if (!min.is_null()) a["min"] = std::move(min);
    if (!max.is_null()) a["max"] = std::move(max);
    accessors_.push_back(std::move(a));
    return static_cast<int>(accessors_.size()) - 1;
  }

  int AddFloats(std::span<const float> values, const char* type, int components, int target,
                bool min_max) {
    const int view = AddView(values.data(), values.size_bytes(), target);
    Json min = nullptr, max = nullptr;
    if (min_max) {
      min = Json::array();
      max = Json::array();
      for (int c = 0; c < components; ++c) {
        float lo = values[c], hi = values[c];
        for (size_t i = c; i < values.size(); i += components) {
          lo = std::min(lo, values[i]);
          hi = std::max(hi, values[i]);
        }
        min.push_back(lo);
        max.push_back(hi);
      }
    }
    return AddAccessor(view, kFloat, values.size() / components, type, std::move(min),
                       std::move(max));
  }

  // Animation inputs are shared between channels with identical key times.
  int AddTimes(const std::vector<float>& times) {
    auto it = time_accessors_.find(times);
    if (it != time_accessors_.end()) return it->second;
    const int a = AddFloats(times, "SCALAR", 1, 0, true);
    time_accessors_.emplace(times, a);
    return a;
  }

  std::string TakeBin() {
    while (bin_.size() % 4 != 0) bin_.push_back('\0');
    return std::move(bin_);
  }
  Json& views() { return views_; }
  Json& accessors() { return accessors_; }

 private:
  std::string bin_;
  Json views_ = Json::array();
  Json accessors_ = Json::array();
  std::map<std::vector<float>, int> time_accessors_;
};

Json QuatJson(const glm::quat& q) {
  return Json::array({q.x, q.y, q.z, q.w});
}
Json Vec3Json(const glm::vec3& v) {
  return Json::array({v.x, v.y, v.z});
}

// ---------------------------------------------------------------------------
// 2. Curve shape analysis
//
// Only the window [0, duration] matters. The analysis picks a plan; the
// frame-by-frame check in section 3 has the last word, so a wrong guess here
// costs keys, never accuracy.

struct CurveShape {
  bool constant = true;            // one value over the whole window
  bool piecewise_constant = true;  // steps only
  bool piecewise_linear = true;    // straight segments and steps
  std::vector<float> key_times;    // key times inside (0, duration)
  std::vector<float> jump_times;   // key times where a step lands on a new value
};

bool SameValue(float a, float b) {
  return a == b;
}

CurveShape AnalyseCurve(const Curve& curve, float duration) {
  CurveShape s;
  const auto& keys = curve.keys();
  if (keys.size() <= 1) return s;
  for (size_t i = 0; i + 1 < keys.size(); ++i) {
    const Key& k0 = keys[i];
    const Key& k1 = keys[i + 1];
    if (k1.time <= 0.0f || k0.time >= duration) continue;  // segment outside the window
    const bool equal = SameValue(k0.value, k1.value);
    bool flat = false, linear = false, step = false;
    switch (k0.interpolation) {
      case Interpolation::kConstant:
        step = true;
        flat = equal;
        break;
      case Interpolation::kLinear:
        linear = true;
        flat = equal;
        break;
      case Interpolation::kEasing:
        flat = equal;
        linear = k0.easing.family == EasingFamily::kLinear;
        break;
      case Interpolation::kBezier: {
        const glm::dvec2 p0(k0.time, k0.value), p1(k0.right_handle), p2(k1.left_handle),
            p3(k1.time, k1.value);
        flat = equal && p1.y == k0.value && p2.y == k0.value;
        const glm::dvec2 d = p3 - p0;
        const double scale = glm::dot(d, d);
        auto cross = [&](const glm::dvec2& p) {
          return std::abs(d.x * (p.y - p0.y) - d.y * (p.x - p0.x));
        };
        linear = cross(p1) <= 1e-9 * scale && cross(p2) <= 1e-9 * scale;
        break;
      }
    }
    if (!flat) {
      s.constant = false;
      if (!step) s.piecewise_constant = false;
      if (!step && !linear) s.piecewise_linear = false;
    }
    if (step && !equal && k1.time < duration) s.jump_times.push_back(k1.time);
    if (k1.time > 0.0f && k1.time < duration) s.key_times.push_back(k1.time);
  }
  if (keys.front().time > 0.0f) s.key_times.insert(s.key_times.begin(), keys.front().time);
  // Outside the keys the curve extrapolates; only holding the end value is
  // known to be exact.
  const bool uncovered = keys.front().time > 0.0f || keys.back().time < duration;
  if (uncovered && curve.extrapolation() != Extrapolation::kConstant && !s.constant) {
    s.piecewise_constant = false;
    s.piecewise_linear = false;
  }
  std::erase_if(s.key_times, [&](float t) { return t <= 0.0f || t >= duration; });
  return s;
}

// ---------------------------------------------------------------------------
// 3. Channel keys

enum class ChannelPath { kRotation, kTranslation };

struct ChannelKeys {
  ChannelPath path = ChannelPath::kRotation;
  bool step = false;
  std::vector<float> times;
  std::vector<glm::vec4> values;  // (x, y, z, w) for rotations; (x, y, z, 0) for translations
  enum class Plan { kStep, kLinear, kResampled } plan = Plan::kResampled;
};

// The clip sampled once at every frame: poses[f * dof_count + d].
struct ClipFrames {
  std::vector<float> times;
  std::vector<float> poses;
  int dof_count = 0;
  float start = 0.0f;  // the first frame's time: 0, or the clip's first key
  std::span<const float> Pose(int f) const {
    return {poses.data() + static_cast<size_t>(f) * dof_count, static_cast<size_t>(dof_count)};
  }
};

// The largest angle (radians) between the rotation nlerp and slerp give for
// two keys a rotation of `turn` apart, over the segment (double precision).
double NlerpDeviation(double turn) {
  const double omega = 0.5 * turn;  // the angle between the two unit quaternions
  double worst = 0.0;
  for (int i = 1; i < 64; ++i) {
    const double u = i / 64.0;
    const double nlerp = std::atan2(u * std::sin(omega), (1.0 - u) + u * std::cos(omega));
    worst = std::max(worst, 2.0 * std::abs(nlerp - u * omega));
  }
  return worst;
}

// Per joint, the widest turn between two rotation keys for which nlerp and
// slerp move no joint below it by more than `tolerance` metres. The budget is
// split evenly over the joints of the deepest chain, since the errors of a
// chain's joints add up at its end.
std::vector<float> MaxSegmentTurns(const Skeleton& skeleton, float tolerance) {
  const int n = skeleton.JointCount();
  const std::vector<glm::mat4> rest = skeleton.Forward(skeleton.DefaultPose());
  std::vector<double> reach(n, 0.0);
  std::vector<int> depth(n, 1);
  int deepest = 1;
  for (int j = 0; j < n; ++j) {
    if (skeleton.joint(j).parent >= 0) depth[j] = depth[skeleton.joint(j).parent] + 1;
    deepest = std::max(deepest, depth[j]);
    for (int a = skeleton.joint(j).parent; a >= 0; a = skeleton.joint(a).parent) {
      reach[a] =
          std::max(reach[a], static_cast<double>(glm::length(glm::vec3(rest[j][3] - rest[a][3]))));
    }
  }
  std::vector<float> out(n, 1.5f);
  if (!(tolerance > 0.0f) || !std::isfinite(tolerance)) return out;
  for (int j = 0; j < n; ++j) {
    if (reach[j] <= 0.0) continue;
    const double budget = tolerance / (deepest * reach[j]);  // radians
    double lo = 0.0, hi = 1.5;
    if (NlerpDeviation(hi) <= budget) continue;
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (NlerpDeviation(mid) <= budget ? lo : hi) = mid;
    }
    out[j] = static_cast<float>(std::max(lo, 1e-4));
  }
  return out;
}

// Per joint, the rotation tolerance: options.rotation_tolerance, tightened
// so that it moves the farthest joint below by at most position_tolerance
// (a 0.1 degree error on the hips is 1.7 mm at the fingertips).
std::vector<float> RotationTolerances(const Skeleton& skeleton, const GltfExportOptions& options) {
  const int n = skeleton.JointCount();
  const std::vector<glm::mat4> rest = skeleton.Forward(skeleton.DefaultPose());
  std::vector<float> out(n, options.rotation_tolerance);
  if (!(options.position_tolerance > 0.0f)) return out;
  for (int j = 0; j < n; ++j) {
    for (int a = skeleton.joint(j).parent; a >= 0; a = skeleton.joint(a).parent) {
      const float reach = glm::length(glm::vec3(rest[j][3] - rest[a][3]));
      if (reach > 0.0f) out[a] = std::min(out[a], options.position_tolerance / reach);
    }
  }
  return out;
}

class ChannelBuilder {
 public:
  ChannelBuilder(const Skeleton& skeleton, const Clip& clip, const std::vector<int>& dof_channel,
                 const ClipFrames& frames, const GltfExportOptions& options)
      : skeleton_(skeleton),
        clip_(clip),
        dof_channel_(dof_channel),
        frames_(frames),
        options_(options) {
    pose_.resize(skeleton.DofCount());
    max_turn_ = MaxSegmentTurns(skeleton, options.nlerp_tolerance);
    rotation_tolerance_ = RotationTolerances(skeleton, options);
    channel_of_dof_.assign(skeleton.DofCount(), -1);
    for (size_t c = 0; c < dof_channel.size(); ++c) {
      if (dof_channel[c] >= 0 && !clip.channels[c].curve.empty())
        channel_of_dof_[dof_channel[c]] = static_cast<int>(c);
    }
  }

  ChannelKeys Build(int joint, ChannelPath path, GltfExportStats* stats) {
    const Joint& j = skeleton_.joint(joint);
    const auto& slots = path == ChannelPath::kRotation ? j.rotation_dof : j.translation_dof;
    std::vector<CurveShape> moving;
    int moving_dof = -1;
    for (int axis = 0; axis < 3; ++axis) {
      const int d = slots[axis];
      if (d < 0 || channel_of_dof_[d] < 0) continue;
      CurveShape shape = AnalyseCurve(clip_.channels[channel_of_dof_[d]].curve, clip_.duration);
      if (!shape.constant) {
        moving.push_back(std::move(shape));
        moving_dof = d;
      }
    }
    const bool all_constant = std::all_of(moving.begin(), moving.end(),
                                          [](const CurveShape& s) { return s.piecewise_constant; });
    const bool all_linear = std::all_of(moving.begin(), moving.end(),
                                        [](const CurveShape& s) { return s.piecewise_linear; });
    const bool exact_linear =
        all_linear && (path == ChannelPath::kTranslation || moving.size() <= 1);

    ChannelKeys keys;
    keys.path = path;
    if (options_.bake) return Resampled(joint, path, stats);
    if (all_constant || exact_linear) {
      keys = ExactKeys(joint, path, moving, all_constant, moving.size() == 1 ? moving_dof : -1);
      double err = 0.0;
      if (Violations(joint, keys, &err).empty()) {
        Record(keys, path, err, stats);
        return keys;
      }
    }
    keys = Resampled(joint, path, stats);
    return keys;
  }

 private:
  glm::vec4 ValueAt(int joint, ChannelPath path, float t) {
    SamplePose(clip_, dof_channel_, skeleton_, t, pose_);
    return FromTransform(skeleton_.LocalTransform(joint, pose_), path);
  }

  static glm::vec4 FromTransform(const Transform& local, ChannelPath path) {
    if (path == ChannelPath::kRotation) {
      const glm::quat q = glm::normalize(local.rotation);
      return {q.x, q.y, q.z, q.w};
    }
    return {local.translation, 0.0f};
  }

  // `moving_dof`: the one DOF that moves in a LINEAR rotation channel (-1 if none).
  ChannelKeys ExactKeys(int joint, ChannelPath path, const std::vector<CurveShape>& moving,
                        bool step, int moving_dof) {
    const float duration = clip_.duration;
    const float start = frames_.start;
    std::set<float> times = {start, duration};
    std::set<float> jumps;
    for (const CurveShape& s : moving) {
      for (float kt : s.key_times) {
        if (kt > start) times.insert(kt);
      }
      if (!step) jumps.insert(s.jump_times.begin(), s.jump_times.end());
    }
    std::vector<float> t(times.begin(), times.end());
    // A step inside a LINEAR sampler: hold the old value until just before the
    // jump. The hold key must stay strictly after the previous key.
    if (!jumps.empty()) {
      std::vector<float> with_holds;
      for (size_t i = 0; i < t.size(); ++i) {
        if (i > 0 && jumps.count(t[i])) {
          const float gap = t[i] - t[i - 1];
          const float hold = t[i] - std::min(1e-3f, 0.5f * gap);
          if (hold > t[i - 1] && hold < t[i]) with_holds.push_back(hold);
        }
        with_holds.push_back(t[i]);
      }
      t = std::move(with_holds);
    }
    ChannelKeys keys;
    keys.path = path;
    keys.step = step;
    keys.plan = step ? ChannelKeys::Plan::kStep : ChannelKeys::Plan::kLinear;
    for (float ti : t) {
      keys.times.push_back(ti);
      keys.values.push_back(ValueAt(joint, path, ti));
    }
    if (path == ChannelPath::kRotation && !step && moving_dof >= 0) {
      // Slerp reproduces a single-axis rotation only along the short arc:
      // split segments over which the moving DOF turns by more than 1.5 rad
      // (the quaternions then stay far from antipodal).
      std::vector<float> split_t;
      std::vector<glm::vec4> split_v;
      std::vector<float> dof_at(keys.times.size());
      for (size_t i = 0; i < keys.times.size(); ++i) {
        ValueAt(joint, path, keys.times[i]);
        dof_at[i] = pose_[moving_dof];
      }
      for (size_t i = 0; i < keys.times.size(); ++i) {
        if (i > 0) {
          const float turn = std::abs(dof_at[i] - dof_at[i - 1]);
          const int pieces = static_cast<int>(std::ceil(turn / std::min(1.5f, max_turn_[joint])));
          for (int p = 1; p < pieces; ++p) {
            float tp = keys.times[i - 1] + (keys.times[i] - keys.times[i - 1]) * p / pieces;
            // On the frame grid when possible, so importers infer the rate.
            const float on_frame =
                static_cast<float>(std::round(tp * static_cast<double>(clip_.frame_rate)) /
                                   static_cast<double>(clip_.frame_rate));
            if (on_frame > split_t.back() && on_frame < keys.times[i]) tp = on_frame;
            if (tp > split_t.back() && tp < keys.times[i]) {
              split_t.push_back(tp);
              split_v.push_back(ValueAt(joint, path, tp));
            }
          }
        }
        split_t.push_back(keys.times[i]);
        split_v.push_back(keys.values[i]);
      }
      keys.times = std::move(split_t);
      keys.values = std::move(split_v);
    }
    AlignHemispheres(&keys);
    return keys;
  }

  ChannelKeys Resampled(int joint, ChannelPath path, GltfExportStats* stats) {
    const int n = static_cast<int>(frames_.times.size());
    std::vector<glm::vec4> samples(n);
    for (int f = 0; f < n; ++f)
      samples[f] = FromTransform(skeleton_.LocalTransform(joint, frames_.Pose(f)), path);
    std::vector<glm::quat> quats;
    std::vector<glm::vec3> points;
    if (path == ChannelPath::kRotation) {
      quats.resize(n);
      for (int f = 0; f < n; ++f) {
        quats[f] = ToQuat(samples[f]);
        if (f > 0 && glm::dot(quats[f], quats[f - 1]) < 0.0f) quats[f] = -quats[f];
        samples[f] = {quats[f].x, quats[f].y, quats[f].z, quats[f].w};
      }
    } else {
      points.resize(n);
      for (int f = 0; f < n; ++f) points[f] = glm::vec3(samples[f]);
    }
    std::vector<char> keep(n, 0);
    ChannelKeys keys;
    keys.path = path;
    keys.plan = ChannelKeys::Plan::kResampled;
    double err = 0.0;
    // Each round keeps the frames the DOF-space check rejected: the segments
    // that hold one are reduced again between their ends (the others stay);
    // the last round keeps every frame, which reproduces the samples exactly.
    // A frame's error depends only on the key segment around it, so after the
    // first round only the frames of segments that changed are decoded again:
    // later rounds cost what they touch, not the whole channel.
    auto reduce = [&](int a, int b) {  // kept frames in [a, b], absolute
      const size_t len = static_cast<size_t>(b - a + 1);
      const std::span<const float> times = std::span<const float>(frames_.times).subspan(a, len);
      const std::span<const char> k = std::span<const char>(keep).subspan(a, len);
      std::vector<int> out =
          path == ChannelPath::kRotation
              ? ReduceSlerpSamples(times, std::span<const glm::quat>(quats).subspan(a, len),
                                   rotation_tolerance_[joint], k)
              : ReduceLinearSamples(times, std::span<const glm::vec3>(points).subspan(a, len),
                                    options_.translation_tolerance, k);
      for (int& i : out) i += a;
      return out;
    };
    std::vector<double> frame_err(n, 0.0);
    std::vector<int> next_kept(n, -1);  // next_kept[a] = b: (a, b) was a segment of the last round
    std::vector<int> last_kept;
    std::vector<int> bad;
    for (int round = 0; round < 8; ++round) {
      std::vector<int> kept;
      if (round == 0 && !options_.bake) {
        kept = reduce(0, n - 1);
      } else if (round == 7 || options_.bake) {
        kept.resize(n);
        for (int f = 0; f < n; ++f) kept[f] = f;
      } else {
        for (int f : bad) keep[f] = 1;
        kept.push_back(0);
        size_t next_bad = 0;
        for (size_t i = 0; i + 1 < last_kept.size(); ++i) {
          const int a = last_kept[i], b = last_kept[i + 1];
          while (next_bad < bad.size() && bad[next_bad] <= a) ++next_bad;
          if (next_bad < bad.size() && bad[next_bad] < b) {
            const std::vector<int> sub = reduce(a, b);
            kept.insert(kept.end(), sub.begin() + 1, sub.end());
          } else {
            kept.push_back(b);
          }
        }
      }
      if (path == ChannelPath::kRotation) kept = SplitWideSegments(kept, quats, max_turn_[joint]);
      keys.times.clear();
      keys.values.clear();
      for (int f : kept) {
        keys.times.push_back(frames_.times[f]);
        keys.values.push_back(samples[f]);
      }
      if (round == 0) {
        FrameErrors(joint, keys, 0, n, 0, frame_err.data());
      } else {
        for (size_t i = 0; i + 1 < kept.size(); ++i) {
          if (next_kept[kept[i]] != kept[i + 1])
            FrameErrors(joint, keys, kept[i], kept[i + 1], i, frame_err.data());
        }
      }
      for (size_t i = 0; i + 1 < last_kept.size(); ++i) next_kept[last_kept[i]] = -1;
      for (size_t i = 0; i + 1 < kept.size(); ++i) next_kept[kept[i]] = kept[i + 1];
      last_kept = std::move(kept);
      bad = Collect(joint, path, frame_err, &err);
      if (bad.empty() || options_.bake) break;  // baked: every frame is already a key
    }
    if (path == ChannelPath::kRotation) SplitBetweenFrames(joint, &keys);
    stats->frames += n;
    Record(keys, path, err, stats);
    return keys;
  }

  // Blender and other clients blend quaternion keys componentwise and
  // normalise (nlerp) where glTF says slerp. Kept frames are added inside any
  // segment that turns by more than `max_turn`, so the two stay within the
  // nlerp tolerance; adjacent frames are never split.
  static std::vector<int> SplitWideSegments(const std::vector<int>& kept,
                                            const std::vector<glm::quat>& quats, float max_turn) {
    std::vector<int> out;
    out.reserve(kept.size());
    for (size_t i = 0; i < kept.size(); ++i) {
      if (i > 0) {
        const int a = kept[i - 1], b = kept[i];
        const float turn = TurnAngle(quats[a], quats[b]);
        const int pieces = std::min(b - a, static_cast<int>(std::ceil(turn / max_turn)));
        for (int p = 1; p < pieces; ++p) {
          const int f = a + static_cast<int>(std::lround(static_cast<double>(b - a) * p / pieces));
          if (f > out.back() && f < b) out.push_back(f);
        }
      }
      out.push_back(kept[i]);
    }
    return out;
  }

  // Where a rotation turns faster than max_turn between two keys a frame
  // apart, keys are added by bisection, sampled from the clip (exact, so no frame's error
  // changes): at most 5 levels, 32 pieces per segment.
  void SplitBetweenFrames(int joint, ChannelKeys* keys) {
    std::vector<float> times = {keys->times.front()};
    std::vector<glm::vec4> values = {keys->values.front()};
    const float max_turn = max_turn_[joint];
    std::function<void(float, glm::vec4, float, glm::vec4, int)> split =
        [&](float t0, glm::vec4 v0, float t1, glm::vec4 v1, int depth) {
          const float tm = 0.5f * (t0 + t1);
          if (depth >= 5 || !(tm > t0 && tm < t1)) return;
          glm::vec4 vm = ValueAt(joint, ChannelPath::kRotation, tm);
          if (glm::dot(vm, v0) < 0.0f) vm = -vm;
          if (TurnAngle(ToQuat(v0), ToQuat(vm)) + TurnAngle(ToQuat(vm), ToQuat(v1)) <= max_turn)
            return;
          split(t0, v0, tm, vm, depth + 1);
          times.push_back(tm);
          values.push_back(vm);
          split(tm, vm, t1, v1, depth + 1);
        };
    // Over several frames the DOF check already bounds the path between the
    // keys; only keys at most a frame apart, turning by more than half the
    // limit, are looked into (each look samples the whole pose).
    const float frame = 1.0001f / clip_.frame_rate;
    for (size_t i = 1; i < keys->times.size(); ++i) {
      glm::vec4 v = keys->values[i];
      if (glm::dot(v, values.back()) < 0.0f) v = -v;
      if (keys->times[i] - times.back() <= frame &&
          TurnAngle(ToQuat(values.back()), ToQuat(v)) > 0.5f * max_turn)
        split(times.back(), values.back(), keys->times[i], v, 0);
      if (glm::dot(v, values.back()) < 0.0f) v = -v;
      times.push_back(keys->times[i]);
      values.push_back(v);
    }
    keys->times = std::move(times);
    keys->values = std::move(values);
  }

  static float TurnAngle(const glm::quat& a, const glm::quat& b) {
    const float d = std::min(1.0f, std::abs(glm::dot(a, b)));
    return 2.0f * std::acos(d);
  }

  void Record(const ChannelKeys& keys, ChannelPath path, double err, GltfExportStats* stats) {
    switch (keys.plan) {
      case ChannelKeys::Plan::kStep:
        ++stats->step_channels;
        break;
      case ChannelKeys::Plan::kLinear:
        ++stats->linear_channels;
        break;
      case ChannelKeys::Plan::kResampled:
        ++stats->resampled_channels;
        break;
    }
    ++stats->channels;
    stats->keys += static_cast<long long>(keys.times.size());
    double& max_err =
        path == ChannelPath::kRotation ? stats->max_rotation_error : stats->max_translation_error;
    max_err = std::max(max_err, err);
  }

  static glm::quat ToQuat(const glm::vec4& v) { return glm::quat(v.w, v.x, v.y, v.z); }

  static void AlignHemispheres(ChannelKeys* keys) {
    if (keys->path != ChannelPath::kRotation) return;
    for (size_t i = 1; i < keys->values.size(); ++i) {
      if (glm::dot(keys->values[i], keys->values[i - 1]) < 0.0f) keys->values[i] = -keys->values[i];
    }
  }

  // The frames at which decoding the keys as glTF (and then as ImportGltf
  // does, back into the joint's DOFs) misses the clip by more than the
  // tolerance. `max_error` receives the largest DOF error.
  std::vector<int> Violations(int joint, const ChannelKeys& keys, double* max_error) const {
    std::vector<double> err(frames_.times.size());
    FrameErrors(joint, keys, 0, static_cast<int>(err.size()), 0, err.data());
    return Collect(joint, keys.path, err, max_error);
  }

  std::vector<int> Collect(int joint, ChannelPath path, const std::vector<double>& err,
                           double* max_error) const {
    const float tol = path == ChannelPath::kRotation ? rotation_tolerance_[joint]
                                                     : options_.translation_tolerance;
    std::vector<int> bad;
    double worst = 0.0;
    for (size_t f = 0; f < err.size(); ++f) {
      worst = std::max(worst, err[f]);
      if (err[f] > tol) bad.push_back(static_cast<int>(f));
    }
    *max_error = worst;
    return bad;
  }

  // err[f] for frames f in [f0, f1): the largest DOF error at frame f of
  // decoding `keys`. `seg` is a key segment that starts at or before frame f0.
  void FrameErrors(int joint, const ChannelKeys& keys, int f0, int f1, size_t seg,
                   double* err) const {
    const Joint& j = skeleton_.joint(joint);
    const glm::quat rest_inv = glm::inverse(glm::normalize(j.rest_rotation));
    const bool rotation = keys.path == ChannelPath::kRotation;
    const auto& slots = rotation ? j.rotation_dof : j.translation_dof;
    size_t slerp_seg = SIZE_MAX;  // the segment `slerp` was set up for
    GltfSlerpSegment slerp(glm::quat(1, 0, 0, 0), glm::quat(1, 0, 0, 0));
    for (int f = f0; f < f1; ++f) {
      const float t = frames_.times[f];
      while (seg + 1 < keys.times.size() && keys.times[seg + 1] <= t) ++seg;
      glm::vec4 v;
      if (t <= keys.times.front()) {
        v = keys.values.front();
      } else if (seg + 1 >= keys.times.size()) {
        v = keys.values.back();
      } else if (keys.step) {
        v = keys.values[seg];
      } else {
        const float u = (t - keys.times[seg]) / (keys.times[seg + 1] - keys.times[seg]);
        if (rotation) {
          if (slerp_seg != seg) {
            slerp = GltfSlerpSegment(ToQuat(keys.values[seg]), ToQuat(keys.values[seg + 1]));
            slerp_seg = seg;
          }
          const glm::quat q = slerp.At(u);
          v = {q.x, q.y, q.z, q.w};
        } else {
          v = keys.values[seg] + (keys.values[seg + 1] - keys.values[seg]) * u;
        }
      }
      const std::span<const float> pose = frames_.Pose(f);
      glm::vec3 original(0.0f);
      for (int axis = 0; axis < 3; ++axis) {
        if (slots[axis] >= 0) original[axis] = pose[slots[axis]];
      }
      glm::vec3 decoded;
      if (rotation) {
        decoded = QuatToEulerNear(j.order, rest_inv * ToQuat(v), original);
      } else {
        decoded = glm::vec3(v) - j.rest_translation;
      }
      double e = 0.0;
      for (int axis = 0; axis < 3; ++axis) {
        if (slots[axis] >= 0)
          e = std::max(e, std::abs(static_cast<double>(decoded[axis]) - original[axis]));
      }
      err[f] = e;
    }
  }

  const Skeleton& skeleton_;
  const Clip& clip_;
  const std::vector<int>& dof_channel_;
  const ClipFrames& frames_;
  const GltfExportOptions& options_;
  std::vector<float> pose_;
  std::vector<float> max_turn_;            // per joint: widest rotation between keys (radians)
  std::vector<float> rotation_tolerance_;  // per joint: the DOF tolerance (radians)
  std::vector<int> channel_of_dof_;
};

// ---------------------------------------------------------------------------
// 4. Document assembly

Json DofKindJson(DofKind kind) {
  return DofKindSuffix(kind);
}

struct CharacterNodes {
  int first_node = 0;  // node index of joint 0; joint j is first_node + j
};

// A node's TRS from a world matrix (the scene's pivot folded into the
// translation), so clients that read only TRS place it the same.
void PutPlacement(const glm::mat4& world, Json* node) {
  const glm::vec3 translation = glm::vec3(world[3]);
  const glm::vec3 scale(glm::length(glm::vec3(world[0])), glm::length(glm::vec3(world[1])),
                        glm::length(glm::vec3(world[2])));
  if (!(scale.x > 0.0f && scale.y > 0.0f && scale.z > 0.0f)) return;
  const glm::mat3 r = glm::mat3(glm::vec3(world[0]) / scale.x, glm::vec3(world[1]) / scale.y,
                                glm::vec3(world[2]) / scale.z);
  const glm::quat rotation = glm::normalize(glm::quat_cast(r));
  if (translation != glm::vec3(0.0f)) (*node)["translation"] = Vec3Json(translation);
  if (rotation != glm::quat(1.0f, 0.0f, 0.0f, 0.0f)) (*node)["rotation"] = QuatJson(rotation);
  if (glm::any(glm::greaterThan(glm::abs(scale - glm::vec3(1.0f)), glm::vec3(1e-6f))))
    (*node)["scale"] = Vec3Json(scale);
}

// The character's own root node: named after it, carrying its scene
// placement, parent of its root joints. Clients that build one armature per
// skin root (Blender) then get one armature per character, named after it.
// Returns the node index of joint 0 (joint j is that + j).
int AddCharacter(const Character& character, const glm::mat4& placement, bool generate_mesh,
                 BinWriter* bin, Json* doc) {
  const Skeleton& skeleton = character.skeleton;
  const int root_node = static_cast<int>((*doc)["nodes"].size());
  const int first = root_node + 1;
  {
    Json root = {{"name", character.name}};
    Json c = Json::array();
    for (int j = 0; j < skeleton.JointCount(); ++j) {
      if (skeleton.joint(j).parent < 0) c.push_back(first + j);
    }
    root["children"] = std::move(c);
    PutPlacement(placement, &root);
    root["extras"] = {{"kinevo", {{"character", character.name}}}};
    (*doc)["nodes"].push_back(std::move(root));
    (*doc)["scenes"][0]["nodes"].push_back(root_node);
  }
  const std::vector<float> rest_pose = skeleton.DefaultPose();
  const std::vector<glm::mat4> bind = skeleton.Forward(rest_pose);
  for (int j = 0; j < skeleton.JointCount(); ++j) {
    const Joint& joint = skeleton.joint(j);
    const Transform local = skeleton.LocalTransform(j, rest_pose);
    Json node = {{"name", joint.name}};
    const std::vector<int> children = skeleton.Children(j);
    if (!children.empty()) {
      Json c = Json::array();
      for (int child : children) c.push_back(first + child);
      node["children"] = std::move(c);
    }
    node["rotation"] = QuatJson(glm::normalize(local.rotation));
    node["translation"] = Vec3Json(local.translation);
    Json dofs = Json::array();
    for (int d = 0; d < skeleton.DofCount(); ++d) {
      const Dof& dof = skeleton.dof(d);
      if (dof.joint != j) continue;
      dofs.push_back({{"kind", DofKindJson(dof.kind)},
                      {"min", dof.min},
                      {"max", dof.max},
                      {"default", dof.default_value}});
    }
    node["extras"] = {{"kinevo",
                       {{"order", std::string(RotationOrderName(joint.order))},
                        {"rest_translation", Vec3Json(joint.rest_translation)},
                        {"rest_rotation", QuatJson(joint.rest_rotation)},
                        {"dofs", std::move(dofs)}}}};
    (*doc)["nodes"].push_back(std::move(node));
  }
  // Skin: inverse bind matrices of the rest pose, rigid, so the bottom row is
  // exactly (0, 0, 0, 1) as the validator requires.
  std::vector<float> ibm;
  ibm.reserve(static_cast<size_t>(skeleton.JointCount()) * 16);
  for (int j = 0; j < skeleton.JointCount(); ++j) {
    glm::mat4 m = glm::inverse(bind[j]);
    m[0][3] = m[1][3] = m[2][3] = 0.0f;
    m[3][3] = 1.0f;
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) ibm.push_back(m[c][r]);
    }
  }
  const int ibm_accessor = bin->AddFloats(ibm, "MAT4", 16, 0, false);
  Json joints = Json::array();
  for (int j = 0; j < skeleton.JointCount(); ++j) joints.push_back(first + j);
  const int skin = static_cast<int>((*doc)["skins"].size());
  (*doc)["skins"].push_back(
      {{"name", character.name},
       {"inverseBindMatrices", ibm_accessor},
       {"skeleton", root_node},
       {"joints", std::move(joints)},
       {"extras", {{"kinevo", {{"character", character.name}, {"version", 1}}}}}});

  if (generate_mesh) {
    const FigureMesh mesh = BuildFigureMesh(skeleton, bind);
    const size_t vcount = mesh.positions.size();
    std::vector<float> pos, nrm, wts;
    pos.reserve(vcount * 3);
    nrm.reserve(vcount * 3);
    wts.reserve(vcount * 4);
    for (size_t v = 0; v < vcount; ++v) {
      for (int c = 0; c < 3; ++c) {
        pos.push_back(mesh.positions[v][c]);
        nrm.push_back(mesh.normals[v][c]);
      }
      wts.insert(wts.end(), {1.0f, 0.0f, 0.0f, 0.0f});
    }
    Json attributes;
    attributes["POSITION"] = bin->AddFloats(pos, "VEC3", 3, kArrayBuffer, true);
    attributes["NORMAL"] = bin->AddFloats(nrm, "VEC3", 3, kArrayBuffer, false);
    if (skeleton.JointCount() <= 256) {
      std::vector<uint8_t> jnt(vcount * 4, 0);
      for (size_t v = 0; v < vcount; ++v) jnt[v * 4] = static_cast<uint8_t>(mesh.joints[v]);
      attributes["JOINTS_0"] = bin->AddAccessor(bin->AddView(jnt.data(), jnt.size(), kArrayBuffer),
                                                kUnsignedByte, vcount, "VEC4");
    } else {
      std::vector<uint16_t> jnt(vcount * 4, 0);
      for (size_t v = 0; v < vcount; ++v) jnt[v * 4] = mesh.joints[v];
      attributes["JOINTS_0"] = bin->AddAccessor(
          bin->AddView(jnt.data(), jnt.size() * 2, kArrayBuffer), kUnsignedShort, vcount, "VEC4");
    }
    attributes["WEIGHTS_0"] = bin->AddFloats(wts, "VEC4", 4, kArrayBuffer, false);
    int indices;
    if (vcount <= 65535) {
      std::vector<uint16_t> idx(mesh.indices.begin(), mesh.indices.end());
      indices = bin->AddAccessor(bin->AddView(idx.data(), idx.size() * 2, kElementArrayBuffer),
                                 kUnsignedShort, idx.size(), "SCALAR");
    } else {
      indices = bin->AddAccessor(
          bin->AddView(mesh.indices.data(), mesh.indices.size() * 4, kElementArrayBuffer),
          kUnsignedInt, mesh.indices.size(), "SCALAR");
    }
    const int mesh_index = static_cast<int>((*doc)["meshes"].size());
    (*doc)["meshes"].push_back({{"name", character.name + "_figure"},
                                {"primitives", Json::array({{{"attributes", std::move(attributes)},
                                                             {"indices", indices},
                                                             {"material", 0}}})}});
    const int mesh_node = static_cast<int>((*doc)["nodes"].size());
    (*doc)["nodes"].push_back(
        {{"name", character.name + "_figure"}, {"mesh", mesh_index}, {"skin", skin}});
    (*doc)["scenes"][0]["nodes"].push_back(mesh_node);
  }
  return first;
}

// Props as empty nodes (their kind and size in extras) and cameras as glTF
// perspective cameras, each placed as in the scene; both look down -Z.
void AddPropsAndCameras(const Scene& scene, const std::vector<glm::mat4>& world, Json* doc) {
  auto place = [&](int node, Json* out) {
    if (node >= 0 && node < static_cast<int>(world.size())) PutPlacement(world[node], out);
  };
  for (const Prop& prop : scene.props) {
    Json node = {{"name", prop.name}};
    place(prop.node, &node);
    node["extras"] = {
        {"kinevo",
         {{"prop", std::string(PropKindName(prop.kind))}, {"size", Vec3Json(prop.size)}}}};
    (*doc)["scenes"][0]["nodes"].push_back((*doc)["nodes"].size());
    (*doc)["nodes"].push_back(std::move(node));
  }
  for (const Camera& camera : scene.cameras) {
    const int index = static_cast<int>((*doc)["cameras"].size());
    (*doc)["cameras"].push_back(
        {{"name", camera.name},
         {"type", "perspective"},
         {"perspective",
          {{"yfov", camera.fov_y}, {"znear", camera.near_plane}, {"zfar", camera.far_plane}}}});
    Json node = {{"name", camera.name}, {"camera", index}};
    place(camera.node, &node);
    (*doc)["scenes"][0]["nodes"].push_back((*doc)["nodes"].size());
    (*doc)["nodes"].push_back(std::move(node));
  }
}

// One glTF animation for the clip; with `into`, its channels and samplers are
// appended to that animation object instead (the timeline: one animation
// over several characters).
Status AddAnimation(const Clip& clip, const Skeleton& skeleton, int first_node,
                    const GltfExportOptions& options, BinWriter* bin, Json* doc,
                    GltfExportStats* stats, Json* into = nullptr) {
  if (!(clip.duration > 0.0f) || !(clip.frame_rate > 0.0f) || !std::isfinite(clip.duration) ||
      !std::isfinite(clip.frame_rate)) {
    return Status::Error("clip '" + clip.name + "': duration and frame rate must be positive");
  }
  // glTF has no modifiers: write the motion they make, baked to keys.
  if (HasModifiers(clip)) {
    return AddAnimation(WithModifiersBaked(clip), skeleton, first_node, options, bin, doc, stats,
                        into);
  }
  const std::vector<int> dof_channel = ResolveDofChannels(clip, skeleton);
  ClipFrames frames;
  frames.dof_count = skeleton.DofCount();
  const int n = clip.FrameCount();
  frames.times.reserve(n);
  frames.poses.resize(static_cast<size_t>(n) * frames.dof_count);
  // A clip whose curves all begin after 0 (an action on Blender frames 1-40)
  // is written from its first key: glTF holds the first key's value before
  // it, which is what the clip does, and clients keep the clip's start frame.
  frames.start = clip.duration;
  for (size_t c = 0; c < clip.channels.size(); ++c) {
    if (dof_channel[c] < 0) continue;
    const Curve& curve = clip.channels[c].curve;
    if (curve.empty() || curve.keys().front().time <= 0.0f ||
        curve.extrapolation() != Extrapolation::kConstant) {
      frames.start = 0.0f;
      break;
    }
    frames.start = std::min(frames.start, curve.keys().front().time);
  }
  if (!(frames.start < clip.duration)) frames.start = 0.0f;
  float last = -1.0f;
  if (frames.start > 0.0f) {
    frames.times.push_back(frames.start);
    last = frames.start;
  }
  for (int f = 0; f < n; ++f) {
    const float t = std::min(static_cast<float>(f / static_cast<double>(clip.frame_rate)),
                             clip.duration);  // as Bake
    if (t <= last) continue;                  // guards a float tie at the very end
    last = t;
    frames.times.push_back(t);
  }
  frames.poses.resize(frames.times.size() * frames.dof_count);
  for (size_t f = 0; f < frames.times.size(); ++f) {
    SamplePose(clip, dof_channel, skeleton, frames.times[f],
               std::span<float>(frames.poses.data() + f * frames.dof_count, frames.dof_count));
  }

  ChannelBuilder builder(skeleton, clip, dof_channel, frames, options);
  Json channels = into ? std::move((*into)["channels"]) : Json::array();
  Json samplers = into ? std::move((*into)["samplers"]) : Json::array();
  auto add = [&](int joint, ChannelPath path) {
    const ChannelKeys keys = builder.Build(joint, path, stats);
    std::vector<float> out;
    const int comps = path == ChannelPath::kRotation ? 4 : 3;
    out.reserve(keys.values.size() * comps);
    for (const glm::vec4& v : keys.values) {
      for (int c = 0; c < comps; ++c) out.push_back(v[c]);
    }
    const int input = bin->AddTimes(keys.times);
    const int output = bin->AddFloats(out, comps == 4 ? "VEC4" : "VEC3", comps, 0, false);
    const int sampler = static_cast<int>(samplers.size());
    samplers.push_back(
        {{"input", input}, {"interpolation", keys.step ? "STEP" : "LINEAR"}, {"output", output}});
    channels.push_back({{"sampler", sampler},
                        {"target",
                         {{"node", first_node + joint},
                          {"path", path == ChannelPath::kRotation ? "rotation" : "translation"}}}});
  };
  for (int j = 0; j < skeleton.JointCount(); ++j) {
    const Joint& joint = skeleton.joint(j);
    auto has = [](const std::array<int, 3>& s) { return s[0] >= 0 || s[1] >= 0 || s[2] >= 0; };
    if (has(joint.rotation_dof)) add(j, ChannelPath::kRotation);
    if (has(joint.translation_dof)) add(j, ChannelPath::kTranslation);
  }
  if (into) {
    (*into)["channels"] = std::move(channels);
    (*into)["samplers"] = std::move(samplers);
    return Status::Ok();
  }
  if (channels.empty()) {
    return Status::Error("clip '" + clip.name + "': character '" + clip.character +
                         "' has no DOFs, so there is nothing to animate");
  }
  ++stats->animations;
  (*doc)["animations"].push_back({{"name", clip.name},
                                  {"channels", std::move(channels)},
                                  {"samplers", std::move(samplers)},
                                  {"extras",
                                   {{"kinevo",
                                     {{"character", clip.character},
                                      {"frame_rate", clip.frame_rate},
                                      {"duration", clip.duration},
                                      {"loop", clip.loop}}}}}});
  return Status::Ok();
}

// The timeline's motion of one character as a clip: every DOF keyed
// linearly at every timeline frame (EvaluateTimeline: strips, blends,
// weights), time 0 at the timeline's start. The export then reduces it as
// any clip.
Clip BakeTimeline(const Timeline& timeline, std::span<const Clip> clips, const Character& c) {
  Clip clip;
  clip.name = "timeline";
  clip.character = c.name;
  clip.frame_rate = timeline.frame_rate;
  clip.duration = timeline.end - timeline.start;
  const int frames = clip.FrameCount();
  const int dofs = c.skeleton.DofCount();
  std::vector<std::vector<Key>> keys(dofs);
  std::vector<float> q(dofs);
  for (int f = 0; f < frames; ++f) {
    const float t =
        std::min(static_cast<float>(f / static_cast<double>(clip.frame_rate)), clip.duration);
    if (f > 0 && !keys.empty() && !keys[0].empty() && t <= keys[0].back().time) continue;
    EvaluateTimeline(timeline, clips, c.name, c.skeleton, timeline.start + t, q);
    for (int d = 0; d < dofs; ++d) {
      Key k;
      k.time = t;
      k.value = q[d];
      k.interpolation = Interpolation::kLinear;
      keys[d].push_back(k);
    }
  }
  for (int d = 0; d < dofs; ++d) {
    Channel ch;
    ch.target = c.skeleton.dof(d).name;
    ch.kind = ChannelKind::kDof;
    ch.curve = Curve(std::move(keys[d]));
    clip.channels.push_back(std::move(ch));
  }
  return clip;
}

// ---------------------------------------------------------------------------
// 5. Files

// Percent-encodes everything but RFC 3986's unreserved characters.
std::string UriEncode(std::string_view name) {
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      out += static_cast<char>(c);
    } else {
      static constexpr char kHex[] = "0123456789ABCDEF";
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

void PutU32(std::string* s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

}  // namespace

Expected<GltfDocument> BuildGltf(const Project& project, const GltfExportOptions& options,
                                 const std::string& bin_uri, bool embed) {
  if (!(options.rotation_tolerance > 0.0f) || !(options.translation_tolerance > 0.0f)) {
    return Status::Error("glTF export: tolerances must be positive");
  }
  // The timeline: one baked clip per character it animates, written as one
  // animation over all of them.
  std::vector<Clip> baked;
  if (options.timeline) {
    const Timeline& tl = project.timeline;
    if (!(tl.end > tl.start) || !(tl.frame_rate > 0.0f))
      return Status::Error("glTF export: project '" + project.name + "' has an empty timeline");
    for (const Track& track : tl.tracks) {
      if (track.mute || track.strips.empty()) continue;
      const int c = project.scene.FindCharacter(track.character);
      if (c < 0) continue;
      if (std::any_of(baked.begin(), baked.end(),
                      [&](const Clip& b) { return b.character == track.character; }))
        continue;
      const double frames = (static_cast<double>(tl.end) - tl.start) * tl.frame_rate;
      if (frames > 1e6)
        return Status::Error("glTF export: the timeline is too long to bake (" +
                             std::to_string(static_cast<long long>(frames)) + " frames)");
      baked.push_back(BakeTimeline(tl, project.clips, project.scene.characters[c]));
    }
    if (baked.empty())
      return Status::Error("glTF export: project '" + project.name +
                           "' has no timeline track that plays a clip");
  }
  std::vector<const Clip*> clips;
  if (options.timeline) {
    for (const Clip& b : baked) clips.push_back(&b);
  } else if (options.clips.empty()) {
    for (const Clip& c : project.clips) clips.push_back(&c);
  } else {
    for (const std::string& name : options.clips) {
      const int i = project.FindClip(name);
      if (i < 0)
        return Status::Error("glTF export: project '" + project.name + "' has no clip named '" +
                             name + "'");
      clips.push_back(&project.clips[i]);
    }
  }
  // Characters: those the clips animate, in scene order; all when no clips.
  std::vector<int> characters;
  for (const Clip* clip : clips) {
    const int c = project.scene.FindCharacter(clip->character);
    if (c < 0) {
      return Status::Error("glTF export: clip '" + clip->name + "' animates character '" +
                           clip->character + "', which the scene does not have");
    }
    if (std::find(characters.begin(), characters.end(), c) == characters.end())
      characters.push_back(c);
  }
  if (clips.empty()) {
    for (int c = 0; c < static_cast<int>(project.scene.characters.size()); ++c)
      characters.push_back(c);
  }
  if (characters.empty())
    return Status::Error("glTF export: project '" + project.name + "' has no character to export");
  std::sort(characters.begin(), characters.end());

  Json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "Kinevo glTF exporter"}};
  doc["scene"] = 0;
  // glTF has no frame rate; clients that look for one read the scene's
  // extras (the clips' own rates are in each animation's extras).
  const float scene_rate = !clips.empty() ? clips.front()->frame_rate : 30.0f;
  doc["scenes"] = Json::array(
      {{{"name", project.name},
        {"nodes", Json::array()},
        {"extras", {{"frame_rate", scene_rate}, {"kinevo", {{"frame_rate", scene_rate}}}}}}});
  doc["nodes"] = Json::array();
  doc["skins"] = Json::array();
  doc["meshes"] = Json::array();
  doc["cameras"] = Json::array();
  doc["animations"] = Json::array();
  BinWriter bin;
  GltfDocument out;
  std::map<int, int> first_node;
  const std::vector<glm::mat4> world = project.scene.WorldMatrices();
  auto placement = [&](int node) {
    return node >= 0 && node < static_cast<int>(world.size()) ? world[node] : glm::mat4(1.0f);
  };
  for (int c : characters) {
    const Character& character = project.scene.characters[c];
    if (Status s = character.skeleton.Validate(); !s.ok()) {
      return Status::Error("glTF export: character '" + character.name + "': " + s.message());
    }
    first_node[c] =
        AddCharacter(character, placement(character.node), options.generate_mesh, &bin, &doc);
  }
  AddPropsAndCameras(project.scene, world, &doc);
  Json timeline = {{"name", "timeline"}, {"channels", Json::array()}, {"samplers", Json::array()}};
  for (const Clip* clip : clips) {
    const int c = project.scene.FindCharacter(clip->character);
    const Skeleton& skeleton = project.scene.characters[c].skeleton;
    if (Status s = AddAnimation(*clip, skeleton, first_node[c], options, &bin, &doc, &out.stats,
                                options.timeline ? &timeline : nullptr);
        !s.ok()) {
      return Status::Error("glTF export: " + s.message());
    }
  }
  if (options.timeline) {
    Json names = Json::array();
    for (const Clip* clip : clips) names.push_back(clip->character);
    timeline["extras"] = {{"kinevo",
                           {{"characters", std::move(names)},
                            {"frame_rate", project.timeline.frame_rate},
                            {"duration", project.timeline.end - project.timeline.start},
                            {"loop", false}}}};
    ++out.stats.animations;
    doc["animations"].push_back(std::move(timeline));
  }
  if (options.generate_mesh) {
    doc["materials"] = Json::array({{{"name", "kinevo_figure"},
                                     {"pbrMetallicRoughness",
                                      {{"baseColorFactor", {0.72, 0.74, 0.78, 1.0}},
                                       {"metallicFactor", 0.0},
                                       {"roughnessFactor", 0.7}}}}});
  }
  for (const char* key : {"meshes", "cameras", "animations", "skins"}) {
    if (doc[key].empty()) doc.erase(key);
  }
  out.bin = bin.TakeBin();
  doc["accessors"] = std::move(bin.accessors());
  doc["bufferViews"] = std::move(bin.views());
  Json buffer = {{"byteLength", out.bin.size()}};
  if (!bin_uri.empty()) {
    buffer["uri"] = bin_uri;
  } else if (embed) {
    buffer["uri"] = "data:application/octet-stream;base64," + EncodeBase64(out.bin);
  }
  doc["buffers"] = Json::array({std::move(buffer)});
  out.json = doc.dump(1);
  return out;
}

std::string PackGlb(const GltfDocument& document) {
  std::string json = document.json;
  while (json.size() % 4 != 0) json.push_back(' ');
  std::string bin = document.bin;
  while (bin.size() % 4 != 0) bin.push_back('\0');
  const bool has_bin = !bin.empty();
  const size_t total = 12 + 8 + json.size() + (has_bin ? 8 + bin.size() : 0);
  std::string out;
  out.reserve(total);
  out += "glTF";
  PutU32(&out, 2);
  PutU32(&out, static_cast<uint32_t>(total));
  PutU32(&out, static_cast<uint32_t>(json.size()));
  PutU32(&out, 0x4E4F534Au);  // "JSON"
  out += json;
  if (has_bin) {
    PutU32(&out, static_cast<uint32_t>(bin.size()));
    PutU32(&out, 0x004E4942u);  // "BIN\0"
    out += bin;
  }
  return out;
}

Status ExportGltf(const Project& project, const GltfExportOptions& options, const std::string& path,
                  GltfExportStats* stats) {
  const size_t slash = path.find_last_of('/');
  const std::string file = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = file.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : Lower(file.substr(dot));
  if (ext != ".glb" && ext != ".gltf") {
    return Status::Error(path + ": unknown glTF extension '" + ext + "'; use .glb or .gltf");
  }
  const bool glb = ext == ".glb";
  const std::string stem = file.substr(0, dot);
  const std::string bin_name = stem + ".bin";
  const bool external = !glb && !options.embed_buffers;
  Expected<GltfDocument> doc =
      BuildGltf(project, options, external ? UriEncode(bin_name) : "", !glb);
  if (!doc.ok()) return Status::Error(path + ": " + doc.message());
  if (stats) *stats = doc->stats;
  if (glb) return WriteFileAtomic(path, PackGlb(*doc), false);
  if (external) {
    const std::string bin_path = path.substr(0, path.size() - file.size()) + bin_name;
    if (Status s = WriteFileAtomic(bin_path, doc->bin, false); !s.ok()) return s;
  }
  return WriteFileAtomic(path, doc->json, false);
}

}  // namespace kinevo::core
