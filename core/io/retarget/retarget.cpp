#include "core/io/retarget/retarget.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/io/gltf/key_reduction.h"
#include "core/base/atomic_file.h"
#include "core/io/retarget/rig_map.h"

namespace kinevo::core {
namespace {

// Far below what an animator sees: keys this close to a straight line are dropped.
constexpr float kKeyTolerance = 1e-5f;

glm::quat RotationBetween(const glm::vec3& from, const glm::vec3& to) {
  const glm::vec3 a = glm::normalize(from), b = glm::normalize(to);
  const float d = glm::dot(a, b);
  if (d > 1.0f - 1e-7f) return glm::quat(1, 0, 0, 0);
  if (d < -1.0f + 1e-7f) {
    glm::vec3 axis = glm::cross(a, glm::vec3(1, 0, 0));
    if (glm::length(axis) < 1e-4f) axis = glm::cross(a, glm::vec3(0, 1, 0));
    return glm::angleAxis(3.14159265f, glm::normalize(axis));
  }
  const glm::vec3 c = glm::cross(a, b);
  return glm::normalize(glm::quat(1.0f + d, c.x, c.y, c.z));
}

glm::quat RotationOf(const glm::mat4& m) {
  glm::mat3 r(m);
  for (int i = 0; i < 3; ++i) r[i] = glm::normalize(r[i]);
  return glm::normalize(glm::quat_cast(r));
}

}  // namespace

JointMap DefaultJointMap(const Skeleton& source, const Skeleton& target) {
  Expected<AutoJointMap> map = AutoMap(source, target);
  return map ? map->ToJointMap() : JointMap{};
}

Expected<JointMap> ParseJointMap(std::string_view json, const std::string& name) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json.begin(), json.end());
  } catch (const nlohmann::json::parse_error& e) {
    return Status::Error(name + ": invalid JSON at byte " + std::to_string(e.byte));
  } catch (const nlohmann::json::exception& e) {
    // A number too large for a double ("1e999") is out_of_range, not a parse_error.
    return Status::Error(name + ": invalid JSON: " + e.what());
  }
  if (!doc.is_object())
    return Status::Error(name + " /: expected an object {\"target joint\": \"source joint\"}");
  JointMap map;
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (!it.value().is_string()) {
      return Status::Error(name + " /" + it.key() +
                           ": expected the source joint's name as a string");
    }
    map[it.key()] = it.value().get<std::string>();
  }
  return map;
}

Expected<JointMap> LoadJointMap(const std::string& path) {
  Expected<std::string> text = ReadFile(path, size_t{16} << 20);
  if (!text.ok()) return text.status();
  const size_t slash = path.find_last_of('/');
  return ParseJointMap(*text, slash == std::string::npos ? path : path.substr(slash + 1));
}

Expected<Clip> RetargetClip(const Clip& source_clip, const Skeleton& source, const Skeleton& target,
                            const std::string& target_character, const JointMap& map,
                            const RetargetOptions& options) {
  const int tn = target.JointCount();
  std::vector<int> src_of(tn, -1);
  int mapped = 0;
  for (const auto& [t, s] : map) {
    const int tj = target.FindJoint(t);
    if (tj < 0) return Status::Error("retarget: the target skeleton has no joint '" + t + "'");
    const int sj = source.FindJoint(s);
    if (sj < 0)
      return Status::Error("retarget: the source skeleton has no joint '" + s + "' (mapped to '" +
                           t + "')");
    src_of[tj] = sj;
    ++mapped;
  }
  if (mapped == 0) {
    return Status::Error(
        "retarget: the joint map maps no joint; give one by hand (kinevo-cli import --retarget "
        "CHARACTER --map MAP.json, {\"target joint\": \"source joint\", ...}, or the Import "
        "dialog's table)");
  }
  Expected<BakedClip> baked = Bake(source_clip, source);
  if (!baked.ok()) return Status::Error("retarget: " + baked.message());

  const std::vector<glm::mat4> s_rest = source.Forward(source.DefaultPose());
  const std::vector<float> t_rest_pose = target.DefaultPose();
  const std::vector<glm::mat4> t_rest = target.Forward(t_rest_pose);
  auto pos = [](const glm::mat4& m) { return glm::vec3(m[3]); };

  // 0. Up: the source's spine direction (the source of the target's highest
  // mapped joint minus that of its lowest, at rest) snapped to an axis; U
  // turns it onto the target's +Y.
  glm::quat up_turn(1, 0, 0, 0);
  {
    int hi = -1, lo = -1;
    for (int j = 0; j < tn; ++j) {
      if (src_of[j] < 0) continue;
      if (hi < 0 || t_rest[j][3].y > t_rest[hi][3].y) hi = j;
      if (lo < 0 || t_rest[j][3].y < t_rest[lo][3].y) lo = j;
    }
    if (hi >= 0 && lo >= 0 && hi != lo) {
      const glm::vec3 d = pos(s_rest[src_of[hi]]) - pos(s_rest[src_of[lo]]);
      if (glm::length(d) > 1e-6f) {
        int axis = 0;
        for (int a = 1; a < 3; ++a) {
          if (std::abs(d[a]) > std::abs(d[axis])) axis = a;
        }
        glm::vec3 up(0.0f);
        up[axis] = d[axis] >= 0.0f ? 1.0f : -1.0f;
        up_turn = RotationBetween(up, glm::vec3(0, 1, 0));
      }
    }
  }
  // 1. Facing, after U.
  glm::quat facing = up_turn;
  if (options.align_facing) {
    const int tl = target.FindJoint("l_thigh"), tr = target.FindJoint("r_thigh");
    if (tl >= 0 && tr >= 0 && src_of[tl] >= 0 && src_of[tr] >= 0) {
      glm::vec3 ls = up_turn * (pos(s_rest[src_of[tl]]) - pos(s_rest[src_of[tr]]));
      glm::vec3 lt = pos(t_rest[tl]) - pos(t_rest[tr]);
      ls.y = lt.y = 0.0f;
      if (glm::length(ls) > 1e-6f && glm::length(lt) > 1e-6f) {
        // The turn about +Y taking ls onto lt: try both signs of the angle.
        const float angle =
            std::acos(std::clamp(glm::dot(glm::normalize(ls), glm::normalize(lt)), -1.0f, 1.0f));
        const glm::quat a = glm::angleAxis(angle, glm::vec3(0, 1, 0));
        const glm::quat b = glm::angleAxis(-angle, glm::vec3(0, 1, 0));
        facing = (glm::dot(a * ls, lt) >= glm::dot(b * ls, lt) ? a : b) * up_turn;
      }
    }
  }
  const glm::quat facing_inv = glm::inverse(facing);

  // 2. Rest alignment per mapped target joint.
  std::vector<glm::quat> align(tn, glm::quat(1, 0, 0, 0));
  for (int j = 0; j < tn; ++j) {
    if (src_of[j] < 0) continue;
    if (target.joint(j).parent >= 0) align[j] = align[target.joint(j).parent];
    if (!options.align_rest) continue;
    // First mapped descendant, depth first in joint order.
    int child = -1;
    for (int k = j + 1; k < tn && child < 0; ++k) {
      if (src_of[k] < 0) continue;
      for (int p = target.joint(k).parent; p >= 0; p = target.joint(p).parent) {
        if (p == j) {
          child = k;
          break;
        }
      }
    }
    glm::vec3 dt(0.0f), ds(0.0f);
    if (child >= 0) {
      dt = pos(t_rest[child]) - pos(t_rest[j]);
      ds = facing * (pos(s_rest[src_of[child]]) - pos(s_rest[src_of[j]]));
    } else {
      // No mapped joint below (a foot whose toes were skipped as digits):
      // align the bones to a child on each side, so the foot still points
      // where the capture's does.
      // The longest child bone on each side: the toes, not a heel helper.
      auto longest_child = [&](const Skeleton& sk, const std::vector<glm::mat4>& rest, int joint) {
        int best = -1;
        float best_len = 0.0f;
        for (int c : sk.Children(joint)) {
          const float l = glm::length(pos(rest[c]) - pos(rest[joint]));
          if (l > best_len) {
            best_len = l;
            best = c;
          }
        }
        return best;
      };
      const int tc = longest_child(target, t_rest, j),
                sc = longest_child(source, s_rest, src_of[j]);
      if (tc < 0 || sc < 0) continue;
      dt = pos(t_rest[tc]) - pos(t_rest[j]);
      ds = facing * (pos(s_rest[sc]) - pos(s_rest[src_of[j]]));
    }
    if (glm::length(dt) > 1e-6f && glm::length(ds) > 1e-6f) align[j] = RotationBetween(dt, ds);
  }

  // 5. Root motion: the source root's displacement from its first frame
  // (captures' rest poses often float at the origin while the motion stands
  // on the floor, so the first frame is taken as standing at rest height),
  // scaled by the ratio of the roots' rest heights above their lowest joints.
  const int troot = 0;
  const int sroot = src_of[troot] >= 0 ? src_of[troot] : 0;
  float height_ratio = 1.0f;
  if (options.scale_root_motion) {
    // Leg length (thigh to knee to ankle, both sides, rest-pose independent)
    // where the map has the legs; else the roots' heights above their lowest
    // joints along the up axis.
    float lt = 0.0f, ls = 0.0f;
    for (const char* side : {"l_", "r_"}) {
      const int th = target.FindJoint(std::string(side) + "thigh");
      const int kn = target.FindJoint(std::string(side) + "knee");
      const int an = target.FindJoint(std::string(side) + "ankle");
      if (th < 0 || kn < 0 || an < 0 || src_of[th] < 0 || src_of[kn] < 0 || src_of[an] < 0) {
        lt = ls = 0.0f;
        break;
      }
      lt += glm::length(pos(t_rest[kn]) - pos(t_rest[th])) +
            glm::length(pos(t_rest[an]) - pos(t_rest[kn]));
      ls += glm::length(pos(s_rest[src_of[kn]]) - pos(s_rest[src_of[th]])) +
            glm::length(pos(s_rest[src_of[an]]) - pos(s_rest[src_of[kn]]));
    }
    if (lt > 1e-4f && ls > 1e-6f) {
      height_ratio = lt / ls;
    } else {
      float t_low = INFINITY, s_low = INFINITY;
      for (const glm::mat4& m : t_rest) t_low = std::min(t_low, m[3].y);
      for (const glm::mat4& m : s_rest) s_low = std::min(s_low, (up_turn * pos(m)).y);
      const float hs = (up_turn * pos(s_rest[sroot])).y - s_low, ht = pos(t_rest[troot]).y - t_low;
      if (hs > 1e-6f && ht > 1e-4f) height_ratio = ht / hs;
    }
  }
  glm::vec3 s_start(0.0f);
  if (baked->frame_count() > 0) s_start = pos(source.Forward(baked->Pose(0))[sroot]);

  const int frames = baked->frame_count();
  std::vector<float> times(frames);
  for (int f = 0; f < frames; ++f)
    times[f] = std::min(static_cast<float>(f / static_cast<double>(source_clip.frame_rate)),
                        source_clip.duration);
  std::vector<std::vector<float>> dof_values(target.DofCount(), std::vector<float>(frames, 0.0f));
  std::vector<char> dof_used(target.DofCount(), 0);
  std::vector<glm::mat4> s_global(source.JointCount());
  std::vector<glm::quat> reached(tn);
  std::vector<glm::vec3> prev(tn, glm::vec3(0.0f));
  for (int j = 0; j < tn; ++j) {
    const Joint& joint = target.joint(j);
    for (int axis = 0; axis < 3; ++axis) {
      if (joint.rotation_dof[axis] >= 0)
        prev[j][axis] = target.dof(joint.rotation_dof[axis]).default_value;
    }
  }
  for (int f = 0; f < frames; ++f) {
    source.Forward(baked->Pose(f), s_global);
    for (int j = 0; j < tn; ++j) {
      const Joint& joint = target.joint(j);
      const glm::quat parent_reached =
          joint.parent >= 0 ? reached[joint.parent] : glm::quat(1, 0, 0, 0);
      const Transform rest_local = target.LocalTransform(j, t_rest_pose);
      if (src_of[j] < 0) {
        reached[j] = parent_reached * rest_local.rotation;
        continue;
      }
      const int s = src_of[j];
      const glm::quat delta =
          facing * RotationOf(s_global[s]) * glm::inverse(RotationOf(s_rest[s])) * facing_inv;
      const glm::quat wanted = delta * align[j] * RotationOf(t_rest[j]);
      const glm::quat local = glm::inverse(parent_reached) * wanted;
      glm::vec3 e =
          QuatToEulerNear(joint.order, glm::inverse(joint.rest_rotation) * local, prev[j]);
      prev[j] = e;
      for (int axis = 0; axis < 3; ++axis) {
        const int d = joint.rotation_dof[axis];
        if (d < 0) {
          e[axis] = 0.0f;
          continue;
        }
        if (options.clamp_to_limits) e[axis] = target.dof(d).Clamp(e[axis]);
        dof_values[d][f] = e[axis];
        dof_used[d] = 1;
      }
      reached[j] = parent_reached * joint.rest_rotation * EulerToQuat(joint.order, e);
    }
    // Root translation.
    const Joint& root = target.joint(troot);
    const glm::vec3 disp = facing * (pos(s_global[sroot]) - s_start) * height_ratio;
    for (int axis = 0; axis < 3; ++axis) {
      const int d = root.translation_dof[axis];
      if (d < 0) continue;
      float v = disp[axis];
      if (options.clamp_to_limits) v = target.dof(d).Clamp(v);
      dof_values[d][f] = v;
      dof_used[d] = 1;
    }
  }

  Clip out;
  out.name = source_clip.name;
  out.character = target_character;
  out.duration = source_clip.duration;
  out.frame_rate = source_clip.frame_rate;
  out.loop = source_clip.loop;
  for (int d = 0; d < target.DofCount(); ++d) {
    if (!dof_used[d]) continue;
    const std::vector<int> kept = ReduceScalarSamples(times, dof_values[d], kKeyTolerance);
    std::vector<Key> keys;
    keys.reserve(kept.size());
    for (int k : kept) keys.push_back(MakeKey(times[k], dof_values[d][k], Interpolation::kLinear));
    Channel ch;
    ch.target = target.dof(d).name;
    ch.curve = Curve(std::move(keys));
    out.channels.push_back(std::move(ch));
  }
  return out;
}

}  // namespace kinevo::core
