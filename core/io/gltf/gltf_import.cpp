// glTF import. Section index:
//   1. tinygltf on the sanitised JSON
//   2. Structural checks (indices, cycles, arrays) with JSON paths
//   3. Accessors and samplers: bounded reads, exact evaluation
//   4. Rigs: which nodes become joints of which character
//   5. Sampling animations into local joint transforms
//   6. Skeletons (generic or from Kinevo extras) and clips
#include "core/io/gltf/gltf_import.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <set>

#include <glm/gtx/matrix_decompose.hpp>

#include "core/io/gltf/key_reduction.h"
#include "core/io/gltf/tiny_gltf_config.h"
#include "core/project/project_io.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core {
namespace {

using Json = nlohmann::json;
constexpr float kPi = 3.14159265358979f;
// Keys that a straight line through their neighbours reproduces this closely
// are dropped on import (radians or metres): far below any visible change.
constexpr float kLosslessTolerance = 1e-6f;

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

std::string Idx(const char* array, size_t i) {
  return std::string("/") + array + "/" + std::to_string(i);
}

// ---------------------------------------------------------------------------
// 1. tinygltf

bool PlaceholderExists(const std::string& path, void*) {
  return path.find("kinevo-buffer-") != std::string::npos;
}
std::string PlaceholderExpand(const std::string& path, void*) {
  return path;
}
bool PlaceholderRead(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void*) {
  if (path.find("kinevo-buffer-") == std::string::npos) {
    if (err) *err = "no such file";
    return false;
  }
  out->assign(1, 0);  // the real bytes live in GltfSource::buffers
  return true;
}
bool PlaceholderWrite(std::string* err, const std::string&, const std::vector<unsigned char>&,
                      void*) {
  if (err) *err = "writing is not allowed";
  return false;
}
bool NoImages(tinygltf::Image*, const int, std::string*, std::string*, int, int,
              const unsigned char*, int, void*) {
  return true;
}

Status ParseWithTinygltf(const GltfSource& src, tinygltf::Model* model) {
  tinygltf::TinyGLTF loader;
  tinygltf::FsCallbacks fs{};
  fs.FileExists = &PlaceholderExists;
  fs.ExpandFilePath = &PlaceholderExpand;
  fs.ReadWholeFile = &PlaceholderRead;
  fs.WriteWholeFile = &PlaceholderWrite;
  fs.user_data = nullptr;
  loader.SetFsCallbacks(fs);
  loader.SetImageLoader(&NoImages, nullptr);
  std::string err, warn;
  const bool ok =
      loader.LoadASCIIFromString(model, &err, &warn, src.tinygltf_json.data(),
                                 static_cast<unsigned int>(src.tinygltf_json.size()), "");
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    for (char& c : err) {
      if (c == '\n') c = ';';
    }
    return Status::Error(src.name + ": " +
                         (err.empty() ? std::string("not a valid glTF file") : err));
  }
  return Status::Ok();
}

// ---------------------------------------------------------------------------
// 2. Structural checks

struct NodeRest {
  glm::dvec3 t{0.0};
  glm::dquat r{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 s{1.0};
};

glm::dmat4 TrsMatrix(const glm::dvec3& t, const glm::dquat& r, const glm::dvec3& s) {
  glm::dmat4 m = glm::mat4_cast(r);
  m[0] *= s.x;
  m[1] *= s.y;
  m[2] *= s.z;
  m[3] = glm::dvec4(t, 1.0);
  return m;
}

bool AllFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

Status CheckNodes(const Ctx& c, std::vector<int>* parent, std::vector<NodeRest>* rest) {
  const auto& nodes = c.model.nodes;
  const int n = static_cast<int>(nodes.size());
  parent->assign(n, -1);
  rest->assign(n, NodeRest{});
  for (int i = 0; i < n; ++i) {
    const tinygltf::Node& node = nodes[i];
    const std::string path = Idx("nodes", i);
    for (size_t k = 0; k < node.children.size(); ++k) {
      const int ch = node.children[k];
      const std::string cp = path + "/children/" + std::to_string(k);
      if (ch < 0 || ch >= n) return c.At(cp, "node " + std::to_string(ch) + " does not exist");
      if (ch == i) return c.At(cp, "a node cannot be its own child");
      if ((*parent)[ch] >= 0) {
        return c.At(cp, "node " + std::to_string(ch) + " already has parent " +
                            std::to_string((*parent)[ch]) + "; glTF nodes form trees");
      }
      (*parent)[ch] = i;
    }
    NodeRest& r = (*rest)[i];
    if (!node.matrix.empty()) {
      if (node.matrix.size() != 16 || !AllFinite(node.matrix))
        return c.At(path + "/matrix", "expected 16 finite numbers");
      glm::dmat4 m;
      for (int k = 0; k < 16; ++k) m[k / 4][k % 4] = node.matrix[k];
      glm::dvec3 skew;
      glm::dvec4 persp;
      if (!glm::decompose(m, r.s, r.r, r.t, skew, persp)) {
        return c.At(path + "/matrix", "is not a TRS matrix (singular)");
      }
      r.r = glm::normalize(r.r);
    } else {
      if (!node.translation.empty()) {
        if (node.translation.size() != 3 || !AllFinite(node.translation)) {
          return c.At(path + "/translation", "expected 3 finite numbers");
        }
        r.t = {node.translation[0], node.translation[1], node.translation[2]};
      }
      if (!node.rotation.empty()) {
        if (node.rotation.size() != 4 || !AllFinite(node.rotation)) {
          return c.At(path + "/rotation", "expected 4 finite numbers (x, y, z, w)");
        }
        r.r = glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
        const double len = glm::length(r.r);
        if (!(len > 1e-6)) return c.At(path + "/rotation", "is not a unit quaternion");
        r.r /= len;
      }
      if (!node.scale.empty()) {
        if (node.scale.size() != 3 || !AllFinite(node.scale))
          return c.At(path + "/scale", "expected 3 finite numbers");
        r.s = {node.scale[0], node.scale[1], node.scale[2]};
      }
    }
  }
  // A cycle without a root: every node on it has a parent. Walk up from each
  // node; more than n steps means a cycle.
  for (int i = 0; i < n; ++i) {
    int steps = 0;
    for (int p = (*parent)[i]; p >= 0; p = (*parent)[p]) {
      if (++steps > n) return c.At(Idx("nodes", i), "is part of a cycle of children");
    }
  }
  return Status::Ok();
}

// ---------------------------------------------------------------------------
// 3. Accessors and samplers

int ComponentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

int ComponentSize(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

// One component as float; normalised integers map to [-1, 1] / [0, 1] per the spec.
float ReadComponent(const uint8_t* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float v = static_cast<float>(static_cast<int8_t>(*p));
      return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const float v = static_cast<float>(*p);
      return normalized ? v / 255.0f : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t s;
      std::memcpy(&s, p, 2);
      return normalized ? std::max(s / 32767.0f, -1.0f) : static_cast<float>(s);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t s;
      std::memcpy(&s, p, 2);
      return normalized ? s / 65535.0f : static_cast<float>(s);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t u;
      std::memcpy(&u, p, 4);
      return static_cast<float>(u);
    }
    default:
      return 0.0f;
  }
}

// Bytes [offset, offset + length) of a buffer view, all checked.
Status ViewBytes(const Ctx& c, int view_index, const std::string& where, const uint8_t** data,
                 size_t* length, size_t* stride) {
  const auto& views = c.model.bufferViews;
  if (view_index < 0 || static_cast<size_t>(view_index) >= views.size()) {
    return c.At(where, "buffer view " + std::to_string(view_index) + " does not exist");
  }
  const tinygltf::BufferView& v = views[view_index];
  const std::string vp = Idx("bufferViews", view_index);
  if (v.buffer < 0 || static_cast<size_t>(v.buffer) >= c.src.buffers.size()) {
    return c.At(vp + "/buffer", "buffer " + std::to_string(v.buffer) + " does not exist");
  }
  if (!c.src.available[v.buffer]) return Status::Error(c.src.unavailable_reason[v.buffer]);
  const std::vector<uint8_t>& buf = c.src.buffers[v.buffer];
  if (v.byteLength == 0) return c.At(vp + "/byteLength", "must be at least 1");
  if (v.byteOffset > buf.size() || v.byteLength > buf.size() - v.byteOffset) {
    return c.At(vp, "bytes " + std::to_string(v.byteOffset) + ".." +
                        std::to_string(v.byteOffset + v.byteLength) + " lie outside buffer " +
                        std::to_string(v.buffer) + " (" + std::to_string(buf.size()) + " bytes)");
  }
  if (v.byteStride != 0 && (v.byteStride < 4 || v.byteStride > 252 || v.byteStride % 4 != 0)) {
    return c.At(vp + "/byteStride", "must be a multiple of 4 in [4, 252]");
  }
  *data = buf.data() + v.byteOffset;
  *length = v.byteLength;
  *stride = v.byteStride;
  return Status::Ok();
}

// Reads accessor `index` as floats (count * components values). `components`
// is what the caller needs; `normalized_ok` admits normalised integer types
// (rotations in glTF may be stored so).
Status ReadAccessor(const Ctx& c, int index, const std::string& where, int components,
                    bool normalized_ok, std::vector<float>* out, size_t* count_out) {
  const auto& accessors = c.model.accessors;
  if (index < 0 || static_cast<size_t>(index) >= accessors.size()) {
    return c.At(where, "accessor " + std::to_string(index) + " does not exist");
  }
  if (auto it = c.src.unusable_accessors.find(static_cast<size_t>(index));
      it != c.src.unusable_accessors.end()) {
    return Status::Error(it->second);
  }
  const tinygltf::Accessor& a = accessors[index];
  const std::string ap = Idx("accessors", index);
  const int comps = ComponentCount(a.type);
  if (comps != components) {
    return c.At(ap + "/type", "has " + std::to_string(comps) + " components per element; " + where +
                                  " needs " + std::to_string(components));
  }
  const int csize = ComponentSize(a.componentType);
  if (csize == 0)
    return c.At(ap + "/componentType",
                std::to_string(a.componentType) + " is not a glTF component type");
  const bool is_float = a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
  if (!is_float &&
      !(normalized_ok && a.normalized && a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
    return c.At(ap + "/componentType",
                "animation data must be float" +
                    std::string(normalized_ok ? " or normalized (u)int8/(u)int16" : ""));
  }
  if (a.count < 1) return c.At(ap + "/count", "must be at least 1");
  if (a.count > c.options.limits.max_accessor_elements) {
    return c.At(ap + "/count", std::to_string(a.count) + " elements exceed the limit of " +
                                   std::to_string(c.options.limits.max_accessor_elements));
  }
  const size_t elem = static_cast<size_t>(csize) * comps;
  out->assign(a.count * comps, 0.0f);
  if (a.bufferView >= 0) {
    const uint8_t* data;
    size_t length, stride;
    if (Status s = ViewBytes(c, a.bufferView, ap + "/bufferView", &data, &length, &stride); !s.ok())
      return s;
    if (stride == 0) stride = elem;
    if (stride < elem) return c.At(ap, "byteStride is smaller than one element");
    if (a.byteOffset % csize != 0)
      return c.At(ap + "/byteOffset", "is not a multiple of the component size");
    // Last element ends at byteOffset + stride * (count - 1) + elem.
    if (a.byteOffset > length || (a.count - 1) > (length - a.byteOffset) / stride ||
        stride * (a.count - 1) + elem > length - a.byteOffset) {
      return c.At(ap, std::to_string(a.count) + " elements starting at byte " +
                          std::to_string(a.byteOffset) + " do not fit in buffer view " +
                          std::to_string(a.bufferView) + " (" + std::to_string(length) + " bytes)");
    }
    for (size_t i = 0; i < a.count; ++i) {
      const uint8_t* p = data + a.byteOffset + i * stride;
      for (int k = 0; k < comps; ++k)
        (*out)[i * comps + k] = ReadComponent(p + k * csize, a.componentType, a.normalized);
    }
  }
  if (a.sparse.isSparse) {
    const std::string sp = ap + "/sparse";
    const int n = a.sparse.count;
    if (n < 1 || static_cast<size_t>(n) > a.count)
      return c.At(sp + "/count", "must be in [1, accessor count]");
    const int isize = ComponentSize(a.sparse.indices.componentType);
    if (isize == 0 || a.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
        a.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT ||
        a.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
      return c.At(sp + "/indices/componentType", "must be an unsigned integer type");
    }
    const uint8_t *idata, *vdata;
    size_t ilen, vlen, istride, vstride;
    if (Status s = ViewBytes(c, a.sparse.indices.bufferView, sp + "/indices/bufferView", &idata,
                             &ilen, &istride);
        !s.ok())
      return s;
    if (Status s = ViewBytes(c, a.sparse.values.bufferView, sp + "/values/bufferView", &vdata,
                             &vlen, &vstride);
        !s.ok())
      return s;
    if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0)
      return c.At(sp, "negative byteOffset");
    const size_t ioff = static_cast<size_t>(a.sparse.indices.byteOffset);
    const size_t voff = static_cast<size_t>(a.sparse.values.byteOffset);
    if (ioff > ilen || static_cast<size_t>(n) > (ilen - ioff) / isize)
      return c.At(sp + "/indices", "does not fit in its buffer view");
    if (voff > vlen || static_cast<size_t>(n) > (vlen - voff) / elem)
      return c.At(sp + "/values", "does not fit in its buffer view");
    int64_t previous = -1;
    for (int k = 0; k < n; ++k) {
      const int64_t target = static_cast<int64_t>(
          ReadComponent(idata + ioff + k * isize, a.sparse.indices.componentType, false));
      if (target <= previous || static_cast<size_t>(target) >= a.count) {
        return c.At(sp + "/indices",
                    "indices must increase strictly and stay below the accessor count");
      }
      previous = target;
      for (int q = 0; q < comps; ++q) {
        (*out)[target * comps + q] =
            ReadComponent(vdata + voff + k * elem + q * csize, a.componentType, a.normalized);
      }
    }
  }
  for (float v : *out) {
    if (!std::isfinite(v)) return c.At(ap, "holds a value that is not a finite number");
  }
  *count_out = a.count;
  return Status::Ok();
}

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

Status ReadSampler(const Ctx& c, int anim, int index, Path path, Sampler* out) {
  const tinygltf::AnimationSampler& s = c.model.animations[anim].samplers[index];
  const std::string sp = Idx("animations", anim) + "/samplers/" + std::to_string(index);
  if (s.interpolation == "STEP") {
    out->mode = Interp::kStep;
  } else if (s.interpolation == "LINEAR" || s.interpolation.empty()) {
    out->mode = Interp::kLinear;
  } else if (s.interpolation == "CUBICSPLINE") {
    out->mode = Interp::kCubic;
  } else {
    return c.At(sp + "/interpolation",
                "'" + s.interpolation + "' is not STEP, LINEAR or CUBICSPLINE");
  }
  out->rotation = path == Path::kRotation;
  out->comps = out->rotation ? 4 : 3;
  size_t n = 0, m = 0;
  if (Status st = ReadAccessor(c, s.input, sp + "/input", 1, false, &out->times, &n); !st.ok())
    return st;
  for (size_t i = 0; i < n; ++i) {
    if (out->times[i] < 0.0f)
      return c.At(Idx("accessors", s.input), "key times must not be negative");
    // The spec asks for strictly increasing times; equal ones (an accessor
    // without data is all zeros) are read as an instant jump.
    if (i > 0 && out->times[i] < out->times[i - 1]) {
      return c.At(Idx("accessors", s.input),
                  "key times must not decrease (key " + std::to_string(i) + ")");
    }
  }
  if (out->times.back() > 86400.0f)
    return c.At(Idx("accessors", s.input), "animation longer than a day");
  if (Status st =
          ReadAccessor(c, s.output, sp + "/output", out->comps, out->rotation, &out->values, &m);
      !st.ok()) {
    return st;
  }
  const size_t expected = out->mode == Interp::kCubic ? 3 * n : n;
  if (m != expected) {
    return c.At(sp + "/output", "has " + std::to_string(m) + " elements; " + std::to_string(n) +
                                    " keys with " + s.interpolation + " need " +
                                    std::to_string(expected));
  }
  if (out->rotation && out->mode != Interp::kCubic) {
    for (size_t i = 0; i < n; ++i) {
      glm::vec4 q = out->Value(i);
      const float len = glm::length(q);
      if (!(len > 1e-6f))
        return c.At(Idx("accessors", s.output),
                    "rotation key " + std::to_string(i) + " is a zero quaternion");
      q /= len;
      std::memcpy(out->values.data() + i * 4, &q[0], sizeof(float) * 4);
    }
  }
  return Status::Ok();
}

// ---------------------------------------------------------------------------
// 4. Rigs

struct Rig {
  std::string name;
  std::vector<int> joint_nodes;   // parents first
  std::vector<int> joint_parent;  // index into joint_nodes, -1 for the root
  std::vector<int> needed;        // the joints and all their ancestors, parents first
};

int TopOf(const std::vector<int>& parent, int node) {
  while (parent[node] >= 0) node = parent[node];
  return node;
}

std::vector<Rig> BuildRigs(const Ctx& c, const std::vector<int>& parent,
                           const std::set<int>& joint_set_in) {
  const int n = static_cast<int>(parent.size());
  std::map<int, std::set<int>> by_top;
  for (int j : joint_set_in) by_top[TopOf(parent, j)].insert(j);
  std::vector<std::vector<int>> children(n);
  for (int i = 0; i < n; ++i) {
    const auto& kids = c.model.nodes[i].children;
    children[i].assign(kids.begin(), kids.end());
  }
  std::vector<Rig> rigs;
  for (auto& entry : by_top) {
    // Named references, not structured bindings: lambdas below capture them.
    const int top = entry.first;
    std::set<int>& joints = entry.second;
    auto nearest_joint_ancestor = [&](int node) {
      for (int p = parent[node]; p >= 0; p = parent[p]) {
        if (joints.count(p)) return p;
      }
      return -1;
    };
    std::vector<int> roots;
    for (int j : joints) {
      if (nearest_joint_ancestor(j) < 0) roots.push_back(j);
    }
    if (roots.size() > 1) {
      // Lowest common ancestor of all roots joins as the single root.
      std::vector<int> chain;
      for (int p = roots[0]; p >= 0; p = parent[p]) chain.push_back(p);
      int lca = -1;
      for (int candidate : chain) {
        bool all = true;
        for (int r : roots) {
          bool found = false;
          for (int p = r; p >= 0; p = parent[p]) {
            if (p == candidate) {
              found = true;
              break;
            }
          }
          if (!found) {
            all = false;
            break;
          }
        }
        if (all) {
          lca = candidate;
          break;
        }
      }
      joints.insert(lca);  // exists: all share `top`
    }
    Rig rig;
    // Depth-first from the top, keeping glTF's child order.
    std::vector<int> stack = {top};
    std::map<int, int> position;
    while (!stack.empty()) {
      const int node = stack.back();
      stack.pop_back();
      rig.needed.push_back(node);
      if (joints.count(node)) {
        const int pj = nearest_joint_ancestor(node);
        position[node] = static_cast<int>(rig.joint_nodes.size());
        rig.joint_nodes.push_back(node);
        rig.joint_parent.push_back(pj < 0 ? -1 : position[pj]);
      }
      for (auto it = children[node].rbegin(); it != children[node].rend(); ++it)
        stack.push_back(*it);
    }
    // Keep only ancestors of joints in `needed` (parents first order holds).
    std::set<int> keep;
    for (int j : rig.joint_nodes) {
      for (int p = j; p >= 0; p = parent[p]) keep.insert(p);
    }
    std::erase_if(rig.needed, [&](int node) { return !keep.count(node); });
    rigs.push_back(std::move(rig));
  }
  return rigs;
}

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

NormalisedGlobal Normalise(const glm::dmat4& m, bool* mirrored) {
  glm::dvec3 x(m[0]), y(m[1]), z(m[2]);
  // Gram-Schmidt: removes scale and shear, keeps the orientation.
  x = glm::length(x) > 0 ? glm::normalize(x) : glm::dvec3(1, 0, 0);
  y = y - x * glm::dot(x, y);
  y = glm::length(y) > 1e-12
          ? glm::normalize(y)
          : glm::normalize(glm::cross(glm::dvec3(0, 0, 1), x) + glm::dvec3(1e-9));
  glm::dvec3 zc = glm::cross(x, y);
  if (glm::dot(zc, z) < 0.0) *mirrored = true;
  const glm::dmat3 r(x, y, zc);
  return {glm::normalize(glm::quat_cast(r)), glm::dvec3(m[3])};
}

float InferFrameRate(const std::vector<const Sampler*>& samplers, float fallback) {
  static constexpr float kRates[] = {24, 25, 30, 48, 50, 60, 90, 100, 120, 240};
  for (float rate : kRates) {
    bool fits = true;
    for (const Sampler* s : samplers) {
      for (float t : s->times) {
        const double frames = static_cast<double>(t) * rate;
        if (std::abs(frames - std::round(frames)) > 1e-3) {
          fits = false;
          break;
        }
      }
      if (!fits) break;
    }
    if (fits) return rate;
  }
  return fallback;
}

const Json* KinevoExtras(const Json& doc, const char* array, size_t index) {
  auto it = doc.find(array);
  if (it == doc.end() || !it->is_array() || index >= it->size()) return nullptr;
  const Json& o = (*it)[index];
  auto ex = o.find("extras");
  if (ex == o.end() || !ex->is_object()) return nullptr;
  auto k = ex->find("kinevo");
  if (k == ex->end() || !k->is_object()) return nullptr;
  return &*k;
}

Status SampleAnimation(const Ctx& c, const Rig& rig, const std::vector<int>& parent,
                       const std::vector<NodeRest>& rest, int anim,
                       std::vector<ChannelRef>& channels, SampledAnimation* out, bool* mirrored) {
  const int joints = static_cast<int>(rig.joint_nodes.size());
  std::map<int, std::array<const Sampler*, 3>> by_node;  // path -> sampler
  std::vector<const Sampler*> all;
  for (ChannelRef& ch : channels) {
    by_node[c.model.animations[anim].channels[ch.channel].target_node][static_cast<int>(ch.path)] =
        &ch.sampler;
    all.push_back(&ch.sampler);
  }
  out->animation = anim;
  const tinygltf::Animation& a = c.model.animations[anim];
  if (a.name.empty()) {
    // Unnamed: after the file ("CesiumMan"), numbered when there are several.
    std::string stem = c.src.name.substr(0, c.src.name.find_last_of('.'));
    if (stem.empty()) stem = "animation";
    out->name = c.model.animations.size() == 1 ? stem : stem + "_" + std::to_string(anim);
  } else {
    out->name = a.name;
  }
  float duration = 0.0f;
  for (const Sampler* s : all) duration = std::max(duration, s->times.back());
  float rate = 0.0f;
  if (const Json* ex =
          c.options.use_kinevo_extras ? KinevoExtras(c.src.doc, "animations", anim) : nullptr) {
    auto num = [&](const char* key) -> std::optional<double> {
      auto it = ex->find(key);
      if (it == ex->end() || !it->is_number()) return std::nullopt;
      return it->get<double>();
    };
    if (auto r = num("frame_rate"); r && *r > 0 && *r <= 10000) rate = static_cast<float>(*r);
    if (auto d = num("duration"); d && *d > 0 && *d <= 86400)
      duration = std::max(duration, static_cast<float>(*d));
    if (auto l = ex->find("loop"); l != ex->end() && l->is_boolean()) out->loop = l->get<bool>();
  }
  if (rate <= 0.0f) rate = InferFrameRate(all, c.options.frame_rate);
  out->frame_rate = rate;
  if (!(duration > 0.0f)) duration = 1.0f / rate;  // a single pose: one frame long
  out->duration = duration;

  // Sample times: the frame grid (as Clip::Bake samples) and every key time.
  const double frame_count = std::floor(static_cast<double>(duration) * rate + 0.5) + 1.0;
  if (frame_count * std::max<size_t>(1, rig.needed.size()) >
      static_cast<double>(c.options.limits.max_samples)) {
    return c.At(Idx("animations", anim),
                "too long to sample (" + std::to_string(static_cast<long long>(frame_count)) +
                    " frames of " + std::to_string(rig.needed.size()) + " nodes)");
  }
  std::vector<float> times;
  for (int f = 0; f < static_cast<int>(frame_count); ++f)
    times.push_back(std::min(static_cast<float>(f / static_cast<double>(rate)), duration));
  for (const Sampler* s : all) times.insert(times.end(), s->times.begin(), s->times.end());
  std::sort(times.begin(), times.end());
  std::vector<float> unique;
  for (float t : times) {
    if (unique.empty() || t - unique.back() > 1e-6f) unique.push_back(t);
  }
  if (unique.size() * std::max<size_t>(1, rig.needed.size()) > c.options.limits.max_samples) {
    return c.At(Idx("animations", anim), "too many keys to sample");
  }
  out->times = std::move(unique);

  // Which joints the channels influence: the nodes from a joint up to (not
  // including) its parent joint, or all ancestors for the root.
  out->joint_animated.assign(joints, 0);
  out->joint_step.assign(joints, 1);
  out->step_times.assign(joints, {});
  for (int j = 0; j < joints; ++j) {
    const int stop = rig.joint_parent[j] < 0 ? -1 : rig.joint_nodes[rig.joint_parent[j]];
    std::set<float> st;
    for (int p = rig.joint_nodes[j]; p >= 0 && p != stop; p = parent[p]) {
      auto it = by_node.find(p);
      if (it == by_node.end()) continue;
      for (const Sampler* s : it->second) {
        if (!s) continue;
        out->joint_animated[j] = 1;
        if (s->mode != Interp::kStep) out->joint_step[j] = 0;
        st.insert(s->times.begin(), s->times.end());
      }
    }
    if (!out->joint_animated[j]) out->joint_step[j] = 0;
    out->step_times[j].assign(st.begin(), st.end());
  }

  const size_t samples = out->times.size();
  out->rotation.resize(samples * joints);
  out->translation.resize(samples * joints);
  std::map<int, std::array<size_t, 3>> cursors;
  std::vector<glm::dmat4> global(parent.size());
  std::vector<NormalisedGlobal> joint_global(joints);
  for (size_t si = 0; si < samples; ++si) {
    const float t = out->times[si];
    for (int node : rig.needed) {
      NodeRest trs = rest[node];
      if (auto it = by_node.find(node); it != by_node.end()) {
        auto& cur = cursors[node];
        if (it->second[0]) trs.t = glm::dvec3(glm::vec3(it->second[0]->Evaluate(t, &cur[0])));
        if (it->second[1]) {
          const glm::vec4 q = it->second[1]->Evaluate(t, &cur[1]);
          trs.r = glm::normalize(glm::dquat(q.w, q.x, q.y, q.z));
        }
        if (it->second[2]) trs.s = glm::dvec3(glm::vec3(it->second[2]->Evaluate(t, &cur[2])));
      }
      const glm::dmat4 local = TrsMatrix(trs.t, trs.r, trs.s);
      global[node] = parent[node] >= 0 ? global[parent[node]] * local : local;
    }
    for (int j = 0; j < joints; ++j) {
      joint_global[j] = Normalise(global[rig.joint_nodes[j]], mirrored);
      glm::dquat r = joint_global[j].r;
      glm::dvec3 tr = joint_global[j].t;
      if (rig.joint_parent[j] >= 0) {
        const NormalisedGlobal& p = joint_global[rig.joint_parent[j]];
        const glm::dquat inv = glm::conjugate(p.r);
        r = inv * r;
        tr = inv * (tr - p.t);
      }
      out->rotation[si * joints + j] = glm::quat(glm::normalize(r));
      out->translation[si * joints + j] = glm::vec3(tr);
    }
  }
  return Status::Ok();
}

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

std::string UniqueName(std::string base, std::set<std::string>* used) {
  if (base.empty()) base = "unnamed";
  std::string name = base;
  for (int k = 2; used->count(name); ++k) name = base + "_" + std::to_string(k);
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
    if (name.empty()) name = model.nodes[rig.joint_nodes[0]].name;
    if (name.empty()) name = "character";
    ImportedCharacter character;
    character.name = UniqueName(name, &character_names);

    // Rest transforms from the nodes' rest globals.
    std::vector<glm::dmat4> rest_global(node_count);
    for (int node : rig.needed) {
      const glm::dmat4 local = TrsMatrix(rest[node].t, rest[node].r, rest[node].s);
      rest_global[node] = parent[node] >= 0 ? rest_global[parent[node]] * local : local;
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
      specs[j].name = UniqueName(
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
      clip.name = UniqueName(s.name, &clip_names);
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
              // Constant keys at the key times (and at 0 if the first key is later).
              size_t si = 0;
              auto add_at = [&](float t) {
                while (si + 1 < n && s.times[si] < t) ++si;
                keys.push_back(MakeKey(t, values[si], Interpolation::kConstant));
              };
              if (s.step_times[j].empty() || s.step_times[j].front() > 0.0f) add_at(0.0f);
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
