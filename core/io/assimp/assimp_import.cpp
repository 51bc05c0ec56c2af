#include "core/io/assimp/assimp_import.h"

// Sections: 1. Assimp's scene to plain matrices, 2. choosing the skeleton's
// nodes, 3. units and axes, 4. resampling the animation, 5. ImportAssimp.

#include <algorithm>
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <new>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/base/atomic_file.h"
#include "core/base/status_try.h"
#include "core/io/bvh/bvh_import.h"
#include "core/math/euler.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core {
namespace {

// --- 1. Assimp's scene to plain matrices ------------------------------------

glm::dmat4 ToGlm(const aiMatrix4x4& m) {
  // Assimp's matrices are row-major with the translation in a4, b4, c4.
  glm::dmat4 g;
  const float* rows[4] = {&m.a1, &m.b1, &m.c1, &m.d1};
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) g[c][r] = rows[r][c];
  }
  return g;
}

bool Finite(const aiVector3D& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool Finite(const aiQuaternion& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

// A node of the file's hierarchy, depth first (parents before children).
struct FileNode {
  const aiNode* node = nullptr;
  int parent = -1;
  std::string name;
};

// A global matrix split into a rotation (scale removed) and a position.
struct RigidPose {
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 position{0.0};
};

RigidPose Rigid(const glm::dmat4& m) {
  glm::dmat3 r(m);
  for (int c = 0; c < 3; ++c) {
    const double len = glm::length(r[c]);
    r[c] = len > 1e-12 ? r[c] / len : glm::dvec3(c == 0, c == 1, c == 2);
  }
  // A mirrored node (negative scale on one axis) has no rotation; flip one
  // axis so the rest is the nearest proper rotation.
  if (glm::determinant(r) < 0.0) r[2] = -r[2];
  RigidPose p;
  p.rotation = glm::normalize(glm::quat_cast(r));
  p.position = glm::dvec3(m[3]);
  return p;
}

std::string FileNameOf(const std::string& name) {
  const size_t slash = name.find_last_of('/');
  return slash == std::string::npos ? name : name.substr(slash + 1);
}

std::string StemOf(const std::string& name) {
  std::string base = FileNameOf(name);
  const size_t dot = base.find_last_of('.');
  if (dot != std::string::npos && dot > 0) base = base.substr(0, dot);
  return base.empty() ? "model" : base;
}

std::string LowerExtension(std::string_view path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) return {};
  std::string ext(path.substr(dot + 1));
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

template <typename T>
bool MetaNumber(const aiScene& scene, const char* key, T* out) {
  if (scene.mMetaData == nullptr) return false;
  int32_t i = 0;
  float f = 0.0f;
  double d = 0.0;
  if (scene.mMetaData->Get(key, i)) {
    *out = static_cast<T>(i);
    return true;
  }
  if (scene.mMetaData->Get(key, f)) {
    *out = static_cast<T>(f);
    return std::isfinite(f);
  }
  if (scene.mMetaData->Get(key, d)) {
    *out = static_cast<T>(d);
    return std::isfinite(d);
  }
  return false;
}

// --- 2. Choosing the skeleton's nodes ----------------------------------------

bool IsAncestorOrSelf(const std::vector<FileNode>& nodes, int ancestor, int node) {
  for (int n = node; n >= 0; n = nodes[n].parent) {
    if (n == ancestor) return true;
  }
  return false;
}

// --- 4. Resampling --------------------------------------------------------

// Samples a key track at increasing times; `cursor` remembers where the last
// sample fell so a whole clip costs O(frames + keys).
template <typename KeyT>
size_t Advance(const KeyT* keys, unsigned count, double t, size_t cursor) {
  while (cursor + 1 < count && keys[cursor + 1].mTime <= t) ++cursor;
  return cursor;
}

glm::dvec3 SampleVector(const aiVectorKey* keys, unsigned count, double t, size_t* cursor) {
  *cursor = Advance(keys, count, t, *cursor);
  const aiVectorKey& a = keys[*cursor];
  if (*cursor + 1 >= count || t <= a.mTime) return {a.mValue.x, a.mValue.y, a.mValue.z};
  const aiVectorKey& b = keys[*cursor + 1];
  const double span = b.mTime - a.mTime;
  const double u = span > 0.0 ? std::clamp((t - a.mTime) / span, 0.0, 1.0) : 0.0;
  const glm::dvec3 va(a.mValue.x, a.mValue.y, a.mValue.z), vb(b.mValue.x, b.mValue.y, b.mValue.z);
  return va + (vb - va) * u;
}

glm::dquat ToGlm(const aiQuaternion& q) {
  return glm::normalize(glm::dquat(q.w, q.x, q.y, q.z));
}

glm::dquat SampleRotation(const aiQuatKey* keys, unsigned count, double t, size_t* cursor) {
  *cursor = Advance(keys, count, t, *cursor);
  const aiQuatKey& a = keys[*cursor];
  if (*cursor + 1 >= count || t <= a.mTime) return ToGlm(a.mValue);
  const aiQuatKey& b = keys[*cursor + 1];
  const double span = b.mTime - a.mTime;
  const double u = span > 0.0 ? std::clamp((t - a.mTime) / span, 0.0, 1.0) : 0.0;
  return glm::slerp(ToGlm(a.mValue), ToGlm(b.mValue), u);
}

template <typename KeyT>
Status CheckKeys(const KeyT* keys, unsigned count, const std::string& where, const char* kind) {
  if (count > 0 && keys == nullptr) return Status::Error(where + ": " + kind + " keys are missing");
  for (unsigned k = 0; k < count; ++k) {
    if (!std::isfinite(keys[k].mTime) || !Finite(keys[k].mValue)) {
      return Status::Error(where + ": " + kind + " key " + std::to_string(k) + " is not finite");
    }
    if (k > 0 && keys[k].mTime < keys[k - 1].mTime) {
      return Status::Error(where + ": " + kind + " key " + std::to_string(k) +
                           " comes before the key it follows (keys out of order)");
    }
  }
  return Status::Ok();
}

// The smallest positive step between keys, in ticks (0 when no channel has
// two keys at different times).
template <typename KeyT>
double SmallestStep(const KeyT* keys, unsigned count, double step) {
  for (unsigned k = 1; k < count; ++k) {
    const double d = keys[k].mTime - keys[k - 1].mTime;
    if (d > 1e-9 && (step == 0.0 || d < step)) step = d;
  }
  return step;
}

// --- Collada accessors, checked before Assimp reads them --------------------

// The value of attribute `name` in the tag text `tag` ("" when absent).
std::string_view Attribute(std::string_view tag, std::string_view name) {
  for (size_t at = tag.find(name); at != std::string_view::npos; at = tag.find(name, at + 1)) {
    const bool word_start = at > 0 && (tag[at - 1] == ' ' || tag[at - 1] == '\t' ||
                                       tag[at - 1] == '\n' || tag[at - 1] == '\r');
    size_t q = at + name.size();
    while (q < tag.size() && tag[q] == ' ') ++q;
    if (!word_start || q >= tag.size() || tag[q] != '=') continue;
    ++q;
    while (q < tag.size() && tag[q] == ' ') ++q;
    if (q >= tag.size() || (tag[q] != '"' && tag[q] != '\'')) continue;
    const size_t end = tag.find(tag[q], q + 1);
    if (end == std::string_view::npos) return {};
    return tag.substr(q + 1, end - q - 1);
  }
  return {};
}

long long Count(std::string_view v, long long fallback) {
  long long n = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), n);
  return r.ec == std::errc() && n >= 0 ? n : fallback;
}

// Assimp 5.2 as Debian builds it keeps its ai_assert checks, and an
// accessor that reads past its array ("count" larger than the array holds)
// aborts the process inside ColladaLoader (found by assimp_fuzz). Every
// <accessor> is checked against the array it names first.
Status CheckColladaAccessors(std::string_view text, const std::string& file) {
  std::map<std::string, long long, std::less<>> arrays;  // id -> count
  for (const char* kind :
       {"<float_array", "<Name_array", "<int_array", "<IDREF_array", "<bool_array"}) {
    for (size_t at = text.find(kind); at != std::string_view::npos; at = text.find(kind, at + 1)) {
      const size_t close = text.find('>', at);
      if (close == std::string_view::npos) break;
      const std::string_view tag = text.substr(at, close - at);
      const std::string_view id = Attribute(tag, "id");
      if (!id.empty()) arrays[std::string(id)] = Count(Attribute(tag, "count"), 0);
    }
  }
  for (size_t at = text.find("<accessor"); at != std::string_view::npos;
       at = text.find("<accessor", at + 1)) {
    const size_t close = text.find('>', at);
    if (close == std::string_view::npos) break;
    const std::string_view tag = text.substr(at, close - at);
    std::string_view source = Attribute(tag, "source");
    if (!source.empty() && source[0] == '#') source.remove_prefix(1);
    const auto it = arrays.find(source);
    if (it == arrays.end()) continue;  // Assimp reports a missing array itself
    const long long count = Count(Attribute(tag, "count"), 0);
    const long long stride = std::max(1LL, Count(Attribute(tag, "stride"), 1));
    const long long offset = Count(Attribute(tag, "offset"), 0);
    const bool fits = count <= (it->second - offset) / stride || count == 0;
    if (!fits || offset > it->second) {
      return Status::Error(file + " accessor of '#" + std::string(source) +
                           "': " + std::to_string(count) + " x " + std::to_string(stride) +
                           " values from " + std::to_string(offset) + ", the array holds " +
                           std::to_string(it->second));
    }
  }
  return Status::Ok();
}

}  // namespace

bool IsAssimpFile(std::string_view path) {
  static const std::set<std::string> kExtensions = {"fbx",     "dae", "x",    "smd",
                                                    "md5mesh", "b3d", "ms3d", "ogex"};
  return kExtensions.count(LowerExtension(path)) > 0;
}

Expected<ImportResult> ImportAssimpFromMemory(std::string_view bytes, const std::string& name,
                                              const AssimpImportOptions& options) {
  const std::string file = FileNameOf(name);
  if (bytes.empty()) return Status::Error(file + ": the file is empty");
  if (bytes.size() > options.max_file_bytes) {
    return Status::Error(file + ": larger than the limit of " +
                         std::to_string(options.max_file_bytes) + " bytes");
  }
  if (bytes.find("<COLLADA") != std::string_view::npos) {
    KINEVO_TRY(CheckColladaAccessors(bytes, file));
  }
  Assimp::Importer importer;
  // Without this Assimp invents a "skeleton mesh" (with every node as its
  // bone) for files without meshes, which would make the scene root a bone.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
  // Assimp's own checks first: it refuses scenes whose arrays and indices do
  // not agree, which this reader then takes on trust.
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), aiProcess_ValidateDataStructure,
                                        LowerExtension(name).c_str());
  } catch (const std::bad_alloc&) {
    return Status::Error(file + ": Assimp ran out of memory reading it");
  } catch (const std::exception& e) {
    return Status::Error(file + ": Assimp could not read it: " + e.what());
  }
  if (scene == nullptr || scene->mRootNode == nullptr) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "no scene";
    return Status::Error(file + ": Assimp could not read it: " + why);
  }
  ImportResult result;

  // The file's nodes, depth first, iteratively (a hostile file may nest
  // deeper than the stack allows) and bounded.
  std::vector<FileNode> nodes;
  {
    const size_t kMaxNodes = static_cast<size_t>(options.max_joints) * 64;
    std::vector<std::pair<const aiNode*, int>> stack = {{scene->mRootNode, -1}};
    while (!stack.empty()) {
      auto [node, parent] = stack.back();
      stack.pop_back();
      if (nodes.size() >= kMaxNodes) {
        return Status::Error(file + ": more than " + std::to_string(kMaxNodes) + " nodes");
      }
      FileNode fn;
      fn.node = node;
      fn.parent = parent;
      fn.name = node->mName.C_Str();
      const int index = static_cast<int>(nodes.size());
      nodes.push_back(std::move(fn));
      if (node->mNumChildren > 0 && node->mChildren == nullptr) {
        return Status::Error(file + " node '" + nodes.back().name + "': children are missing");
      }
      for (unsigned c = node->mNumChildren; c-- > 0;) {
        if (node->mChildren[c] == nullptr) {
          return Status::Error(file + " node '" + nodes.back().name + "': child " +
                               std::to_string(c) + " is missing");
        }
        stack.push_back({node->mChildren[c], index});
      }
    }
  }
  std::map<std::string, int> node_by_name;  // the first node of each name
  for (size_t n = 0; n < nodes.size(); ++n)
    node_by_name.emplace(nodes[n].name, static_cast<int>(n));

  // The animation: the first with channels.
  const aiAnimation* anim = nullptr;
  for (unsigned a = 0; a < scene->mNumAnimations; ++a) {
    const aiAnimation* candidate = scene->mAnimations[a];
    if (candidate != nullptr && candidate->mNumChannels > 0 && candidate->mChannels != nullptr) {
      if (anim == nullptr) {
        anim = candidate;
      } else {
        result.warnings.push_back(file + " animation '" + std::string(candidate->mName.C_Str()) +
                                  "': only the first animation is imported");
      }
    }
  }
  const std::string anim_place =
      anim == nullptr ? file : file + " animation '" + std::string(anim->mName.C_Str()) + "'";

  // --- 2. The skeleton's nodes: bones, then animated nodes.
  std::set<int> used;
  int skinned_meshes = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (mesh == nullptr || mesh->mNumBones == 0) continue;
    ++skinned_meshes;
    for (unsigned b = 0; b < mesh->mNumBones; ++b) {
      const std::string bone = mesh->mBones[b]->mName.C_Str();
      auto it = node_by_name.find(bone);
      if (it == node_by_name.end()) {
        return Status::Error(file + " mesh '" + std::string(mesh->mName.C_Str()) + "' bone '" +
                             bone + "': no node of that name in the hierarchy");
      }
      used.insert(it->second);
    }
  }
  const bool has_bones = !used.empty();
  std::vector<int> channel_node;  // per channel of `anim`, its node (-1: skipped)
  if (anim != nullptr) {
    for (unsigned c = 0; c < anim->mNumChannels; ++c) {
      const aiNodeAnim* ch = anim->mChannels[c];
      const std::string target = ch == nullptr ? std::string() : ch->mNodeName.C_Str();
      auto it = node_by_name.find(target);
      if (ch == nullptr || it == node_by_name.end()) {
        return Status::Error(anim_place + " channel '" + target +
                             "': no node of that name in the hierarchy");
      }
      const bool rigid_object = nodes[it->second].node->mNumMeshes > 0;
      if (has_bones && rigid_object) {
        channel_node.push_back(-1);  // a mesh's own animation beside a skeleton
        continue;
      }
      channel_node.push_back(it->second);
      used.insert(it->second);
    }
  }
  if (used.empty()) {
    return Status::Error(
        file + ": the file holds no skeleton (no mesh has bones and no node is animated)");
  }
  int root = *used.begin();
  for (int n : used) {
    while (!IsAncestorOrSelf(nodes, root, n)) root = nodes[root].parent;
  }
  // Included: every used node and its ancestors up to the root, then the
  // mesh-less nodes below included ones (leaves such as "Bone_end").
  std::vector<char> included(nodes.size(), 0);
  for (int n : used) {
    for (int a = n; a != nodes[root].parent; a = nodes[a].parent) included[a] = 1;
  }
  for (size_t n = 0; n < nodes.size(); ++n) {
    if (!included[n] && nodes[n].parent >= 0 && included[nodes[n].parent] &&
        nodes[n].node->mNumMeshes == 0 && static_cast<int>(n) != root) {
      included[n] = 1;
    }
  }
  std::vector<int> joint_nodes;  // joint index -> node index
  std::vector<int> joint_of(nodes.size(), -1);
  for (size_t n = 0; n < nodes.size(); ++n) {
    if (!included[n]) continue;
    if (static_cast<int>(joint_nodes.size()) >= options.max_joints) {
      return Status::Error(file + " node '" + nodes[n].name + "': more than " +
                           std::to_string(options.max_joints) + " joints");
    }
    joint_of[n] = static_cast<int>(joint_nodes.size());
    joint_nodes.push_back(static_cast<int>(n));
  }

  // --- 3. Axes and units. `above` takes the root's parent frame (every
  // ancestor's transform) into Kinevo's Y-up axes.
  glm::dmat4 axes(1.0);
  {
    int up = 1, up_sign = 1, front = 2, front_sign = 1, coord = 0, coord_sign = 1;
    const bool has_axes = MetaNumber(*scene, "UpAxis", &up);
    MetaNumber(*scene, "UpAxisSign", &up_sign);
    MetaNumber(*scene, "FrontAxis", &front);
    MetaNumber(*scene, "FrontAxisSign", &front_sign);
    MetaNumber(*scene, "CoordAxis", &coord);
    MetaNumber(*scene, "CoordAxisSign", &coord_sign);
    const bool valid = up >= 0 && up < 3 && front >= 0 && front < 3 && coord >= 0 && coord < 3 &&
                       up != front && up != coord && front != coord;
    if (has_axes && valid) {
      glm::dmat3 m(0.0);  // row k of the file-to-Kinevo map picks file axis a
      m[coord][0] = coord_sign < 0 ? -1.0 : 1.0;
      m[up][1] = up_sign < 0 ? -1.0 : 1.0;
      m[front][2] = front_sign < 0 ? -1.0 : 1.0;
      if (glm::determinant(m) > 0.0) {
        axes = glm::dmat4(m);
      } else {
        result.warnings.push_back(file +
                                  ": the file's axes are left-handed; they are kept as they are "
                                  "(the retargeter finds up from the spine)");
      }
    } else if (has_axes) {
      result.warnings.push_back(file +
                                ": the file's UpAxis / FrontAxis / CoordAxis are not "
                                "three different axes; they are ignored");
    }
  }
  std::vector<glm::dmat4> rest_global(nodes.size());
  for (size_t n = 0; n < nodes.size(); ++n) {
    const glm::dmat4 local = ToGlm(nodes[n].node->mTransformation);
    rest_global[n] = nodes[n].parent < 0 ? axes * local : rest_global[nodes[n].parent] * local;
  }
  for (int n : joint_nodes) {
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) {
        if (!std::isfinite(rest_global[n][c][r])) {
          return Status::Error(file + " node '" + nodes[n].name +
                               "': its rest transform is not finite");
        }
      }
    }
  }
  const glm::dmat4 above = nodes[root].parent < 0 ? axes : rest_global[nodes[root].parent];
  double scale = options.scale;
  if (!(scale > 0.0)) {
    double unit_cm = 0.0;
    if (MetaNumber(*scene, "UnitScaleFactor", &unit_cm) && unit_cm > 0.0 && unit_cm < 1e6) {
      scale = unit_cm * 0.01;
    } else {
      double lo = INFINITY, hi = -INFINITY;
      for (int n : joint_nodes) {
        lo = std::min(lo, rest_global[n][3][1]);
        hi = std::max(hi, rest_global[n][3][1]);
      }
      scale = GuessBvhScale(static_cast<float>(hi - lo));
    }
  }

  // Local rigid transforms of the joints, from global matrices.
  auto locals = [&](const std::vector<glm::dmat4>& global, std::vector<RigidPose>* out) {
    std::vector<RigidPose> g(joint_nodes.size());
    for (size_t j = 0; j < joint_nodes.size(); ++j) {
      g[j] = Rigid(global[joint_nodes[j]]);
      g[j].position *= scale;
    }
    const RigidPose parent_of_root = [&] {
      RigidPose p = Rigid(above);
      p.position *= scale;
      return p;
    }();
    out->resize(joint_nodes.size());
    for (size_t j = 0; j < joint_nodes.size(); ++j) {
      const int pn = nodes[joint_nodes[j]].parent;
      const RigidPose& p = j == 0 ? parent_of_root : g[joint_of[pn]];
      // The root keeps its ancestors' frame: Kinevo's root is in model space.
      if (j == 0) {
        (*out)[j] = g[j];
        continue;
      }
      const glm::dquat inv = glm::conjugate(p.rotation);
      (*out)[j].rotation = glm::normalize(inv * g[j].rotation);
      (*out)[j].position = inv * (g[j].position - p.position);
    }
  };
  std::vector<RigidPose> rest;
  locals(rest_global, &rest);

  // Which joints are animated, and the channel that drives each.
  std::vector<const aiNodeAnim*> channel_of(joint_nodes.size(), nullptr);
  if (anim != nullptr) {
    for (size_t c = 0; c < channel_node.size(); ++c) {
      if (channel_node[c] < 0) continue;
      const aiNodeAnim* ch = anim->mChannels[c];
      const std::string where =
          anim_place + " channel '" + std::string(ch->mNodeName.C_Str()) + "'";
      KINEVO_TRY(CheckKeys(ch->mPositionKeys, ch->mNumPositionKeys, where, "position"));
      KINEVO_TRY(CheckKeys(ch->mRotationKeys, ch->mNumRotationKeys, where, "rotation"));
      KINEVO_TRY(CheckKeys(ch->mScalingKeys, ch->mNumScalingKeys, where, "scaling"));
      for (unsigned k = 0; k < ch->mNumRotationKeys; ++k) {
        const aiQuaternion& q = ch->mRotationKeys[k].mValue;
        if (q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z < 1e-12f) {
          return Status::Error(where + ": rotation key " + std::to_string(k) +
                               " is a zero quaternion");
        }
      }
      const int j = joint_of[channel_node[c]];
      if (channel_of[j] != nullptr) {
        result.warnings.push_back(where + ": a second channel on the same node is ignored");
        continue;
      }
      channel_of[j] = ch;
    }
  }

  // --- Skeleton: names made unique, three rotations on every animated joint,
  // the root's translations.
  ImportedCharacter character;
  character.name = StemOf(name);
  SkeletonBuilder sk;
  std::set<std::string> names;
  for (size_t j = 0; j < joint_nodes.size(); ++j) {
    std::string base = nodes[joint_nodes[j]].name;
    if (base.empty()) base = "node_" + std::to_string(joint_nodes[j]);
    std::string jn = base;
    for (int k = 2; names.count(jn); ++k) jn = base + "_" + std::to_string(k);
    names.insert(jn);
    std::vector<DofSpec> dofs;
    const bool animated = anim != nullptr && (j == 0 || channel_of[j] != nullptr);
    if (animated && j == 0) {
      for (int axis = 0; axis < 3; ++axis) {
        DofSpec d;
        d.kind = static_cast<DofKind>(static_cast<int>(DofKind::kTranslateX) + axis);
        d.min = -1000.0f;
        d.max = 1000.0f;
        dofs.push_back(d);
      }
    }
    if (animated) {
      for (int axis = 0; axis < 3; ++axis) {
        DofSpec d;
        d.kind = static_cast<DofKind>(static_cast<int>(DofKind::kRotateX) + axis);
        dofs.push_back(d);
      }
    }
    const int parent = j == 0 ? -1 : joint_of[nodes[joint_nodes[j]].parent];
    sk.AddJoint(jn, parent, glm::vec3(rest[j].position), glm::quat(rest[j].rotation),
                RotationOrder::kXYZ, dofs);
  }
  if (skinned_meshes > 0) {
    result.warnings.push_back(file + ": " + std::to_string(skinned_meshes) +
                              " skinned mesh(es) not imported (Kinevo draws characters as "
                              "figures); the skeleton and animation are");
  }

  Clip clip;
  if (anim != nullptr) {
    // --- 4. Rate and frame count.
    const double tps = anim->mTicksPerSecond > 0.0 && std::isfinite(anim->mTicksPerSecond)
                           ? anim->mTicksPerSecond
                           : 25.0;  // Assimp's documented default
    double step = 0.0, last = std::isfinite(anim->mDuration) ? std::max(0.0, anim->mDuration) : 0.0;
    for (const aiNodeAnim* ch : channel_of) {
      if (ch == nullptr) continue;
      step = SmallestStep(ch->mPositionKeys, ch->mNumPositionKeys, step);
      step = SmallestStep(ch->mRotationKeys, ch->mNumRotationKeys, step);
      if (ch->mNumPositionKeys > 0)
        last = std::max(last, ch->mPositionKeys[ch->mNumPositionKeys - 1].mTime);
      if (ch->mNumRotationKeys > 0)
        last = std::max(last, ch->mRotationKeys[ch->mNumRotationKeys - 1].mTime);
    }
    double rate = step > 0.0 ? tps / step : tps;
    // Sparse keys on a frame grid (a Blender FBX: ticks are frames) play at
    // the grid's rate, not the keys'.
    if (tps >= 1.0 && tps <= 240.0 && rate < tps) rate = tps;
    // Keys sparser than 24 per second (a hand-keyed Collada file at 0, 0.5
    // and 1 s) are sampled at a multiple of their rate, so curves between
    // keys keep their shape and every key still falls on a frame.
    if (rate > 0.0 && rate < 24.0) rate *= std::ceil(24.0 / rate - 1e-9);
    rate = std::clamp(rate, 1.0, 240.0);
    if (std::abs(rate - std::round(rate)) <= 1e-3 * rate) rate = std::round(rate);
    const double duration = last / tps;
    if (!(duration <= options.max_duration)) {
      return Status::Error(anim_place + ": lasts " + std::to_string(duration) +
                           " s, more than the limit of " + std::to_string(options.max_duration) +
                           " s");
    }
    const long long frames = static_cast<long long>(std::floor(duration * rate + 1e-6)) + 1;
    if (frames > options.max_values / std::max(1, sk.DofCount())) {
      return Status::Error(anim_place + ": " + std::to_string(frames) + " frames of " +
                           std::to_string(sk.DofCount()) + " DOFs exceed the limit of " +
                           std::to_string(options.max_values) + " values");
    }

    // Each frame: the animated nodes' local matrices, the joints' globals,
    // then their local rigid transforms relative to rest.
    std::vector<std::array<size_t, 3>> cursors(joint_nodes.size(), {0, 0, 0});
    std::vector<glm::dmat4> global(nodes.size());
    std::vector<RigidPose> pose;
    const int dof_count = sk.DofCount();
    std::vector<std::vector<Key>> keys(dof_count);
    for (auto& k : keys) k.reserve(static_cast<size_t>(frames));
    std::vector<glm::dvec3> previous(joint_nodes.size(), glm::dvec3(0.0));
    std::vector<char> moved_warned(joint_nodes.size(), 0);
    const Key proto = MakeKey(0.0f, 0.0f, Interpolation::kLinear);
    auto put = [&](int dof, float time, float value) {
      Key& key = keys[dof].emplace_back(proto);
      key.time = time;
      key.value = value;
      key.left_handle = key.right_handle = glm::vec2(time, value);
    };
    for (long long f = 0; f < frames; ++f) {
      const float time = static_cast<float>(static_cast<double>(f) / rate);  // as Bake samples
      const double t = static_cast<double>(f) / rate * tps;
      for (size_t j = 0; j < joint_nodes.size(); ++j) {
        const int n = joint_nodes[j];
        const aiNodeAnim* ch = channel_of[j];
        glm::dmat4 local = ToGlm(nodes[n].node->mTransformation);
        if (ch != nullptr) {
          // A missing track keeps the node's rest component, as Assimp does.
          aiVector3D rs, rp;
          aiQuaternion rq;
          nodes[n].node->mTransformation.Decompose(rs, rq, rp);
          glm::dvec3 p(rp.x, rp.y, rp.z), s(rs.x, rs.y, rs.z);
          glm::dquat q = ToGlm(rq);
          if (ch->mNumPositionKeys > 0)
            p = SampleVector(ch->mPositionKeys, ch->mNumPositionKeys, t, &cursors[j][0]);
          if (ch->mNumRotationKeys > 0)
            q = SampleRotation(ch->mRotationKeys, ch->mNumRotationKeys, t, &cursors[j][1]);
          if (ch->mNumScalingKeys > 0)
            s = SampleVector(ch->mScalingKeys, ch->mNumScalingKeys, t, &cursors[j][2]);
          local = glm::translate(glm::dmat4(1.0), p) * glm::dmat4(glm::mat3_cast(q)) *
                  glm::scale(glm::dmat4(1.0), s);
        }
        global[n] = j == 0 ? above * local : global[nodes[n].parent] * local;
      }
      locals(global, &pose);
      for (size_t j = 0; j < joint_nodes.size(); ++j) {
        const Joint& joint = sk.joint(static_cast<int>(j));
        if (joint.rotation_dof[0] < 0) {
          continue;
        }
        const glm::dquat relative = glm::conjugate(rest[j].rotation) * pose[j].rotation;
        const glm::vec3 angles =
            QuatToEulerNear(joint.order, glm::quat(relative), glm::vec3(previous[j]));
        previous[j] = angles;
        for (int axis = 0; axis < 3; ++axis) put(joint.rotation_dof[axis], time, angles[axis]);
        const glm::dvec3 moved = pose[j].position - rest[j].position;
        if (j == 0) {
          for (int axis = 0; axis < 3; ++axis)
            put(joint.translation_dof[axis], time, static_cast<float>(moved[axis]));
        } else if (!moved_warned[j] && glm::length(moved) > 1e-3) {
          moved_warned[j] = 1;
          result.warnings.push_back(anim_place + " channel '" + nodes[joint_nodes[j]].name +
                                    "': its translation is dropped (Kinevo's joints rotate)");
        }
      }
    }
    clip.name = character.name;
    clip.character = character.name;
    clip.frame_rate = static_cast<float>(rate);
    clip.duration = frames > 1 ? static_cast<float>(static_cast<double>(frames - 1) / rate)
                               : static_cast<float>(1.0 / rate);
    for (int d = 0; d < dof_count; ++d) {
      float lo = sk.dof(d).min, hi = sk.dof(d).max;
      for (const Key& k : keys[d]) {
        if (!std::isfinite(k.value)) {
          return Status::Error(anim_place + " channel '" + sk.dof(d).name +
                               "': the resampled motion is not finite");
        }
        lo = std::min(lo, k.value);
        hi = std::max(hi, k.value);
      }
      sk.SetDofLimits(d, lo, hi);
      Channel ch;
      ch.target = sk.dof(d).name;
      ch.curve = Curve(std::move(keys[d]));
      clip.channels.push_back(std::move(ch));
    }
  }
  Expected<Skeleton> built = sk.Build();
  if (!built.ok()) return Status::Error(file + ": " + built.message());
  character.skeleton = std::move(built).value();
  result.characters.push_back(std::move(character));
  if (anim != nullptr) result.clips.push_back(std::move(clip));
  return result;
}

Expected<ImportResult> ImportAssimp(const std::string& path, const AssimpImportOptions& options) {
  Expected<std::string> bytes = ReadFile(path, options.max_file_bytes);
  if (!bytes.ok()) return bytes.status();
  return ImportAssimpFromMemory(*bytes, path, options);
}

}  // namespace kinevo::core
