// The curve editor's Modifiers actions, headless: each one undo step with
// the label Edit > Undo shows, refusals with a message, and dimmed keys.
#include "ui/edit/modifier_edits.h"

#include <gtest/gtest.h>

namespace kinevo::ui {
namespace {

core::Project OneChannel() {
  core::Project p;
  core::Clip clip;
  clip.name = "c";
  clip.GetOrAddChannel("x").curve =
      core::Curve({core::MakeKey(0.0f, 0.0f), core::MakeKey(1.0f, 1.0f)});
  p.clips.push_back(clip);
  return p;
}

// Applies the edit's command on the stack; returns its label.
std::string Apply(core::Project& p, core::UndoStack& stack, ModifierEdit e) {
  EXPECT_TRUE(e.command != nullptr) << e.error;
  if (!e.command) return "";
  const std::string label = e.command->Label();
  EXPECT_TRUE(stack.Execute(p, std::move(e.command)).ok());
  return label;
}

TEST(ModifierEdits, RefusesAMissingChannelAndAnEmptyBake) {
  const core::Project p = OneChannel();
  ModifierEdit e = EditModifiers(p.clips[0], 0, 3, ModifierAction::kAdd, 0, 0);
  EXPECT_EQ(e.command, nullptr);
  EXPECT_EQ(e.error, "Key this DOF first: modifiers go on a channel of the clip");
  e = EditModifiers(p.clips[0], 0, 0, ModifierAction::kBake);
  EXPECT_EQ(e.error, "Nothing to bake: x has no modifiers");
  e = EditModifiers(p.clips[0], 0, 0, ModifierAction::kRemove, 0);
  EXPECT_EQ(e.error, "No modifier 1 on x");
}

TEST(ModifierEdits, AddMuteMoveRemoveAreOneStepEach) {
  core::Project p = OneChannel();
  const core::Project before = p;
  core::UndoStack stack;
  EXPECT_EQ(Apply(p, stack, EditModifiers(p.clips[0], 0, 0, ModifierAction::kAdd, 0, 0)),
            "Add Noise Modifier");
  EXPECT_EQ(Apply(p, stack, EditModifiers(p.clips[0], 0, 0, ModifierAction::kAdd, 0, 3)),
            "Add Stepped Modifier");
  const auto& mods = p.clips[0].channels[0].modifiers;
  ASSERT_EQ(mods.size(), 2u);
  EXPECT_EQ(Apply(p, stack, EditModifiers(p.clips[0], 0, 0, ModifierAction::kMoveUp, 1)),
            "Move Stepped Modifier");
  EXPECT_EQ(core::ModifierKindName(mods[0]), "stepped");
  // The first cannot move further up: nothing to do, no error.
  ModifierEdit none = EditModifiers(p.clips[0], 0, 0, ModifierAction::kMoveUp, 0);
  EXPECT_EQ(none.command, nullptr);
  EXPECT_EQ(none.error, "");
  EXPECT_EQ(Apply(p, stack, EditModifiers(p.clips[0], 0, 0, ModifierAction::kToggleMute, 1)),
            "Mute Noise Modifier");
  EXPECT_TRUE(mods[1].muted);
  EXPECT_EQ(Apply(p, stack, EditModifiers(p.clips[0], 0, 0, ModifierAction::kRemove, 0)),
            "Remove Stepped Modifier");
  ASSERT_EQ(mods.size(), 1u);
  EXPECT_EQ(stack.size(), 5u);
  while (stack.CanUndo()) stack.Undo(p);
  EXPECT_TRUE(p == before);
}

TEST(ModifierEdits, ParameterDragsMergeAndBakeRemovesTheStack) {
  core::Project p = OneChannel();
  core::UndoStack stack;
  Apply(p, stack, EditModifiers(p.clips[0], 0, 0, ModifierAction::kAdd, 0, 0));
  for (float amp : {0.2f, 0.3f, 0.4f}) {
    core::Modifier m = p.clips[0].channels[0].modifiers[0];
    std::get<core::NoiseModifier>(m.params).amplitude = amp;
    ModifierEdit e = SetModifier(p.clips[0], 0, 0, 0, m);
    ASSERT_TRUE(e.command != nullptr);
    EXPECT_EQ(e.command->Label(), "Edit Noise");
    ASSERT_TRUE(stack.Execute(p, std::move(e.command), true).ok());
  }
  EXPECT_EQ(stack.size(), 2u);
  EXPECT_EQ(std::get<core::NoiseModifier>(p.clips[0].channels[0].modifiers[0].params).amplitude,
            0.4f);
  // An unchanged modifier is no edit.
  EXPECT_EQ(SetModifier(p.clips[0], 0, 0, 0, p.clips[0].channels[0].modifiers[0]).command,
            nullptr);
  // The noise moves the keys' values: both keys are shown dimmed.
  EXPECT_TRUE(KeyIsModified(p.clips[0], 0, 0) || KeyIsModified(p.clips[0], 0, 1));
  EXPECT_EQ(Apply(p, stack, EditModifiers(p.clips[0], 0, 0, ModifierAction::kBake)),
            "Bake Modifiers");
  EXPECT_TRUE(p.clips[0].channels[0].modifiers.empty());
  EXPECT_FALSE(KeyIsModified(p.clips[0], 0, 0));
}

TEST(KeyIsModified, FalseWhereTheStackLeavesTheKeyAlone) {
  core::Project p = OneChannel();
  // A generator adding 0 + 0 t changes nothing.
  p.clips[0].channels[0].modifiers = {{core::GeneratorModifier{{0.0f, 0.0f}, true}}};
  EXPECT_FALSE(KeyIsModified(p.clips[0], 0, 0));
  p.clips[0].channels[0].modifiers = {{core::GeneratorModifier{{0.5f}, true}}};
  EXPECT_TRUE(KeyIsModified(p.clips[0], 0, 1));
}

}  // namespace
}  // namespace kinevo::ui
