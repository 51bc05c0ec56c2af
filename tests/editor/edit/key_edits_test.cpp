// Dope sheet and key-property editing logic (ui/edit/key_edits.h,
// ui/edit/live_edit.h): rows, selection, the move / scale / delete / paste
// commands and the active key's frame / value / handle edits, each checked
// against the project values and undone back to the exact previous project.
#include "ui/edit/key_edits.h"
#include "ui/edit/curve_geometry.h"

#include <gtest/gtest.h>

#include <numbers>

#include "ui/edit/live_edit.h"
#include "ui/editor_state.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::ui {
namespace {

constexpr float kRate = 30.0f;
float F(int frame) {
  return static_cast<float>(frame) / kRate;
}  // as EditorState::SnapTime

// A character "arm" with joints root (tx, rz), elbow (ry, rz) and hand (rx),
// and a clip animating root.rz (frames 0, 10, 20), elbow.ry (0, 20) and the
// environment channel box.height (5).
core::Project ArmProject() {
  core::SkeletonBuilder sk_builder;
  int root = sk_builder.AddJoint("root", -1, {0, 1, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
                                 {core::DofSpec{core::DofKind::kTranslateX, -5.0f, 5.0f, 0.0f},
                                  core::DofSpec{core::DofKind::kRotateZ, -3.0f, 3.0f, 0.0f}});
  int elbow = sk_builder.AddJoint("elbow", root, {1, 0, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
                                  {core::DofSpec{core::DofKind::kRotateY, -3.0f, 3.0f, 0.0f},
                                   core::DofSpec{core::DofKind::kRotateZ, -3.0f, 3.0f, 0.0f}});
  sk_builder.AddJoint("hand", elbow, {1, 0, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
                      {core::DofSpec{core::DofKind::kRotateX, -3.0f, 3.0f, 0.0f}});
  core::Skeleton sk = sk_builder.Build().value();
  core::Project p;
  p.scene.AddCharacter("arm", std::move(sk));
  core::Clip clip;
  clip.name = "wave";
  clip.character = "arm";
  clip.duration = 2.0f;
  clip.frame_rate = kRate;
  clip.channels.push_back({"root.rz", core::ChannelKind::kDof,
                           core::Curve({core::MakeKey(F(0), 0.0f), core::MakeKey(F(10), 1.0f),
                                        core::MakeKey(F(20), 0.5f)})});
  clip.channels.push_back({"elbow.ry", core::ChannelKind::kDof,
                           core::Curve({core::MakeKey(F(0), 0.2f), core::MakeKey(F(20), -0.2f)})});
  clip.channels.push_back(
      {"box.height", core::ChannelKind::kEnvironment, core::Curve({core::MakeKey(F(5), 0.3f)}), {}});
  p.clips.push_back(std::move(clip));
  return p;
}

std::vector<float> Times(const core::Curve& c) {
  std::vector<float> t;
  for (const core::Key& k : c.keys()) t.push_back(k.time);
  return t;
}

// Runs the edit on a stack, checks it is one undo step, undoes it and checks
// the project is exactly as before. Returns the edited project.
core::Project RunAndUndo(core::Project& p, KeyEdit edit) {
  const core::Project before = p;
  core::UndoStack undo;
  EXPECT_NE(edit.command, nullptr) << edit.error;
  EXPECT_TRUE(undo.Execute(p, std::move(edit.command)));
  EXPECT_EQ(undo.size(), 1u);
  core::Project after = p;
  EXPECT_TRUE(undo.Undo(p));
  EXPECT_EQ(p, before);
  return after;
}

TEST(DopeRows, CharacterJointDofAndEnvironmentRows) {
  core::Project p = ArmProject();
  const core::Clip& clip = p.clips[0];
  std::vector<DopeRow> rows = BuildDopeRows(clip, p.SkeletonFor(clip), {}, -1);
  std::vector<std::string> ids;
  for (const DopeRow& r : rows) ids.push_back(r.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"arm", "root", "root.rz", "elbow", "elbow.ry", "env",
                                           "box.height"}));
  EXPECT_EQ(rows[0].kind, DopeRowKind::kCharacter);
  EXPECT_EQ(rows[0].channels, (std::vector<int>{0, 1}));
  EXPECT_EQ(rows[1].channels, (std::vector<int>{0}));
  EXPECT_EQ(rows[2].label, "Z Rotation");
  EXPECT_EQ(rows[2].channel, 0);
  EXPECT_EQ(rows[2].depth, 2);
  EXPECT_EQ(rows[5].channels, (std::vector<int>{2}));
}

TEST(DopeRows, CollapsedSummaryHidesChildrenAndSelectedJointShowsAllDofs) {
  core::Project p = ArmProject();
  const core::Clip& clip = p.clips[0];
  const int hand = p.SkeletonFor(clip)->FindJoint("hand");
  std::vector<DopeRow> rows = BuildDopeRows(clip, p.SkeletonFor(clip), {"root"}, hand);
  std::vector<std::string> ids;
  for (const DopeRow& r : rows) ids.push_back(r.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"arm", "root", "elbow", "elbow.ry", "hand", "hand.rx",
                                           "env", "box.height"}));
  EXPECT_TRUE(rows[1].collapsed);
  EXPECT_EQ(rows[5].channel, -1);  // not animated yet
  EXPECT_TRUE(rows[5].channels.empty());
  rows = BuildDopeRows(clip, p.SkeletonFor(clip), {"arm", "env"}, hand);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].channels, (std::vector<int>{0, 1}));
}

TEST(DopeRows, SummaryKeysAreTheUnionByFrame) {
  core::Project p = ArmProject();
  const core::Clip& clip = p.clips[0];
  std::vector<DopeRow> rows = BuildDopeRows(clip, p.SkeletonFor(clip), {}, -1);
  std::vector<RowKey> keys = RowKeys(clip, rows[0], kRate);
  ASSERT_EQ(keys.size(), 3u);  // frames 0, 10, 20
  EXPECT_EQ(keys[0].keys, (std::vector<core::KeyRef>{{0, 0}, {1, 0}}));
  EXPECT_EQ(keys[1].keys, (std::vector<core::KeyRef>{{0, 1}}));
  EXPECT_EQ(keys[2].keys, (std::vector<core::KeyRef>{{0, 2}, {1, 1}}));
  EXPECT_FLOAT_EQ(keys[2].time, F(20));
}

TEST(DopeSheetRows, RowKeysInATimeWindowKeepOnlyThoseKeys) {
  core::Project p = ArmProject();
  const core::Clip& clip = p.clips[0];
  std::vector<DopeRow> rows = BuildDopeRows(clip, p.SkeletonFor(clip), {}, -1);
  // Frames 5..20 hold the columns at 10 and 20 (the window's ends included).
  std::vector<RowKey> keys = RowKeys(clip, rows[0], kRate, F(5), F(20));
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0].keys, (std::vector<core::KeyRef>{{0, 1}}));
  EXPECT_EQ(keys[1].keys, (std::vector<core::KeyRef>{{0, 2}, {1, 1}}));
  EXPECT_TRUE(RowKeys(clip, rows[0], kRate, F(21), F(40)).empty());
  const core::Curve& curve = clip.channels[0].curve;
  EXPECT_EQ(KeysBetween(curve, F(5), F(20)), (std::pair<int, int>{1, 3}));
  EXPECT_EQ(KeysBetween(curve, F(0), F(0)), (std::pair<int, int>{0, 1}));
  EXPECT_EQ(KeysBetween(curve, F(30), F(40)), (std::pair<int, int>{3, 3}));
}

TEST(KeySelection, SelectedSetAnswersAsTheListDoes) {
  const std::vector<core::KeyRef> sel = {{3, 7}, {0, 1}, {1, 0}, {0, 100000}};
  const SelectedSet set(sel);
  EXPECT_FALSE(set.empty());
  for (int c = 0; c < 4; ++c) {
    for (int k : {0, 1, 7, 100000}) {
      EXPECT_EQ(set.Contains({c, k}), ContainsKey(sel, {c, k})) << c << " " << k;
    }
  }
  EXPECT_TRUE(SelectedSet({}).empty());
  EXPECT_FALSE(SelectedSet({}).Contains({0, 0}));
}

TEST(KeySelection, BoxAddRemoveAndAll) {
  core::Project p = ArmProject();
  const core::Clip& clip = p.clips[0];
  std::vector<DopeRow> rows = BuildDopeRows(clip, p.SkeletonFor(clip), {}, -1);
  // Rows root.rz and elbow (2..3), frames 5..25: root.rz keys 1, 2 and elbow.ry key 1.
  std::vector<core::KeyRef> box = KeysInBox(clip, rows, 2, 4, F(25), F(5));
  EXPECT_EQ(box, (std::vector<core::KeyRef>{{0, 1}, {0, 2}, {1, 1}}));
  std::vector<core::KeyRef> sel = {{0, 1}};
  SelectAdd(sel, box);
  EXPECT_EQ(sel.size(), 3u);
  EXPECT_TRUE(AllSelected(sel, box));
  SelectRemove(sel, std::vector<core::KeyRef>{{0, 2}});
  EXPECT_FALSE(AllSelected(sel, box));
  EXPECT_TRUE(AnySelected(sel, box));
  EXPECT_EQ(AllKeys(clip).size(), 6u);
}

TEST(TransformKeys, MoveByWholeFramesStaysOnFramesAndReselects) {
  core::Project p = ArmProject();
  // Move root.rz frame 0 and elbow.ry frame 20 by +3 frames.
  TimeTransform move{0.0f, 1.0f, 3.0f / kRate, kRate};
  KeyEdit edit =
      TransformKeys(p.clips[0], 0, std::vector<core::KeyRef>{{0, 0}, {1, 1}}, move, "Move keys");
  EXPECT_EQ(edit.selection, (std::vector<core::KeyRef>{{0, 0}, {1, 1}}));
  core::Project after = RunAndUndo(p, std::move(edit));
  EXPECT_EQ(Times(after.clips[0].channels[0].curve), (std::vector<float>{F(3), F(10), F(20)}));
  EXPECT_EQ(Times(after.clips[0].channels[1].curve), (std::vector<float>{F(0), F(23)}));
  EXPECT_FLOAT_EQ(after.clips[0].channels[1].curve.key(1).value, -0.2f);
}

TEST(TransformKeys, MovePastANeighbourResortsAndTheSelectionFollows) {
  core::Project p = ArmProject();
  TimeTransform move{0.0f, 1.0f, 15.0f / kRate, kRate};
  KeyEdit edit = TransformKeys(p.clips[0], 0, std::vector<core::KeyRef>{{0, 0}}, move, "Move");
  EXPECT_EQ(edit.selection, (std::vector<core::KeyRef>{{0, 1}}));  // now between 10 and 20
  core::Project after = RunAndUndo(p, std::move(edit));
  EXPECT_EQ(Times(after.clips[0].channels[0].curve), (std::vector<float>{F(10), F(15), F(20)}));
  EXPECT_FLOAT_EQ(after.clips[0].channels[0].curve.key(1).value, 0.0f);
}

TEST(TransformKeys, LandingOnAnUnmovedKeyReplacesIt) {
  core::Project p = ArmProject();
  TimeTransform move{0.0f, 1.0f, 10.0f / kRate, kRate};
  KeyEdit edit = TransformKeys(p.clips[0], 0, std::vector<core::KeyRef>{{0, 0}}, move, "Move");
  core::Project after = RunAndUndo(p, std::move(edit));
  const core::Curve& c = after.clips[0].channels[0].curve;
  EXPECT_EQ(Times(c), (std::vector<float>{F(10), F(20)}));
  EXPECT_FLOAT_EQ(c.key(0).value, 0.0f);  // the moved key's value
}

TEST(TransformKeys, ScaleAboutThePlayheadPivot) {
  core::Project p = ArmProject();
  // Scale root.rz about frame 10 by 2: 0 → -10, 10 → 10, 20 → 30.
  TimeTransform scale{F(10), 2.0f, 0.0f, kRate};
  std::vector<core::KeyRef> keys = {{0, 0}, {0, 1}, {0, 2}};
  const core::Key before = p.clips[0].channels[0].curve.key(2);
  core::Project after = RunAndUndo(p, TransformKeys(p.clips[0], 0, keys, scale, "Scale keys"));
  const core::Curve& c = after.clips[0].channels[0].curve;
  EXPECT_EQ(Times(c), (std::vector<float>{F(-10), F(10), F(30)}));
  EXPECT_EQ(c.key(1).value, 1.0f);
  // Free handles would keep their offsets scaled; auto-clamped ones are recomputed
  // from the new spacing, which doubled.
  EXPECT_NEAR(c.key(2).left_handle.x - c.key(2).time, 2.0f * (before.left_handle.x - before.time),
              1e-5f);
  // Scale 0.5 about frame 0 without snapping: 10 → 5, 20 → 10 (exactly half).
  TimeTransform half{0.0f, 0.5f, 0.0f, 0.0f};
  after = RunAndUndo(p, TransformKeys(p.clips[0], 0, keys, half, "Scale keys"));
  EXPECT_EQ(Times(after.clips[0].channels[0].curve),
            (std::vector<float>{0.0f, F(10) * 0.5f, F(20) * 0.5f}));
}

TEST(TransformKeys, RefusesABadScaleAndAnEmptySelection) {
  core::Project p = ArmProject();
  KeyEdit e = TransformKeys(p.clips[0], 0, std::vector<core::KeyRef>{{0, 0}},
                            TimeTransform{0.0f, 0.0f, 0.0f, kRate}, "Scale keys");
  EXPECT_EQ(e.command, nullptr);
  EXPECT_EQ(e.error, "Scale keys: the scale must be a number > 0");
  e = TransformKeys(p.clips[0], 0, std::vector<core::KeyRef>{{7, 0}}, TimeTransform{}, "Move");
  EXPECT_EQ(e.command, nullptr);
  EXPECT_EQ(e.error, "Move: no keys selected");
}

TEST(DeleteKeys, SeveralChannelsInOneUndoStep) {
  core::Project p = ArmProject();
  KeyEdit edit =
      DeleteKeys(p.clips[0], 0, std::vector<core::KeyRef>{{0, 0}, {0, 2}, {1, 1}, {2, 0}});
  EXPECT_EQ(edit.command->Label(), "Delete 4 keys");
  EXPECT_TRUE(edit.selection.empty());
  core::Project after = RunAndUndo(p, std::move(edit));
  EXPECT_EQ(Times(after.clips[0].channels[0].curve), (std::vector<float>{F(10)}));
  EXPECT_EQ(Times(after.clips[0].channels[1].curve), (std::vector<float>{F(0)}));
  EXPECT_TRUE(after.clips[0].channels[2].curve.empty());
}

TEST(CopyPaste, PasteAtThePlayheadKeepsSpacingAndDofs) {
  core::Project p = ArmProject();
  // Copy root.rz frames 10, 20 and elbow.ry frame 20; the earliest is frame 10.
  KeyClipboard board = CopyKeys(p.clips[0], std::vector<core::KeyRef>{{0, 1}, {0, 2}, {1, 1}});
  ASSERT_EQ(board.channels.size(), 2u);
  EXPECT_EQ(board.KeyCount(), 3);
  EXPECT_FLOAT_EQ(board.channels[0].keys[0].time, 0.0f);
  // Paste at frame 40: root.rz gets 40, 50; elbow.ry gets 50.
  KeyEdit edit = PasteKeys(p, 0, board, F(40), kRate);
  EXPECT_TRUE(edit.error.empty()) << edit.error;
  EXPECT_EQ(edit.selection, (std::vector<core::KeyRef>{{0, 3}, {0, 4}, {1, 2}}));
  core::Project after = RunAndUndo(p, std::move(edit));
  EXPECT_EQ(Times(after.clips[0].channels[0].curve),
            (std::vector<float>{F(0), F(10), F(20), F(40), F(50)}));
  EXPECT_EQ(after.clips[0].channels[0].curve.key(3).value, 1.0f);
  EXPECT_EQ(Times(after.clips[0].channels[1].curve), (std::vector<float>{F(0), F(20), F(50)}));
}

TEST(CopyPaste, PasteIntoAnotherClipCreatesChannelsAndSkipsUnknownDofs) {
  core::Project p = ArmProject();
  core::Clip other;
  other.name = "other";
  other.character = "arm";
  other.duration = 1.0f;
  p.clips.push_back(other);
  KeyClipboard board = CopyKeys(p.clips[0], std::vector<core::KeyRef>{{1, 0}, {1, 1}});
  board.channels.push_back({"tail.rz", core::ChannelKind::kDof, {core::MakeKey(0.0f, 1.0f)}});
  KeyEdit edit = PasteKeys(p, 1, board, F(6), kRate);
  EXPECT_EQ(edit.error, "Paste keys: 'arm' has no tail.rz (skipped)");
  EXPECT_EQ(edit.selection, (std::vector<core::KeyRef>{{0, 0}, {0, 1}}));
  core::Project after = RunAndUndo(p, std::move(edit));
  ASSERT_EQ(after.clips[1].channels.size(), 1u);
  EXPECT_EQ(after.clips[1].channels[0].target, "elbow.ry");
  EXPECT_EQ(Times(after.clips[1].channels[0].curve), (std::vector<float>{F(6), F(26)}));
  EXPECT_EQ(PasteKeys(p, 1, KeyClipboard{}, 0.0f, kRate).error,
            "Paste keys: nothing copied (Ctrl+C copies the selected keys)");
}

TEST(LiveEdit, ADragOfManyFramesIsOneUndoStep) {
  EditorState s;
  s.project = ArmProject();
  s.current_clip = 0;
  const core::Project before = s.project;
  const std::vector<core::KeyRef> keys = {{0, 1}};
  LiveEdit drag;
  // Each frame computes the move from the drag's start: 1, 2, then 5 frames.
  for (int frames : {1, 2, 5}) {
    drag.Update(s, nullptr);  // back to where the drag began
    ASSERT_EQ(s.project, before);
    KeyEdit e = TransformKeys(s.project.clips[0], 0, keys,
                              TimeTransform{0.0f, 1.0f, frames / kRate, kRate}, "Move keys");
    ASSERT_TRUE(drag.Update(s, std::move(e.command)));
  }
  drag.Finish(s);
  EXPECT_EQ(s.undo.size(), 1u);
  EXPECT_EQ(Times(s.project.clips[0].channels[0].curve), (std::vector<float>{F(0), F(15), F(20)}));
  EXPECT_EQ(s.status, "Move keys");
  s.Undo();
  EXPECT_EQ(s.project, before);
  // A cancelled drag leaves nothing behind.
  LiveEdit cancelled;
  cancelled.Update(s, TransformKeys(s.project.clips[0], 0, keys,
                                    TimeTransform{0.0f, 1.0f, F(3), kRate}, "Move keys")
                          .command);
  cancelled.Cancel(s);
  EXPECT_EQ(s.project, before);
}

TEST(LiveEdit, AnUndoMidDragIsNotUndoneAgain) {
  EditorState s;
  s.project = ArmProject();
  s.current_clip = 0;
  // An earlier edit the drag must never take back.
  ASSERT_TRUE(
      s.Execute(DeleteKeys(s.project.clips[0], 0, std::vector<core::KeyRef>{{2, 0}}).command));
  const core::Project after_delete = s.project;
  LiveEdit drag;
  const std::vector<core::KeyRef> keys = {{0, 1}};
  drag.Update(
      s, TransformKeys(s.project.clips[0], 0, keys, TimeTransform{0, 1, F(2), kRate}, "Move keys")
             .command);
  s.Undo();  // Ctrl+Z in the middle of the drag takes the live step back
  EXPECT_EQ(s.project, after_delete);
  drag.Update(s, nullptr);  // must not undo the delete as well
  EXPECT_EQ(s.project, after_delete);
  drag.Finish(s);
  EXPECT_TRUE(s.project.clips[0].channels[2].curve.empty());
}

// ---- the active key's properties -------------------------------------------------

constexpr float kDeg = static_cast<float>(180.0 / std::numbers::pi);

TEST(KeyProperties, DisplayScaleIsDegreesForRotationsOnly) {
  const core::Project p = ArmProject();
  EXPECT_FLOAT_EQ(ChannelDisplayScale(p, p.clips[0], 0), kDeg);  // root.rz
  EXPECT_FLOAT_EQ(ChannelDisplayScale(p, p.clips[0], 2), 1.0f);  // box.height
  EXPECT_FLOAT_EQ(ChannelDisplayScale(p, p.clips[0], 7), 1.0f);  // no such channel
}

TEST(KeyProperties, AFrameOccupiedByAnotherKeyIsRefused) {
  const core::Project p = ArmProject();
  const std::vector<core::KeyRef> sel = {{0, 1}};
  KeyEdit e = SetKeyFrame(p.clips[0], 0, sel, {0, 1}, 20);
  EXPECT_EQ(e.command, nullptr);
  EXPECT_EQ(e.error,
            "Key frame: root.rz already has a key at frame 20 (key 3); move or delete that key "
            "first");
  // Its own frame is not "occupied": nothing to do, no error.
  e = SetKeyFrame(p.clips[0], 0, sel, {0, 1}, 10);
  EXPECT_EQ(e.command, nullptr);
  EXPECT_EQ(e.error, "");
  EXPECT_EQ(SetKeyFrame(p.clips[0], 0, sel, {0, 9}, 3).error, "Key frame: no key selected");
}

TEST(KeyProperties, TypingAFrameMovesTheKeyWithItsHandlesAndTheSelectionFollows) {
  core::Project p = ArmProject();
  // Give key 1 free handles so their offsets are the animator's, not recomputed.
  {
    core::Curve& c = p.clips[0].channels[0].curve;
    core::Key k = c.key(1);
    k.left_type = k.right_type = core::HandleType::kFree;
    k.left_handle = {F(8), 0.9f};
    k.right_handle = {F(13), 1.2f};
    c.SetKey(1, k);
  }
  // root.rz keys 1 (active) and 2 selected, elbow.ry key 0 too.
  const std::vector<core::KeyRef> sel = {{0, 2}, {1, 0}, {0, 1}};
  KeyEdit e = SetKeyFrame(p.clips[0], 0, sel, {0, 1}, 25);
  ASSERT_NE(e.command, nullptr) << e.error;
  // Key 1 passes key 2 (frame 20): it is now key 2, and the old key 2 is key 1.
  EXPECT_EQ(e.selection, (std::vector<core::KeyRef>{{0, 1}, {1, 0}, {0, 2}}));
  EXPECT_EQ(e.command->Label(), "Move root.rz key 2 to frame 25");
  core::Project after = RunAndUndo(p, std::move(e));
  const core::Curve& c = after.clips[0].channels[0].curve;
  EXPECT_EQ(Times(c), (std::vector<float>{F(0), F(20), F(25)}));
  EXPECT_FLOAT_EQ(c.key(2).value, 1.0f);
  EXPECT_NEAR(c.key(2).left_handle.x - c.key(2).time, F(8) - F(10), 1e-6f);
  EXPECT_NEAR(c.key(2).right_handle.x - c.key(2).time, F(13) - F(10), 1e-6f);
  EXPECT_FLOAT_EQ(c.key(2).right_handle.y, 1.2f);
}

TEST(KeyProperties, ATypedValueAppliesToEverySelectedKeyOfTheSameUnit) {
  core::Project p = ArmProject();
  // root.rz key 1 (active, degrees), elbow.ry key 1 (degrees), box.height key 0 (metres).
  const std::vector<core::KeyRef> sel = {{1, 1}, {2, 0}, {0, 1}};
  KeyEdit e = SetKeyValue(p, 0, sel, {0, 1}, 45.0f);
  ASSERT_NE(e.command, nullptr) << e.error;
  EXPECT_EQ(e.command->Label(), "Set value of 2 keys");
  EXPECT_EQ(e.error, "Key value: 1 key in metres left alone (another unit)");
  core::Project after = RunAndUndo(p, std::move(e));
  EXPECT_FLOAT_EQ(after.clips[0].channels[0].curve.key(1).value, 45.0f / kDeg);
  EXPECT_FLOAT_EQ(after.clips[0].channels[1].curve.key(1).value, 45.0f / kDeg);
  EXPECT_FLOAT_EQ(after.clips[0].channels[2].curve.key(0).value, 0.3f);
  // Untouched keys stay as they were.
  EXPECT_FLOAT_EQ(after.clips[0].channels[0].curve.key(0).value, 0.0f);
  // A metre key typed alone takes the value in metres.
  KeyEdit m = SetKeyValue(p, 0, std::vector<core::KeyRef>{{2, 0}}, {2, 0}, 0.75f);
  EXPECT_EQ(m.command->Label(), "Set value of box.height key 1");
  after = RunAndUndo(p, std::move(m));
  EXPECT_FLOAT_EQ(after.clips[0].channels[2].curve.key(0).value, 0.75f);
  EXPECT_EQ(SetKeyValue(p, 0, sel, {0, 1}, NAN).error, "Key value: not a number");
}

TEST(KeyProperties, VectorHandlesPointAThirdOfTheWayToTheNeighbours) {
  core::Project p = ArmProject();
  const std::vector<core::KeyRef> sel = {{0, 1}};
  KeyEdit e = SetKeyHandleType(p.clips[0], 0, sel, HandleSide::kBoth, core::HandleType::kVector);
  ASSERT_NE(e.command, nullptr);
  EXPECT_EQ(e.command->Label(), "Set handle type Vector");
  core::Project after = RunAndUndo(p, std::move(e));
  const core::Key& k = after.clips[0].channels[0].curve.key(1);  // frame 10, value 1
  EXPECT_EQ(k.left_type, core::HandleType::kVector);
  EXPECT_EQ(k.right_type, core::HandleType::kVector);
  // Toward key 0 (frame 0, 0) and key 2 (frame 20, 0.5).
  EXPECT_NEAR(k.left_handle.x, F(10) - F(10) / 3.0f, 1e-6f);
  EXPECT_NEAR(k.left_handle.y, 1.0f - 1.0f / 3.0f, 1e-6f);
  EXPECT_NEAR(k.right_handle.x, F(10) + F(10) / 3.0f, 1e-6f);
  EXPECT_NEAR(k.right_handle.y, 1.0f - 0.5f / 3.0f, 1e-6f);
  // The same type again changes nothing.
  KeyEdit again =
      SetKeyHandleType(after.clips[0], 0, sel, HandleSide::kLeft, core::HandleType::kVector);
  EXPECT_EQ(again.command, nullptr);
  EXPECT_EQ(again.error, "");
}

TEST(KeyProperties, AutoHandlesFollowTheNeighboursWhereAutoClampedStayFlat) {
  core::Project p = ArmProject();
  // Key 1 of root.rz is a peak (0, 1, 0.5): auto-clamped handles are flat.
  EXPECT_FLOAT_EQ(p.clips[0].channels[0].curve.key(1).right_handle.y, 1.0f);
  // Two keys, one per channel, one undo step.
  const std::vector<core::KeyRef> sel = {{0, 1}, {1, 0}};
  KeyEdit e = SetKeyHandleType(p.clips[0], 0, sel, HandleSide::kBoth, core::HandleType::kAuto);
  ASSERT_NE(e.command, nullptr);
  EXPECT_EQ(e.command->Label(), "Set handle type Auto (2 keys)");
  core::Project after = RunAndUndo(p, std::move(e));
  const core::Key& k = after.clips[0].channels[0].curve.key(1);
  EXPECT_EQ(k.left_type, core::HandleType::kAuto);
  EXPECT_EQ(k.right_type, core::HandleType::kAuto);
  // Auto: slope = mean of the slopes to the neighbours, (3 + -1.5) / 2 per second.
  EXPECT_NEAR(k.right_handle.y, 1.0f + F(10) / 3.0f * 0.75f, 1e-5f);
  EXPECT_NEAR(k.left_handle.y, 1.0f - F(10) / 3.0f * 0.75f, 1e-5f);
  EXPECT_EQ(after.clips[0].channels[1].curve.key(0).right_type, core::HandleType::kAuto);
  // One side only: the key's other side still clamps it (as in Blender).
  after = RunAndUndo(p, SetKeyHandleType(p.clips[0], 0, std::vector<core::KeyRef>{{0, 1}},
                                         HandleSide::kRight, core::HandleType::kAuto));
  EXPECT_EQ(after.clips[0].channels[0].curve.key(1).left_type, core::HandleType::kAutoClamped);
  EXPECT_FLOAT_EQ(after.clips[0].channels[0].curve.key(1).right_handle.y, 1.0f);
}

TEST(KeyProperties, ComputedHandlesAreRefusedFreeOnesMoveAndUndoExactly) {
  core::Project p = ArmProject();
  KeyEdit refused = SetKeyHandle(p, 0, {0, 1}, true, -2.0f, 50.0f);
  EXPECT_EQ(refused.command, nullptr);
  EXPECT_EQ(refused.error,
            "Handle: the left handle of root.rz key 2 is Auto Clamped (placed by the curve); set "
            "its type to Free or Aligned to edit it");
  // Free both, then move the left handle to 2 frames before the key at 50 degrees.
  p = RunAndUndo(p, SetKeyHandleType(p.clips[0], 0, std::vector<core::KeyRef>{{0, 1}},
                                     HandleSide::kBoth, core::HandleType::kFree));
  const core::Key before = p.clips[0].channels[0].curve.key(1);
  KeyEdit e = SetKeyHandle(p, 0, {0, 1}, true, -2.0f, 50.0f);
  ASSERT_NE(e.command, nullptr) << e.error;
  EXPECT_EQ(e.command->Label(), "Move the left handle of root.rz key 2");
  core::Project after = RunAndUndo(p, std::move(e));
  const core::Key& k = after.clips[0].channels[0].curve.key(1);
  EXPECT_NEAR(k.left_handle.x, F(8), 1e-6f);
  EXPECT_NEAR(k.left_handle.y, 50.0f / kDeg, 1e-6f);
  EXPECT_EQ(k.right_handle, before.right_handle);  // free: the partner stays
  // A positive offset on the left is clamped onto the key's time.
  after = RunAndUndo(p, SetKeyHandle(p, 0, {0, 1}, true, 3.0f, 50.0f));
  EXPECT_NEAR(after.clips[0].channels[0].curve.key(1).left_handle.x, F(10), 1e-6f);
}

}  // namespace
}  // namespace kinevo::ui
