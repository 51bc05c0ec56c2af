// glTF import, sections 4-5 (index in gltf_import_parts.h): which nodes
// become joints of which character, and sampling animations into local
// joint transforms.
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
// 4. Rigs

namespace {

int TopOf(const std::vector<int>& parent, int node) {
  while (parent[node] >= 0) node = parent[node];
  return node;
}

}  // namespace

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
    if (!rig.joint_nodes.empty()) {
      const int p = parent[rig.joint_nodes[0]];
      // Only Kinevo's character roots: other files' ancestors (CesiumMan's
      // Z_UP node) stay folded into the joints, as their model space asks.
      const Json* ex =
          p >= 0 && c.options.use_kinevo_extras ? KinevoExtras(c.src.doc, "nodes", p) : nullptr;
      if (p >= 0 && !joints.count(p) && ex && ex->contains("character")) {
        rig.placement_node = p;
        for (int a = p; a >= 0; a = parent[a]) rig.placing.insert(a);
      }
    }
    rigs.push_back(std::move(rig));
  }
  return rigs;
}

// ---------------------------------------------------------------------------
// 5. Sampling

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

namespace {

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

}  // namespace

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
  // The clip starts where its first key is (a Blender action on frames
  // 1-40 stays there): no grid samples before it, so the curves begin there
  // and hold their first value before, as glTF does, and a re-export starts
  // at the same time.
  float start = duration;
  for (const Sampler* s : all) start = std::min(start, s->times.front());
  std::erase_if(times, [&](float t) { return t < start; });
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
      if (rig.placing.count(node)) {  // places the character, not part of its motion
        global[node] = glm::dmat4(1.0);
        continue;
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
}  // namespace kinevo::core::gltf_import_internal
