// Project files: save -> load gives the identical project, every kind of
// damage is refused with a message naming the file and the JSON path, saves
// are atomic (a save killed midway leaves the old or the new file, never a
// torn one), and the previous version is kept as a backup.
#include "core/project/project_io.h"
#include "core/skeleton/skeleton_builder.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

namespace kinevo::core {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// ---------------------------------------------------------------------------
// Fixtures

// A fresh directory per test, removed afterwards.
class ProjectIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "kinevo_project_io_XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr) << std::strerror(errno);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }

  std::string dir_;
};

std::string Slurp(const std::string& path) {
  Expected<std::string> bytes = ReadFile(path);
  EXPECT_TRUE(bytes.ok()) << bytes.message();
  return bytes.ok() ? *bytes : std::string();
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  ASSERT_TRUE(WriteFileAtomic(path, bytes, false).ok());
}

// Names of the "*.tmp.*" files in dir.
std::vector<std::string> TempFiles(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) out.push_back(name);
  }
  return out;
}

Key MakeTypedKey(float time, float value, Interpolation interpolation, HandleType left,
                 HandleType right, glm::vec2 left_handle = {0, 0},
                 glm::vec2 right_handle = {0, 0}) {
  Key k = MakeKey(time, value, interpolation);
  k.left_type = left;
  k.right_type = right;
  k.left_handle = left_handle == glm::vec2(0, 0) ? glm::vec2(time - 0.1f, value) : left_handle;
  k.right_handle = right_handle == glm::vec2(0, 0) ? glm::vec2(time + 0.1f, value) : right_handle;
  return k;
}

glm::quat Rotation(float angle, glm::vec3 axis) {
  return glm::angleAxis(angle, glm::normalize(axis));
}

// Several joints with 0..6 DOFs in different orders, a renamed DOF, every
// interpolation and handle type, easing keys of several families, all
// extrapolations, environment channels, a clip without a character, props of
// every kind, two cameras, nested nodes, and timeline tracks with strips.
Project RichProject() {
  Project p;
  p.name = "rich \"demo\" \xC3\xA9";  // quotes and UTF-8 survive

  SkeletonBuilder hero_builder;
  const float pi = 3.14159265f;
  hero_builder.AddJoint("hips", -1, {0.0f, 0.95f, 0.0f}, Rotation(0.1f, {0, 1, 0}),
                        RotationOrder::kZXY,
                        {{DofKind::kTranslateX, -5.0f, 5.0f, 0.0f},
                         {DofKind::kTranslateY, -1.0f, 2.0f, 0.0f},
                         {DofKind::kTranslateZ, -5.0f, 5.0f, 0.0f},
                         {DofKind::kRotateX, -pi, pi, 0.0f},
                         {DofKind::kRotateY, -pi, pi, 0.25f},
                         {DofKind::kRotateZ, -pi, pi, 0.0f}});
  hero_builder.AddJoint(
      "spine", 0, {0.0f, 0.1f, 0.0f}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ,
      {{DofKind::kRotateX, -0.5f, 0.8f, 0.0f}, {DofKind::kRotateZ, -0.3f, 0.3f, 0.1f}});
  hero_builder.AddJoint("l_knee", 0, {0.1f, -0.45f, 0.0f}, Rotation(-0.2f, {1, 0, 0}),
                        RotationOrder::kYXZ, {{DofKind::kRotateX, 0.0f, 2.5f, 0.0f}});
  hero_builder.AddJoint("l_elbow", 1, {0.3f, 0.4f, -0.05f}, Rotation(0.7f, {0.2f, 1, 0.3f}),
                        RotationOrder::kYZX,
                        {{DofKind::kRotateY, -2.0f, 0.1f, -0.5f},
                         {DofKind::kRotateZ, -1.0f, 1.0f, 0.0f},
                         {DofKind::kRotateX, -0.1f, 2.6f, 1.0f / 3.0f}});
  hero_builder.AddJoint("head_end", 1, {0.0f, 0.6f, 0.0f}, glm::quat(1, 0, 0, 0),
                        RotationOrder::kZYX, {});
  Skeleton hero = hero_builder.Build().value();
  hero_builder.SetDofName(hero.FindDof("spine.rx"), "spine.bend");
  hero = hero_builder.Build().value();

  SkeletonBuilder walker_builder;
  walker_builder.AddJoint(
      "pelvis", -1, {0, 0.5f, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kXZY,
      {{DofKind::kTranslateY, -0.5f, 0.5f, 0.0f}, {DofKind::kRotateY, -pi, pi, 0.0f}});
  walker_builder.AddJoint("leg", 0, {0, -0.25f, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kZXY,
                          {{DofKind::kRotateX, -1.2f, 1.2f, 0.0f}});
  Skeleton walker = walker_builder.Build().value();

  Node stage;
  stage.name = "stage";
  stage.position = {1.0f, -0.0f, 2.5f};
  stage.rotation = Rotation(0.3f, {0, 1, 0});
  stage.scale = {2.0f, 2.0f, 2.0f};
  stage.pivot = {0.1f, 1e-40f, -7.0f};  // a denormal
  stage.visible = false;
  const int stage_node = p.scene.AddNode(stage);
  p.scene.AddCharacter("hero", hero, stage_node);
  p.scene.AddCharacter("walker", walker);
  p.scene.AddProp("crate", PropKind::kBox, {2.0f, 0.25f, 0.0f}, {0.5f, 0.5f, 0.5f});
  p.scene.AddProp("goal", PropKind::kTarget, {0.0f, 1.7f, 3.0f}, {0.1f, 0.1f, 0.1f});
  p.scene.AddProp("door", PropKind::kDoor, {4.0f, 0.0f, 0.0f}, {1.0f, 2.1f, 0.1f});
  p.scene.AddProp("fence", PropKind::kBarrier, {-2.0f, 0.0f, 1.0f}, {3.0f, 0.6f, 0.2f});
  p.scene.AddProp("bridge", PropKind::kBridge, {0.0f, 0.0f, -6.0f}, {1.2f, 0.3f, 8.0f});
  p.scene.AddCamera("main", {0.0f, 1.6f, 6.0f}, Rotation(-0.1f, {1, 0, 0}));
  p.scene.AddCamera("side", {6.0f, 1.0f, 0.0f}, Rotation(1.5707964f, {0, 1, 0}));
  p.scene.cameras[1].fov_y = 0.45f;
  p.scene.cameras[1].near_plane = 0.2f;
  p.scene.cameras[1].far_plane = 80.0f;

  Clip walk;
  walk.name = "walk";
  walk.character = "hero";
  walk.duration = 1.2f;
  walk.frame_rate = 30.0f;
  walk.loop = true;
  {
    Channel& ch = walk.GetOrAddChannel("l_knee.rx");
    ch.curve = Curve({
        MakeTypedKey(0.0f, 0.1f, Interpolation::kBezier, HandleType::kAutoClamped,
                     HandleType::kAutoClamped),
        MakeTypedKey(0.3f, 1.2f, Interpolation::kBezier, HandleType::kFree, HandleType::kFree,
                     {0.25f, 1.5f}, {0.4f, 0.9f}),
        MakeTypedKey(0.6f, 0.4f, Interpolation::kBezier, HandleType::kAligned, HandleType::kAligned,
                     {0.5f, 0.5f}, {0.7f, 0.2f}),
        MakeTypedKey(0.9f, 0.8f, Interpolation::kBezier, HandleType::kVector, HandleType::kAuto),
        MakeTypedKey(1.2f, 0.1f, Interpolation::kConstant, HandleType::kAuto, HandleType::kVector),
    });
    ch.curve.set_extrapolation(Extrapolation::kCycle);
    ch.curve.MoveHandle(0, false, {0.08f, 0.6f});  // auto -> aligned, as the editor does
  }
  {
    Channel& ch = walk.GetOrAddChannel("hips.ty");
    ch.curve = Curve({MakeKey(0.0f, 0.0f, Interpolation::kLinear),
                      MakeEasedKey(0.4f, 0.05f, {EasingFamily::kQuad, EasingMode::kIn}),
                      MakeEasedKey(0.6f, -0.02f, {EasingFamily::kElastic, EasingMode::kOut}),
                      MakeEasedKey(0.8f, 0.03f, {EasingFamily::kBack, EasingMode::kInOut}),
                      MakeEasedKey(1.0f, 0.0f, {EasingFamily::kBounce, EasingMode::kOut}),
                      MakeKey(1.2f, 0.0f, Interpolation::kLinear)});
    ch.curve.set_extrapolation(Extrapolation::kLinear);
  }
  {
    Channel& ch = walk.GetOrAddChannel("spine.bend");
    ch.curve = Curve({MakeKey(0.0f, 0.1f), MakeKey(0.6f, -0.1f), MakeKey(1.2f, 0.1f)});
  }
  {
    Channel& ch = walk.GetOrAddChannel("l_elbow.rx");
    ch.curve = Curve({MakeEasedKey(0.0f, 0.3f, {EasingFamily::kSine, EasingMode::kInOut}),
                      MakeEasedKey(0.7f, 1.9f, {EasingFamily::kExpo, EasingMode::kIn}),
                      MakeKey(1.2f, 0.3f)});
  }
  {
    Channel& ch = walk.GetOrAddChannel("box.height", ChannelKind::kEnvironment);
    ch.curve = Curve({MakeKey(0.0f, 0.25f, Interpolation::kConstant), MakeKey(0.6f, 0.5f)});
  }
  walk.GetOrAddChannel("target.x", ChannelKind::kEnvironment).curve =
      Curve({MakeKey(0.0f, -1.0f / 3.0f), MakeKey(1.2f, 16777216.0f)});
  walk.GetOrAddChannel("hips.rz");  // an empty curve
  p.clips.push_back(walk);

  Clip kick;
  kick.name = "kick";
  kick.character = "walker";
  kick.duration = 0.8f;
  kick.frame_rate = 24.0f;
  kick.GetOrAddChannel("leg.rx").curve = Curve(
      {MakeEasedKey(0.0f, 0.0f, {EasingFamily::kCirc, EasingMode::kOut}),
       MakeEasedKey(0.3f, 1.1f, {EasingFamily::kQuint, EasingMode::kIn}), MakeKey(0.8f, 0.0f)});
  p.clips.push_back(kick);

  Clip cue;  // environment only: needs no character
  cue.name = "cue";
  cue.duration = 2.0f;
  cue.frame_rate = 60.0f;
  cue.GetOrAddChannel("sound.level", ChannelKind::kEnvironment).curve = Curve(
      {MakeEasedKey(0.0f, 0.0f, {EasingFamily::kCubic, EasingMode::kOut}), MakeKey(2.0f, 1.0f)});
  p.clips.push_back(cue);

  p.timeline.start = 0.5f;
  p.timeline.end = 6.0f;
  p.timeline.frame_rate = 25.0f;
  p.timeline.mode = PlayMode::kPingPong;
  Track main_track;
  main_track.name = "hero main";
  main_track.character = "hero";
  main_track.weight = 0.75f;
  main_track.strips.push_back({"walk", 0.5f, 0.1f, 2.4f, 1.0f, 0.0f, 0.3f, true});
  main_track.strips.push_back({"walk", 2.6f, 0.0f, 1.5f, 1.25f, 0.3f, 0.0f, false});
  p.timeline.tracks.push_back(main_track);
  Track muted;
  muted.name = "walker layer";
  muted.character = "walker";
  muted.mute = true;
  muted.strips.push_back({"kick", 1.0f, 0.0f, 0.8f, 0.5f, 0.1f, 0.1f, true});
  p.timeline.tracks.push_back(muted);
  return p;
}

// ---------------------------------------------------------------------------
// Round trips

TEST(ProjectIoRichProject, CoversEveryInterpolationAndHandleType) {
  // Guards the round-trip tests below against a fixture that lost coverage.
  const Project p = RichProject();
  ASSERT_TRUE(p.Validate().ok()) << p.Validate().message();
  bool interpolation[4] = {}, handle[5] = {};
  int eased = 0, environment = 0;
  for (const Clip& clip : p.clips) {
    for (const Channel& ch : clip.channels) {
      environment += ch.kind == ChannelKind::kEnvironment;
      for (const Key& k : ch.curve.keys()) {
        interpolation[static_cast<int>(k.interpolation)] = true;
        handle[static_cast<int>(k.left_type)] = handle[static_cast<int>(k.right_type)] = true;
        eased += k.interpolation == Interpolation::kEasing;
      }
    }
  }
  for (bool b : interpolation) EXPECT_TRUE(b);
  for (bool b : handle) EXPECT_TRUE(b);
  EXPECT_EQ(eased, 9);
  EXPECT_EQ(environment, 3);
  EXPECT_EQ(p.scene.characters[0].skeleton.DofCount(), 12);
  EXPECT_EQ(p.scene.nodes.size(), 10u);
}

TEST_F(ProjectIoTest, SaveThenLoadGivesTheIdenticalProject) {
  const Project p = RichProject();
  const std::string path = Path("rich.kinevo");
  ASSERT_TRUE(SaveProject(p, path).ok());
  Expected<Project> loaded = LoadProject(path);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_TRUE(*loaded == p);
  // Spot checks that == really looked at the details.
  const Skeleton& s = loaded->scene.characters[0].skeleton;
  EXPECT_EQ(s.dof(6).name, "spine.bend");
  EXPECT_EQ(s.joint(3).order, RotationOrder::kYZX);
  EXPECT_EQ(s.joint(3).rotation_dof, (std::array<int, 3>{11, 9, 10}));
  EXPECT_EQ(s.dof(11).default_value, 1.0f / 3.0f);
  const Key& eased = loaded->clips[0].channels[1].curve.key(2);
  EXPECT_EQ(eased.easing, (Easing{EasingFamily::kElastic, EasingMode::kOut}));
  EXPECT_EQ(loaded->clips[0].channels[0].curve.key(1).left_handle, glm::vec2(0.25f, 1.5f));
  EXPECT_EQ(loaded->clips[0].channels[0].curve.extrapolation(), Extrapolation::kCycle);
  EXPECT_EQ(loaded->timeline.tracks[0].strips[1].speed, 1.25f);
  EXPECT_TRUE(std::signbit(loaded->scene.nodes[0].position.y));
  EXPECT_EQ(loaded->scene.nodes[0].pivot.y, 1e-40f);
  EXPECT_EQ(loaded->name, "rich \"demo\" \xC3\xA9");
}

TEST_F(ProjectIoTest, ReloadedProjectSerializesByteIdentically) {
  const Project p = RichProject();
  const std::string path = Path("rich.kinevo");
  ASSERT_TRUE(SaveProject(p, path).ok());
  const std::string text = ProjectToJson(p);
  EXPECT_EQ(Slurp(path), text);  // the file is exactly ProjectToJson
  Expected<Project> loaded = LoadProject(path);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_EQ(ProjectToJson(*loaded), text);
}

TEST(ProjectIoFormat, StartsWithTheFormatTagAndVersionAndWritesShortFloats) {
  const std::string text = ProjectToJson(RichProject());
  EXPECT_EQ(text.rfind("{\n  \"format\": \"kinevo-project\",\n  \"version\": 1,\n  \"name\": ", 0),
            0u);
  EXPECT_EQ(text.back(), '\n');
  // Shortest round-tripping text: 0.95f is written "0.95", not 0.949999988.
  EXPECT_NE(text.find("\"rest_translation\": [0, 0.95, 0]"), std::string::npos);
  // A key is one line; -0 keeps its sign.
  EXPECT_NE(text.find("{\"time\": 0, \"value\": 0.1, \"interpolation\": \"bezier\", \"easing\": "
                      "\"linear.in_out\", \"left_type\": \"aligned\", \"left_handle\": ["),
            std::string::npos);
  EXPECT_NE(text.find("\"position\": [1, -0.0, 2.5]"), std::string::npos);
  // The text is plain JSON.
  const Json doc = Json::parse(text);
  EXPECT_EQ(doc["scene"]["characters"][0]["skeleton"]["joints"][0]["dofs"].size(), 6u);
  EXPECT_EQ(doc["timeline"]["mode"], "ping_pong");
}

TEST(ProjectIoFormat, EveryFloatBitPatternSurvives) {
  // 3,000 random finite floats of every magnitude (denormals to 3e38) in node
  // positions and pivots come back bit for bit.
  Project p;
  std::mt19937 rng(20240611u);
  std::vector<float> written;
  for (int i = 0; i < 500; ++i) {
    Node n;
    n.name = std::string("n").append(std::to_string(i));
    float v[6];
    for (float& f : v) {
      do {
        const uint32_t bits = rng();
        std::memcpy(&f, &bits, sizeof(f));
      } while (!std::isfinite(f));
      written.push_back(f);
    }
    n.position = {v[0], v[1], v[2]};
    n.pivot = {v[3], v[4], v[5]};
    p.scene.AddNode(n);
  }
  Expected<Project> loaded = ProjectFromJson(ProjectToJson(p), "floats.kinevo");
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  ASSERT_EQ(loaded->scene.nodes.size(), 500u);
  int same_bits = 0;
  for (int i = 0; i < 500; ++i) {
    const Node& n = loaded->scene.nodes[i];
    const float v[6] = {n.position.x, n.position.y, n.position.z, n.pivot.x, n.pivot.y, n.pivot.z};
    for (int k = 0; k < 6; ++k)
      same_bits += std::memcmp(&v[k], &written[6 * i + k], sizeof(float)) == 0;
  }
  EXPECT_EQ(same_bits, 3000);
}

// ---------------------------------------------------------------------------
// Damaged files: each is refused with the file name and the JSON path, and
// the open project is untouched.

// The rich project's JSON, edited.
std::string Damaged(const std::function<void(Json&)>& edit) {
  Json doc = Json::parse(ProjectToJson(RichProject()));
  edit(doc);
  return doc.dump(1);
}

// Loads `text` as "demo.kinevo" the way the editor opens a file over its
// open project, and returns the error; checks the open project is unchanged.
std::string LoadError(const std::string& text) {
  const Project before = RichProject();
  Project open = before;
  Expected<Project> loaded = ProjectFromJson(text, "demo.kinevo");
  EXPECT_FALSE(loaded.ok());
  if (loaded.ok()) open = *loaded;
  EXPECT_TRUE(open == before);
  return loaded.ok() ? std::string("(loaded)") : loaded.message();
}

TEST(ProjectIoDamage, WrongTypeNamesThePath) {
  EXPECT_EQ(
      LoadError(Damaged([](Json& d) { d["clips"][0]["channels"][0]["keys"][1]["time"] = "0.3"; })),
      "demo.kinevo /clips/0/channels/0/keys/1/time: expected a number, got a string");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["clips"][0]["loop"] = 1; })),
            "demo.kinevo /clips/0/loop: expected true or false, got a number");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["scene"]["nodes"] = Json::object(); })),
            "demo.kinevo /scene/nodes: expected an array, got an object");
  EXPECT_EQ(LoadError(Damaged(
                [](Json& d) { d["clips"][1]["channels"][0]["keys"][2]["value"] = nullptr; })),
            "demo.kinevo /clips/1/channels/0/keys/2/value: expected a number, got null");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["name"] = Json::array(); })),
            "demo.kinevo /name: expected a string, got an array");
}

TEST(ProjectIoDamage, MissingFieldNamesIt) {
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["clips"][0].erase("duration"); })),
            "demo.kinevo /clips/0/duration: required field is missing");
  EXPECT_EQ(LoadError(Damaged([](Json& d) {
              d["scene"]["characters"][1]["skeleton"]["joints"][1].erase("dofs");
            })),
            "demo.kinevo /scene/characters/1/skeleton/joints/1/dofs: required field is missing");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d.erase("timeline"); })),
            "demo.kinevo /timeline: required field is missing");
}

TEST(ProjectIoDamage, UnknownFieldIsRefused) {
  EXPECT_EQ(
      LoadError(Damaged([](Json& d) { d["scene"]["nodes"][0]["colour"] = 3; })),
      "demo.kinevo /scene/nodes/0/colour: unknown field (expected name, parent, kind, payload, "
      "position, rotation, scale, pivot, visible)");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["a/b~"] = 1; })),
            "demo.kinevo /a~1b~0: unknown field (expected format, version, name, scene, clips, "
            "timeline, extensions)");
}

TEST(ProjectIoExtensions, KeptVerbatimThroughSaveAndLoad) {
  Project p = RichProject();
  // In the canonical form the owners write (nlohmann::json::dump: compact,
  // keys sorted), which is what a load gives back.
  p.extensions["evolution"] = R"({"generations":[{"fitness":[0.5,1e-40],"seed":7}]})";
  p.extensions["mogen"] = R"([1,2,"three"])";
  p.clips[0].label = "kick";
  const std::string text = ProjectToJson(p);
  EXPECT_NE(text.find(R"("evolution": {"generations":[{"fitness":[0.5,1e-40],"seed":7}]})"),
            std::string::npos)
      << text.substr(text.size() - 200);
  Expected<Project> loaded = ProjectFromJson(text, "ext.kinevo");
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_TRUE(*loaded == p);
  EXPECT_EQ(loaded->extensions.at("mogen"), R"([1,2,"three"])");
  EXPECT_EQ(loaded->clips[0].label, "kick");
  EXPECT_NE(text.find(R"("label": "kick")"), std::string::npos);
  EXPECT_EQ(ProjectToJson(*loaded), text);
  // A project without extensions writes no "extensions" member at all.
  EXPECT_EQ(ProjectToJson(RichProject()).find("\"extensions\""), std::string::npos);
}

TEST(ProjectIoExtensions, BadNamesAndKindsNameThePlace) {
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["extensions"] = Json::array(); })),
            "demo.kinevo /extensions: expected an object, got an array");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["extensions"]["Evolution!"] = 1; })),
            "demo.kinevo /extensions/Evolution!: an extension name is 1-64 characters of a-z, "
            "0-9, '_', '.', '-'");
  Project p = RichProject();
  p.extensions["ok"] = "";
  EXPECT_EQ(p.Validate().message(), "extension 'ok': empty document");
}

TEST(ProjectIoDamage, BadEnumStringListsTheChoices) {
  EXPECT_EQ(LoadError(Damaged([](Json& d) {
              d["clips"][0]["channels"][0]["keys"][0]["interpolation"] = "cubic";
            })),
            "demo.kinevo /clips/0/channels/0/keys/0/interpolation: unknown interpolation \"cubic\" "
            "(expected constant, linear, bezier or easing)");
  EXPECT_EQ(LoadError(Damaged(
                [](Json& d) { d["clips"][0]["channels"][0]["keys"][3]["right_type"] = "smooth"; })),
            "demo.kinevo /clips/0/channels/0/keys/3/right_type: unknown handle type \"smooth\" "
            "(expected free, aligned, vector, auto or auto_clamped)");
  EXPECT_EQ(
      LoadError(Damaged(
          [](Json& d) { d["scene"]["characters"][0]["skeleton"]["joints"][2]["order"] = "XXY"; })),
      "demo.kinevo /scene/characters/0/skeleton/joints/2/order: unknown rotation order \"XXY\" "
      "(expected XYZ, XZY, YXZ, YZX, ZXY or ZYX)");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["scene"]["props"][0]["kind"] = "crate"; })),
            "demo.kinevo /scene/props/0/kind: unknown prop kind \"crate\" "
            "(expected box, target, door, barrier or bridge)");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["timeline"]["mode"] = "bounce"; })),
            "demo.kinevo /timeline/mode: unknown play mode \"bounce\" (expected once, loop or "
            "ping_pong)");
  EXPECT_EQ(
      LoadError(Damaged([](Json& d) {
        d["scene"]["characters"][0]["skeleton"]["joints"][0]["dofs"][0]["kind"] = "sx";
      })),
      "demo.kinevo /scene/characters/0/skeleton/joints/0/dofs/0/kind: unknown DOF kind \"sx\" "
      "(expected rx, ry, rz, tx, ty or tz)");
}

TEST(ProjectIoDamage, UnknownEasingIsRefused) {
  EXPECT_EQ(LoadError(Damaged([](Json& d) {
              d["clips"][0]["channels"][1]["keys"][1]["easing"] = "quad.sideways";
            })),
            "demo.kinevo /clips/0/channels/1/keys/1/easing: unknown easing \"quad.sideways\" "
            "(expected a family and a mode, such as \"quad.in_out\")");
}

TEST(ProjectIoDamage, IndexOutOfRangeExplainsTheRule) {
  EXPECT_EQ(
      LoadError(Damaged(
          [](Json& d) { d["scene"]["characters"][0]["skeleton"]["joints"][2]["parent"] = 9; })),
      "demo.kinevo /scene/characters/0/skeleton/joints/2/parent: 9 is out of range; a joint's "
      "parent must be an earlier joint (0..1); only joint 0 is a root");
  EXPECT_EQ(
      LoadError(Damaged(
          [](Json& d) { d["scene"]["characters"][0]["skeleton"]["joints"][0]["parent"] = 0; })),
      "demo.kinevo /scene/characters/0/skeleton/joints/0/parent: 0 is out of range; the first "
      "joint is the root; its parent must be -1");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["scene"]["nodes"][3]["parent"] = 3; })),
            "demo.kinevo /scene/nodes/3/parent: 3 is out of range; a node's parent must be -1 (top "
            "level) or an earlier node (0..2)");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["scene"]["props"][1]["node"] = 10; })),
            "demo.kinevo /scene/props/1/node: 10 is out of range; must name a node (0..9)");
  EXPECT_EQ(
      LoadError(Damaged([](Json& d) { d["scene"]["nodes"][1]["payload"] = 2; })),
      "demo.kinevo /scene/nodes/1/payload: 2 is out of range; a character node's payload must "
      "name a character (0..1)");
  EXPECT_EQ(
      LoadError(Damaged([](Json& d) { d["scene"]["nodes"][0]["payload"] = 0; })),
      "demo.kinevo /scene/nodes/0/payload: 0 is out of range; a group node has no payload (-1)");
}

TEST(ProjectIoDamage, NumbersOfTheWrongShape) {
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["scene"]["nodes"][2]["parent"] = 0.5; })),
            "demo.kinevo /scene/nodes/2/parent: expected an integer, got 0.5");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["scene"]["nodes"][2]["parent"] = 4294967296LL; })),
            "demo.kinevo /scene/nodes/2/parent: the integer 4294967296 is out of range");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["scene"]["props"][0]["size"][2] = 1e300; })),
            "demo.kinevo /scene/props/0/size/2: the number 1e+300 is outside the range of a 32-bit "
            "float");
  EXPECT_EQ(
      LoadError(Damaged([](Json& d) {
        d["scene"]["nodes"][0]["position"] = Json::array({1, 2});
      })),
      "demo.kinevo /scene/nodes/0/position: expected an array of 3 numbers, got an array of 2");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["scene"]["nodes"][0]["rotation"] = "identity"; })),
            "demo.kinevo /scene/nodes/0/rotation: expected an array of 4 numbers, got a string");
}

TEST(ProjectIoDamage, SkeletonStructureIsChecked) {
  EXPECT_EQ(
      LoadError(Damaged([](Json& d) {
        auto& dofs = d["scene"]["characters"][0]["skeleton"]["joints"][1]["dofs"];
        dofs[1]["kind"] = "rx";
      })),
      "demo.kinevo /scene/characters/0/skeleton/joints/1/dofs/1/kind: the joint already has a "
      "DOF of kind rx (each kind at most once)");
  EXPECT_EQ(
      LoadError(Damaged([](Json& d) {
        auto& dofs = d["scene"]["characters"][0]["skeleton"]["joints"][0]["dofs"];
        dofs.push_back(dofs[0]);
      })),
      "demo.kinevo /scene/characters/0/skeleton/joints/0/dofs: 7 entries exceed the limit of 6 "
      "DOFs per joint");
  // What only the skeleton builder sees is about the skeleton as a whole, so
  // it names the file and the character, not a JSON pointer.
  EXPECT_EQ(
      LoadError(Damaged([](Json& d) {
        auto& joints = d["scene"]["characters"][0]["skeleton"]["joints"];
        joints[1]["name"] = joints[0]["name"];
      })),
      "demo.kinevo: character 0 'hero' skeleton: joint 1 'hips': name already used by joint 0");
}

TEST(ProjectIoDamage, KeysOutOfOrderAreRefused) {
  EXPECT_EQ(
      LoadError(Damaged([](Json& d) { d["clips"][0]["channels"][2]["keys"][2]["time"] = 0.6; })),
      "demo.kinevo /clips/0/channels/2/keys/2/time: time 0.600000024 is not after the previous "
      "key's 0.600000024; keys must have strictly increasing times");
  EXPECT_EQ(LoadError(Damaged([](Json& d) {
              auto& keys = d["clips"][0]["channels"][2]["keys"];
              keys[1]["time"] = keys[0]["time"].get<double>() + 1e-7;
            })),
            "demo.kinevo /clips/0/channels/2/keys: keys too close in time merged into one (3 keys "
            "became 2); keys must lie more than 1e-6 s apart");
}

TEST(ProjectIoDamage, ValidationErrorsArePrefixedWithTheFileName) {
  Project bad = RichProject();
  bad.clips[2].name = "walk";
  const Status why = bad.Validate();
  ASSERT_FALSE(why.ok());
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["clips"][2]["name"] = "walk"; })),
            "demo.kinevo: " + why.message());

  bad = RichProject();
  bad.clips[0].channels[0].target = "r_knee.rx";
  EXPECT_EQ(
      LoadError(Damaged([](Json& d) { d["clips"][0]["channels"][0]["target"] = "r_knee.rx"; })),
      "demo.kinevo: " + bad.Validate().message());
}

TEST(ProjectIoDamage, WrongFormatTagIsRefused) {
  EXPECT_EQ(
      LoadError(Damaged([](Json& d) { d["format"] = "blender-project"; })),
      "demo.kinevo /format: expected \"kinevo-project\", got \"blender-project\"; this is not "
      "a Kinevo project file");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["format"] = 1; })),
            "demo.kinevo /format: expected \"kinevo-project\", got a number; this is not a Kinevo "
            "project file");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d.erase("format"); })),
            "demo.kinevo /format: required field is missing; this is not a Kinevo project file");
  EXPECT_EQ(LoadError("[1, 2, 3]"),
            "demo.kinevo: expected a JSON object at the top level, got an array; this is not a "
            "Kinevo project file");
  EXPECT_EQ(LoadError(R"({"asset": {"version": "2.0"}})"),
            "demo.kinevo /format: required field is missing; this is not a Kinevo project file");
}

TEST(ProjectIoDamage, NewerVersionIsRefusedBeforeItsFields) {
  EXPECT_EQ(
      LoadError(Damaged([](Json& d) {
        d["version"] = 7;
        d["scene"]["nodes"][0]["colour"] = "red";  // a field a newer Kinevo may write
      })),
      "demo.kinevo /version: file format version 7 is newer than this Kinevo (reads up to 2)");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["version"] = 0; })),
            "demo.kinevo /version: file format version 0 is not valid (versions start at 1)");
  EXPECT_EQ(LoadError(Damaged([](Json& d) { d["version"] = "1"; })),
            "demo.kinevo /version: expected an integer, got a string");
}

TEST(ProjectIoDamage, EmptyFileIsRefused) {
  EXPECT_EQ(LoadError(""), "demo.kinevo: the file is empty; it is not a Kinevo project");
  EXPECT_EQ(LoadError(" \n\t\n"), "demo.kinevo: the file is empty; it is not a Kinevo project");
}

TEST(ProjectIoDamage, NotJsonNamesLineColumnAndByte) {
  EXPECT_EQ(LoadError("hello"),
            "demo.kinevo line 1, column 1 (byte 0): not valid JSON: syntax error while parsing "
            "value - invalid literal; last read: 'h'");
  // Break line 4 (the name) of a real file: the message points at the line
  // and at the last character of the token the parser could not take (the
  // name's value, which arrives where the ':' should be).
  std::string text = ProjectToJson(RichProject());
  const size_t at = text.find("\"name\": ");
  ASSERT_EQ(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'), 3);
  text.replace(at, 8, "\"name\"  ");
  const size_t line_start = text.rfind('\n', at) + 1;
  const size_t closing_quote = text.find("\xC3\xA9\"", at) + 2;
  EXPECT_EQ(LoadError(text), "demo.kinevo line 4, column " +
                                 std::to_string(closing_quote - line_start + 1) + " (byte " +
                                 std::to_string(closing_quote) +
                                 "): not valid JSON: syntax error while parsing object separator - "
                                 "unexpected string literal; expected ':'");
}

TEST(ProjectIoDamage, TruncatedFileSaysSo) {
  // Cut inside a string, inside the keys, and just before the final brace:
  // each names the end of the file as the place and says it may be truncated.
  const std::string text = ProjectToJson(RichProject());
  const std::string tail = "(the file ends early; it may be truncated)";
  for (const size_t size : {text.size() / 3, text.size() / 2, text.size() - 2}) {
    const std::string cut = text.substr(0, size);
    const long lines = std::count(cut.begin(), cut.end(), '\n');
    const std::string message = LoadError(cut);
    EXPECT_EQ(message.rfind("demo.kinevo line " + std::to_string(lines + 1) + ", column " +
                                std::to_string(cut.size() - cut.rfind('\n')) + " (byte " +
                                std::to_string(cut.size()) + "): not valid JSON: ",
                            0),
              0u)
        << message;
    ASSERT_GE(message.size(), tail.size());
    EXPECT_EQ(message.substr(message.size() - tail.size()), tail) << message;
  }
  EXPECT_EQ(LoadError(text.substr(0, text.size() - 2)),
            "demo.kinevo line " + std::to_string(std::count(text.begin(), text.end(), '\n')) +
                ", column 1 (byte " + std::to_string(text.size() - 2) +
                "): not valid JSON: syntax error while parsing object - unexpected end of input; "
                "expected '}' (the file ends early; it may be truncated)");
}

TEST(ProjectIoDamage, InvalidUtf8IsNotJson) {
  std::string text = ProjectToJson(RichProject());
  text[text.find("rich")] = '\xFF';
  const std::string message = LoadError(text);
  EXPECT_EQ(message.rfind("demo.kinevo line 4, column ", 0), 0u) << message;
  EXPECT_NE(message.find("ill-formed UTF-8 byte"), std::string::npos) << message;
}

TEST_F(ProjectIoTest, DamagedFileOnDiskIsLeftAsItWas) {
  const std::string path = Path("demo.kinevo");
  const std::string damaged =
      Damaged([](Json& d) { d["clips"][0]["channels"][0]["keys"][1]["time"] = "x"; });
  WriteBytes(path, damaged);
  Expected<Project> loaded = LoadProject(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.message(),
            path + " /clips/0/channels/0/keys/1/time: expected a number, got a string");
  EXPECT_EQ(Slurp(path), damaged);
  EXPECT_FALSE(fs::exists(BackupPathFor(path)));
}

TEST_F(ProjectIoTest, UnreadableFilesNameThePathAndTheReason) {
  Expected<Project> missing = LoadProject(Path("nope.kinevo"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.message(),
            "cannot open " + Path("nope.kinevo") + ": No such file or directory");

  Expected<Project> directory = LoadProject(dir_);
  ASSERT_FALSE(directory.ok());
  EXPECT_EQ(directory.message(), "cannot read " + dir_ + ": it is a directory");

  WriteBytes(Path("small.kinevo"), std::string(100, ' '));
  Expected<std::string> limited = ReadFile(Path("small.kinevo"), 10);
  ASSERT_FALSE(limited.ok());
  EXPECT_EQ(limited.message(), "cannot read " + Path("small.kinevo") +
                                   ": the file is 100 bytes, over the limit of 10 bytes");
  Expected<std::string> exact = ReadFile(Path("small.kinevo"), 100);
  ASSERT_TRUE(exact.ok());
  EXPECT_EQ(exact->size(), 100u);
}

TEST_F(ProjectIoTest, FilesOverOneGibibyteAreRefusedUnread) {
  // A sparse file: 1 GiB + 1 byte long, costing no disk space or read time.
  const std::string path = Path("huge.kinevo");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, static_cast<off_t>(kMaxProjectFileBytes) + 1), 0);
  ::close(fd);
  Expected<Project> loaded = LoadProject(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(
      loaded.message(),
      "cannot read " + path + ": the file is 1073741825 bytes, over the limit of 1073741824 bytes");
}

// ---------------------------------------------------------------------------
// Saving

TEST_F(ProjectIoTest, BackupHoldsThePreviousVersion) {
  const std::string path = Path("demo.kinevo");
  Project a = RichProject();
  Project b = a;
  b.name = "second";
  Project c = a;
  c.clips.pop_back();
  c.name = "third";

  ASSERT_TRUE(SaveProject(a, path).ok());
  EXPECT_FALSE(fs::exists(BackupPathFor(path)));  // nothing to back up yet
  ASSERT_TRUE(SaveProject(b, path).ok());
  EXPECT_EQ(Slurp(path), ProjectToJson(b));
  EXPECT_EQ(Slurp(BackupPathFor(path)), ProjectToJson(a));
  ASSERT_TRUE(SaveProject(c, path).ok());
  EXPECT_EQ(Slurp(BackupPathFor(path)), ProjectToJson(b));
  Expected<Project> backup = LoadProject(BackupPathFor(path));
  ASSERT_TRUE(backup.ok()) << backup.message();
  EXPECT_TRUE(*backup == b);
  EXPECT_EQ(BackupPathFor(path), path + ".bak");
  EXPECT_TRUE(TempFiles(dir_).empty());
}

TEST_F(ProjectIoTest, WriteWithoutBackupLeavesTheBackupAlone) {
  const std::string path = Path("notes.txt");
  ASSERT_TRUE(WriteFileAtomic(path, "one", true).ok());
  ASSERT_TRUE(WriteFileAtomic(path, "two", true).ok());
  ASSERT_TRUE(WriteFileAtomic(path, "three", false).ok());
  EXPECT_EQ(Slurp(path), "three");
  EXPECT_EQ(Slurp(path + ".bak"), "one");
}

TEST_F(ProjectIoTest, SaveKeepsTheFilePermissions) {
  const std::string path = Path("demo.kinevo");
  ASSERT_TRUE(SaveProject(RichProject(), path).ok());
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  ASSERT_TRUE(SaveProject(RichProject(), path).ok());
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
}

TEST_F(ProjectIoTest, RecoveryFileLeavesTheProjectAndBackupAlone) {
  const std::string path = Path("demo.kinevo");
  Project a = RichProject();
  Project b = a;
  b.name = "saved";
  Project edited = a;
  edited.name = "autosaved";
  ASSERT_TRUE(SaveProject(a, path).ok());
  ASSERT_TRUE(SaveProject(b, path).ok());
  ASSERT_TRUE(SaveRecovery(edited, path).ok());
  EXPECT_EQ(RecoveryPathFor(path), Path("demo.recovery.kinevo"));
  EXPECT_EQ(RecoveryPathFor("/x/notes"), "/x/notes.recovery.kinevo");
  EXPECT_EQ(Slurp(path), ProjectToJson(b));
  EXPECT_EQ(Slurp(BackupPathFor(path)), ProjectToJson(a));
  Expected<Project> recovered = LoadProject(RecoveryPathFor(path));
  ASSERT_TRUE(recovered.ok()) << recovered.message();
  EXPECT_TRUE(*recovered == edited);
  EXPECT_FALSE(fs::exists(RecoveryPathFor(path) + ".bak"));
}

TEST_F(ProjectIoTest, SaveRefusesValuesThatWouldNotLoadBack) {
  const std::string path = Path("demo.kinevo");
  const Project good = RichProject();
  ASSERT_TRUE(SaveProject(good, path).ok());
  const std::string before = Slurp(path);

  Project nan = good;
  nan.scene.props[0].size.y = std::numeric_limits<float>::quiet_NaN();
  Status s = SaveProject(nan, path);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(),
            "cannot save " + path + ": /scene/props/0/size/1 is NaN, not a number a file can hold");

  Project inf = good;
  inf.clips[1].duration = std::numeric_limits<float>::infinity();
  s = SaveProject(inf, path);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "cannot save " + path + ": /clips/1/duration is infinite");

  Project bytes = good;
  {
    SkeletonBuilder builder(bytes.scene.characters[1].skeleton);
    builder.SetJointName(1, "leg\xC0\xAF");  // overlong '/'
    bytes.scene.characters[1].skeleton = builder.Build().value();
  }
  s = SaveProject(bytes, path);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(),
            "cannot save " + path +
                ": /scene/characters/1/skeleton/joints/1/name is not valid UTF-8 text");

  Project invalid = good;
  invalid.clips[1].name = "walk";
  s = SaveProject(invalid, path);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(),
            "cannot save " + path + ": the project is invalid: " + invalid.Validate().message());

  EXPECT_EQ(Slurp(path), before);  // nothing was written
  EXPECT_FALSE(fs::exists(BackupPathFor(path)));
  EXPECT_TRUE(TempFiles(dir_).empty());
}

TEST_F(ProjectIoTest, UnwritablePlacesNameThePathAndTheReason) {
  const std::string pid = std::to_string(::getpid());
  const std::string in_missing_dir = Path("missing/demo.kinevo");
  Status s = SaveProject(RichProject(), in_missing_dir);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "cannot save " + in_missing_dir + ": cannot create " + in_missing_dir +
                             ".tmp." + pid + ": No such file or directory");

  WriteBytes(Path("file"), "x");
  const std::string under_file = Path("file/demo.kinevo");
  s = SaveProject(RichProject(), under_file);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "cannot save " + under_file + ": cannot create " + under_file + ".tmp." +
                             pid + ": Not a directory");

  s = SaveProject(RichProject(), dir_);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "cannot save " + dir_ + ": it is a directory");
}

// A process id that no longer exists: a child that has exited and been reaped.
pid_t DeadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

TEST_F(ProjectIoTest, StrayTempFilesDoNotBreakLaterSaves) {
  const std::string path = Path("demo.kinevo");
  const Project p = RichProject();
  ASSERT_TRUE(SaveProject(p, path).ok());
  const std::string dead = std::to_string(DeadPid());
  // Junk a killed save left behind, one of them under our own pid (pid reuse)
  // and read-only, and one of a live process (pid 1) that must be left alone.
  WriteBytes(path + ".tmp." + dead, "{\"format\": \"kinevo-proj");
  WriteBytes(path + ".tmp.bak." + dead, "{");
  WriteBytes(path + ".tmp." + std::to_string(::getpid()), "junk");
  ASSERT_EQ(::chmod((path + ".tmp." + std::to_string(::getpid())).c_str(), 0400), 0);
  WriteBytes(path + ".tmp.1", "a save in progress elsewhere");

  Project q = p;
  q.name = "after the crash";
  ASSERT_TRUE(SaveProject(q, path).ok());
  Expected<Project> loaded = LoadProject(path);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_TRUE(*loaded == q);
  EXPECT_EQ(Slurp(BackupPathFor(path)), ProjectToJson(p));
  EXPECT_EQ(TempFiles(dir_), std::vector<std::string>{"demo.kinevo.tmp.1"});
}

// ---------------------------------------------------------------------------
// A save killed midway never damages the previous file.

// Sanitizer builds run several times slower; they save a smaller project
// (still far larger than a write can finish in the moments the test picks).
#if defined(__SANITIZE_ADDRESS__)
constexpr int kLargeClips = 12;  // about 8 MB
#else
constexpr int kLargeClips = 32;  // about 20 MB
#endif

// kLargeClips clips x 27 channels x 96 keys of a 27-DOF skeleton, about
// 0.64 MB of JSON per clip; `salt` makes the values differ.
Project LargeProject(float salt) {
  Project p;
  p.name = "large " + std::to_string(salt);
  SkeletonBuilder s_builder;
  s_builder.AddJoint("root", -1, {0, 1, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ,
                     {{DofKind::kTranslateX}, {DofKind::kTranslateY}, {DofKind::kTranslateZ}});
  for (int j = 1; j < 8; ++j) {
    s_builder.AddJoint(std::string("j").append(std::to_string(j)), j - 1, {0, 0.2f, 0},
                       glm::quat(1, 0, 0, 0), RotationOrder::kZXY,
                       {{DofKind::kRotateX}, {DofKind::kRotateY}, {DofKind::kRotateZ}});
  }
  s_builder.AddJoint("tip", 7, {0, 0.1f, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ,
                     {{DofKind::kRotateX}, {DofKind::kRotateY}, {DofKind::kRotateZ}});
  Skeleton s = s_builder.Build().value();
  p.scene.AddCharacter("big", s);
  std::mt19937 rng(static_cast<uint32_t>(salt * 1000));
  std::uniform_real_distribution<float> value(-1.0f, 1.0f);
  for (int c = 0; c < kLargeClips; ++c) {
    Clip clip;
    clip.name = "clip" + std::to_string(c);
    clip.character = "big";
    clip.duration = 4.0f;
    for (const Dof& dof : s.Dofs()) {
      std::vector<Key> keys;
      for (int k = 0; k < 96; ++k) keys.push_back(MakeKey(k / 24.0f, salt + value(rng)));
      clip.GetOrAddChannel(dof.name).curve = Curve(std::move(keys));
    }
    p.clips.push_back(std::move(clip));
  }
  return p;
}

// Kills the child on scope exit, whatever an assertion did.
struct ChildGuard {
  pid_t pid = -1;
  ~ChildGuard() {
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  }
};

TEST_F(ProjectIoTest, SaveKilledMidwayLeavesTheOldOrTheNewFile) {
  const std::string path = Path("big.kinevo");
  const Project projects[2] = {LargeProject(1.0f), LargeProject(2.0f)};
  const std::string texts[2] = {ProjectToJson(projects[0]), ProjectToJson(projects[1])};
  ASSERT_GT(texts[0].size(), kLargeClips * 600'000u);
  ASSERT_TRUE(WriteFileAtomic(path, texts[0], true).ok());

  std::mt19937 rng(777);
  int current = 0;  // which project the file holds
  int killed_while_writing = 0, killed_after_a_save = 0;
  bool seen[2] = {true, false};
  for (int round = 0; round < 6; ++round) {
    const int next = 1 - current;
    int done_pipe[2];
    ASSERT_EQ(::pipe(done_pipe), 0);
    ChildGuard child;
    child.pid = ::fork();
    ASSERT_GE(child.pid, 0);
    if (child.pid == 0) {
      // The child: save `next` over and over, telling the parent after each.
      ::close(done_pipe[0]);
      for (;;) {
        if (!SaveProject(projects[next], path).ok()) ::_exit(3);
        if (::write(done_pipe[1], "s", 1) != 1) ::_exit(4);
      }
    }
    ::close(done_pipe[1]);
    const std::string child_temp = path + ".tmp." + std::to_string(child.pid);
    // Even rounds kill while the temp file is being written (a random moment
    // after it appears); odd rounds after a completed save, at a random
    // moment of the next one.
    const bool during_write = round % 2 == 0;
    if (during_write) {
      struct stat st {};
      int polls = 0;
      while (::stat(child_temp.c_str(), &st) != 0 && polls < 600'000) {
        ::usleep(50);
        ++polls;
      }
      ASSERT_LT(polls, 600'000) << "the child never started writing";
      ::usleep(std::uniform_int_distribution<int>(0, 4000)(rng));
    } else {
      char byte = 0;
      ASSERT_EQ(::read(done_pipe[0], &byte, 1), 1) << "the child failed to save";
      ::usleep(std::uniform_int_distribution<int>(0, 30'000)(rng));
    }
    ::kill(child.pid, SIGKILL);
    int wstatus = 0;
    ASSERT_EQ(::waitpid(child.pid, &wstatus, 0), child.pid);
    child.pid = -1;
    ::close(done_pipe[0]);
    ASSERT_TRUE(WIFSIGNALED(wstatus) && WTERMSIG(wstatus) == SIGKILL) << "child exit " << wstatus;

    const std::string now = Slurp(path);
    const bool is_old = now == texts[current];
    const bool is_new = now == texts[next];
    ASSERT_TRUE(is_old || is_new) << "round " << round << ": the file holds " << now.size()
                                  << " bytes of neither version";
    if (!during_write) {
      EXPECT_TRUE(is_new) << "round " << round << ": a completed save was lost";
      ++killed_after_a_save;
    }
    struct stat st {};
    if (during_write && ::stat(child_temp.c_str(), &st) == 0 &&
        static_cast<size_t>(st.st_size) < texts[next].size()) {
      ++killed_while_writing;  // a torn temp file proves the kill hit mid-write
    }
    current = is_new ? next : current;
    seen[current] = true;
  }
  EXPECT_GE(killed_while_writing, 1);
  EXPECT_EQ(killed_after_a_save, 3);
  EXPECT_TRUE(seen[0] && seen[1]);

  // The file loads as the project it holds (so "holds the bytes of A" above
  // means "loads as A"), and the next save by a live process succeeds and
  // sweeps away the killed saves' temp files.
  Expected<Project> loaded = LoadProject(path);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_TRUE(*loaded == projects[current]);
  ASSERT_TRUE(WriteFileAtomic(path, texts[1 - current], true).ok());
  EXPECT_EQ(Slurp(BackupPathFor(path)), texts[current]);
  EXPECT_TRUE(TempFiles(dir_).empty());
}

}  // namespace
}  // namespace kinevo::core

// ---------------------------------------------------------------------------
// Modifier stacks and Feel: optional fields, so files without them are the
// bytes they always were.

namespace kinevo::core {
namespace {

Project WithModifiers() {
  Project p = RichProject();
  p.clips[0].feel = 3;
  Modifier muted{NoiseModifier{0.25f, 0.5f, 0.125f, -7}};
  muted.muted = true;
  p.clips[0].channels[0].modifiers = {
      muted,
      {CyclesModifier{CycleMode::kMirror, CycleMode::kRepeatOffset}},
      {EnvelopeModifier{0.5f, {{0.0f, 1.0f}, {0.75f, 0.25f}}}},
      {SteppedModifier{2.0f, 1.0f}},
      {GeneratorModifier{{0.0f, 1.0f, -0.5f}, false}}};
  return p;
}

TEST(ProjectIoModifiers, StackAndFeelSurviveSaveAndLoad) {
  const Project p = WithModifiers();
  const std::string text = ProjectToJson(p);
  Expected<Project> loaded = ProjectFromJson(text, "m.kinevo");
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_TRUE(*loaded == p);
  EXPECT_EQ(ProjectToJson(*loaded), text);
  EXPECT_NE(text.find("\"kind\": \"cycles\", \"before\": \"mirror\", \"after\": \"repeat_offset\""),
            std::string::npos)
      << text;
}

TEST(ProjectIoModifiers, ProjectsWithoutThemWriteNoNewFields) {
  const std::string text = ProjectToJson(RichProject());
  EXPECT_EQ(text.find("modifiers"), std::string::npos);
  EXPECT_EQ(text.find("\"feel\""), std::string::npos);
}

std::string ModifierError(const std::function<void(Json&)>& edit) {
  Json doc = Json::parse(ProjectToJson(WithModifiers()));
  edit(doc);
  Expected<Project> loaded = ProjectFromJson(doc.dump(1), "m.kinevo");
  return loaded.ok() ? std::string("(loaded)") : loaded.message();
}

TEST(ProjectIoModifiers, BadModifiersAreRefusedWithTheirPath) {
  const auto stack = [](Json& d) -> Json& { return d["clips"][0]["channels"][0]["modifiers"]; };
  EXPECT_EQ(ModifierError([&](Json& d) { stack(d)[1]["kind"] = "wobble"; }),
            "m.kinevo /clips/0/channels/0/modifiers/1/kind: unknown modifier kind \"wobble\" "
            "(expected noise, cycles, envelope, stepped or generator)");
  EXPECT_EQ(ModifierError([&](Json& d) { stack(d)[0]["scale"] = 0; }),
            "m.kinevo /clips/0/channels/0/modifiers/0: scale must be > 0 seconds");
  EXPECT_EQ(ModifierError([&](Json& d) { stack(d)[1]["after"] = "forever"; }),
            "m.kinevo /clips/0/channels/0/modifiers/1/after: unknown cycle mode \"forever\" "
            "(expected none, repeat, repeat_offset or mirror)");
  EXPECT_EQ(ModifierError([&](Json& d) { stack(d)[2]["points"][1][0] = -1; }),
            "m.kinevo /clips/0/channels/0/modifiers/2: control point 1 is not after the "
            "previous one; times must increase");
  EXPECT_EQ(ModifierError([&](Json& d) { stack(d)[3]["extra"] = 1; }),
            "m.kinevo /clips/0/channels/0/modifiers/3/extra: unknown field (expected kind, "
            "muted, step, offset)");
  EXPECT_EQ(ModifierError([&](Json& d) { stack(d)[4]["coefficients"] = Json::array(); }),
            "m.kinevo /clips/0/channels/0/modifiers/4: a generator needs at least one "
            "coefficient");
  EXPECT_EQ(ModifierError([&](Json& d) { stack(d) = Json(std::vector<int>(65, 0)); }),
            "m.kinevo /clips/0/channels/0/modifiers: 65 entries exceed the limit of 64 "
            "modifiers per channel");
  EXPECT_EQ(ModifierError([&](Json& d) { stack(d)[0] = 5; }),
            "m.kinevo /clips/0/channels/0/modifiers/0: expected an object, got a number");
  EXPECT_EQ(ModifierError([](Json& d) { d["clips"][0]["feel"] = 9; }),
            "m.kinevo /clips/0/feel: 9 is out of range; a feel rating is 1..5 (0 = not rated)");
}

}  // namespace
}  // namespace kinevo::core
