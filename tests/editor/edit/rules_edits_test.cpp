// The Rules window's edits, headless: stepping and editing the document are
// one undo step each, a bake adds a character and a clip as one step (named
// so they do not clash) that undo removes exactly, and a bad document or a
// blow-up is refused with the message.
#include "ui/edit/rules_edits.h"

#include <gtest/gtest.h>

#include "core/clip/metrics.h"

namespace kinevo::ui {
namespace {

TEST(RulesEdits, RefusesABadDocumentAndABlowUp) {
  core::Project p;
  p.extensions["rules"] = R"({"life":{"width":0}})";
  EXPECT_EQ(ProjectRules(p).status().message(),
            "rules /extensions/rules/life/width: expected an integer in [1, 32], got 0");
  core::rules::RulesDocument doc = core::rules::DefaultRulesDocument();
  doc.plant.system.axiom = "F";
  doc.plant.system.rules = {{'F', "FFFFFFFF", 1.0}};
  doc.plant.system.iterations = 6;  // 8^6 = 262144 symbols
  EXPECT_EQ(BakeRulesCommand(core::Project{}, doc, RuleSystem::kPlant).status().message(),
            "L-system: iteration 6 would make more than 100000 symbols, the limit (use fewer "
            "iterations or shorter rules)");
}

TEST(RulesEdits, StepIsOneUndoStepAndUnchangedIsNone) {
  core::Project p;
  core::UndoStack stack;
  auto doc = ProjectRules(p);
  ASSERT_TRUE(doc.ok());
  EXPECT_EQ(doc->life.grid.Population(), 5);  // the default glider
  ASSERT_TRUE(stack.Execute(p, SetRulesCommand(p, StepLifeBoard(*doc), "Rules: step Life")).ok());
  auto stepped = ProjectRules(p);
  ASSERT_TRUE(stepped.ok());
  EXPECT_EQ(stepped->life.generation, 1);
  EXPECT_EQ(stepped->life.grid, core::rules::StepLife(doc->life.grid, doc->life.rule));
  EXPECT_EQ(SetRulesCommand(p, *stepped, "same"), nullptr);
  EXPECT_EQ(stack.UndoLabel(), "Rules: step Life");
  stack.Undo(p);
  EXPECT_TRUE(p.extensions.empty());
}

TEST(RulesEdits, BakeAddsACharacterAndClipAsOneStep) {
  core::Project p;
  core::UndoStack stack;
  const core::rules::RulesDocument doc = core::rules::DefaultRulesDocument();
  for (int n = 0; n < 2; ++n) {
    auto bake = BakeRulesCommand(p, doc, RuleSystem::kLife);
    ASSERT_TRUE(bake.ok()) << bake.status().message();
    ASSERT_TRUE(stack.Execute(p, std::move(*bake)).ok());
  }
  ASSERT_EQ(p.scene.characters.size(), 2u);
  EXPECT_EQ(p.scene.characters[1].name, "Life board (2)");
  ASSERT_EQ(p.clips.size(), 2u);
  EXPECT_EQ(p.clips[1].name, "life_2");
  EXPECT_EQ(p.clips[1].character, "Life board (2)");
  EXPECT_EQ(p.scene.characters[0].skeleton.JointCount(), 1 + 2 * 16 * 16);
  EXPECT_TRUE(p.Validate().ok()) << p.Validate().message();
  // A glider over 32 generations on a 16 x 16 torus crosses 8 cells: every
  // cell it passes is keyed, each change 2 keys.
  EXPECT_EQ(stack.UndoLabel().rfind("Bake Life board (", 0), 0u);
  auto plant = BakeRulesCommand(p, doc, RuleSystem::kPlant);
  ASSERT_TRUE(plant.ok()) << plant.status().message();
  ASSERT_TRUE(stack.Execute(p, std::move(*plant)).ok());
  EXPECT_EQ(p.clips.back().name, "plant");
  EXPECT_TRUE(p.Validate().ok()) << p.Validate().message();
  for (int k = 0; k < 3; ++k) stack.Undo(p);
  EXPECT_TRUE(p.scene.characters.empty());
  EXPECT_TRUE(p.clips.empty());
}

}  // namespace
}  // namespace kinevo::ui
