// glTF import of the Khronos sample models: structure, rest pose, and the
// animated model-space joint transforms checked against an independent
// evaluation of the file (tinygltf's parse, evaluated here), for STEP,
// LINEAR and CUBICSPLINE samplers.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "core/io/gltf/gltf_import.h"
#include "core/io/gltf/tiny_gltf_config.h"

namespace kinevo::core {
namespace {

const std::string kData = std::string(KINEVO_TEST_DATA_DIR) + "/gltf";

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---- An independent reference: tinygltf's model, evaluated by the book.

bool AcceptImages(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                  const unsigned char*, int, void*) {
  return true;
}

struct Reference {
  tinygltf::Model model;
  std::vector<int> parent;

  explicit Reference(const std::string& glb_path) {
    const std::string bytes = Read(glb_path);
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&AcceptImages, nullptr);
    std::string err, warn;
    EXPECT_TRUE(loader.LoadBinaryFromMemory(&model, &err, &warn,
                                            reinterpret_cast<const unsigned char*>(bytes.data()),
                                            static_cast<unsigned>(bytes.size())))
        << err;
    parent.assign(model.nodes.size(), -1);
    for (size_t i = 0; i < model.nodes.size(); ++i) {
      for (int c : model.nodes[i].children) parent[c] = static_cast<int>(i);
    }
  }

  const std::vector<float>& Floats(int accessor) const {
    auto it = cache.find(accessor);
    if (it != cache.end()) return it->second;
    const tinygltf::Accessor& a = model.accessors[accessor];
    const tinygltf::BufferView& v = model.bufferViews[a.bufferView];
    const int n = tinygltf::GetNumComponentsInType(a.type);
    std::vector<float> out(a.count * n);
    const size_t stride = v.byteStride ? v.byteStride : n * 4;
    for (size_t i = 0; i < a.count; ++i) {
      std::memcpy(&out[i * n],
                  model.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset + i * stride,
                  n * 4);
    }
    return cache.emplace(accessor, std::move(out)).first->second;
  }
  mutable std::map<int, std::vector<float>> cache;

  // The sampler's value at t, by the spec's formulas.
  std::vector<double> Sample(const tinygltf::AnimationSampler& s, int comps, double t) const {
    const std::vector<float>& in = Floats(s.input);
    const std::vector<float>& out = Floats(s.output);
    const size_t n = in.size();
    const bool cubic = s.interpolation == "CUBICSPLINE";
    auto value = [&](size_t k, int slot) {
      std::vector<double> v(comps);
      const size_t base = cubic ? (3 * k + slot) * comps : k * comps;
      for (int c = 0; c < comps; ++c) v[c] = out[base + c];
      return v;
    };
    if (t <= in[0]) return value(0, 1);
    if (t >= in[n - 1]) return value(n - 1, 1);
    size_t k = 0;
    while (in[k + 1] <= t) ++k;
    const double dt = in[k + 1] - in[k], u = (t - in[k]) / dt;
    if (s.interpolation == "STEP") return value(k, 1);
    std::vector<double> r(comps);
    if (cubic) {
      const auto v0 = value(k, 1), b0 = value(k, 2), a1 = value(k + 1, 0), v1 = value(k + 1, 1);
      for (int c = 0; c < comps; ++c) {
        r[c] = (2 * u * u * u - 3 * u * u + 1) * v0[c] + (u * u * u - 2 * u * u + u) * dt * b0[c] +
               (-2 * u * u * u + 3 * u * u) * v1[c] + (u * u * u - u * u) * dt * a1[c];
      }
    } else if (comps == 4) {
      glm::dquat a(value(k, 1)[3], value(k, 1)[0], value(k, 1)[1], value(k, 1)[2]);
      glm::dquat b(value(k + 1, 1)[3], value(k + 1, 1)[0], value(k + 1, 1)[1], value(k + 1, 1)[2]);
      const glm::dquat q = glm::slerp(a, b, u);  // GLM takes the short arc, as the spec
      return {q.x, q.y, q.z, q.w};
    } else {
      const auto a = value(k, 1), b = value(k + 1, 1);
      for (int c = 0; c < comps; ++c) r[c] = a[c] + (b[c] - a[c]) * u;
    }
    if (comps == 4) {
      double len = 0;
      for (double x : r) len += x * x;
      for (double& x : r) x /= std::sqrt(len);
    }
    return r;
  }

  // World matrix of every node at time t of animation `anim` (-1: rest).
  std::vector<glm::dmat4> World(int anim, double t) const {
    std::vector<glm::dmat4> world(model.nodes.size());
    std::vector<char> done(model.nodes.size(), 0);
    std::function<glm::dmat4(int)> get = [&](int i) -> glm::dmat4 {
      if (done[i]) return world[i];
      const tinygltf::Node& n = model.nodes[i];
      glm::dmat4 local(1.0);
      if (n.matrix.size() == 16) {
        for (int k = 0; k < 16; ++k) local[k / 4][k % 4] = n.matrix[k];
      } else {
        glm::dvec3 tr(0), sc(1);
        glm::dquat r(1, 0, 0, 0);
        if (n.translation.size() == 3) tr = {n.translation[0], n.translation[1], n.translation[2]};
        if (n.rotation.size() == 4)
          r = glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
        if (n.scale.size() == 3) sc = {n.scale[0], n.scale[1], n.scale[2]};
        if (anim >= 0) {
          for (const auto& ch : model.animations[anim].channels) {
            if (ch.target_node != i) continue;
            const auto& s = model.animations[anim].samplers[ch.sampler];
            if (ch.target_path == "translation") {
              const auto v = Sample(s, 3, t);
              tr = {v[0], v[1], v[2]};
            } else if (ch.target_path == "rotation") {
              const auto v = Sample(s, 4, t);
              r = glm::dquat(v[3], v[0], v[1], v[2]);
            } else if (ch.target_path == "scale") {
              const auto v = Sample(s, 3, t);
              sc = {v[0], v[1], v[2]};
            }
          }
        }
        local = glm::translate(glm::dmat4(1.0), tr) * glm::mat4_cast(r) *
                glm::scale(glm::dmat4(1.0), sc);
      }
      world[i] = parent[i] >= 0 ? get(parent[i]) * local : local;
      done[i] = 1;
      return world[i];
    };
    for (size_t i = 0; i < model.nodes.size(); ++i) world[i] = get(static_cast<int>(i));
    return world;
  }

  // The node a joint came from: by name, or "node_<i>" for unnamed nodes.
  int Node(const std::string& name) const {
    for (size_t i = 0; i < model.nodes.size(); ++i) {
      if (model.nodes[i].name == name) return static_cast<int>(i);
    }
    if (name.rfind("node_", 0) == 0) {
      const int i = std::stoi(name.substr(5));
      if (i >= 0 && i < static_cast<int>(model.nodes.size()) && model.nodes[i].name.empty())
        return i;
    }
    return -1;
  }
};

// Compares the imported character's joints (matched to nodes by name) with
// the reference at the times given: positions within `tol` metres,
// orientations within `angle` radians (scale removed).
void ExpectJointsMatch(const Reference& ref, const ImportedCharacter& ch, const Clip* clip,
                       int anim, const std::vector<double>& times, double tol, double angle) {
  angle = std::max(angle, 2e-3);  // float32 FK: finer angles are not resolvable
  const Skeleton& s = ch.skeleton;
  const std::vector<int> dof_channel = clip ? ResolveDofChannels(*clip, s) : std::vector<int>{};
  std::vector<float> q = s.DefaultPose();
  for (double t : times) {
    if (clip) SamplePose(*clip, dof_channel, s, static_cast<float>(t), q);
    const std::vector<glm::mat4> g = s.Forward(q);
    const std::vector<glm::dmat4> w = ref.World(clip ? anim : -1, t);
    for (int j = 0; j < s.JointCount(); ++j) {
      const int node = ref.Node(s.joint(j).name);
      ASSERT_GE(node, 0) << s.joint(j).name;
      const glm::dvec3 p(w[node][3]);
      EXPECT_LT(glm::length(p - glm::dvec3(glm::vec3(g[j][3]))), tol)
          << s.joint(j).name << " t=" << t;
      glm::dmat3 r(w[node]);
      for (int k = 0; k < 3; ++k) r[k] = glm::normalize(r[k]);
      const glm::dquat qr = glm::quat_cast(r);
      const glm::dquat qi = glm::quat_cast(glm::dmat3(glm::mat3(g[j])));
      EXPECT_GT(std::abs(glm::dot(qr, qi)), std::cos(angle / 2)) << s.joint(j).name << " t=" << t;
    }
  }
}

// Every key time of the animation and every frame of the imported clip (the
// times a player samples): between keys the frames test the interpolation.
std::vector<double> KeyAndFrameTimes(const Reference& ref, int anim, const Clip& clip) {
  std::set<double> t;
  for (const auto& s : ref.model.animations[anim].samplers) {
    const std::vector<float>& in = ref.Floats(s.input);
    t.insert(in.begin(), in.end());
  }
  for (int f = 0; f < clip.FrameCount(); ++f) {
    t.insert(std::min(static_cast<float>(f / static_cast<double>(clip.frame_rate)), clip.duration));
  }
  return {t.begin(), t.end()};
}

const Clip* FindClip(const ImportResult& r, const std::string& name) {
  for (const Clip& c : r.clips) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

TEST(GltfImport, CesiumManSkinBecomesOneCharacterAndItsClip) {
  const std::string path = kData + "/CesiumMan/glTF-Binary/CesiumMan.glb";
  Expected<ImportResult> r = ImportGltf(path);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->characters.size(), 1u);
  EXPECT_EQ(r->characters[0].skeleton.JointCount(), 19);
  ASSERT_EQ(r->clips.size(), 1u);
  EXPECT_EQ(r->clips[0].name, "CesiumMan");  // the file's one unnamed animation
  EXPECT_NEAR(r->clips[0].duration, 2.0f, 1e-3f);
  EXPECT_TRUE(ValidateClip(r->clips[0], r->characters[0].skeleton).ok());
  const Reference ref(path);
  ExpectJointsMatch(ref, r->characters[0], nullptr, -1, {0.0}, 1e-5, 1e-4);
  ExpectJointsMatch(ref, r->characters[0], &r->clips[0], 0, KeyAndFrameTimes(ref, 0, r->clips[0]),
                    1e-4, 1e-4);
}

TEST(GltfImport, FoxHasThreeSeparateClips) {
  const std::string path = kData + "/Fox/glTF-Binary/Fox.glb";
  Expected<ImportResult> r = ImportGltf(path);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->characters.size(), 1u);
  EXPECT_EQ(r->characters[0].skeleton.JointCount(), 24);
  ASSERT_EQ(r->clips.size(), 3u);
  EXPECT_EQ(r->clips[0].name, "Survey");
  EXPECT_EQ(r->clips[1].name, "Walk");
  EXPECT_EQ(r->clips[2].name, "Run");
  const Reference ref(path);
  // Fox is in centimetres: 0.05 mm in model units.
  ExpectJointsMatch(ref, r->characters[0], nullptr, -1, {0.0}, 1e-3, 1e-4);
  for (int a = 0; a < 3; ++a) {
    ExpectJointsMatch(ref, r->characters[0], &r->clips[a], a, KeyAndFrameTimes(ref, a, r->clips[a]),
                      1e-3, 1e-3);
  }
}

TEST(GltfImport, InterpolationTestEvaluatesStepLinearAndCubicSpline) {
  const std::string path = kData + "/InterpolationTest/glTF-Binary/InterpolationTest.glb";
  Expected<ImportResult> r = ImportGltf(path);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->clips.size(), 9u);
  // Scale is not representable: one warning per scale animation.
  int scale_warnings = 0;
  for (const std::string& w : r->warnings)
    scale_warnings += w.find("scale animation") != std::string::npos;
  EXPECT_EQ(scale_warnings, 3);
  const Reference ref(path);
  for (size_t a = 0; a < ref.model.animations.size(); ++a) {
    const std::string& name = ref.model.animations[a].name;
    if (name.find("Scale") != std::string::npos) continue;
    const Clip* clip = FindClip(*r, name);
    ASSERT_NE(clip, nullptr) << name;
    const int c = r->FindCharacter(clip->character);
    ASSERT_GE(c, 0);
    // Key times, midpoints, and quarter points between keys.
    ExpectJointsMatch(ref, r->characters[c], clip, static_cast<int>(a),
                      KeyAndFrameTimes(ref, static_cast<int>(a), *clip), 1e-4, 1e-4);
    if (name.rfind("Step", 0) == 0) {
      for (const Channel& ch : clip->channels) {
        for (const Key& k : ch.curve.keys())
          EXPECT_EQ(k.interpolation, Interpolation::kConstant) << name;
      }
    }
  }
}

TEST(GltfImport, RiggedSimpleGltfWithExternalBin) {
  const std::string path = kData + "/RiggedSimple/glTF/RiggedSimple.gltf";
  Expected<ImportResult> r = ImportGltf(path);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->characters.size(), 1u);
  EXPECT_EQ(r->characters[0].skeleton.JointCount(), 2);
  ASSERT_EQ(r->clips.size(), 1u);
  const Reference ref(kData + "/RiggedSimple/glTF-Binary/RiggedSimple.glb");
  ExpectJointsMatch(ref, r->characters[0], &r->clips[0], 0, KeyAndFrameTimes(ref, 0, r->clips[0]),
                    1e-4, 1e-4);
}

TEST(GltfImport, RiggedFigureSimpleSkinAndBoxAnimatedImport) {
  Expected<ImportResult> figure = ImportGltf(kData + "/RiggedFigure/glTF-Binary/RiggedFigure.glb");
  ASSERT_TRUE(figure.ok()) << figure.message();
  EXPECT_EQ(figure->characters[0].skeleton.JointCount(), 19);
  EXPECT_EQ(figure->clips.size(), 1u);
  const Reference ref(kData + "/RiggedFigure/glTF-Binary/RiggedFigure.glb");
  ExpectJointsMatch(ref, figure->characters[0], &figure->clips[0], 0,
                    KeyAndFrameTimes(ref, 0, figure->clips[0]), 1e-4, 1e-4);

  Expected<ImportResult> skin = ImportGltf(kData + "/SimpleSkin/glTF-Embedded/SimpleSkin.gltf");
  ASSERT_TRUE(skin.ok()) << skin.message();
  EXPECT_EQ(skin->characters[0].skeleton.JointCount(), 2);
  ASSERT_EQ(skin->clips.size(), 1u);
  EXPECT_NEAR(skin->clips[0].duration, 5.5f, 1e-4f);
  Expected<ImportResult> external = ImportGltf(kData + "/SimpleSkin/glTF/SimpleSkin.gltf");
  ASSERT_TRUE(external.ok()) << external.message();
  EXPECT_EQ(external->clips[0], skin->clips[0]);

  // BoxAnimated has no skin: its animated nodes become a character.
  Expected<ImportResult> box = ImportGltf(kData + "/BoxAnimated/glTF-Binary/BoxAnimated.glb");
  ASSERT_TRUE(box.ok()) << box.message();
  ASSERT_EQ(box->characters.size(), 1u);
  ASSERT_EQ(box->clips.size(), 1u);
  const Reference bref(kData + "/BoxAnimated/glTF-Binary/BoxAnimated.glb");
  ExpectJointsMatch(bref, box->characters[0], &box->clips[0], 0,
                    KeyAndFrameTimes(bref, 0, box->clips[0]), 1e-4, 1e-4);
}

TEST(GltfImport, FrameRateIsInferredFromKeyTimes) {
  Expected<ImportResult> r = ImportGltf(kData + "/Fox/glTF-Binary/Fox.glb");
  ASSERT_TRUE(r.ok());
  for (const Clip& c : r->clips) {
    EXPECT_TRUE(c.frame_rate == 24.0f || c.frame_rate == 120.0f) << c.name << " " << c.frame_rate;
  }
}

}  // namespace
}  // namespace kinevo::core
