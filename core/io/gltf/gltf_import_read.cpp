// glTF import, sections 1-3 (index in gltf_import_parts.h): tinygltf on the
// sanitised JSON, structural checks of nodes, bounded accessor reads and
// animation samplers.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <set>

#include <glm/gtx/matrix_decompose.hpp>

#include "core/io/gltf/gltf_import_parts.h"

namespace kinevo::core::gltf_import_internal {

// ---------------------------------------------------------------------------
// 1. tinygltf

namespace {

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

}  // namespace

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

glm::dmat4 TrsMatrix(const glm::dvec3& t, const glm::dquat& r, const glm::dvec3& s) {
  glm::dmat4 m = glm::mat4_cast(r);
  m[0] *= s.x;
  m[1] *= s.y;
  m[2] *= s.z;
  m[3] = glm::dvec4(t, 1.0);
  return m;
}

namespace {

bool AllFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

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

namespace {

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

}  // namespace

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
}  // namespace kinevo::core::gltf_import_internal
