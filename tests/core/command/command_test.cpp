// Commands and the undo stack: each command's effect by hand, its undo
// restoring the project exactly (whole-project ==), failures changing
// nothing, merging, maximum depth, and 10,000 seeded random edit / undo /
// redo steps checked against snapshots after every step.
#include "core/command/command.h"
#include "core/skeleton/skeleton_builder.h"

#include <cstdio>
#include <functional>
#include <random>

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

constexpr glm::quat kNoRotation{1.0f, 0.0f, 0.0f, 0.0f};

// hero: hips.tx hips.ty hips.ry knee.rx (DOFs 0..3); walker: leg.rx leg.rz.
Skeleton HeroSkeleton() {
  SkeletonBuilder s_builder;
  const int hips =
      s_builder.AddJoint("hips", -1, {0.0f, 1.0f, 0.0f}, kNoRotation, RotationOrder::kXYZ,
                         {DofSpec{DofKind::kTranslateX, -5.0f, 5.0f, 0.0f},
                          DofSpec{DofKind::kTranslateY, -2.0f, 2.0f, 0.0f},
                          DofSpec{DofKind::kRotateY, -3.0f, 3.0f, 0.0f}});
  s_builder.AddJoint("knee", hips, {0.0f, -0.5f, 0.0f}, kNoRotation, RotationOrder::kXYZ,
                     {DofSpec{DofKind::kRotateX, -0.1f, 2.5f, 0.0f}});
  Skeleton s = s_builder.Build().value();
  return s;
}

Skeleton WalkerSkeleton() {
  SkeletonBuilder s_builder;
  s_builder.AddJoint("leg", -1, glm::vec3(0.0f), kNoRotation, RotationOrder::kZYX,
                     {DofSpec{DofKind::kRotateX, -1.0f, 1.0f, 0.0f},
                      DofSpec{DofKind::kRotateZ, -1.0f, 1.0f, 0.5f}});
  Skeleton s = s_builder.Build().value();
  return s;
}

Curve ThreeKeys(float v0, float v1, float v2) {
  return Curve({MakeKey(0.0f, v0), MakeKey(0.5f, v1), MakeKey(1.0f, v2)});
}

Project MakeProject() {
  Project p;
  p.name = "undo";
  p.scene.AddCharacter("hero", HeroSkeleton());
  p.scene.AddCharacter("walker", WalkerSkeleton());
  p.scene.AddProp("box", PropKind::kBox, {1.0f, 0.0f, 0.0f}, glm::vec3(0.5f));
  p.scene.AddCamera("cam", {0.0f, 1.0f, 5.0f}, kNoRotation);

  Clip walk;
  walk.name = "walk";
  walk.character = "hero";
  walk.loop = true;
  walk.GetOrAddChannel("hips.ty").curve = ThreeKeys(0.0f, 0.1f, 0.0f);
  walk.GetOrAddChannel("knee.rx").curve = ThreeKeys(0.2f, 1.0f, 0.2f);
  walk.GetOrAddChannel("box.height", ChannelKind::kEnvironment).curve =
      Curve({MakeKey(0.0f, 0.3f)});
  p.clips.push_back(walk);

  Clip stride;
  stride.name = "stride";
  stride.character = "walker";
  stride.duration = 2.0f;
  stride.GetOrAddChannel("leg.rx").curve =
      Curve({MakeKey(0.0f, -0.5f, Interpolation::kLinear),
             MakeEasedKey(1.0f, 0.5f, Easing{EasingFamily::kQuad, EasingMode::kIn}),
             MakeKey(2.0f, -0.5f)});
  p.clips.push_back(stride);

  Track hero_track;
  hero_track.name = "hero main";
  hero_track.character = "hero";
  ClipStrip s;
  s.clip = "walk";
  s.length = 2.0f;
  s.blend_out = 0.5f;
  hero_track.strips.push_back(s);
  s.start = 1.5f;
  s.blend_in = 0.5f;
  s.blend_out = 0.0f;
  hero_track.strips.push_back(s);
  p.timeline.tracks.push_back(hero_track);

  Track walker_track;
  walker_track.name = "walker";
  walker_track.character = "walker";
  s = ClipStrip{};
  s.clip = "stride";
  s.length = 4.0f;
  walker_track.strips.push_back(s);
  p.timeline.tracks.push_back(walker_track);
  return p;
}

// Executes `command`, checks it changed the project, that undo restores the
// start exactly and redo the edited state exactly. Returns the edited state.
Project ExpectExactUndoRedo(Project& p, std::unique_ptr<Command> command) {
  const Project before = p;
  UndoStack stack;
  const Status s = stack.Execute(p, std::move(command));
  EXPECT_TRUE(s.ok()) << s.message();
  EXPECT_FALSE(p == before) << "the command changed nothing";
  const Project after = p;
  EXPECT_TRUE(stack.Undo(p));
  EXPECT_TRUE(p == before) << "undo did not restore the project";
  EXPECT_TRUE(stack.Redo(p));
  EXPECT_TRUE(p == after) << "redo did not reproduce the edit";
  EXPECT_TRUE(p.Validate().ok()) << p.Validate().message();
  return after;
}

// A failed command returns the message and leaves project and stack alone.
void ExpectFailure(std::unique_ptr<Command> command, const std::string& message) {
  Project p = MakeProject();
  const Project before = p;
  UndoStack stack;
  const uint64_t revision = stack.revision();
  const Status s = stack.Execute(p, std::move(command));
  ASSERT_FALSE(s.ok()) << "expected: " << message;
  EXPECT_EQ(s.message(), message);
  EXPECT_TRUE(p == before);
  EXPECT_EQ(stack.size(), 0u);
  EXPECT_FALSE(stack.CanUndo());
  EXPECT_EQ(stack.revision(), revision);
}

std::vector<float> KeyTimes(const Curve& c) {
  std::vector<float> times;
  for (const Key& k : c.keys()) times.push_back(k.time);
  return times;
}

// ---- Keys ----

TEST(SetExtensionCommand, SetsReplacesAndRemovesWithExactUndo) {
  Project p = MakeProject();
  Project after = ExpectExactUndoRedo(p, SetExtensionCommand("evolution", "[1]", "Evolve start"));
  EXPECT_EQ(after.extensions.at("evolution"), "[1]");
  after = ExpectExactUndoRedo(p, SetExtensionCommand("evolution", "[1,2]", "Evolve generation 1"));
  EXPECT_EQ(after.extensions.at("evolution"), "[1,2]");
  after = ExpectExactUndoRedo(p, SetExtensionCommand("evolution", std::nullopt, "Clear"));
  EXPECT_EQ(after.extensions.count("evolution"), 0u);
  UndoStack stack;
  ASSERT_TRUE(stack.Execute(p, SetExtensionCommand("classifier", "{}", "Train")).ok());
  EXPECT_EQ(stack.UndoLabel(), "Train");
}

TEST(SetClipLabelCommand, LabelsWithExactUndoAndMergesWhileTyping) {
  Project p = MakeProject();
  const Project before = p;
  UndoStack stack;
  ASSERT_TRUE(stack.Execute(p, SetClipLabelCommand(0, "k")).ok());
  ASSERT_TRUE(stack.Execute(p, SetClipLabelCommand(0, "kick"), /*merge=*/true).ok());
  EXPECT_EQ(stack.size(), 1u);
  EXPECT_EQ(p.clips[0].label, "kick");
  EXPECT_EQ(stack.UndoLabel(), "Label Clip 'kick'");
  ASSERT_TRUE(stack.Undo(p));
  EXPECT_TRUE(p == before);
  ExpectFailure(SetClipLabelCommand(9, "kick"),
                "Clip label: clip 9 does not exist (the project has 2 clips)");
}

TEST(SetExtensionCommand, EditsUnderOneLabelMergeIntoOneStep) {
  Project p = MakeProject();
  const Project before = p;
  UndoStack stack;
  ASSERT_TRUE(stack.Execute(p, SetExtensionCommand("evolution", "[1]", "Rank")).ok());
  ASSERT_TRUE(stack.Execute(p, SetExtensionCommand("evolution", "[2]", "Rank"), true).ok());
  ASSERT_TRUE(stack.Execute(p, SetExtensionCommand("evolution", "[3]", "Rank"), true).ok());
  EXPECT_EQ(stack.size(), 1u);
  EXPECT_EQ(p.extensions.at("evolution"), "[3]");
  // Another label or another document is a new step.
  ASSERT_TRUE(stack.Execute(p, SetExtensionCommand("evolution", "[4]", "Step"), true).ok());
  ASSERT_TRUE(stack.Execute(p, SetExtensionCommand("classifier", "{}", "Step"), true).ok());
  EXPECT_EQ(stack.size(), 3u);
  ASSERT_TRUE(stack.Undo(p));
  ASSERT_TRUE(stack.Undo(p));
  EXPECT_EQ(p.extensions.at("evolution"), "[3]");
  ASSERT_TRUE(stack.Undo(p));
  EXPECT_TRUE(p == before);
  ASSERT_TRUE(stack.Redo(p));
  EXPECT_EQ(p.extensions.at("evolution"), "[3]");
}

TEST(SetExtensionCommand, Failures) {
  ExpectFailure(SetExtensionCommand("Bad Name", "[]", "Evolve"),
                "Evolve: 'Bad Name' is not an extension name (1-64 of a-z, 0-9, '_', '.', '-')");
  ExpectFailure(SetExtensionCommand("evolution", "", "Evolve"), "Evolve: empty document");
}

TEST(InsertKeyCommand, CreatesTheChannelAndUndoRemovesIt) {
  Project p = MakeProject();
  const Project after = ExpectExactUndoRedo(
      p, InsertKeyCommand(0, "hips.ry", ChannelKind::kDof, MakeKey(0.25f, 1.5f)));
  ASSERT_EQ(after.clips[0].channels.size(), 4u);
  const Channel& ch = after.clips[0].channels[3];
  EXPECT_EQ(ch.target, "hips.ry");
  EXPECT_EQ(ch.kind, ChannelKind::kDof);
  ASSERT_EQ(ch.curve.KeyCount(), 1);
  EXPECT_EQ(ch.curve.key(0).value, 1.5f);
}

TEST(InsertKeyCommand, IntoAnExistingChannelRestoresNeighbourHandles) {
  Project p = MakeProject();
  const Key old_neighbour = p.clips[0].channels[1].curve.key(1);
  const Project after = ExpectExactUndoRedo(
      p, InsertKeyCommand(0, "knee.rx", ChannelKind::kDof, MakeKey(0.75f, 2.0f)));
  const Curve& c = after.clips[0].channels[1].curve;
  EXPECT_EQ(KeyTimes(c), (std::vector<float>{0.0f, 0.5f, 0.75f, 1.0f}));
  // The insert re-resolved the neighbour's auto handles: keeping only the new
  // key for undo would not have restored this.
  EXPECT_NE(c.key(1).right_handle, old_neighbour.right_handle);
}

TEST(InsertKeyCommand, EnvironmentChannelNeedsNoDof) {
  Project p = MakeProject();
  const Project after = ExpectExactUndoRedo(
      p, InsertKeyCommand(1, "target.x", ChannelKind::kEnvironment, MakeKey(0.0f, 2.0f)));
  EXPECT_EQ(after.clips[1].FindChannel("target.x", ChannelKind::kEnvironment), 1);
}

TEST(InsertKeyCommand, Failures) {
  ExpectFailure(InsertKeyCommand(2, "knee.rx", ChannelKind::kDof, MakeKey(0.0f, 0.0f)),
                "Insert key: clip 2 does not exist (the project has 2 clips)");
  ExpectFailure(InsertKeyCommand(0, "leg.rx", ChannelKind::kDof, MakeKey(0.0f, 0.0f)),
                "Insert key: character 'hero' has no DOF 'leg.rx'");
  ExpectFailure(InsertKeyCommand(0, "", ChannelKind::kEnvironment, MakeKey(0.0f, 0.0f)),
                "Insert key: the channel has no name");
  ExpectFailure(InsertKeyCommand(0, "knee.rx", ChannelKind::kDof, MakeKey(std::nanf(""), 0.0f)),
                "Insert key: the key is not finite");
}

TEST(SetKeyCommand, MovingPastANeighbourResorts) {
  Project p = MakeProject();
  Key k = p.clips[0].channels[1].curve.key(0);
  k.time = 0.75f;
  k.value = 3.0f;
  const Project after = ExpectExactUndoRedo(p, SetKeyCommand(0, 1, 0, k));
  const Curve& c = after.clips[0].channels[1].curve;
  EXPECT_EQ(KeyTimes(c), (std::vector<float>{0.5f, 0.75f, 1.0f}));
  EXPECT_EQ(c.key(1).value, 3.0f);
}

TEST(SetKeyCommand, Failures) {
  ExpectFailure(SetKeyCommand(0, 5, 0, MakeKey(0.0f, 0.0f)),
                "Set key: clip 'walk' has no channel 5 (it has 3 channels)");
  ExpectFailure(SetKeyCommand(0, 2, 1, MakeKey(0.0f, 0.0f)),
                "Set key: channel 'box.height' of clip 'walk' has no key 1 (it has 1 key)");
  ExpectFailure(SetKeyCommand(-1, 0, 0, MakeKey(0.0f, 0.0f)),
                "Set key: clip -1 does not exist (the project has 2 clips)");
}

TEST(RemoveKeyCommand, RemovesAndRestores) {
  Project p = MakeProject();
  const Project after = ExpectExactUndoRedo(p, RemoveKeyCommand(1, 0, 1));
  EXPECT_EQ(KeyTimes(after.clips[1].channels[0].curve), (std::vector<float>{0.0f, 2.0f}));
  ExpectFailure(RemoveKeyCommand(1, 0, 3),
                "Delete key: channel 'leg.rx' of clip 'stride' has no key 3 (it has 3 keys)");
}

TEST(MoveKeysCommand, ShiftsKeysWithTheirHandles) {
  Project p = MakeProject();
  // Free handles keep their stored positions, so the shift is visible exactly.
  Key k = p.clips[0].channels[0].curve.key(1);
  k.left_type = k.right_type = HandleType::kFree;
  k.left_handle = {0.375f, 0.125f};
  k.right_handle = {0.625f, 0.125f};
  p.clips[0].channels[0].curve.SetKey(1, k);
  const Project after = ExpectExactUndoRedo(p, MoveKeysCommand(0, {{0, 1}, {1, 2}}, 0.25f, 0.5f));
  const Key& moved = after.clips[0].channels[0].curve.key(1);
  EXPECT_EQ(moved.time, 0.75f);
  EXPECT_EQ(moved.value, 0.1f + 0.5f);
  EXPECT_EQ(moved.left_handle, glm::vec2(0.625f, 0.625f));
  EXPECT_EQ(moved.right_handle, glm::vec2(0.875f, 0.625f));
  const Curve& knee = after.clips[0].channels[1].curve;
  EXPECT_EQ(KeyTimes(knee), (std::vector<float>{0.0f, 0.5f, 1.25f}));
  EXPECT_EQ(knee.key(2).value, 0.7f);
  // Untouched channels are untouched.
  EXPECT_EQ(after.clips[0].channels[2], MakeProject().clips[0].channels[2]);
}

TEST(MoveKeysCommand, LandingOnAKeyReplacesIt) {
  Project p = MakeProject();
  const Project after = ExpectExactUndoRedo(p, MoveKeysCommand(0, {{1, 0}}, 0.5f, 0.0f));
  const Curve& knee = after.clips[0].channels[1].curve;
  EXPECT_EQ(KeyTimes(knee), (std::vector<float>{0.5f, 1.0f}));
  EXPECT_EQ(knee.key(0).value, 0.2f);  // the moved key's value, not the replaced 1.0
}

TEST(MoveKeysCommand, Failures) {
  ExpectFailure(MoveKeysCommand(0, {}, 0.1f, 0.0f), "Move keys: no keys selected");
  ExpectFailure(MoveKeysCommand(0, {{0, 1}, {0, 1}}, 0.1f, 0.0f),
                "Move keys: key 1 of channel 0 is listed twice");
  ExpectFailure(MoveKeysCommand(0, {{0, 1}, {1, 7}}, 0.1f, 0.0f),
                "Move keys: channel 'knee.rx' of clip 'walk' has no key 7 (it has 3 keys)");
  ExpectFailure(MoveKeysCommand(0, {{0, 1}}, INFINITY, 0.0f),
                "Move keys: the offset is not finite");
}

TEST(MoveKeysCommand, ConsecutiveDragsMergeIntoOneStep) {
  Project p = MakeProject();
  const Project start = p;
  UndoStack stack;
  const std::vector<KeyRef> selection = {{0, 1}, {1, 1}};
  ASSERT_TRUE(stack.Execute(p, MoveKeysCommand(0, selection, 0.01f, 0.1f), true).ok());
  ASSERT_TRUE(stack.Execute(p, MoveKeysCommand(0, selection, 0.01f, 0.1f), true).ok());
  ASSERT_TRUE(stack.Execute(p, MoveKeysCommand(0, selection, 0.03f, -0.3f), true).ok());
  EXPECT_EQ(stack.size(), 1u);
  EXPECT_EQ(stack.UndoLabel(), "Move Keys");
  const Project dragged = p;
  EXPECT_FLOAT_EQ(dragged.clips[0].channels[1].curve.key(1).time, 0.55f);
  EXPECT_FLOAT_EQ(dragged.clips[0].channels[1].curve.key(1).value, 1.0f - 0.1f);
  ASSERT_TRUE(stack.Undo(p));
  EXPECT_TRUE(p == start);
  ASSERT_TRUE(stack.Redo(p));
  EXPECT_TRUE(p == dragged);  // bit for bit, although 0.01 + 0.01 + 0.03 is not 0.05 in floats
}

TEST(MoveKeysCommand, DoesNotMergeOtherKeysOrWithoutTheFlag) {
  Project p = MakeProject();
  UndoStack stack;
  ASSERT_TRUE(stack.Execute(p, MoveKeysCommand(0, {{0, 1}}, 0.01f, 0.0f), true).ok());
  ASSERT_TRUE(stack.Execute(p, MoveKeysCommand(0, {{1, 1}}, 0.01f, 0.0f), true).ok());  // other key
  EXPECT_EQ(stack.size(), 2u);
  ASSERT_TRUE(stack.Execute(p, MoveKeysCommand(0, {{1, 1}}, 0.01f, 0.0f), false).ok());  // no flag
  EXPECT_EQ(stack.size(), 3u);
  ASSERT_TRUE(
      stack.Execute(p, MoveKeysCommand(1, {{0, 1}}, 0.01f, 0.0f), true).ok());  // other clip
  EXPECT_EQ(stack.size(), 4u);
  ASSERT_TRUE(
      stack
          .Execute(p, SetNodeTransformCommand(0, glm::vec3(1.0f), kNoRotation, glm::vec3(1.0f)),
                   true)
          .ok());  // other kind
  EXPECT_EQ(stack.size(), 5u);
}

TEST(MoveKeysCommand, AnEditAfterUndoDoesNotMerge) {
  Project p = MakeProject();
  UndoStack stack;
  ASSERT_TRUE(stack.Execute(p, MoveKeysCommand(0, {{0, 1}}, 0.01f, 0.0f), true).ok());
  ASSERT_TRUE(stack.Execute(p, MoveKeysCommand(0, {{0, 1}}, 0.01f, 0.0f), false).ok());
  ASSERT_TRUE(stack.Undo(p));
  const Project after_first = p;
  ASSERT_TRUE(stack.Execute(p, MoveKeysCommand(0, {{0, 1}}, 0.02f, 0.0f), true).ok());
  EXPECT_EQ(stack.size(), 2u);
  ASSERT_TRUE(stack.Undo(p));
  EXPECT_TRUE(p == after_first);
}

TEST(SetCurveCommand, ReplacesTheWholeCurve) {
  Project p = MakeProject();
  Curve c({MakeKey(0.0f, 1.0f, Interpolation::kConstant), MakeKey(2.0f, 2.0f)});
  c.set_extrapolation(Extrapolation::kLinear);
  const Project after = ExpectExactUndoRedo(p, SetCurveCommand(1, 0, c));
  EXPECT_EQ(after.clips[1].channels[0].curve, c);
  ExpectFailure(SetCurveCommand(1, 1, c),
                "Set curve: clip 'stride' has no channel 1 (it has 1 channel)");
}

// ---- Clips ----

TEST(AddClipCommand, AppendsAndUndoRemoves) {
  Project p = MakeProject();
  Clip jump;
  jump.name = "jump";
  jump.character = "hero";
  jump.GetOrAddChannel("hips.ty").curve = ThreeKeys(0.0f, 0.5f, 0.0f);
  const Project after = ExpectExactUndoRedo(p, AddClipCommand(jump));
  ASSERT_EQ(after.clips.size(), 3u);
  EXPECT_EQ(after.clips[2], jump);
}

TEST(AddClipCommand, Failures) {
  Clip c;
  c.name = "walk";
  c.character = "hero";
  ExpectFailure(AddClipCommand(c), "Add clip: a clip named 'walk' already exists");
  c.name = "";
  ExpectFailure(AddClipCommand(c), "Add clip: the clip has no name");
  c.name = "run";
  c.character = "nobody";
  c.GetOrAddChannel("hips.ty");
  ExpectFailure(AddClipCommand(c), "Add clip: clip 'run': character 'nobody' is not in the scene");
  c.character = "walker";
  ExpectFailure(
      AddClipCommand(c),
      "Add clip: clip \"run\" channel 0 (\"hips.ty\"): no such DOF in skeleton of \"walker\"");
}

TEST(RemoveClipCommand, TakesItsStripsAlongAndUndoRestoresBoth) {
  Project p = MakeProject();
  const Project after = ExpectExactUndoRedo(p, RemoveClipCommand(0));
  ASSERT_EQ(after.clips.size(), 1u);
  EXPECT_EQ(after.clips[0].name, "stride");
  EXPECT_TRUE(after.timeline.tracks[0].strips.empty());
  EXPECT_EQ(after.timeline.tracks[1].strips.size(), 1u);
  ExpectFailure(RemoveClipCommand(2),
                "Delete clip: clip 2 does not exist (the project has 2 clips)");
}

TEST(SetClipPropertiesCommand, RenameFollowsIntoStrips) {
  Project p = MakeProject();
  const Project after =
      ExpectExactUndoRedo(p, SetClipPropertiesCommand(0, "stroll", 1.5f, 24.0f, false));
  const Clip& c = after.clips[0];
  EXPECT_EQ(c.name, "stroll");
  EXPECT_EQ(c.duration, 1.5f);
  EXPECT_EQ(c.frame_rate, 24.0f);
  EXPECT_FALSE(c.loop);
  EXPECT_EQ(c.channels, MakeProject().clips[0].channels);
  EXPECT_EQ(after.timeline.tracks[0].strips[0].clip, "stroll");
  EXPECT_EQ(after.timeline.tracks[0].strips[1].clip, "stroll");
  EXPECT_EQ(after.timeline.tracks[1].strips[0].clip, "stride");
}

TEST(SetClipPropertiesCommand, Failures) {
  ExpectFailure(SetClipPropertiesCommand(0, "stride", 1.0f, 30.0f, true),
                "Clip properties: a clip named 'stride' already exists");
  ExpectFailure(SetClipPropertiesCommand(0, "", 1.0f, 30.0f, true),
                "Clip properties: the clip needs a name");
  ExpectFailure(
      SetClipPropertiesCommand(0, "walk", 0.0f, 30.0f, true),
      "Clip properties: clip \"walk\": duration must be a positive number of seconds, got 0");
}

TEST(SetClipPropertiesCommand, ScrubbingMergesButRenamingDoesNot) {
  Project p = MakeProject();
  const Project start = p;
  UndoStack stack;
  ASSERT_TRUE(stack.Execute(p, SetClipPropertiesCommand(0, "walk", 1.1f, 30.0f, true), true).ok());
  ASSERT_TRUE(stack.Execute(p, SetClipPropertiesCommand(0, "walk", 1.2f, 30.0f, true), true).ok());
  EXPECT_EQ(stack.size(), 1u);
  ASSERT_TRUE(stack.Execute(p, SetClipPropertiesCommand(0, "amble", 1.2f, 30.0f, true), true).ok());
  ASSERT_TRUE(stack.Execute(p, SetClipPropertiesCommand(0, "amble", 1.3f, 30.0f, true), true).ok());
  EXPECT_EQ(stack.size(), 3u);
  while (stack.Undo(p)) {
  }
  EXPECT_TRUE(p == start);
}

// ---- Scene ----

TEST(SetNodeTransformCommand, SetsAndRestores) {
  Project p = MakeProject();
  const glm::quat r = glm::angleAxis(0.5f, glm::vec3(0.0f, 1.0f, 0.0f));
  const Project after =
      ExpectExactUndoRedo(p, SetNodeTransformCommand(2, {1.0f, 2.0f, 3.0f}, r, glm::vec3(2.0f)));
  EXPECT_EQ(after.scene.nodes[2].position, glm::vec3(1.0f, 2.0f, 3.0f));
  EXPECT_EQ(after.scene.nodes[2].rotation, r);
  EXPECT_EQ(after.scene.nodes[2].scale, glm::vec3(2.0f));
  ExpectFailure(SetNodeTransformCommand(4, glm::vec3(0.0f), r, glm::vec3(1.0f)),
                "Transform: node 4 does not exist (the scene has 4 nodes)");
  ExpectFailure(SetNodeTransformCommand(0, glm::vec3(0.0f), glm::quat(2.0f, 0.0f, 0.0f, 0.0f),
                                        glm::vec3(1.0f)),
                "Transform: the rotation is not a unit quaternion");
}

TEST(SetDofDefaultCommand, SetsWithinLimits) {
  Project p = MakeProject();
  const Project after = ExpectExactUndoRedo(p, SetDofDefaultCommand(0, 3, 1.25f));
  EXPECT_EQ(after.scene.characters[0].skeleton.dof(3).default_value, 1.25f);
  ExpectFailure(SetDofDefaultCommand(0, 3, 3.0f),
                "Set rest value: value 3 lies outside the limits [-0.1, 2.5] of DOF 'knee.rx'");
  ExpectFailure(SetDofDefaultCommand(1, 2, 0.0f),
                "Set rest value: character 'walker' has no DOF 2 (it has 2 DOFs)");
  ExpectFailure(SetDofDefaultCommand(2, 0, 0.0f),
                "Set rest value: character 2 does not exist (the scene has 2 characters)");
}

// ---- Timeline ----

ClipStrip StripOf(const std::string& clip, float start) {
  ClipStrip s;
  s.clip = clip;
  s.start = start;
  return s;
}

TEST(AddStripCommand, InsertsSortedByStart) {
  Project p = MakeProject();
  const Project after = ExpectExactUndoRedo(p, AddStripCommand(0, StripOf("stride", 1.0f)));
  const auto& strips = after.timeline.tracks[0].strips;
  ASSERT_EQ(strips.size(), 3u);
  EXPECT_EQ(strips[1].clip, "stride");
  EXPECT_EQ(strips[0].start, 0.0f);
  EXPECT_EQ(strips[2].start, 1.5f);
  ExpectFailure(AddStripCommand(0, StripOf("run", 0.0f)), "Add strip: clip 'run' does not exist");
  ExpectFailure(AddStripCommand(3, StripOf("walk", 0.0f)),
                "Add strip: timeline track 3 does not exist (the timeline has 2 tracks)");
  ClipStrip bad = StripOf("walk", 0.0f);
  bad.length = -1.0f;
  ExpectFailure(AddStripCommand(0, bad), "Add strip: strip of clip 'walk': length -1 must be > 0");
}

TEST(SetStripCommand, ResortsAndRestoresTheOrder) {
  Project p = MakeProject();
  ClipStrip moved = p.timeline.tracks[0].strips[0];
  moved.start = 3.0f;
  moved.speed = 0.5f;
  const Project after = ExpectExactUndoRedo(p, SetStripCommand(0, 0, moved));
  const auto& strips = after.timeline.tracks[0].strips;
  EXPECT_EQ(strips[0].start, 1.5f);
  EXPECT_EQ(strips[1], moved);
  ExpectFailure(SetStripCommand(1, 1, moved),
                "Edit strip: timeline track 'walker' has no strip 1 (it has 1 strip)");
}

TEST(SetStripCommand, DraggingPastANeighbourMergesExactly) {
  Project p = MakeProject();
  const Project start = p;
  UndoStack stack;
  ClipStrip s = p.timeline.tracks[0].strips[0];
  int index = 0;
  for (float t : {0.5f, 1.0f, 1.75f, 2.5f}) {  // passes the strip at 1.5 on the way
    s.start = t;
    ASSERT_TRUE(stack.Execute(p, SetStripCommand(0, index, s), true).ok());
    index = p.timeline.tracks[0].strips[0].start == t ? 0 : 1;
  }
  EXPECT_EQ(stack.size(), 1u);
  const Project dragged = p;
  EXPECT_EQ(dragged.timeline.tracks[0].strips[1].start, 2.5f);
  ASSERT_TRUE(stack.Undo(p));
  EXPECT_TRUE(p == start);
  ASSERT_TRUE(stack.Redo(p));
  EXPECT_TRUE(p == dragged);
}

TEST(RemoveStripCommand, RemovesAndRestores) {
  Project p = MakeProject();
  const Project after = ExpectExactUndoRedo(p, RemoveStripCommand(0, 0));
  ASSERT_EQ(after.timeline.tracks[0].strips.size(), 1u);
  EXPECT_EQ(after.timeline.tracks[0].strips[0].start, 1.5f);
  ExpectFailure(RemoveStripCommand(0, 2),
                "Delete strip: timeline track 'hero main' has no strip 2 (it has 2 strips)");
}

TEST(AddTrackCommand, AppendsAndRemoves) {
  Project p = MakeProject();
  Track t;
  t.name = "layer";
  t.character = "hero";
  t.weight = 0.5f;
  t.strips = {StripOf("walk", 0.0f), StripOf("walk", 2.0f)};
  const Project after = ExpectExactUndoRedo(p, AddTrackCommand(t));
  ASSERT_EQ(after.timeline.tracks.size(), 3u);
  EXPECT_EQ(after.timeline.tracks[2], t);
  Track bad = t;
  bad.character = "ghost";
  ExpectFailure(AddTrackCommand(bad), "Add track: character 'ghost' is not in the scene");
  bad = t;
  bad.weight = 2.0f;
  ExpectFailure(AddTrackCommand(bad), "Add track: weight 2 must lie in [0, 1]");
  bad = t;
  std::swap(bad.strips[0], bad.strips[1]);
  ExpectFailure(AddTrackCommand(bad), "Add track: strips must be sorted by start (strip 1)");
}

TEST(RemoveTrackCommand, RemovesAndRestores) {
  Project p = MakeProject();
  const Project after = ExpectExactUndoRedo(p, RemoveTrackCommand(0));
  ASSERT_EQ(after.timeline.tracks.size(), 1u);
  EXPECT_EQ(after.timeline.tracks[0].name, "walker");
  ExpectFailure(RemoveTrackCommand(2),
                "Delete track: timeline track 2 does not exist (the timeline has 2 tracks)");
}

TEST(SetTrackPropertiesCommand, SetsAndRestores) {
  Project p = MakeProject();
  const Project after = ExpectExactUndoRedo(p, SetTrackPropertiesCommand(1, "legs", 0.25f, true));
  const Track& t = after.timeline.tracks[1];
  EXPECT_EQ(t.name, "legs");
  EXPECT_EQ(t.weight, 0.25f);
  EXPECT_TRUE(t.mute);
  ExpectFailure(SetTrackPropertiesCommand(1, "legs", -0.5f, false),
                "Track properties: weight -0.5 must lie in [0, 1]");
}

TEST(SetTimelineRangeCommand, SetsAndRestores) {
  Project p = MakeProject();
  const Project after =
      ExpectExactUndoRedo(p, SetTimelineRangeCommand(1.0f, 9.0f, 24.0f, PlayMode::kPingPong));
  EXPECT_EQ(after.timeline.start, 1.0f);
  EXPECT_EQ(after.timeline.end, 9.0f);
  EXPECT_EQ(after.timeline.frame_rate, 24.0f);
  EXPECT_EQ(after.timeline.mode, PlayMode::kPingPong);
  ExpectFailure(SetTimelineRangeCommand(2.0f, 2.0f, 24.0f, PlayMode::kOnce),
                "Timeline range: the range [2, 2] needs end > start");
  ExpectFailure(SetTimelineRangeCommand(0.0f, 2.0f, 0.0f, PlayMode::kOnce),
                "Timeline range: frame rate 0 must be > 0");
}

// ---- Macro ----

TEST(MacroCommand, IsOneStep) {
  Project p = MakeProject();
  std::vector<std::unique_ptr<Command>> steps;
  steps.push_back(InsertKeyCommand(0, "hips.tx", ChannelKind::kDof, MakeKey(0.0f, 1.0f)));
  steps.push_back(InsertKeyCommand(0, "hips.tx", ChannelKind::kDof, MakeKey(1.0f, 2.0f)));
  steps.push_back(SetDofDefaultCommand(0, 0, 0.5f));
  const Project after = ExpectExactUndoRedo(p, MacroCommand("Key Hips", std::move(steps)));
  EXPECT_EQ(after.clips[0].channels[3].curve.KeyCount(), 2);
  EXPECT_EQ(after.scene.characters[0].skeleton.dof(0).default_value, 0.5f);
}

TEST(MacroCommand, AFailingStepUndoesTheOthers) {
  std::vector<std::unique_ptr<Command>> steps;
  steps.push_back(InsertKeyCommand(0, "hips.tx", ChannelKind::kDof, MakeKey(0.0f, 1.0f)));
  steps.push_back(RemoveClipCommand(1));
  steps.push_back(SetDofDefaultCommand(0, 0, 50.0f));
  ExpectFailure(MacroCommand("Key Hips", std::move(steps)),
                "Key Hips (step 3 of 3): Set rest value: value 50 lies outside the limits [-5, 5] "
                "of DOF 'hips.tx'");
  ExpectFailure(MacroCommand("Nothing", {}), "Nothing: nothing to do");
}

// ---- UndoStack ----

TEST(UndoStack, LabelsRevisionAndRedoHistory) {
  Project p = MakeProject();
  UndoStack stack;
  EXPECT_EQ(stack.UndoLabel(), "");
  EXPECT_EQ(stack.RedoLabel(), "");
  EXPECT_FALSE(stack.Undo(p));
  EXPECT_FALSE(stack.Redo(p));
  EXPECT_EQ(stack.revision(), 0u);
  ASSERT_TRUE(
      stack.Execute(p, InsertKeyCommand(0, "knee.rx", ChannelKind::kDof, MakeKey(0.25f, 1.0f)))
          .ok());
  ASSERT_TRUE(stack.Execute(p, RemoveStripCommand(0, 1)).ok());
  EXPECT_EQ(stack.revision(), 2u);
  EXPECT_EQ(stack.UndoLabel(), "Delete Strip");
  ASSERT_TRUE(stack.Undo(p));
  EXPECT_EQ(stack.UndoLabel(), "Insert Key knee.rx");
  EXPECT_EQ(stack.RedoLabel(), "Delete Strip");
  EXPECT_TRUE(stack.CanRedo());
  EXPECT_EQ(stack.revision(), 3u);
  // A new edit drops the redo history.
  ASSERT_TRUE(stack.Execute(p, SetDofDefaultCommand(0, 3, 0.5f)).ok());
  EXPECT_FALSE(stack.CanRedo());
  EXPECT_EQ(stack.size(), 2u);
  EXPECT_EQ(stack.revision(), 4u);
  // A failed edit does not drop it, nor count.
  ASSERT_TRUE(stack.Undo(p));
  EXPECT_FALSE(stack.Execute(p, RemoveStripCommand(7, 0)).ok());
  EXPECT_TRUE(stack.CanRedo());
  EXPECT_EQ(stack.revision(), 5u);
  stack.Clear();
  EXPECT_FALSE(stack.CanUndo());
  EXPECT_FALSE(stack.CanRedo());
  EXPECT_EQ(stack.size(), 0u);
}

TEST(UndoStack, MaxDepthDropsTheOldest) {
  Project p = MakeProject();
  UndoStack stack(3);
  std::vector<Project> states = {p};
  for (int i = 1; i <= 5; ++i) {
    ASSERT_TRUE(stack.Execute(p, SetDofDefaultCommand(0, 0, 0.5f * i)).ok());
    states.push_back(p);
  }
  EXPECT_EQ(stack.size(), 3u);
  for (int i = 4; i >= 2; --i) {
    ASSERT_TRUE(stack.Undo(p));
    EXPECT_TRUE(p == states[i]);
  }
  EXPECT_FALSE(stack.Undo(p));
  EXPECT_TRUE(p == states[2]);  // the two oldest steps are gone for good
  while (stack.Redo(p)) {
  }
  EXPECT_TRUE(p == states[5]);
}

// ---- 10,000 random steps ----

class RandomEdits {
 public:
  explicit RandomEdits(uint32_t seed) : rng_(seed) {}

  static constexpr int kKinds = 18;
  static const char* KindName(int kind) {
    static const char* const kNames[kKinds] = {
        "InsertKey",        "SetKey",        "RemoveKey",   "MoveKeys",
        "SetCurve",         "AddClip",       "RemoveClip",  "SetClipProperties",
        "SetNodeTransform", "SetDofDefault", "AddStrip",    "SetStrip",
        "RemoveStrip",      "AddTrack",      "RemoveTrack", "SetTrackProperties",
        "SetTimelineRange", "Macro"};
    return kNames[kind];
  }

  int Kind() {
    // Removals of whole clips / tracks are rarer than additions, so the
    // project neither empties nor explodes.
    static constexpr int kWeights[kKinds] = {10, 8, 6, 10, 4, 2, 2, 5, 4,
                                             4,  4, 5, 3,  1, 1, 3, 3, 3};
    // Half the time, a successful slider-like edit continues as a drag.
    if (drag_kind_ >= 0 && Chance(0.5)) return drag_kind_;
    std::discrete_distribution<int> d(std::begin(kWeights), std::end(kWeights));
    return d(rng_);
  }

  // A command of `kind` against `p`, now and then with an invalid index or
  // value. Sets *merge for the kinds that merge.
  std::unique_ptr<Command> Make(int kind, const Project& p, bool* merge) {
    *merge = false;
    switch (kind) {
      case 0: {
        const int clip = Index(p.clips.size());
        std::string target = "box.height";
        ChannelKind ck = ChannelKind::kEnvironment;
        if (clip >= 0 && clip < static_cast<int>(p.clips.size()) && Chance(0.8)) {
          const Skeleton* s = p.SkeletonFor(p.clips[clip]);
          if (s != nullptr && s->DofCount() > 0) {
            target = s->dof(Uniform(0, s->DofCount() - 1)).name;
            ck = ChannelKind::kDof;
          }
        }
        if (Chance(0.05)) {
          target = "nope.rx";
          ck = ChannelKind::kDof;
        }
        return InsertKeyCommand(clip, target, ck, RandomKey());
      }
      case 1: {
        int clip, channel, key;
        PickKey(p, &clip, &channel, &key);
        return SetKeyCommand(clip, channel, key, RandomKey());
      }
      case 2: {
        int clip, channel, key;
        PickKey(p, &clip, &channel, &key);
        return RemoveKeyCommand(clip, channel, key);
      }
      case 3: {
        if (last_move_ok_ && Chance(0.6)) {
          *merge = true;
          return MoveKeysCommand(last_move_clip_, last_move_keys_, Value(-0.05f, 0.05f),
                                 Value(-0.1f, 0.1f));
        }
        int clip, channel, key;
        PickKey(p, &clip, &channel, &key);
        std::vector<KeyRef> refs = {{channel, key}};
        if (Chance(0.5)) {
          int c2, ch2, k2;
          PickKey(p, &c2, &ch2, &k2);
          refs.push_back({ch2, k2});  // may name another clip's key, or repeat: then it fails
        }
        pending_move_clip_ = clip;
        pending_move_keys_ = refs;
        *merge = Chance(0.5);
        return MoveKeysCommand(clip, refs, Value(-0.3f, 0.3f), Value(-0.5f, 0.5f));
      }
      case 4: {
        int clip, channel, key;
        PickKey(p, &clip, &channel, &key);
        std::vector<Key> keys;
        const int n = Uniform(0, 4);
        for (int i = 0; i < n; ++i) keys.push_back(RandomKey());
        Curve c(std::move(keys));
        c.set_extrapolation(static_cast<Extrapolation>(Uniform(0, 2)));
        return SetCurveCommand(clip, channel, std::move(c));
      }
      case 5: {
        Clip clip;
        clip.name = Chance(0.1) ? "walk" : "clip" + std::to_string(Uniform(0, 7));
        clip.character = Chance(0.5) ? "hero" : "walker";
        clip.duration = Chance(0.05) ? 0.0f : Value(0.5f, 3.0f);
        clip.loop = Chance(0.5);
        const Skeleton& s = p.scene.characters[clip.character == "hero" ? 0 : 1].skeleton;
        clip.GetOrAddChannel(s.dof(Uniform(0, s.DofCount() - 1)).name).curve =
            Curve({RandomKey(), RandomKey()});
        return AddClipCommand(std::move(clip));
      }
      case 6:
        return RemoveClipCommand(Index(p.clips.size()));
      case 7: {
        const bool drag = Continuing(kind, merge);
        const int clip = drag ? drag_a_ : Index(p.clips.size());
        pending_a_ = clip;
        std::string name = "clip" + std::to_string(Uniform(0, 7));
        if (clip >= 0 && clip < static_cast<int>(p.clips.size()) && (drag || Chance(0.7)))
          name = p.clips[clip].name;
        return SetClipPropertiesCommand(clip, name, Chance(0.05) ? -1.0f : Value(0.5f, 3.0f),
                                        Chance(0.5) ? 30.0f : 24.0f, Chance(0.5));
      }
      case 8: {
        glm::quat r =
            glm::normalize(glm::quat(Value(-1, 1), Value(-1, 1), Value(-1, 1), Value(-1, 1)));
        if (Chance(0.05)) r = glm::quat(0.5f, 0.0f, 0.0f, 0.0f);
        const int node = Continuing(kind, merge) ? drag_a_ : Index(p.scene.nodes.size());
        pending_a_ = node;
        return SetNodeTransformCommand(node, glm::vec3(Value(-2, 2), Value(0, 2), Value(-2, 2)), r,
                                       glm::vec3(Value(0.5f, 2.0f)));
      }
      case 9: {
        const bool drag = Continuing(kind, merge);
        const int character = drag ? drag_a_ : Index(p.scene.characters.size());
        int dof = drag ? drag_b_ : 0;
        float value = Value(-0.5f, 0.5f);
        if (!drag && character >= 0 && character < static_cast<int>(p.scene.characters.size())) {
          const Skeleton& s = p.scene.characters[character].skeleton;
          dof = Index(static_cast<size_t>(s.DofCount()));
        }
        if (Chance(0.05)) value = 100.0f;
        pending_a_ = character;
        pending_b_ = dof;
        return SetDofDefaultCommand(character, dof, value);
      }
      case 10:
        return AddStripCommand(Index(p.timeline.tracks.size()), RandomStrip(p));
      case 11: {
        const int track = Index(p.timeline.tracks.size());
        int strip = 0;
        if (track >= 0 && track < static_cast<int>(p.timeline.tracks.size())) {
          strip = Index(p.timeline.tracks[track].strips.size());
        }
        *merge = Chance(0.5);
        return SetStripCommand(track, strip, RandomStrip(p));
      }
      case 12: {
        const int track = Index(p.timeline.tracks.size());
        int strip = 0;
        if (track >= 0 && track < static_cast<int>(p.timeline.tracks.size())) {
          strip = Index(p.timeline.tracks[track].strips.size());
        }
        return RemoveStripCommand(track, strip);
      }
      case 13: {
        Track t;
        t.name = "track" + std::to_string(Uniform(0, 9));
        t.character = Chance(0.05) ? "ghost" : (Chance(0.5) ? "hero" : "walker");
        t.weight = Value(0.0f, 1.0f);
        if (Chance(0.5)) t.strips.push_back(RandomStrip(p));
        return AddTrackCommand(std::move(t));
      }
      case 14:
        return RemoveTrackCommand(Index(p.timeline.tracks.size()));
      case 15: {
        const int track = Continuing(kind, merge) ? drag_a_ : Index(p.timeline.tracks.size());
        pending_a_ = track;
        return SetTrackPropertiesCommand(track, "t" + std::to_string(Uniform(0, 5)),
                                         Chance(0.05) ? 1.5f : Value(0.0f, 1.0f), Chance(0.3));
      }
      case 16: {
        const float start = Value(-1.0f, 1.0f);
        Continuing(kind, merge);  // the range has no target: any range edit continues a drag
        return SetTimelineRangeCommand(start, Chance(0.05) ? start : start + Value(0.5f, 8.0f),
                                       Chance(0.5) ? 30.0f : 60.0f,
                                       static_cast<PlayMode>(Uniform(0, 2)));
      }
      default: {
        std::vector<std::unique_ptr<Command>> steps;
        const int n = Uniform(1, 3);
        for (int i = 0; i < n; ++i) {
          bool ignored = false;
          // Sub-steps are made against the state before the macro, so later
          // ones may address things earlier ones moved, and then fail.
          steps.push_back(Make(Uniform(0, kKinds - 2), p, &ignored));
        }
        last_move_ok_ = false;  // sub-steps do not count as the last move
        return MacroCommand("Macro", std::move(steps));
      }
    }
  }

  // Records the outcome, so that the next move may continue a successful one.
  void Outcome(int kind, bool ok) {
    const bool draggable =
        kind == 3 || kind == 7 || kind == 8 || kind == 9 || kind == 15 || kind == 16;
    drag_kind_ = ok && draggable ? kind : -1;
    drag_a_ = pending_a_;
    drag_b_ = pending_b_;
    if (kind == 3 && ok) {
      if (!pending_move_keys_.empty()) {
        last_move_clip_ = pending_move_clip_;
        last_move_keys_ = pending_move_keys_;
      }
      last_move_ok_ = true;
    } else {
      last_move_ok_ = false;
    }
    pending_move_keys_.clear();
  }

  int Uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool Chance(double p) { return std::bernoulli_distribution(p)(rng_); }

 private:
  float Value(float lo, float hi) {
    // Half the values on a 1/16 grid, so keys land on each other's times.
    if (Chance(0.5))
      return std::round(std::uniform_real_distribution<float>(lo, hi)(rng_) * 16.0f) / 16.0f;
    return std::uniform_real_distribution<float>(lo, hi)(rng_);
  }

  // An index into n things, now and then out of range.
  int Index(size_t n) {
    if (n == 0 || Chance(0.04)) return Chance(0.5) ? -1 : static_cast<int>(n);
    return Uniform(0, static_cast<int>(n) - 1);
  }

  Key RandomKey() {
    Key k =
        MakeKey(Value(-0.5f, 2.5f), Value(-1.0f, 1.0f), static_cast<Interpolation>(Uniform(0, 3)));
    k.easing =
        Easing{static_cast<EasingFamily>(Uniform(0, 10)), static_cast<EasingMode>(Uniform(0, 2))};
    k.left_type = static_cast<HandleType>(Uniform(0, 4));
    k.right_type = static_cast<HandleType>(Uniform(0, 4));
    k.left_handle = {k.time - Value(0.0f, 0.3f), k.value + Value(-0.5f, 0.5f)};
    k.right_handle = {k.time + Value(0.0f, 0.3f), k.value + Value(-0.5f, 0.5f)};
    if (Chance(0.02)) k.value = std::nanf("");
    return k;
  }

  ClipStrip RandomStrip(const Project& p) {
    ClipStrip s;
    s.clip = p.clips.empty() || Chance(0.05)
                 ? "missing"
                 : p.clips[Uniform(0, static_cast<int>(p.clips.size()) - 1)].name;
    s.start = Value(-1.0f, 6.0f);
    s.offset = Value(0.0f, 1.0f);
    s.length = Chance(0.05) ? 0.0f : Value(0.25f, 3.0f);
    s.speed = Value(0.5f, 2.0f);
    s.blend_in = Value(0.0f, 0.5f);
    s.blend_out = Value(0.0f, 0.5f);
    s.loop_clip = Chance(0.5);
    return s;
  }

  // A (clip, channel, key) triple, valid most of the time.
  void PickKey(const Project& p, int* clip, int* channel, int* key) {
    *clip = Index(p.clips.size());
    *channel = 0;
    *key = 0;
    if (*clip < 0 || *clip >= static_cast<int>(p.clips.size())) return;
    const Clip& c = p.clips[*clip];
    *channel = Index(c.channels.size());
    if (*channel < 0 || *channel >= static_cast<int>(c.channels.size())) return;
    *key = Index(static_cast<size_t>(c.channels[*channel].curve.KeyCount()));
  }

  // True when this edit continues the last successful one of its kind (a
  // drag): it then addresses the same thing and asks to merge.
  bool Continuing(int kind, bool* merge) {
    const bool drag = drag_kind_ == kind;
    *merge = drag || Chance(0.3);
    return drag;
  }

  std::mt19937 rng_;
  int drag_kind_ = -1;
  int drag_a_ = 0;
  int drag_b_ = 0;
  int pending_a_ = 0;
  int pending_b_ = 0;
  bool last_move_ok_ = false;
  int last_move_clip_ = 0;
  std::vector<KeyRef> last_move_keys_;
  int pending_move_clip_ = 0;
  std::vector<KeyRef> pending_move_keys_;
};

// Drives `steps` random edit / undo / redo steps, mirroring the stack with a
// list of whole-project snapshots: history[i] is the project after the first
// i commands still on the stack, cursor the number applied.
struct RandomRun {
  std::vector<int> ok_by_kind = std::vector<int>(RandomEdits::kKinds, 0);
  std::vector<int> failed_by_kind = std::vector<int>(RandomEdits::kKinds, 0);
  int merges = 0;
  int undos = 0;
  int redos = 0;
};

// Without allow_merge every command is executed with merge = false, so that
// at the depth limit a push (which drops the oldest step) cannot be mistaken
// for a merge.
void RunRandomSteps(uint32_t seed, int steps, size_t max_depth, bool allow_merge, Project& p,
                    UndoStack& stack, std::vector<Project>& history, size_t& cursor,
                    RandomRun& run) {
  RandomEdits edits(seed);
  for (int step = 0; step < steps; ++step) {
    const int action = edits.Uniform(0, 99);
    if (action < 22) {
      const bool did = stack.Undo(p);
      ASSERT_EQ(did, cursor > 0) << "step " << step;
      if (did) {
        --cursor;
        ++run.undos;
      }
      edits.Outcome(-1, false);
    } else if (action < 35) {
      const bool did = stack.Redo(p);
      ASSERT_EQ(did, cursor + 1 < history.size()) << "step " << step;
      if (did) {
        ++cursor;
        ++run.redos;
      }
      edits.Outcome(-1, false);
    } else {
      const int kind = edits.Kind();
      bool merge = false;
      std::unique_ptr<Command> command = edits.Make(kind, p, &merge);
      const size_t size_before = stack.size();
      const Status s = stack.Execute(p, std::move(command), merge && allow_merge);
      edits.Outcome(kind, s.ok());
      if (!s.ok()) {
        ++run.failed_by_kind[kind];
        ASSERT_FALSE(s.message().empty());
        ASSERT_EQ(stack.size(), size_before) << "step " << step << ": " << s.message();
        ASSERT_TRUE(p == history[cursor])
            << "step " << step << ": failed " << RandomEdits::KindName(kind)
            << " changed the project: " << s.message();
        continue;
      }
      ++run.ok_by_kind[kind];
      history.resize(cursor + 1);
      // Merged when the stack did not grow past the applied commands.
      if (allow_merge && stack.size() == cursor) {
        ++run.merges;
        history[cursor] = p;
      } else {
        history.push_back(p);
        ++cursor;
      }
      if (history.size() > max_depth + 1) {
        const size_t drop = history.size() - (max_depth + 1);
        history.erase(history.begin(), history.begin() + static_cast<std::ptrdiff_t>(drop));
        cursor -= drop;
      }
      ASSERT_EQ(stack.size(), cursor);
      const Status valid = p.Validate();
      ASSERT_TRUE(valid.ok()) << "step " << step << " after " << RandomEdits::KindName(kind) << ": "
                              << valid.message();
    }
    ASSERT_TRUE(p == history[cursor]) << "step " << step;
    ASSERT_EQ(stack.CanUndo(), cursor > 0);
    ASSERT_EQ(stack.CanRedo(), cursor + 1 < history.size());
  }
}

TEST(UndoStackRandom, TenThousandStepsEndExactlyAtTheStart) {
  const Project start = MakeProject();
  ASSERT_TRUE(start.Validate().ok()) << start.Validate().message();
  Project p = start;
  UndoStack stack(100000);
  std::vector<Project> history = {p};
  size_t cursor = 0;
  RandomRun run;
  RunRandomSteps(20240611u, 10000, 100000, true, p, stack, history, cursor, run);
  if (HasFatalFailure()) return;

  // Every kind of command ran, succeeded and (where it can) failed.
  for (int k = 0; k < RandomEdits::kKinds; ++k) {
    EXPECT_GE(run.ok_by_kind[k], 10) << RandomEdits::KindName(k);
    EXPECT_GE(run.failed_by_kind[k], 1) << RandomEdits::KindName(k);
  }
  EXPECT_GE(run.merges, 300);
  std::printf("random run: %d merges, %d undos, %d redos, %zu steps on the stack\n", run.merges,
              run.undos, run.redos, stack.size());
  for (int k = 0; k < RandomEdits::kKinds; ++k) {
    std::printf("  %-20s ok %4d  failed %4d\n", RandomEdits::KindName(k), run.ok_by_kind[k],
                run.failed_by_kind[k]);
  }
  EXPECT_GE(run.undos, 1000);
  EXPECT_GE(run.redos, 300);

  // Undo everything: exactly the start. Redo everything: exactly the state
  // before the undos, and every state on the way matches its snapshot.
  while (stack.CanRedo()) ASSERT_TRUE(stack.Redo(p));
  const Project end = p;
  ASSERT_TRUE(end == history.back());
  size_t undone = 0;
  while (stack.Undo(p)) {
    ++undone;
    ASSERT_TRUE(p == history[history.size() - 1 - undone]);
  }
  EXPECT_EQ(undone, history.size() - 1);
  EXPECT_TRUE(p == start);
  while (stack.Redo(p)) {
  }
  EXPECT_TRUE(p == end);
}

TEST(UndoStackRandom, WithASmallDepthTheOldestKeptStateIsTheFloor) {
  const Project start = MakeProject();
  Project p = start;
  UndoStack stack(16);
  std::vector<Project> history = {p};
  size_t cursor = 0;
  RandomRun run;
  RunRandomSteps(99u, 2000, 16, false, p, stack, history, cursor, run);
  if (HasFatalFailure()) return;
  EXPECT_EQ(history.size(), stack.size() + 1);
  while (stack.Undo(p)) {
  }
  EXPECT_TRUE(p == history.front());
  EXPECT_FALSE(p == start);  // 2000 steps later the start is out of reach
}

}  // namespace
}  // namespace kinevo::core

// ---------------------------------------------------------------------------
// Modifier stacks, baking and Feel

namespace kinevo::core {
namespace {

std::vector<Modifier> NoiseStack() {
  return {{NoiseModifier{0.2f, 0.1f, 0.0f, 3}}};
}

TEST(SetModifiersCommand, SetsTheStackWithExactUndoAndMergesUnderOneLabel) {
  Project p = MakeProject();
  const Project before = p;
  UndoStack stack;
  ASSERT_TRUE(stack.Execute(p, SetModifiersCommand(0, 1, NoiseStack(), "Add Noise")).ok());
  EXPECT_EQ(p.clips[0].channels[1].modifiers, NoiseStack());
  std::vector<Modifier> louder = NoiseStack();
  std::get<NoiseModifier>(louder[0].params).amplitude = 0.5f;
  ASSERT_TRUE(stack.Execute(p, SetModifiersCommand(0, 1, louder, "Edit Noise"), true).ok());
  louder[0].muted = true;
  ASSERT_TRUE(stack.Execute(p, SetModifiersCommand(0, 1, louder, "Edit Noise"), true).ok());
  EXPECT_EQ(stack.size(), 2u);  // add, then one drag
  EXPECT_EQ(stack.UndoLabel(), "Edit Noise");
  stack.Undo(p);
  EXPECT_EQ(p.clips[0].channels[1].modifiers, NoiseStack());
  stack.Undo(p);
  EXPECT_TRUE(p == before);
}

TEST(SetModifiersCommand, Failures) {
  ExpectFailure(SetModifiersCommand(0, 7, NoiseStack(), "Add Noise"),
                "Modifiers: clip 'walk' has no channel 7 (it has 3 channels)");
  ExpectFailure(SetModifiersCommand(0, 0, {{SteppedModifier{0.0f, 0.0f}}}, "Add Stepped"),
                "Modifiers: modifier 0 (stepped): step must be >= 1 frame");
  ExpectFailure(SetModifiersCommand(0, 0, std::vector<Modifier>(65, {CyclesModifier{}}), "x"),
                "Modifiers: 65 modifiers exceed the limit of 64");
}

TEST(BakeModifiersCommand, BakesWithinTheToleranceAndUndoRestoresKeysAndStack) {
  Project p = MakeProject();
  UndoStack stack;
  ASSERT_TRUE(stack.Execute(p, SetModifiersCommand(0, 1, NoiseStack(), "Add Noise")).ok());
  const Project modified = p;
  const Channel ch = p.clips[0].channels[1];
  ASSERT_TRUE(stack.Execute(p, BakeModifiersCommand(0, 1)).ok());
  const Channel& baked = p.clips[0].channels[1];
  EXPECT_TRUE(baked.modifiers.empty());
  for (int f = 0; f < p.clips[0].FrameCount(); ++f) {
    const float t = f / p.clips[0].frame_rate;
    EXPECT_NEAR(baked.curve.Evaluate(t), EvaluateChannel(ch, p.clips[0].frame_rate, t), 1e-4f);
  }
  stack.Undo(p);
  EXPECT_TRUE(p == modified);
  ExpectFailure(BakeModifiersCommand(0, 1), "Bake modifiers: channel 'knee.rx' has no modifiers");
}

TEST(SetClipFeelCommand, RatesWithExactUndoAndRefusesOutOfRange) {
  Project p = MakeProject();
  const Project before = p;
  UndoStack stack;
  ASSERT_TRUE(stack.Execute(p, SetClipFeelCommand(1, 4)).ok());
  EXPECT_EQ(p.clips[1].feel, 4);
  EXPECT_EQ(stack.UndoLabel(), "Rate Clip Feel 4");
  stack.Undo(p);
  EXPECT_TRUE(p == before);
  ExpectFailure(SetClipFeelCommand(0, 6), "Clip feel: the rating 6 is not 1..5 (0 clears it)");
}

}  // namespace
}  // namespace kinevo::core
