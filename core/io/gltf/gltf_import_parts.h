// The parts of glTF import (gltf_import.cpp) shared by its files; not an
// API for anyone else. Section index, one file each:
//   gltf_import_read.cpp     1. tinygltf on the sanitised JSON
//                            2. Structural checks (indices, cycles, arrays) with JSON paths
//                            3. Accessors and samplers: bounded reads, exact evaluation
//   gltf_import_sampling.cpp 4. Rigs: which nodes become joints of which character
//                            5. Sampling animations into local joint transforms
//   gltf_import.cpp          6. Skeletons (generic or from Kinevo extras) and clips
// Every error names the file and the JSON path (Ctx::At).
#pragma once

#include <array>
#include <set>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/base/status.h"
#include "core/io/gltf/gltf_import.h"
#include "core/io/gltf/key_reduction.h"
#include "core/io/gltf/tiny_gltf_config.h"

namespace kinevo::core::gltf_import_internal {

using Json = nlohmann::json;

struct Ctx {
  const GltfSource& src;
  const tinygltf::Model& model;
  const GltfImportOptions& options;
  std::vector<std::string>* warnings;

  Status At(const std::string& path, const std::string& what) const {
    return Status::Error(src.name + " " + path + ": " + what);
  }
  std::string Warn(const std::string& path, const std::string& what) const {
    return src.name + " " + path + ": " + what;
  }
};

inline std::string Idx(const char* array, size_t i) {
  return std::string("/") + array + "/" + std::to_string(i);
}

// ---------------------------------------------------------------------------
// 1. tinygltf on the sanitised JSON

// Parses src.tinygltf_json (external buffers already replaced by
// placeholders); tinygltf's own error text, one line, after the file name.
Status ParseWithTinygltf(const GltfSource& src, tinygltf::Model* model);

// ---------------------------------------------------------------------------
// 2. Structural checks

struct NodeRest {
  glm::dvec3 t{0.0};
  glm::dquat r{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 s{1.0};
};

glm::dmat4 TrsMatrix(const glm::dvec3& t, const glm::dquat& r, const glm::dvec3& s);
// Fills every node's parent (-1 for a root) and rest TRS; fails on bad
// indices, cycles, a node with two parents, or non-finite transforms.
Status CheckNodes(const Ctx& c, std::vector<int>* parent, std::vector<NodeRest>* rest);

// ---------------------------------------------------------------------------
// 3. Accessors and samplers

enum class Interp { kStep, kLinear, kCubic };
enum class Path { kTranslation, kRotation, kScale };

struct Sampler {
  Interp mode = Interp::kLinear;
  int comps = 3;
  bool rotation = false;
  std::vector<float> times;
  std::vector<float> values;  // CUBICSPLINE: (in-tangent, value, out-tangent) per key

  glm::vec4 Element(size_t key, int slot) const {  // slot 0/1/2 for cubic, 0 otherwise
    const size_t stride = mode == Interp::kCubic ? 3 : 1;
    const float* p = values.data() + (key * stride + slot) * comps;
    glm::vec4 v(0.0f);
    for (int k = 0; k < comps; ++k) v[k] = p[k];
    return v;
  }
  glm::vec4 Value(size_t key) const { return Element(key, mode == Interp::kCubic ? 1 : 0); }

  // The sampler's output at time t (clamped outside the keys). `cursor` speeds
  // up increasing t.
  glm::vec4 Evaluate(float t, size_t* cursor) const {
    const size_t n = times.size();
    if (n == 1 || t <= times.front()) return Value(0);
    if (t >= times.back()) return Value(n - 1);
    size_t k = *cursor < n ? *cursor : 0;
    if (times[k] > t) k = 0;
    while (k + 1 < n && times[k + 1] <= t) {
      ++k;
      if (k > *cursor + 8) {  // far jump: bisect instead of walking
        k = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) -
            1;
        break;
      }
    }
    *cursor = k;
    if (mode == Interp::kStep) return Value(k);
    const float dt = times[k + 1] - times[k];
    const float u = dt > 0.0f ? (t - times[k]) / dt : 1.0f;
    if (mode == Interp::kLinear) {
      const glm::vec4 a = Value(k), b = Value(k + 1);
      if (rotation) {
        const glm::quat q =
            GltfSlerp(glm::quat(a.w, a.x, a.y, a.z), glm::quat(b.w, b.x, b.y, b.z), u);
        return {q.x, q.y, q.z, q.w};
      }
      return a + (b - a) * u;
    }
    const glm::vec4 v0 = Element(k, 1), b0 = Element(k, 2), a1 = Element(k + 1, 0),
                    v1 = Element(k + 1, 1);
    glm::vec4 r;
    for (int i = 0; i < 4; ++i) r[i] = GltfCubicSpline(v0[i], b0[i], a1[i], v1[i], dt, u);
    if (rotation) {
      const float len = glm::length(r);
      r = len > 0.0f ? r / len : glm::vec4(0, 0, 0, 1);
    }
    return r;
  }
};

// Reads sampler `index` of animation `anim` for a channel of `path`.
Status ReadSampler(const Ctx& c, int anim, int index, Path path, Sampler* out);

// ---------------------------------------------------------------------------
// 4. Rigs

struct Rig {
  std::string name;
  std::vector<int> joint_nodes;   // parents first
  std::vector<int> joint_parent;  // index into joint_nodes, -1 for the root
  std::vector<int> needed;        // the joints and all their ancestors, parents first
  // The armature root: the root joint's parent when it is no joint (Kinevo
  // writes one per character, carrying its scene placement; Blender builds
  // one armature per such node). It and its ancestors place the character:
  // they are left out of the joints' transforms. -1: none.
  int placement_node = -1;
  std::set<int> placing;  // placement_node and its ancestors
};

// One rig per skinned hierarchy (joints grouped under their top node).
std::vector<Rig> BuildRigs(const Ctx& c, const std::vector<int>& parent,
                           const std::set<int>& joint_set_in);

// ---------------------------------------------------------------------------
// 5. Sampling

struct ChannelRef {
  int channel = -1;
  Path path = Path::kRotation;
  Sampler sampler;
};

// A rig's joints sampled over one animation: local rotation / translation of
// every joint at every sample time (joint-major within a sample).
struct SampledAnimation {
  int animation = -1;
  std::vector<float> times;
  std::vector<glm::quat> rotation;  // times.size() * joints
  std::vector<glm::vec3> translation;
  std::vector<char> joint_animated;  // some channel influences the joint
  std::vector<char> joint_step;      // all influencing channels are STEP
  std::vector<std::vector<float>> step_times;
  float frame_rate = 30.0f;
  float duration = 0.0f;
  bool loop = false;
  std::string name;
};

struct NormalisedGlobal {
  glm::dquat r;
  glm::dvec3 t;
};

// The rotation and translation of m with scale and shear removed;
// *mirrored is set when m mirrors.
NormalisedGlobal Normalise(const glm::dmat4& m, bool* mirrored);
// doc[array][index].extras.kinevo when it is an object, else nullptr.
const Json* KinevoExtras(const Json& doc, const char* array, size_t index);
// Samples animation `anim`'s channels on `rig` into *out.
Status SampleAnimation(const Ctx& c, const Rig& rig, const std::vector<int>& parent,
                       const std::vector<NodeRest>& rest, int anim,
                       std::vector<ChannelRef>& channels, SampledAnimation* out, bool* mirrored);

}  // namespace kinevo::core::gltf_import_internal
