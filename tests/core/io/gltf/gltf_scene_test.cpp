// The exported scene as clients see it: one root node per character carrying
// its placement, props and cameras placed, keys dense enough that clients
// interpolating rotations by nlerp (Blender) agree with glTF's slerp, the
// clip's own start time kept, and the two-character demo read back with its
// placement.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <set>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "core/io/gltf/gltf_export.h"
#include "core/io/gltf/gltf_import.h"
#include "core/io/gltf/key_reduction.h"
#include "core/project/project_io.h"

namespace kinevo::core {
namespace {

using Json = nlohmann::json;

Project Demo() {
  Expected<Project> p = LoadProject(std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo");
  EXPECT_TRUE(p.ok()) << p.message();
  return p.ok() ? std::move(*p) : Project{};
}

int NodeNamed(const Json& j, const std::string& name) {
  for (size_t i = 0; i < j["nodes"].size(); ++i) {
    if (j["nodes"][i]["name"] == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<float> Floats(const Json& j, const std::string& bin, int accessor) {
  const Json& a = j["accessors"][accessor];
  const Json& v = j["bufferViews"][a["bufferView"].get<int>()];
  const std::map<std::string, int> width = {{"SCALAR", 1}, {"VEC3", 3}, {"VEC4", 4}};
  std::vector<float> out(a["count"].get<size_t>() * width.at(a["type"].get<std::string>()));
  std::memcpy(out.data(), bin.data() + v["byteOffset"].get<size_t>(), out.size() * 4);
  return out;
}

TEST(GltfScene, EachCharacterIsARootNodeAtItsPlacementWithPropsAndCameras) {
  const Project p = Demo();
  Expected<GltfDocument> doc = BuildGltf(p, {}, "", false);
  ASSERT_TRUE(doc.ok()) << doc.message();
  const Json j = Json::parse(doc->json);
  const std::vector<glm::mat4> world = p.scene.WorldMatrices();
  const Json& roots = j["scenes"][0]["nodes"];
  for (const Character& c : p.scene.characters) {
    const int root = NodeNamed(j, c.name);
    ASSERT_GE(root, 0) << c.name;
    EXPECT_NE(std::find(roots.begin(), roots.end(), root), roots.end()) << c.name;
    const glm::vec3 want(world[c.node][3]);
    const Json t = j["nodes"][root].value("translation", Json::array({0.0, 0.0, 0.0}));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(t[k].get<double>(), want[k], 1e-7) << c.name;
    // Its skin's skeleton is the root, whose only children are the root joints.
    bool skinned = false;
    for (const Json& skin : j["skins"]) {
      if (skin["name"] == c.name) {
        EXPECT_EQ(skin["skeleton"], root);
        skinned = true;
      }
    }
    EXPECT_TRUE(skinned) << c.name;
    ASSERT_EQ(j["nodes"][root]["children"].size(), 1u);
    EXPECT_EQ(j["nodes"][j["nodes"][root]["children"][0].get<int>()]["name"],
              c.skeleton.joint(0).name);
  }
  // The walker stands beside the humanoid, not on it.
  EXPECT_EQ(j["nodes"][NodeNamed(j, "walker")]["translation"][0], 1.5);
  // Animations are named after their clip alone and move only their character.
  ASSERT_EQ(j["animations"].size(), p.clips.size());
  for (size_t a = 0; a < p.clips.size(); ++a) {
    const Json& anim = j["animations"][a];
    EXPECT_EQ(anim["name"], p.clips[a].name);
    const int root = NodeNamed(j, p.clips[a].character);
    std::function<bool(int, int)> below = [&](int node, int r) {
      for (const Json& c : j["nodes"][r].value("children", Json::array())) {
        if (c == node || below(node, c.get<int>())) return true;
      }
      return false;
    };
    for (const Json& ch : anim["channels"])
      EXPECT_TRUE(below(ch["target"]["node"].get<int>(), root)) << p.clips[a].name;
  }
  // Props and cameras are placed nodes.
  for (const Prop& prop : p.scene.props) {
    const int n = NodeNamed(j, prop.name);
    ASSERT_GE(n, 0) << prop.name;
    const glm::vec3 want(world[prop.node][3]);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(j["nodes"][n]["translation"][k].get<double>(), want[k], 1e-7) << prop.name;
    EXPECT_EQ(j["nodes"][n]["extras"]["kinevo"]["prop"], std::string(PropKindName(prop.kind)));
  }
  ASSERT_EQ(j["cameras"].size(), p.scene.cameras.size());
  const int cam = NodeNamed(j, p.scene.cameras[0].name);
  ASSERT_GE(cam, 0);
  EXPECT_EQ(j["nodes"][cam]["camera"], 0);
  EXPECT_NEAR(j["cameras"][0]["perspective"]["yfov"].get<double>(), p.scene.cameras[0].fov_y, 1e-7);
  EXPECT_NEAR(j["nodes"][cam]["rotation"][0].get<double>(),
              p.scene.nodes[p.scene.cameras[0].node].rotation.x, 1e-6);
  EXPECT_EQ(j["scenes"][0]["extras"]["frame_rate"], p.clips[0].frame_rate);
}

// Evaluates the exported document as a client would, with slerp or with
// nlerp for rotations, and returns every joint's world position at time t.
std::vector<glm::vec3> Evaluate(const Json& j, const std::string& bin, int anim, float t,
                                bool nlerp) {
  const size_t n = j["nodes"].size();
  std::vector<glm::vec3> tr(n, glm::vec3(0.0f)), sc(n, glm::vec3(1.0f));
  std::vector<glm::quat> rot(n, glm::quat(1, 0, 0, 0));
  for (size_t i = 0; i < n; ++i) {
    const Json& node = j["nodes"][i];
    if (node.contains("translation"))
      tr[i] = {node["translation"][0], node["translation"][1], node["translation"][2]};
    if (node.contains("rotation"))
      rot[i] = glm::quat(node["rotation"][3], node["rotation"][0], node["rotation"][1],
                         node["rotation"][2]);
  }
  const Json& a = j["animations"][anim];
  for (const Json& ch : a["channels"]) {
    const Json& s = a["samplers"][ch["sampler"].get<int>()];
    const std::vector<float> in = Floats(j, bin, s["input"]);
    const std::vector<float> out = Floats(j, bin, s["output"]);
    const int node = ch["target"]["node"];
    const bool rotation = ch["target"]["path"] == "rotation";
    const int w = rotation ? 4 : 3;
    size_t k = 0;
    while (k + 1 < in.size() && in[k + 1] <= t) ++k;
    const size_t k1 = std::min(k + 1, in.size() - 1);
    float u = 0.0f;
    if (t > in[k] && k1 != k && s["interpolation"] == "LINEAR")
      u = std::min(1.0f, (t - in[k]) / (in[k1] - in[k]));
    if (rotation) {
      const glm::quat q0(out[k * w + 3], out[k * w], out[k * w + 1], out[k * w + 2]);
      const glm::quat q1(out[k1 * w + 3], out[k1 * w], out[k1 * w + 1], out[k1 * w + 2]);
      if (nlerp) {
        const glm::quat b = glm::dot(q0, q1) < 0.0f ? -q1 : q1;
        rot[node] = glm::normalize(q0 * (1.0f - u) + b * u);
      } else {
        rot[node] = GltfSlerp(q0, q1, u);
      }
    } else {
      for (int c = 0; c < 3; ++c)
        tr[node][c] = out[k * w + c] + (out[k1 * w + c] - out[k * w + c]) * u;
    }
  }
  std::vector<glm::mat4> global(n, glm::mat4(1.0f));
  std::vector<int> parent(n, -1);
  for (size_t i = 0; i < n; ++i) {
    for (const Json& c : j["nodes"][i].value("children", Json::array())) parent[c.get<int>()] = i;
  }
  std::function<glm::mat4(int)> world = [&](int i) {
    const glm::mat4 local = glm::translate(glm::mat4(1.0f), tr[i]) * glm::mat4_cast(rot[i]) *
                            glm::scale(glm::mat4(1.0f), sc[i]);
    return parent[i] < 0 ? local : world(parent[i]) * local;
  };
  std::vector<glm::vec3> p(n);
  for (size_t i = 0; i < n; ++i) p[i] = glm::vec3(world(static_cast<int>(i))[3]);
  return p;
}

TEST(GltfScene, NlerpClientsAgreeWithSlerpWithinATenthOfAMillimetre) {
  const Project p = Demo();
  Expected<GltfDocument> doc = BuildGltf(p, {}, "", false);
  ASSERT_TRUE(doc.ok()) << doc.message();
  const Json j = Json::parse(doc->json);
  double worst = 0.0;
  for (size_t a = 0; a < p.clips.size(); ++a) {
    const Clip& clip = p.clips[a];
    // Four samples per frame: between the keys is where the two differ.
    for (float t = 0.0f; t <= clip.duration; t += 0.25f / clip.frame_rate) {
      const std::vector<glm::vec3> s = Evaluate(j, doc->bin, static_cast<int>(a), t, false);
      const std::vector<glm::vec3> n = Evaluate(j, doc->bin, static_cast<int>(a), t, true);
      for (size_t i = 0; i < s.size(); ++i)
        worst = std::max(worst, double(glm::length(s[i] - n[i])));
    }
  }
  EXPECT_LE(worst, 1e-4);
  // Without the density rule, the demo's thinned keys put nlerp further off.
  GltfExportOptions loose;
  loose.nlerp_tolerance = 0.0f;
  loose.position_tolerance = 0.0f;
  Expected<GltfDocument> thin = BuildGltf(p, loose, "", false);
  ASSERT_TRUE(thin.ok());
  const Json jt = Json::parse(thin->json);
  double thin_worst = 0.0;
  for (size_t a = 0; a < p.clips.size(); ++a) {
    for (float t = 0.0f; t <= p.clips[a].duration; t += 0.25f / p.clips[a].frame_rate) {
      const std::vector<glm::vec3> s = Evaluate(jt, thin->bin, static_cast<int>(a), t, false);
      const std::vector<glm::vec3> n = Evaluate(jt, thin->bin, static_cast<int>(a), t, true);
      for (size_t i = 0; i < s.size(); ++i)
        thin_worst = std::max(thin_worst, double(glm::length(s[i] - n[i])));
    }
  }
  EXPECT_GT(thin_worst, 1e-4);
  EXPECT_GT(doc->stats.keys, thin->stats.keys);
}

TEST(GltfScene, BakeWritesAKeyAtEveryFrameOfEveryChannel) {
  const Project p = Demo();
  GltfExportOptions options;
  options.bake = true;
  Expected<GltfDocument> doc = BuildGltf(p, options, "", false);
  ASSERT_TRUE(doc.ok()) << doc.message();
  const Json j = Json::parse(doc->json);
  for (size_t a = 0; a < p.clips.size(); ++a) {
    for (const Json& s : j["animations"][a]["samplers"]) {
      EXPECT_EQ(s["interpolation"], "LINEAR");
      EXPECT_GE(j["accessors"][s["input"].get<int>()]["count"].get<int>(), p.clips[a].FrameCount())
          << p.clips[a].name;
    }
  }
  EXPECT_EQ(doc->stats.resampled_channels, doc->stats.channels);
  EXPECT_LT(doc->stats.max_rotation_error, 1e-4);
  Expected<GltfDocument> thinned = BuildGltf(p, {}, "", false);
  ASSERT_TRUE(thinned.ok());
  EXPECT_GT(doc->stats.keys, thinned->stats.keys);
}

TEST(GltfScene, TheTimelineIsOneAnimationOverEveryCharacterItAnimates) {
  const Project p = Demo();
  GltfExportOptions options;
  options.timeline = true;
  Expected<GltfDocument> doc = BuildGltf(p, options, "", false);
  ASSERT_TRUE(doc.ok()) << doc.message();
  const Json j = Json::parse(doc->json);
  ASSERT_EQ(j["animations"].size(), 1u);
  const Json& anim = j["animations"][0];
  EXPECT_EQ(anim["name"], "timeline");
  // Its channels move both characters: find each target's character root.
  std::vector<int> parent(j["nodes"].size(), -1);
  for (size_t i = 0; i < j["nodes"].size(); ++i) {
    for (const Json& c : j["nodes"][i].value("children", Json::array())) parent[c.get<int>()] = i;
  }
  std::set<std::string> moved;
  for (const Json& ch : anim["channels"]) {
    int n = ch["target"]["node"];
    while (parent[n] >= 0) n = parent[n];
    moved.insert(j["nodes"][n]["name"].get<std::string>());
  }
  EXPECT_EQ(moved, (std::set<std::string>{"humanoid", "walker"}));
  // The timeline's length, and at a time inside the second strips (the run)
  // the same pose as EvaluateTimeline gives, read back through the importer.
  const float length = p.timeline.end - p.timeline.start;
  for (const Json& s : anim["samplers"])
    EXPECT_NEAR(j["accessors"][s["input"].get<int>()]["max"][0].get<double>(), length, 1e-5);
  Expected<ImportResult> back = ImportGltfFromMemory(PackGlb(*doc), "timeline.glb");
  ASSERT_TRUE(back.ok()) << back.message();
  ASSERT_EQ(back->clips.size(), 2u);
  for (const Clip& clip : back->clips) {
    EXPECT_NEAR(clip.duration, length, 1e-5f);
    const Character& c = p.scene.characters[p.scene.FindCharacter(clip.character)];
    std::vector<float> want(c.skeleton.DofCount()), got(c.skeleton.DofCount());
    EvaluateTimeline(p.timeline, p.clips, c.name, c.skeleton, 5.0f, want);
    SamplePose(clip, ResolveDofChannels(clip, c.skeleton), c.skeleton, 5.0f, got);
    for (size_t d = 0; d < want.size(); ++d)
      EXPECT_NEAR(got[d], want[d], 2e-3f) << c.name << " " << c.skeleton.dof(d).name;
  }
}

TEST(GltfScene, AClipThatStartsAfterZeroKeepsItsStartThroughExportAndImport) {
  Project p = Demo();
  Clip& clip = p.clips[0];
  // Everything before 0.2 s removed: the clip holds its 0.2 s pose until then.
  for (Channel& ch : clip.channels) {
    std::vector<Key> keys;
    const float v = ch.curve.Evaluate(0.2f);
    keys.push_back({0.2f, v});
    keys.back().interpolation = Interpolation::kLinear;
    for (const Key& k : ch.curve.keys()) {
      if (k.time > 0.2f) keys.push_back(k);
    }
    ch.curve = Curve(keys);
  }
  GltfExportOptions options;
  options.clips = {clip.name};
  Expected<GltfDocument> doc = BuildGltf(p, options, "", false);
  ASSERT_TRUE(doc.ok()) << doc.message();
  const Json j = Json::parse(doc->json);
  for (const Json& s : j["animations"][0]["samplers"]) {
    EXPECT_NEAR(j["accessors"][s["input"].get<int>()]["min"][0].get<double>(), 0.2, 1e-6);
    EXPECT_NEAR(j["accessors"][s["input"].get<int>()]["max"][0].get<double>(), clip.duration, 1e-6);
  }
  Expected<ImportResult> back = ImportGltfFromMemory(PackGlb(*doc), "start.glb");
  ASSERT_TRUE(back.ok()) << back.message();
  ASSERT_EQ(back->clips.size(), 1u);
  EXPECT_FLOAT_EQ(back->clips[0].duration, clip.duration);
  for (const Channel& ch : back->clips[0].channels) {
    if (ch.curve.empty()) continue;
    EXPECT_NEAR(ch.curve.keys().front().time, 0.2f, 1e-6f) << ch.target;
  }
  // And out again: the same start.
  Project again = p;
  again.clips = back->clips;
  Expected<GltfDocument> redo = BuildGltf(again, {}, "", false);
  ASSERT_TRUE(redo.ok()) << redo.message();
  const Json r = Json::parse(redo->json);
  EXPECT_NEAR(
      r["accessors"][r["animations"][0]["samplers"][0]["input"].get<int>()]["min"][0].get<double>(),
      0.2, 1e-6);
}

TEST(GltfScene, TheTwoCharacterDemoComesBackWithItsPlacement) {
  const Project p = Demo();
  Expected<GltfDocument> doc = BuildGltf(p, {}, "", false);
  ASSERT_TRUE(doc.ok());
  Expected<ImportResult> back = ImportGltfFromMemory(PackGlb(*doc), "demo.glb");
  ASSERT_TRUE(back.ok()) << back.message();
  ASSERT_EQ(back->characters.size(), p.scene.characters.size());
  const std::vector<glm::mat4> world = p.scene.WorldMatrices();
  for (const Character& c : p.scene.characters) {
    const int i = back->FindCharacter(c.name);
    ASSERT_GE(i, 0) << c.name;
    const ImportedCharacter& got = back->characters[i];
    ASSERT_TRUE(got.placement.has_value()) << c.name;
    EXPECT_LE(glm::length(got.placement->position - glm::vec3(world[c.node][3])), 1e-4f) << c.name;
    EXPECT_EQ(got.skeleton.JointCount(), c.skeleton.JointCount());
    // Skeleton in character space, as it was: the same rest pose.
    const std::vector<glm::mat4> a = c.skeleton.Forward(c.skeleton.DefaultPose());
    const std::vector<glm::mat4> b = got.skeleton.Forward(got.skeleton.DefaultPose());
    for (size_t k = 0; k < a.size(); ++k)
      EXPECT_LE(glm::length(glm::vec3(a[k][3]) - glm::vec3(b[k][3])), 1e-4f) << c.name << " " << k;
  }
  EXPECT_EQ(back->clips.size(), p.clips.size());
}

}  // namespace
}  // namespace kinevo::core
