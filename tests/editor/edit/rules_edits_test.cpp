// The Rules window's edits, headless: stepping and editing the document are
// one undo step each, a bake adds a character and a clip as one step (named
// so they do not clash) that undo removes exactly, and a bad document or a
// blow-up is refused with the message.
#include "ui/edit/rules_edits.h"

#include <gtest/gtest.h>

#include "core/clip/metrics.h"
#include "core/skeleton/skeleton_builder.h"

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

// An "arm" (root, elbow with rz in [-1, 1]) and its clip "wave" keying the root.
core::Project ArmProject() {
  core::Project p;
  core::SkeletonBuilder sk;
  const int root = sk.AddJoint("root", -1, {0, 1, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
                               {core::DofSpec{core::DofKind::kRotateZ, -3.0f, 3.0f, 0.0f}});
  sk.AddJoint("elbow", root, {1, 0, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
              {core::DofSpec{core::DofKind::kRotateZ, -1.0f, 1.0f, 0.0f}});
  core::Node node;
  node.name = "arm";
  node.kind = core::NodeKind::kCharacter;
  node.payload = 0;
  p.scene.nodes.push_back(node);
  p.scene.characters.push_back({"arm", 0, std::move(sk.Build()).value()});
  core::Clip wave;
  wave.name = "wave";
  wave.character = "arm";
  wave.duration = 0.5f;
  wave.channels.push_back({"root.rz",
                           core::ChannelKind::kDof,
                           core::Curve({core::MakeKey(0.0f, 0.0f), core::MakeKey(0.5f, 1.0f)}),
                           {}});
  p.clips.push_back(wave);
  return p;
}

TEST(RulesEdits, ABindingNamingAMissingClipOrDofIsRefusedWithItsPath) {
  const core::Project p = ArmProject();
  core::rules::RulesDocument doc = core::rules::DefaultRulesDocument();
  doc.bindings.push_back({core::rules::RuleSignal::kLifePopulation, 0, 0, "wave", "elbw.rz"});
  EXPECT_EQ(BakeBindingCommand(p, doc, 0).status().message(),
            "rules /extensions/rules/bindings/0/dof: character 'arm' has no DOF 'elbw.rz'");
  doc.bindings[0].clip = "walk";
  EXPECT_EQ(BakeBindingCommand(p, doc, 0).status().message(),
            "rules /extensions/rules/bindings/0/clip: the project has no clip 'walk'");
  EXPECT_EQ(BakeBindingCommand(p, doc, 1).status().message(),
            "rules /extensions/rules/bindings/1: no such binding (the document has 1)");
}

TEST(RulesEdits, ABlinkerCellDrivesAnElbowAsOneUndoStep) {
  core::Project p = ArmProject();
  const core::Project before = p;
  core::UndoStack stack;
  core::rules::RulesDocument doc = core::rules::DefaultRulesDocument();
  doc.life.grid = core::rules::LifeGrid::Empty(5, 5, false);
  for (int x = 1; x <= 3; ++x) doc.life.grid.Set(x, 2, true);
  doc.life.generations = 4;
  doc.life.seconds_per_generation = 0.25f;
  // The bar's end cell: on, off, on, ...; 2 rad on is clamped to the limit.
  doc.bindings.push_back(
      {core::rules::RuleSignal::kLifeCell, 1, 2, "wave", "elbow.rz", 2.0f, -0.5f});
  auto bake = BakeBindingCommand(p, doc, 0);
  ASSERT_TRUE(bake.ok()) << bake.status().message();
  EXPECT_EQ((*bake)->Label(), "Bake rule drive life_cell -> elbow.rz (5 keys)");
  ASSERT_TRUE(stack.Execute(p, std::move(*bake)).ok());
  const core::Clip& wave = p.clips[0];
  EXPECT_FLOAT_EQ(wave.duration, 1.0f);  // lengthened to the last generation
  const int ch = wave.FindChannel("elbow.rz");
  ASSERT_GE(ch, 0);
  const core::Curve& c = wave.channels[ch].curve;
  ASSERT_EQ(c.KeyCount(), 5);
  const float want[] = {1.0f, -0.5f, 1.0f, -0.5f, 1.0f};
  for (int g = 0; g < 5; ++g) {
    EXPECT_FLOAT_EQ(c.KeyTime(g), 0.25f * g);
    EXPECT_FLOAT_EQ(c.KeyValue(g), want[g]);
  }
  EXPECT_FLOAT_EQ(c.Evaluate(0.375f), -0.5f);  // a cell's state holds between generations
  EXPECT_TRUE(p.Validate().ok()) << p.Validate().message();
  EXPECT_EQ(stack.UndoLabel(), "Bake rule drive life_cell -> elbow.rz (5 keys)");
  stack.Undo(p);
  EXPECT_EQ(p.clips, before.clips);
}

}  // namespace
}  // namespace kinevo::ui
