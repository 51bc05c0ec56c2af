// The UI script parser and its synthetic input, without a window: key chords,
// anchor look-up with near names, the frames a click / drag / press / wheel /
// wait queues and what ApplyInput puts into ImGui's IO, and the assertions.
#include "ui/script/ui_script.h"
#include "core/skeleton/skeleton_builder.h"

#include <unistd.h>  // getpid: one temp folder per test process

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "session/evolution/evolution_document.h"
#include "ui/backend/key_input.h"

namespace kinevo::ui {
namespace {

namespace fs = std::filesystem;

// A one-joint character "arm" (root.rz) and a clip "c" with two keys on it.
core::Project ArmProject() {
  core::SkeletonBuilder sk_builder;
  sk_builder.AddJoint("root", -1, {0, 1, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
                      {core::DofSpec{core::DofKind::kRotateZ, -2.0f, 2.0f, 0.0f}});
  core::Skeleton sk = sk_builder.Build().value();
  core::Project p;
  p.scene.AddCharacter("arm", std::move(sk));
  core::Clip clip;
  clip.name = "c";
  clip.character = "arm";
  clip.duration = 1.0f;
  core::Curve& curve = clip.GetOrAddChannel("root.rz").curve;
  curve.InsertKey(core::MakeKey(0.0f, 0.0f, core::Interpolation::kLinear));
  curve.InsertKey(
      core::MakeEasedKey(0.5f, 1.0f, {core::EasingFamily::kQuad, core::EasingMode::kOut}));
  p.clips.push_back(std::move(clip));
  return p;
}

struct UiScriptTest : ::testing::Test {
  void SetUp() override {
    s.SetProject(ArmProject(), "");
    s.SwitchClip(0);
    ASSERT_TRUE(s.SelectJointByName("root"));
  }
  // Hands out the next queued frame and applies it to `io`.
  void Frame() {
    ASSERT_TRUE(script.Step(s, &shot));
    script.ApplyInput(io);
  }
  core::Status Run(const std::string& line) { return script.RunLine(s, line, &shot); }

  EditorState s;
  UiScript script;
  ImGuiIO io;
  std::string shot;
};

TEST(ParseKeyChord, ReadsModifiersAndAKey) {
  KeyChord c;
  ASSERT_TRUE(ParseKeyChord("ctrl+z", &c));
  EXPECT_EQ(c.key, Key::kZ);
  EXPECT_TRUE(c.ctrl);
  EXPECT_FALSE(c.shift);
  ASSERT_TRUE(ParseKeyChord("shift+ctrl+z", &c));
  EXPECT_TRUE(c.ctrl && c.shift && !c.alt);
  ASSERT_TRUE(ParseKeyChord("Home", &c));
  EXPECT_EQ(c.key, Key::kHome);
  ASSERT_TRUE(ParseKeyChord("t", &c));
  EXPECT_EQ(c.key, Key::kT);
  ASSERT_TRUE(ParseKeyChord("alt+f5", &c));
  EXPECT_EQ(c.key, Key::kF5);
  EXPECT_TRUE(c.alt);
  ASSERT_TRUE(ParseKeyChord("shift", &c, /*modifiers_only=*/true));
  EXPECT_TRUE(c.shift);
  EXPECT_EQ(c.key, Key::kNone);
}

TEST(ParseKeyChord, RejectsUnknownKeysAndMisplacedParts) {
  KeyChord c;
  core::Status s = ParseKeyChord("hyper+z", &c);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("'hyper' must be the last part"), std::string::npos) << s.message();
  s = ParseKeyChord("ctrl+banana", &c);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("unknown key 'banana'"), std::string::npos) << s.message();
  EXPECT_FALSE(ParseKeyChord("ctrl", &c));                        // no key
  EXPECT_FALSE(ParseKeyChord("f13", &c));                         // no such F key
  EXPECT_FALSE(ParseKeyChord("t", &c, /*modifiers_only=*/true));  // a key where modifiers go
}

TEST(NearAnchors, PrefersTheLongestSharedPrefixThenTheSmallestEdit) {
  std::map<std::string, glm::vec2> anchors = {{"curve.key:a.rx:0", {}},
                                              {"curve.key:a.rx:1", {}},
                                              {"curve.key:a.ry:0", {}},
                                              {"menu:File", {}},
                                              {"tab:Curves", {}}};
  std::vector<std::string> near = NearAnchors(anchors, "curve.key:a.rx:5", 3);
  ASSERT_EQ(near.size(), 3u);
  EXPECT_EQ(near[0], "curve.key:a.rx:0");
  EXPECT_EQ(near[1], "curve.key:a.rx:1");
  EXPECT_EQ(near[2], "curve.key:a.ry:0");
  EXPECT_EQ(NearAnchors(anchors, "tab:Curve", 1), std::vector<std::string>{"tab:Curves"});
}

TEST_F(UiScriptTest, ClickHoversThenPressesAndReleases) {
  ASSERT_TRUE(Run("click 120 40 right"));
  ASSERT_EQ(script.pending().size(), 3u);
  const bool expected_down[3] = {false, true, false};
  for (bool down : expected_down) {
    Frame();
    EXPECT_EQ(io.MousePos.x, 120.0f);
    EXPECT_EQ(io.MousePos.y, 40.0f);
    EXPECT_EQ(io.MouseDown[1], down);
    EXPECT_FALSE(io.MouseDown[0]);
  }
  EXPECT_TRUE(script.pending().empty());
  // The pointer stays where the script left it.
  ASSERT_TRUE(Run("assert_selected_keys 0"));
  script.ApplyInput(io);
  EXPECT_EQ(io.MousePos.x, 120.0f);
}

TEST_F(UiScriptTest, ClickOnAnAnchorWithAModifier) {
  s.anchors["curve.key:root.rz:1"] = {300.0f, 90.0f};
  ASSERT_TRUE(Run("click @curve.key:root.rz:1 shift"));
  Frame();
  Frame();
  EXPECT_EQ(io.MousePos.x, 300.0f);
  EXPECT_TRUE(io.MouseDown[0]);
  EXPECT_TRUE(io.KeyShift);
  EXPECT_TRUE(io.KeysDown[ImGuiKeyIndex(Key::kLeftShift)]);
}

TEST_F(UiScriptTest, AnUnknownAnchorNamesTheNearestOnes) {
  s.anchors = {{"curve.key:root.rz:0", {1, 1}}, {"curve.key:root.rz:1", {2, 2}}, {"menu:File", {}}};
  core::Status st = Run("click @curve.key:root.rz:7");
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("no anchor 'curve.key:root.rz:7' on screen (nearest: "
                              "curve.key:root.rz:0, curve.key:root.rz:1, menu:File)"),
            std::string::npos)
      << st.message();
  EXPECT_TRUE(script.pending().empty());
  st = Run("assert_anchor nothing.here");
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("no anchor 'nothing.here'"), std::string::npos);
}

TEST_F(UiScriptTest, DragMovesInEvenStepsWithTheButtonHeld) {
  ASSERT_TRUE(Run("drag 10 20 by 100 -40 4"));
  // Hover, press, 4 moves, release.
  ASSERT_EQ(script.pending().size(), 7u);
  Frame();
  EXPECT_FALSE(io.MouseDown[0]);
  Frame();
  EXPECT_TRUE(io.MouseDown[0]);
  EXPECT_EQ(io.MousePos.x, 10.0f);
  for (int i = 1; i <= 4; ++i) {
    Frame();
    EXPECT_TRUE(io.MouseDown[0]);
    EXPECT_FLOAT_EQ(io.MousePos.x, 10.0f + 25.0f * i);
    EXPECT_FLOAT_EQ(io.MousePos.y, 20.0f - 10.0f * i);
  }
  Frame();
  EXPECT_FALSE(io.MouseDown[0]);
  EXPECT_EQ(io.MousePos.x, 110.0f);
  EXPECT_EQ(io.MousePos.y, -20.0f);
  // Two points work too; a middle-button drag.
  ASSERT_TRUE(Run("drag 0 0 50 50 2 middle"));
  EXPECT_EQ(script.pending().size(), 5u);
  Frame();
  Frame();
  EXPECT_TRUE(io.MouseDown[2]);
}

TEST_F(UiScriptTest, PressHoldsTheKeyForOneFrameWithItsModifiers) {
  ASSERT_TRUE(Run("press shift+ctrl+z"));
  ASSERT_EQ(script.pending().size(), 2u);
  Frame();
  EXPECT_TRUE(io.KeysDown[ImGuiKeyIndex(Key::kZ)]);
  EXPECT_TRUE(io.KeyCtrl);
  EXPECT_TRUE(io.KeyShift);
  EXPECT_FALSE(io.KeyAlt);
  Frame();
  EXPECT_FALSE(io.KeysDown[ImGuiKeyIndex(Key::kZ)]);
  EXPECT_FALSE(io.KeyCtrl);
  EXPECT_FALSE(io.KeyShift);
}

TEST_F(UiScriptTest, WheelAndWait) {
  ASSERT_TRUE(Run("wheel -2 ctrl"));
  io.MouseWheel = 0.0f;
  Frame();
  EXPECT_EQ(io.MouseWheel, -2.0f);
  EXPECT_TRUE(io.KeyCtrl);
  ASSERT_TRUE(Run("wait 3"));
  EXPECT_EQ(script.pending().size(), 3u);
}

TEST_F(UiScriptTest, ScriptIsDoneOnlyAfterItsLastInputFrame) {
  const fs::path dir = fs::temp_directory_path() / ("kinevo_ui_script_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "s.script";
  std::ofstream(file) << "# comment\nwait 2\nassert_selected_keys 0\n";
  ASSERT_TRUE(script.Load(file.string()));
  int frames = 0;
  while (!script.Done()) {
    ASSERT_TRUE(script.Step(s, &shot));
    ++frames;
  }
  // The comment, the wait line with its first frame, its second frame, the assertion.
  EXPECT_EQ(frames, 4);
  EXPECT_EQ(script.LineNumber(), 3u);
  fs::remove_all(dir);
}

TEST_F(UiScriptTest, AssertsInterpolationEasingKeyFramesAndSelection) {
  EXPECT_TRUE(Run("assert_interpolation root.rz 0 linear"));
  EXPECT_TRUE(Run("assert_interpolation root.rz 1 easing"));
  EXPECT_TRUE(Run("assert_easing root.rz 1 quad.out"));
  EXPECT_TRUE(Run("assert_easing root.rz 1 easeOutQuad"));  // any name ParseEasing reads
  EXPECT_TRUE(Run("assert_key_frame root.rz 1 15"));
  core::Status st = Run("assert_easing root.rz 0 quad.out");
  ASSERT_FALSE(st);
  EXPECT_EQ(st.message(), "assert_easing root.rz 0: linear, expected quad.out");
  st = Run("assert_interpolation root.rz 1 bezier");
  ASSERT_FALSE(st);
  EXPECT_EQ(st.message(), "assert_interpolation root.rz 1: easing, expected bezier");
  st = Run("assert_interpolation root.rz 5 linear");
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("no key 5 (the channel has 2 keys)"), std::string::npos);
  EXPECT_FALSE(Run("assert_easing root.rz 1 wobbly"));
  s.selected_keys = {{0, 1}};
  EXPECT_TRUE(Run("assert_selected_keys 1"));
  st = Run("assert_selected_keys 2");
  ASSERT_FALSE(st);
  EXPECT_EQ(st.message(), "assert_selected_keys: 1 keys selected, expected 2");
}

TEST_F(UiScriptTest, TypeQueuesItsTextAsCharactersForOneFrame) {
  ASSERT_TRUE(Run("type -25.5 deg"));
  ASSERT_EQ(script.pending().size(), 2u);  // the text, then a frame to let it land
  EXPECT_EQ(script.pending().front().text, "-25.5 deg");
  Frame();
  ASSERT_EQ(io.InputQueueCharacters.Size, 9);
  EXPECT_EQ(io.InputQueueCharacters[0], '-');
  EXPECT_EQ(io.InputQueueCharacters[8], 'g');
  EXPECT_FALSE(Run("type"));
}

TEST_F(UiScriptTest, AssertsKeyValuesHandleTypesHandlesAndTheLog) {
  EXPECT_TRUE(Run("assert_key_value root.rz 1 57.2958"));  // 1 rad, in degrees
  core::Status st = Run("assert_key_value root.rz 1 50");
  ASSERT_FALSE(st);
  EXPECT_EQ(st.message(), "assert_key_value root.rz 1: 57.295780, expected 50");
  EXPECT_TRUE(Run("assert_key_value root.rz 1 50 8"));  // within the tolerance
  EXPECT_TRUE(Run("assert_handles root.rz 0 auto_clamped"));
  EXPECT_TRUE(Run("assert_handle_type root.rz 0 right auto_clamped"));
  st = Run("assert_handle_type root.rz 0 left vector");
  ASSERT_FALSE(st);
  EXPECT_EQ(st.message(),
            "assert_handle_type root.rz 0: auto_clamped / auto_clamped, expected left vector");
  st = Run("assert_handle_type root.rz 0 up free");
  ASSERT_FALSE(st);
  EXPECT_EQ(st.message(), "assert_handle_type: 'up' is not left or right");
  EXPECT_FALSE(Run("assert_handles root.rz 0 smooth"));
  st = Run("assert_key_value root.rz 7 0");
  ASSERT_FALSE(st);
  EXPECT_EQ(st.message(), "assert_key_value root.rz: no key 7 (the channel has 2 keys)");
  // The handle as stored, read back in frames from the key and degrees.
  const core::Key& k = s.project.clips[0].channels[0].curve.key(1);
  const float frames = (k.right_handle.x - k.time) * s.FrameRate();
  EXPECT_TRUE(Run("assert_handle root.rz 1 right " + std::to_string(frames) + " " +
                  std::to_string(k.right_handle.y * kRadToDeg)));
  EXPECT_FALSE(Run("assert_handle root.rz 1 right " + std::to_string(frames + 1.0f) + " 0"));
  s.Log("Key frame: root.rz already has a key at frame 15");
  EXPECT_TRUE(Run("assert_log already has a key at frame 15"));
  st = Run("assert_log nothing like this");
  ASSERT_FALSE(st);
  EXPECT_EQ(st.message(),
            "assert_log: no recent log line contains 'nothing like this' (last: 'Key frame: "
            "root.rz already has a key at frame 15')");
}

TEST_F(UiScriptTest, MalformedLinesFailWithAMessage) {
  EXPECT_FALSE(Run("click"));
  EXPECT_FALSE(Run("click 10"));
  EXPECT_FALSE(Run("click 10 20 sideways"));
  EXPECT_FALSE(Run("press"));
  EXPECT_FALSE(Run("press ctrl+nope"));
  EXPECT_FALSE(Run("wheel x"));
  EXPECT_FALSE(Run("drag 1 2"));
  core::Status st = Run("assert_pixel 1 1 255 0 0 10");
  ASSERT_FALSE(st);
  EXPECT_EQ(st.message(), "assert_pixel: no screenshot taken yet");
  st = Run("frobnicate");
  ASSERT_FALSE(st);
  EXPECT_EQ(st.message(), "unknown command 'frobnicate'");
  EXPECT_TRUE(script.pending().empty());
}

TEST_F(UiScriptTest, AssertClipCountsKeysOverTheClipsChannels) {
  EXPECT_TRUE(Run("assert_clip c"));
  EXPECT_TRUE(Run("assert_clip c 2"));
  EXPECT_EQ(Run("assert_clip c 3").message(), "assert_clip c: 2 keys, expected at least 3");
  EXPECT_EQ(Run("assert_clip kick").message(), "assert_clip: no clip 'kick'");
  EXPECT_TRUE(Run("assert_no_clip kick"));
  EXPECT_EQ(Run("assert_no_clip c").message(), "assert_no_clip: 'c' exists");
}

TEST_F(UiScriptTest, AssertWorkspaceNamesTheOneShown) {
  EXPECT_TRUE(Run("assert_workspace layout"));
  s.workspace = Workspace::kEvolve;
  EXPECT_TRUE(Run("assert_workspace evolve"));
  EXPECT_EQ(Run("assert_workspace layout").message(), "assert_workspace: evolve, expected layout");
  s.workspace = Workspace::kMogen;
  EXPECT_TRUE(Run("assert_workspace mogen"));
  EXPECT_EQ(Run("assert_workspace evolve").message(), "assert_workspace: mogen, expected evolve");
}

TEST_F(UiScriptTest, AssertEvolutionReadsTheSavedSessionsCurrentRecord) {
  EXPECT_EQ(Run("assert_evolution 0 0").message(),
            "assert_evolution: the project has no evolution session");
  session::EvolutionDocument doc;
  doc.config = nlohmann::json::object();
  doc.records.resize(2);
  // Two candidates a record, one gene of two points each (ids 3 and 7).
  for (session::EvolutionRecord& r : doc.records) {
    r.next_id = 8;
    for (uint64_t id : {3u, 7u}) {
      evolve::Individual ind;
      ind.id = id;
      ind.genome.genes.push_back({0, {{0.0f, 0.0f}, {1.0f, 0.5f}}});
      r.population.push_back(ind);
    }
  }
  doc.records[1].parent = 0;
  doc.records[1].generation = 1;
  doc.records[1].ranking = {7, 3};
  doc.current = 1;
  s.project.extensions["evolution"] = session::EvolutionDocumentToText(doc);
  EXPECT_TRUE(Run("assert_evolution 1 2"));
  EXPECT_EQ(Run("assert_evolution 1 1").message(),
            "assert_evolution: generation 1 with 2 ranked, expected 1 with 1");
  s.project.extensions["evolution"] = "{";
  EXPECT_FALSE(Run("assert_evolution 1 2"));
}

}  // namespace
}  // namespace kinevo::ui
