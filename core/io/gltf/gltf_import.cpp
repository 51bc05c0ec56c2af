// glTF import, section 6 and the entry points (the section index of all
// three files is in gltf_import_parts.h): skeletons, generic or from Kinevo
// extras, and clips.
#include "core/io/gltf/gltf_import.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <set>

#include <glm/gtx/matrix_decompose.hpp>

#include "core/base/unique_name.h"
#include "core/io/gltf/gltf_import_parts.h"
#include "core/io/gltf/key_reduction.h"
#include "core/io/gltf/tiny_gltf_config.h"
#include "core/project/project_io.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core {

using namespace gltf_import_internal;  // NOLINT: this file is one of the three parts

namespace {

constexpr float kPi = 3.14159265358979f;

// Keys that a straight line through their neighbours reproduces this closely
// are dropped on import (radians or metres): far below any visible change.
constexpr float kLosslessTolerance = 1e-6f;

// ---------------------------------------------------------------------------
// 6. Skeletons and clips

struct JointSpec {
  std::string name;
  glm::vec3 rest_t{0.0f};
  glm::quat rest_r{1.0f, 0.0f, 0.0f, 0.0f};
  RotationOrder order = RotationOrder::kXYZ;
  std::vector<DofSpec> dofs;
};

std::optional<DofKind> ParseDofKind(const std::string& s) {
  static const std::pair<const char*, DofKind> kKinds[] = {
      {"rx", DofKind::kRotateX},    {"ry", DofKind::kRotateY},    {"rz", DofKind::kRotateZ},
      {"tx", DofKind::kTranslateX}, {"ty", DofKind::kTranslateY}, {"tz", DofKind::kTranslateZ}};
  for (const auto& [name, kind] : kKinds) {
    if (s == name) return kind;
  }
  return std::nullopt;
}

// Joint settings recorded by Kinevo's exporter; nullopt when absent or malformed.
std::optional<JointSpec> JointFromExtras(const Json& k) {
  JointSpec spec;
  auto order = k.find("order");
  if (order == k.end() || !order->is_string()) return std::nullopt;
  const auto parsed = ParseRotationOrder(order->get<std::string>());
  if (!parsed) return std::nullopt;
  spec.order = *parsed;
  auto vec = [&](const char* key, size_t n, float* out) {
    auto it = k.find(key);
    if (it == k.end() || !it->is_array() || it->size() != n) return false;
    for (size_t i = 0; i < n; ++i) {
      if (!(*it)[i].is_number()) return false;
      out[i] = (*it)[i].get<float>();
      if (!std::isfinite(out[i])) return false;
    }
    return true;
  };
  float t[3], r[4];
  if (!vec("rest_translation", 3, t) || !vec("rest_rotation", 4, r)) return std::nullopt;
  spec.rest_t = {t[0], t[1], t[2]};
  spec.rest_r = glm::quat(r[3], r[0], r[1], r[2]);
  const float len = glm::length(spec.rest_r);
  if (std::abs(len - 1.0f) > 1e-3f) return std::nullopt;
  spec.rest_r /= len;
  auto dofs = k.find("dofs");
  if (dofs == k.end() || !dofs->is_array() || dofs->size() > 6) return std::nullopt;
  for (const Json& d : *dofs) {
    if (!d.is_object()) return std::nullopt;
    auto kind = d.find("kind");
    if (kind == d.end() || !kind->is_string()) return std::nullopt;
    const auto dk = ParseDofKind(kind->get<std::string>());
    if (!dk) return std::nullopt;
    DofSpec s;
    s.kind = *dk;
    for (auto [key, field] : {std::pair{"min", &s.min}, std::pair{"max", &s.max},
                              std::pair{"default", &s.default_value}}) {
      auto it = d.find(key);
      if (it == d.end() || !it->is_number()) return std::nullopt;
      *field = it->get<float>();
      if (!std::isfinite(*field)) return std::nullopt;
    }
    if (s.min > s.max || s.default_value < s.min || s.default_value > s.max) return std::nullopt;
    spec.dofs.push_back(s);
  }
  return spec;
}

// A name not in *used yet ("hip", else "hip_2", ...), which it then holds.
std::string ClaimName(const std::string& base, std::set<std::string>* used) {
  std::string name = UniqueName(base, *used, NameNumbering::kUnderscore);
  used->insert(name);
  return name;
}

bool HasTranslationDof(const JointSpec& s, int axis) {
  return std::any_of(s.dofs.begin(), s.dofs.end(), [&](const DofSpec& d) {
    return !IsRotation(d.kind) && DofAxis(d.kind) == axis;
  });
}

Expected<ImportResult> Import(const GltfSource& src, const GltfImportOptions& options) {
  ImportResult result;
  result.warnings = src.warnings;
  tinygltf::Model model;
  if (Status s = ParseWithTinygltf(src, &model); !s.ok()) return s;
  const Ctx c{src, model, options, &result.warnings};

  std::vector<int> parent;
  std::vector<NodeRest> rest;
  if (Status s = CheckNodes(c, &parent, &rest); !s.ok()) return s;
  const int node_count = static_cast<int>(model.nodes.size());

  // Joints: every skin joint and every node an animation moves.
  std::set<int> joint_set;
  for (size_t si = 0; si < model.skins.size(); ++si) {
    std::set<int> seen;
    for (size_t k = 0; k < model.skins[si].joints.size(); ++k) {
      const int j = model.skins[si].joints[k];
      const std::string path = Idx("skins", si) + "/joints/" + std::to_string(k);
      if (j < 0 || j >= node_count)
        return c.At(path, "node " + std::to_string(j) + " does not exist");
      if (!seen.insert(j).second)
        return c.At(path, "node " + std::to_string(j) + " is listed twice");
      joint_set.insert(j);
    }
  }
  std::vector<std::string> unsupported;
  auto unsupported_item = [&](const std::string& path, const std::string& what) -> Status {
    const std::string msg = c.Warn(path, what);
    if (options.strict) return Status::Error(msg);
    unsupported.push_back(msg);
    result.warnings.push_back(msg);
    return Status::Ok();
  };
  // Per animation, the channels Kinevo reads.
  std::vector<std::vector<ChannelRef>> anim_channels(model.animations.size());
  for (size_t ai = 0; ai < model.animations.size(); ++ai) {
    const tinygltf::Animation& a = model.animations[ai];
    std::set<std::pair<int, std::string>> targets;
    for (size_t ci = 0; ci < a.channels.size(); ++ci) {
      const tinygltf::AnimationChannel& ch = a.channels[ci];
      const std::string path = Idx("animations", ai) + "/channels/" + std::to_string(ci);
      if (ch.sampler < 0 || static_cast<size_t>(ch.sampler) >= a.samplers.size()) {
        return c.At(path + "/sampler", "sampler " + std::to_string(ch.sampler) + " does not exist");
      }
      if (ch.target_node < 0) {
        if (Status s = unsupported_item(path + "/target", "has no node (an extension's target)");
            !s.ok())
          return s;
        continue;
      }
      if (ch.target_node >= node_count) {
        return c.At(path + "/target/node",
                    "node " + std::to_string(ch.target_node) + " does not exist");
      }
      const std::string node_label =
          "node " + std::to_string(ch.target_node) + " '" + model.nodes[ch.target_node].name + "'";
      if (ch.target_path == "weights") {
        if (Status s = unsupported_item(path, "morph target weights animation of " + node_label +
                                                  " is not supported (Kinevo animates skeletons)");
            !s.ok()) {
          return s;
        }
        continue;
      }
      Path p;
      if (ch.target_path == "translation") {
        p = Path::kTranslation;
      } else if (ch.target_path == "rotation") {
        p = Path::kRotation;
      } else if (ch.target_path == "scale") {
        p = Path::kScale;
      } else {
        if (Status s = unsupported_item(path + "/target/path",
                                        "'" + ch.target_path + "' is not a supported path");
            !s.ok()) {
          return s;
        }
        continue;
      }
      if (!targets.insert({ch.target_node, ch.target_path}).second) {
        result.warnings.push_back(
            c.Warn(path, "animates the " + ch.target_path + " of " + node_label +
                             " a second time; only the first channel is used"));
        continue;
      }
      ChannelRef ref;
      ref.channel = static_cast<int>(ci);
      ref.path = p;
      if (Status s = ReadSampler(c, static_cast<int>(ai), ch.sampler, p, &ref.sampler); !s.ok())
        return s;
      if (p == Path::kScale) {
        // Scale folds into child translations but never into the joint itself.
        const glm::dvec3 rs = rest[ch.target_node].s;
        double dev = 0.0;
        for (size_t k = 0; k < ref.sampler.values.size() / 3; ++k) {
          for (int q = 0; q < 3; ++q)
            dev = std::max(dev, std::abs(ref.sampler.values[k * 3 + q] / rs[q] - 1.0));
        }
        if (dev > 1e-3) {
          if (Status s = unsupported_item(
                  path, "scale animation of " + node_label +
                            " cannot be represented (joints do not scale); positions of its "
                            "children are kept where they have translation DOFs");
              !s.ok()) {
            return s;
          }
        }
      }
      joint_set.insert(ch.target_node);
      anim_channels[ai].push_back(std::move(ref));
    }
  }

  if (joint_set.empty()) {
    if (!unsupported.empty()) {
      return Status::Error(src.name + ": nothing Kinevo can import; " + unsupported.front());
    }
    result.warnings.push_back(src.name +
                              ": no skin and no animated node, so there is nothing to import");
    return result;
  }

  bool mirrored = false;
  std::set<std::string> character_names;
  std::set<std::string> clip_names;
  for (Rig& rig : BuildRigs(c, parent, joint_set)) {
    const int joints = static_cast<int>(rig.joint_nodes.size());
    // Name: the skin covering the root, else the root node.
    std::string name;
    for (size_t si = 0; si < model.skins.size() && name.empty(); ++si) {
      const auto& sj = model.skins[si].joints;
      const bool covers = std::any_of(sj.begin(), sj.end(), [&](int j) {
        return std::find(rig.joint_nodes.begin(), rig.joint_nodes.end(), j) !=
               rig.joint_nodes.end();
      });
      if (!covers) continue;
      name = model.skins[si].name;
      if (const Json* ex =
              options.use_kinevo_extras ? KinevoExtras(src.doc, "skins", si) : nullptr) {
        if (auto it = ex->find("character"); it != ex->end() && it->is_string())
          name = it->get<std::string>();
      }
    }
    if (name.empty() && rig.placement_node >= 0) name = model.nodes[rig.placement_node].name;
    if (name.empty()) name = model.nodes[rig.joint_nodes[0]].name;
    if (name.empty()) name = "character";
    ImportedCharacter character;
    character.name = ClaimName(name, &character_names);

    // Rest transforms from the nodes' rest globals.
    std::vector<glm::dmat4> rest_global(node_count);
    for (int node : rig.needed) {
      const glm::dmat4 local = TrsMatrix(rest[node].t, rest[node].r, rest[node].s);
      rest_global[node] = parent[node] >= 0 ? rest_global[parent[node]] * local : local;
    }
    if (rig.placement_node >= 0) {
      bool mirrors = false;
      const NormalisedGlobal place = Normalise(rest_global[rig.placement_node], &mirrors);
      if (mirrors) {
        // A mirroring placement cannot be a scene node's: fold it in as before.
        rig.placement_node = -1;
        rig.placing.clear();
      } else {
        const glm::dmat4& m = rest_global[rig.placement_node];
        character.placement = ImportedPlacement{
            glm::vec3(place.t), glm::normalize(glm::quat(place.r)),
            glm::vec3(glm::length(glm::dvec3(m[0])), glm::length(glm::dvec3(m[1])),
                      glm::length(glm::dvec3(m[2])))};
        for (int node : rig.placing) rest_global[node] = glm::dmat4(1.0);
        for (int node : rig.needed) {
          if (rig.placing.count(node)) continue;
          const glm::dmat4 local = TrsMatrix(rest[node].t, rest[node].r, rest[node].s);
          rest_global[node] = rest_global[parent[node]] * local;
        }
      }
    }
    std::vector<JointSpec> specs(joints);
    std::set<std::string> joint_names;
    std::vector<NormalisedGlobal> g(joints);
    for (int j = 0; j < joints; ++j) {
      const int node = rig.joint_nodes[j];
      g[j] = Normalise(rest_global[node], &mirrored);
      glm::dquat r = g[j].r;
      glm::dvec3 t = g[j].t;
      if (rig.joint_parent[j] >= 0) {
        const NormalisedGlobal& p = g[rig.joint_parent[j]];
        r = glm::conjugate(p.r) * r;
        t = glm::conjugate(p.r) * (t - p.t);
      }
      specs[j].name = ClaimName(
          model.nodes[node].name.empty() ? "node_" + std::to_string(node) : model.nodes[node].name,
          &joint_names);
      specs[j].rest_t = glm::vec3(t);
      specs[j].rest_r = glm::normalize(glm::quat(r));
      specs[j].order = options.order;
    }
    // Kinevo's extras, when every joint has them.
    bool exact = options.use_kinevo_extras;
    std::vector<JointSpec> from_extras(joints);
    for (int j = 0; exact && j < joints; ++j) {
      const Json* ex = KinevoExtras(src.doc, "nodes", rig.joint_nodes[j]);
      std::optional<JointSpec> s = ex ? JointFromExtras(*ex) : std::nullopt;
      if (!s) {
        exact = false;
        break;
      }
      s->name = specs[j].name;
      from_extras[j] = std::move(*s);
    }
    if (exact) specs = std::move(from_extras);

    // Sample every animation that moves this rig.
    std::vector<SampledAnimation> sampled;
    for (size_t ai = 0; ai < model.animations.size(); ++ai) {
      std::vector<ChannelRef> mine;
      for (ChannelRef& ch : anim_channels[ai]) {
        const int node = model.animations[ai].channels[ch.channel].target_node;
        if (std::find(rig.needed.begin(), rig.needed.end(), node) != rig.needed.end())
          mine.push_back(ch);
      }
      if (mine.empty()) continue;
      SampledAnimation s;
      if (Status st =
              SampleAnimation(c, rig, parent, rest, static_cast<int>(ai), mine, &s, &mirrored);
          !st.ok())
        return st;
      sampled.push_back(std::move(s));
    }

    if (!exact) {
      // Generic DOFs: three rotations everywhere; translations on the root and
      // on joints whose translation really moves.
      for (int j = 0; j < joints; ++j) {
        specs[j].dofs = {DofSpec{DofKind::kRotateX}, DofSpec{DofKind::kRotateY},
                         DofSpec{DofKind::kRotateZ}};
        bool moves = rig.joint_parent[j] < 0;
        for (const SampledAnimation& s : sampled) {
          for (size_t si = 0; !moves && si < s.times.size(); ++si) {
            if (glm::length(s.translation[si * joints + j] - specs[j].rest_t) >
                options.translation_threshold)
              moves = true;
          }
        }
        if (moves) {
          for (DofKind k : {DofKind::kTranslateX, DofKind::kTranslateY, DofKind::kTranslateZ}) {
            specs[j].dofs.push_back(DofSpec{k, -1000.0f, 1000.0f, 0.0f});
          }
        }
      }
    } else {
      for (int j = 0; j < joints; ++j) {
        for (const SampledAnimation& s : sampled) {
          bool warned = false;
          for (size_t si = 0; !warned && si < s.times.size(); ++si) {
            const glm::vec3 d = s.translation[si * joints + j] - specs[j].rest_t;
            for (int axis = 0; axis < 3 && !warned; ++axis) {
              if (!HasTranslationDof(specs[j], axis) &&
                  std::abs(d[axis]) > options.translation_threshold) {
                result.warnings.push_back(
                    c.Warn(Idx("animations", s.animation),
                           "moves joint '" + specs[j].name +
                               "' along an axis it has no translation DOF for; ignored"));
                warned = true;
              }
            }
          }
        }
      }
    }
    SkeletonBuilder sk;
    for (int j = 0; j < joints; ++j) {
      const int p = rig.joint_parent[j];
      sk.AddJoint(specs[j].name, p, specs[j].rest_t, specs[j].rest_r, specs[j].order,
                  specs[j].dofs);
    }

    // Clips.
    std::vector<float> lo(sk.DofCount(), INFINITY), hi(sk.DofCount(), -INFINITY);
    for (const SampledAnimation& s : sampled) {
      Clip clip;
      clip.name = ClaimName(s.name, &clip_names);
      clip.character = character.name;
      clip.duration = s.duration;
      clip.frame_rate = s.frame_rate;
      clip.loop = s.loop;
      const size_t n = s.times.size();
      std::vector<float> values(n);
      for (int j = 0; j < joints; ++j) {
        if (!s.joint_animated[j]) continue;
        const Joint& joint = sk.joint(j);
        const glm::quat rest_inv = glm::inverse(joint.rest_rotation);
        std::vector<glm::vec3> euler(n);
        glm::vec3 prev(0.0f);
        for (int axis = 0; axis < 3; ++axis) {
          if (joint.rotation_dof[axis] >= 0)
            prev[axis] = sk.dof(joint.rotation_dof[axis]).default_value;
        }
        for (size_t si = 0; si < n; ++si) {
          prev = QuatToEulerNear(joint.order, rest_inv * s.rotation[si * joints + j], prev);
          euler[si] = prev;
        }
        for (int pass = 0; pass < 2; ++pass) {
          for (int axis = 0; axis < 3; ++axis) {
            const int d = pass == 0 ? joint.rotation_dof[axis] : joint.translation_dof[axis];
            if (d < 0) continue;
            for (size_t si = 0; si < n; ++si) {
              values[si] =
                  pass == 0 ? euler[si][axis]
                            : s.translation[si * joints + j][axis] - joint.rest_translation[axis];
              lo[d] = std::min(lo[d], values[si]);
              hi[d] = std::max(hi[d], values[si]);
            }
            std::vector<Key> keys;
            if (s.joint_step[j]) {
              // Constant keys at the key times; the curve holds its first value
              // before the first key, as glTF does, so the clip keeps its start.
              size_t si = 0;
              auto add_at = [&](float t) {
                while (si + 1 < n && s.times[si] < t) ++si;
                keys.push_back(MakeKey(t, values[si], Interpolation::kConstant));
              };
              if (s.step_times[j].empty()) add_at(0.0f);
              for (float t : s.step_times[j]) {
                if (t <= s.duration) add_at(t);
              }
            } else {
              const std::vector<int> kept =
                  ReduceScalarSamples(s.times, values, kLosslessTolerance);
              keys.reserve(kept.size());
              for (int k : kept)
                keys.push_back(MakeKey(s.times[k], values[k], Interpolation::kLinear));
            }
            Channel ch;
            ch.target = sk.dof(d).name;
            ch.kind = ChannelKind::kDof;
            ch.curve = Curve(std::move(keys));
            clip.channels.push_back(std::move(ch));
          }
        }
      }
      result.clips.push_back(std::move(clip));
    }
    if (!exact) {
      // Limits wide enough for the imported motion (rotations at least +-pi).
      for (int d = 0; d < sk.DofCount(); ++d) {
        const float reach = IsRotation(sk.dof(d).kind) ? kPi : 1000.0f;
        sk.SetDofLimits(d, std::min(-reach, std::isfinite(lo[d]) ? lo[d] : 0.0f),
                        std::max(reach, std::isfinite(hi[d]) ? hi[d] : 0.0f));
      }
    }
    Expected<Skeleton> built = sk.Build();
    if (!built.ok())
      return Status::Error(src.name + ": imported skeleton '" + character.name +
                           "': " + built.message());
    character.skeleton = std::move(built).value();
    result.characters.push_back(std::move(character));
  }
  if (mirrored) {
    result.warnings.push_back(
        src.name +
        ": some node transforms mirror (negative scale); joints keep the rotation "
        "and lose the mirroring");
  }
  if (result.clips.empty() && !unsupported.empty() && model.skins.empty()) {
    return Status::Error(src.name + ": nothing Kinevo can import; " + unsupported.front());
  }
  return result;
}

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string DirName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

Expected<ImportResult> ImportGltf(const std::string& path, const GltfImportOptions& options) {
  Expected<std::string> bytes = ReadFile(path, options.limits.max_file_bytes);
  if (!bytes.ok()) return bytes.status();
  Expected<GltfSource> src = ReadGltfSource(*bytes, BaseName(path), DirName(path), options.limits);
  if (!src.ok()) return src.status();
  return Import(*src, options);
}

Expected<ImportResult> ImportGltfFromMemory(std::string_view bytes, const std::string& name,
                                            const GltfImportOptions& options) {
  Expected<GltfSource> src = ReadGltfSource(bytes, name, "", options.limits);
  if (!src.ok()) return src.status();
  return Import(*src, options);
}

}  // namespace kinevo::core
