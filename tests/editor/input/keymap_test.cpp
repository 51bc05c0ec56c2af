#include "ui/input/keymap.h"

#include <gtest/gtest.h>

#include <array>
#include <set>
#include <utility>

namespace kinevo::ui {
namespace {

constexpr uint8_t kCtrlShift = kModCtrl | kModShift;

TEST(KeymapTest, ValidateNamesAChordBoundTwice) {
  const std::array<Shortcut, 3> table = {{{Action::kUndo, {Key::kZ, kModCtrl}},
                                          {Action::kSave, {Key::kS, kModCtrl}},
                                          {Action::kRedo, {Key::kZ, kModCtrl}}}};
  const core::Status s = Keymap(table).Validate();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.message(), "keymap: Ctrl+Z is bound to Undo and to Redo");
}

TEST(KeymapTest, ValidateNamesABindingWithoutKey) {
  const std::array<Shortcut, 1> table = {{{Action::kQuit, {Key::kNone, kModCtrl}}}};
  const core::Status s = Keymap(table).Validate();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.message(), "keymap: Quit is bound to no key");
}

TEST(KeymapTest, DefaultBindsNoChordTwice) {
  const Keymap keymap = Keymap::Default();
  EXPECT_TRUE(keymap.Validate()) << keymap.Validate().message();
  std::set<std::pair<Key, uint8_t>> seen;
  for (const Shortcut& s : keymap.shortcuts()) {
    EXPECT_TRUE(seen.insert({s.chord.key, s.chord.mods}).second) << ChordName(s.chord);
  }
  EXPECT_EQ(seen.size(), 23u);
}

TEST(KeymapTest, OnionSkinAndMotionPathsToggleWithAltOAndAltP) {
  const Keymap keymap = Keymap::Default();
  EXPECT_EQ(keymap.Lookup({Key::kO, kModAlt}), Action::kToggleOnionSkin);
  EXPECT_EQ(keymap.Lookup({Key::kP, kModAlt}), Action::kToggleMotionPaths);
  EXPECT_EQ(keymap.Label(Action::kToggleOnionSkin), "Alt+O");
  EXPECT_EQ(keymap.Lookup({Key::kO, kModNone}), std::nullopt);
}

TEST(KeymapTest, WorkspaceKeysAreBlendersCtrlPageUpAndDown) {
  const Keymap keymap = Keymap::Default();
  EXPECT_EQ(keymap.Lookup({Key::kPageDown, kModCtrl}), Action::kSwitchWorkspace);
  EXPECT_EQ(keymap.Lookup({Key::kPageUp, kModCtrl}), Action::kSwitchWorkspace);
  EXPECT_EQ(keymap.Label(Action::kSwitchWorkspace), "Ctrl+Page Down");
}

TEST(KeymapTest, LookupNeedsTheExactModifiers) {
  const Keymap keymap = Keymap::Default();
  EXPECT_EQ(keymap.Lookup({Key::kZ, kModCtrl}), Action::kUndo);
  EXPECT_EQ(keymap.Lookup({Key::kZ, kCtrlShift}), Action::kRedo);
  EXPECT_EQ(keymap.Lookup({Key::kY, kModCtrl}), Action::kRedo);  // both redo chords
  EXPECT_EQ(keymap.Lookup({Key::kY, kModNone}), std::nullopt);
  EXPECT_EQ(keymap.Lookup({Key::kZ, kModNone}), std::nullopt);
  EXPECT_EQ(keymap.Lookup({Key::kZ, kModCtrl | kModAlt}), std::nullopt);
  EXPECT_EQ(keymap.Lookup({Key::kI, kModNone}), Action::kInsertKey);
  EXPECT_EQ(keymap.Lookup({Key::kI, kModCtrl}), Action::kImport);
  EXPECT_EQ(keymap.Lookup({Key::kF12, kModNone}), Action::kRenderImage);
  EXPECT_EQ(keymap.Lookup({Key::kF12, kModCtrl}), Action::kRenderAnimation);
  EXPECT_EQ(keymap.Lookup({Key::kSpace, kModNone}), Action::kPlayPause);
}

TEST(KeymapTest, AnActionMayHaveSeveralChords) {
  const Keymap keymap = Keymap::Default();
  EXPECT_EQ(keymap.Lookup({Key::kDelete, kModNone}), Action::kDeleteKeys);
  EXPECT_EQ(keymap.Lookup({Key::kX, kModNone}), Action::kDeleteKeys);
  // Menus show the first.
  EXPECT_EQ(keymap.ChordFor(Action::kDeleteKeys), (Chord{Key::kDelete, kModNone}));
}

TEST(KeymapTest, OnlyFrameSteppingRepeats) {
  const Keymap keymap = Keymap::Default();
  for (const Shortcut& s : keymap.shortcuts()) {
    const bool stepping = s.action == Action::kPreviousFrame || s.action == Action::kNextFrame;
    EXPECT_EQ(s.repeat, stepping) << ActionName(s.action);
  }
  ASSERT_NE(keymap.Find({Key::kRight, kModNone}), nullptr);
  EXPECT_TRUE(keymap.Find({Key::kRight, kModNone})->repeat);
  EXPECT_EQ(keymap.Find({Key::kRight, kModCtrl}), nullptr);
}

TEST(KeymapTest, ChordNamesReadAsInMenus) {
  const Keymap keymap = Keymap::Default();
  EXPECT_EQ(ChordName(keymap.ChordFor(Action::kRedo)), "Ctrl+Shift+Z");
  EXPECT_EQ(ChordName(keymap.ChordFor(Action::kSaveAs)), "Ctrl+Shift+S");
  EXPECT_EQ(ChordName(keymap.ChordFor(Action::kRenderAnimation)), "Ctrl+F12");
  EXPECT_EQ(ChordName(keymap.ChordFor(Action::kPlayPause)), "Space");
  EXPECT_EQ(ChordName({Key::kA, kModAlt}), "Alt+A");
  EXPECT_EQ(ChordName({Key::k7, static_cast<uint8_t>(kModShift | kModAlt)}), "Shift+Alt+7");
  EXPECT_EQ(ChordName({Key::kPageDown, kModNone}), "Page Down");
}

TEST(KeymapTest, LabelIsEmptyForAnUnboundAction) {
  const std::array<Shortcut, 1> table = {{{Action::kUndo, {Key::kZ, kModCtrl}}}};
  const Keymap keymap(table);
  EXPECT_EQ(keymap.Label(Action::kRedo), "");
  EXPECT_EQ(keymap.ChordFor(Action::kRedo).key, Key::kNone);
  EXPECT_EQ(keymap.Label(Action::kUndo), "Ctrl+Z");
  EXPECT_EQ(Keymap::Default().Label(Action::kQuit), "Ctrl+Q");
  EXPECT_EQ(Keymap::Default().Label(Action::kRenderImage), "F12");
}

TEST(KeysTest, ScriptNamesMapToKeys) {
  EXPECT_EQ(KeyFromScriptName(""), std::nullopt);
  EXPECT_EQ(KeyFromScriptName("f13"), std::nullopt);
  EXPECT_EQ(KeyFromScriptName("f0"), std::nullopt);
  EXPECT_EQ(KeyFromScriptName("fx"), std::nullopt);
  EXPECT_EQ(KeyFromScriptName("Z"), std::nullopt);  // scripts lower-case names first
  EXPECT_EQ(KeyFromScriptName("ctrl"), std::nullopt);
  EXPECT_EQ(KeyFromScriptName("z"), Key::kZ);
  EXPECT_EQ(KeyFromScriptName("a"), Key::kA);
  EXPECT_EQ(KeyFromScriptName("0"), Key::k0);
  EXPECT_EQ(KeyFromScriptName("9"), Key::k9);
  EXPECT_EQ(KeyFromScriptName("f1"), Key::kF1);
  EXPECT_EQ(KeyFromScriptName("f12"), Key::kF12);
  EXPECT_EQ(KeyFromScriptName("esc"), Key::kEscape);
  EXPECT_EQ(KeyFromScriptName("return"), Key::kEnter);
  EXPECT_EQ(KeyFromScriptName("pagedown"), Key::kPageDown);
}

TEST(KeysTest, EveryKeyHasAName) {
  for (int k = static_cast<int>(Key::kA); k < static_cast<int>(Key::kCount); ++k) {
    EXPECT_FALSE(KeyName(static_cast<Key>(k)).empty()) << k;
  }
  EXPECT_EQ(KeyName(Key::kNone), "");
  EXPECT_EQ(KeyName(Key::kQ), "Q");
  EXPECT_EQ(KeyName(Key::kF10), "F10");
}

}  // namespace
}  // namespace kinevo::ui
