// Life (blinker, glider, HighLife's replicator, rule parsing), L-systems
// (algae, Koch, the bound, stochastic determinism, the turtle), the "rules"
// document (round trip, refusals with the JSON path) and both bakes. One file
// for the whole folder: each test file costs a compile and a link in three
// trees.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/clip/metrics.h"
#include "core/rules/life.h"
#include "core/rules/lsystem.h"
#include "core/rules/rule_drive.h"
#include "core/rules/rules_document.h"

namespace kinevo::core::rules {
namespace {

LifeGrid FromRows(const std::vector<std::string>& rows, bool toroidal) {
  LifeGrid g =
      LifeGrid::Empty(static_cast<int>(rows[0].size()), static_cast<int>(rows.size()), toroidal);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) g.Set(x, y, rows[y][x] == '#');
  return g;
}

LifeRule Rule(std::string_view text) {
  auto r = ParseLifeRule(text);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return r.ok() ? *r : LifeRule{};
}

// ---- Life: invalid input first

TEST(LifeRule, RefusesBadNotationWithTheReason) {
  EXPECT_EQ(ParseLifeRule("B9/S23").status().message(),
            "rule \"B9/S23\": expected B/S notation such as \"B3/S23\" (births, then survivals, "
            "digits 0 to 8), got '9' at character 2");
  EXPECT_EQ(ParseLifeRule("B3").status().message(),
            "rule \"B3\": expected B/S notation such as \"B3/S23\" with both a B and an S part");
  EXPECT_EQ(ParseLifeRule("B33/S2").status().message(), "rule \"B33/S2\": digit 3 twice");
  EXPECT_EQ(ParseLifeRule("23/3").status().ok(), false);
}

TEST(LifeRule, ParsesAndPrintsCanonically) {
  EXPECT_EQ(Rule("B3/S23"), LifeRule{});
  EXPECT_EQ(LifeRuleText(Rule("s32/b63")), "B36/S23");
  EXPECT_EQ(LifeRuleText(Rule("B/S")), "B/S");
  EXPECT_EQ(Rule("B36/S23").birth, (1u << 3) | (1u << 6));
}

TEST(Life, BlinkerHasPeriodTwo) {
  const LifeGrid a = FromRows({".....", "..#..", "..#..", "..#..", "....."}, false);
  const LifeGrid b = StepLife(a, LifeRule{});
  EXPECT_EQ(b, FromRows({".....", ".....", ".###.", ".....", "....."}, false));
  EXPECT_EQ(StepLife(b, LifeRule{}), a);
  EXPECT_EQ(b.Population(), 3);
}

TEST(Life, GliderMovesOneCellDiagonallyEveryFourGenerations) {
  LifeGrid g = LifeGrid::Empty(8, 8, true);
  for (auto [x, y] : {std::pair{1, 0}, {2, 1}, {0, 2}, {1, 2}, {2, 2}}) g.Set(x, y, true);
  const LifeGrid start = g;
  for (int n = 1; n <= 8; ++n) {
    for (int k = 0; k < 4; ++k) g = StepLife(g, LifeRule{});
    LifeGrid moved = LifeGrid::Empty(8, 8, true);
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) moved.Set((x + n) % 8, (y + n) % 8, start.Alive(x, y));
    ASSERT_EQ(g, moved) << "after " << 4 * n << " generations";
  }
  // Eight cycles of four on an 8 x 8 torus: back where it began, 5 cells.
  EXPECT_EQ(g, start);
  EXPECT_EQ(g.Population(), 5);
}

TEST(Life, BoundedGridTreatsOutsideAsDeadAndTorusWraps) {
  // A blinker on the edge of a 3 x 3 board: bounded it loses cells,
  // toroidally every cell sees three neighbours in its row and column wrap.
  const std::vector<std::string> rows = {"#..", "#..", "#.."};
  EXPECT_EQ(StepLife(FromRows(rows, false), LifeRule{}), FromRows({"...", "##.", "..."}, false));
  EXPECT_EQ(StepLife(FromRows(rows, true), LifeRule{}), FromRows({"###", "###", "###"}, true));
}

TEST(Life, HighLifeReplicatorCopiesItself) {
  // HighLife's replicator (B36/S23): after 12 generations two copies of it
  // stand two cells up-left and down-right of where it was, and nothing else
  // (24 cells: two copies of 12).
  LifeGrid g = LifeGrid::Empty(32, 32, false);
  const std::vector<std::string> rep = {"..###", ".#..#", "#...#", "#..#.", "###.."};
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) g.Set(14 + x, 14 + y, rep[y][x] == '#');
  const LifeRule high = Rule("B36/S23");
  for (int k = 0; k < 12; ++k) g = StepLife(g, high);
  auto copy_at = [&](int ox, int oy) {
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 5; ++x)
        if (g.Alive(ox + x, oy + y) != (rep[y][x] == '#')) return false;
    return true;
  };
  EXPECT_TRUE(copy_at(12, 12));
  EXPECT_TRUE(copy_at(16, 16));
  EXPECT_EQ(g.Population(), 24);
}

TEST(Life, SeedIsDeterministic) {
  LifeGrid a = LifeGrid::Empty(16, 16, true), b = a, c = a;
  SeedLife(&a, 7, 0.3);
  SeedLife(&b, 7, 0.3);
  SeedLife(&c, 8, 0.3);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_GT(a.Population(), 40);
  EXPECT_LT(a.Population(), 115);
}

// ---- L-systems: invalid input first

TEST(LSystem, RefusesABlowUpBeforeExpanding) {
  LSystem s{"F", {{'F', "FFFF", 1.0}}, 90.0f, 9, 1};  // 4^9 = 262144 symbols
  EXPECT_EQ(ExpandedLengthBound(s, 8), 65536);
  EXPECT_EQ(Expand(s).status().message(),
            "L-system: iteration 9 would make more than 100000 symbols, the limit (use fewer "
            "iterations or shorter rules)");
  s.iterations = 8;
  ASSERT_TRUE(Expand(s).ok());
  EXPECT_EQ(Expand(s)->size(), 65536u);
  // A bound that would overflow 64 bits saturates instead.
  LSystem huge{"F", {{'F', std::string(256, 'F'), 1.0}}, 90.0f, 16, 1};
  EXPECT_EQ(ExpandedLengthBound(huge, 16), kMaxLSystemLength + 1);
  EXPECT_EQ(LSystemProblem({"F", {{'F', "F", 0.0}}, 90.0f, 1, 1}), "rule 0: weight must be > 0");
  EXPECT_EQ(LSystemProblem({"", {}, 90.0f, 1, 1}), "the axiom is empty");
}

TEST(LSystem, AlgaeGrowsByTheFibonacciNumbers) {
  const LSystem algae{"A", {{'A', "AB", 1.0}, {'B', "A", 1.0}}, 0.0f, 0, 1};
  const std::vector<std::string> known = {"A", "AB", "ABA", "ABAAB", "ABAABABA", "ABAABABAABAAB"};
  for (int n = 0; n < static_cast<int>(known.size()); ++n) {
    LSystem s = algae;
    s.iterations = n;
    ASSERT_EQ(*Expand(s), known[n]);
  }
  LSystem s = algae;
  s.iterations = 16;
  ASSERT_TRUE(Expand(s).ok());
  EXPECT_EQ(Expand(s)->size(), 2584u);  // Fibonacci(18)
  EXPECT_EQ(ExpandedLengthBound(s, 16), 2584);
}

TEST(LSystem, KochCurveHasKnownStringAndLength) {
  LSystem koch{"F", {{'F', "F+F-F-F+F", 1.0}}, 90.0f, 1, 1};
  EXPECT_EQ(*Expand(koch), "F+F-F-F+F");
  koch.iterations = 2;
  EXPECT_EQ(*Expand(koch), "F+F-F-F+F+F+F-F-F+F-F+F-F-F+F-F+F-F-F+F+F+F-F-F+F");
  koch.iterations = 4;
  // Each F becomes 5 F and 4 turns: L(n) = 5 L(n-1) + 4, L(0) = 1, so
  // L(n) = 2 * 5^n - 1: L(4) = 1249.
  EXPECT_EQ(Expand(koch)->size(), 1249u);
  auto drawn = DrawPlant(*Expand(koch), 90.0f, 1.0f);
  ASSERT_TRUE(drawn.ok());
  EXPECT_EQ(drawn->size(), 625u);  // 5^4 segments
  // The quadratic Koch curve spans 3^4 = 81 steps; heading starts +Y.
  EXPECT_NEAR(drawn->back().to.y, 81.0f, 1e-3f);
  EXPECT_NEAR(drawn->back().to.x, 0.0f, 1e-3f);
}

TEST(LSystem, StochasticRulesFollowTheSeed) {
  LSystem s{"F", {{'F', "F[+F]F", 1.0}, {'F', "F[-F]F", 1.0}, {'F', "FF", 1.0}}, 30.0f, 4, 5};
  const std::string a = *Expand(s);
  EXPECT_EQ(*Expand(s), a);
  s.seed = 6;
  EXPECT_NE(*Expand(s), a);
  EXPECT_LE(static_cast<int64_t>(a.size()), ExpandedLengthBound(s, 4));
}

TEST(LSystem, TurtleBranchesAndRefusesUnmatchedBrackets) {
  auto drawn = DrawPlant("F[+F]-F", 90.0f, 1.0f);
  ASSERT_TRUE(drawn.ok());
  ASSERT_EQ(drawn->size(), 3u);
  EXPECT_EQ((*drawn)[1].parent, 0);
  EXPECT_EQ((*drawn)[2].parent, 0);
  EXPECT_NEAR((*drawn)[1].to.x, -1.0f, 1e-6f);  // left of +Y
  EXPECT_NEAR((*drawn)[2].to.x, 1.0f, 1e-6f);
  EXPECT_EQ((*drawn)[2].depth, 1);
  EXPECT_EQ(DrawPlant("F]", 90.0f, 1.0f).status().message(),
            "L-system: ']' at symbol 2 has no matching '['");
  EXPECT_EQ(DrawPlant("[F", 90.0f, 1.0f).status().message(), "L-system: 1 '[' never closed");
  EXPECT_EQ(DrawPlant(std::string(kMaxPlantSegments + 1, 'F'), 90.0f, 1.0f).status().message(),
            "L-system: the plant would have more than 1024 segments, the limit (use fewer "
            "iterations)");
}

// ---- The document

TEST(RulesDocument, RefusesBadInputWithTheJsonPath) {
  auto msg = [](std::string_view text) {
    return ReadRulesDocument(text, "p.kinevo").status().message();
  };
  EXPECT_EQ(msg(R"({"life":{"width":500}})"),
            "p.kinevo /extensions/rules/life/width: expected an integer in [1, 32], got 500");
  EXPECT_EQ(msg(R"({"life":{"rule":"B3"}})"),
            "p.kinevo /extensions/rules/life/rule: rule \"B3\": expected B/S notation such as "
            "\"B3/S23\" with both a B and an S part");
  EXPECT_EQ(msg(R"({"life":{"width":2,"height":1,"cells":["#x"]}})"),
            "p.kinevo /extensions/rules/life/cells/0: expected '.' (dead) or '#' (alive), got "
            "'x' at cell 1");
  EXPECT_EQ(msg(R"({"life":{"width":2,"height":2,"cells":["##"]}})"),
            "p.kinevo /extensions/rules/life/cells: expected 2 rows (the height), got 1");
  EXPECT_EQ(msg(R"({"lsystem":{"iterations":40}})"),
            "p.kinevo /extensions/rules/lsystem/iterations: expected an integer in [0, 16], got "
            "40");
  EXPECT_EQ(msg(R"({"lsystem":{"rules":[{"symbol":"FF","successor":"F"}]}})"),
            "p.kinevo /extensions/rules/lsystem/rules/0/symbol: expected one character");
}

// Known 3D strings and their end points (angle 90 degrees, step 1): the
// turtle starts at the origin heading +Y, left -X, up +Z.
TEST(LSystem, TheTurtleTurnsIn3D) {
  auto end = [](const std::string& symbols) {
    auto drawn = DrawPlant(symbols, 90.0f, 1.0f);
    EXPECT_TRUE(drawn.ok()) << drawn.status().message();
    return drawn.ok() && !drawn->empty() ? drawn->back().to : glm::vec3(NAN);
  };
  auto near = [](glm::vec3 a, glm::vec3 b) { return glm::length(a - b) < 1e-5f; };
  EXPECT_TRUE(near(end("F+F"), {-1, 1, 0}));    // yaw left
  EXPECT_TRUE(near(end("F^F"), {0, 1, 1}));     // pitch up, toward +Z
  EXPECT_TRUE(near(end("F&F"), {0, 1, -1}));    // pitch down
  EXPECT_TRUE(near(end("F|F"), {0, 0, 0}));     // turn around
  EXPECT_TRUE(near(end("F\\+F"), {0, 1, -1}));  // roll left: the left is now -Z
  EXPECT_TRUE(near(end("F/+F"), {0, 1, 1}));    // roll right: the left is now +Z
  // A square in the XZ plane after pitching down: up, back, then around.
  EXPECT_TRUE(near(end("F&F+F+F+F"), {0, 1, 0}));
  EXPECT_TRUE(near(end("F&F+F"), {-1, 1, -1}));
  // Branches restore the whole frame, not only the heading.
  EXPECT_TRUE(near(end("F[\\&F]+F"), {-1, 1, 0}));
}

TEST(RuleBake, A3DPlantGetsADepthDofAndAFlatOneDoesNot) {
  PlantSettings plant;
  plant.system.axiom = "F&F";
  plant.system.rules = {};
  plant.system.angle_degrees = 90.0f;
  plant.step = 0.5f;
  auto bake = BakePlant(plant);
  ASSERT_TRUE(bake.ok()) << bake.status().message();
  ASSERT_EQ(bake->clip.channels.size(), 6u);
  EXPECT_EQ(bake->clip.channels[5].target, "seg_1.tz");
  const Skeleton& sk = bake->skeleton;
  const std::vector<glm::mat4> rest = sk.Forward(sk.DefaultPose());
  const glm::vec3 tip(rest[sk.FindJoint("seg_1")][3]);
  EXPECT_NEAR(glm::length(tip - glm::vec3(0.0f, 0.5f, -0.5f)), 0.0f, 1e-6f);
  plant.system.axiom = "F+F";
  auto flat = BakePlant(plant);
  ASSERT_TRUE(flat.ok()) << flat.status().message();
  EXPECT_EQ(flat->clip.channels.size(), 4u);
  EXPECT_EQ(flat->skeleton.FindDof("seg_1.tz"), -1);
}

TEST(RulesDocument, RefusesABadBindingWithTheJsonPath) {
  auto msg = [](std::string_view text) {
    return ReadRulesDocument(text, "p.kinevo").status().message();
  };
  EXPECT_EQ(msg(R"({"bindings":[{"signal":"life_count","clip":"c","dof":"d"}]})"),
            "p.kinevo /extensions/rules/bindings/0/signal: expected \"life_population\", "
            "\"life_cell\" or \"turtle_angle\", got \"life_count\"");
  EXPECT_EQ(
      msg(R"({"bindings":[{"signal":"life_cell","clip":"c","dof":"d"}]})"),
      "p.kinevo /extensions/rules/bindings/0: a \"life_cell\" binding needs \"cell\": [x, y]");
  EXPECT_EQ(msg(R"({"bindings":[{"signal":"life_cell","cell":[1,40],"clip":"c","dof":"d"}]})"),
            "p.kinevo /extensions/rules/bindings/0/cell/1: expected an integer in [0, 31], got 40");
  EXPECT_EQ(msg(R"({"bindings":[{"signal":"life_population","dof":"d"}]})"),
            "p.kinevo /extensions/rules/bindings/0: missing member \"clip\"");
}

TEST(RulesDocument, RoundTripsBindingsAndWritesNoneWhenEmpty) {
  RulesDocument doc = DefaultRulesDocument();
  EXPECT_EQ(WriteRulesDocument(doc).find("bindings"), std::string::npos);
  doc.bindings.push_back({RuleSignal::kLifeCell, 3, 2, "wave", "elbow.rz", 0.5f, -0.25f});
  doc.bindings.push_back({RuleSignal::kTurtleAngle, 0, 0, "wave", "root.rz", 1.0f, 0.0f});
  const std::string text = WriteRulesDocument(doc);
  auto back = ReadRulesDocument(text, "p");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(*back, doc);
  EXPECT_EQ(WriteRulesDocument(*back), text);
}

TEST(RuleDrive, TheBlinkersCellsAndPopulationPerGeneration) {
  RulesDocument doc = DefaultRulesDocument();
  doc.life.grid = FromRows({".....", ".....", ".###.", ".....", "....."}, false);
  doc.life.generations = 4;
  RuleBinding b;
  b.signal = RuleSignal::kLifePopulation;
  auto population = BindingSeries(doc, b);
  ASSERT_TRUE(population.ok()) << population.message();
  EXPECT_EQ(population->values, (std::vector<float>{3, 3, 3, 3, 3}));
  EXPECT_EQ(population->seconds, doc.life.seconds_per_generation);
  b.signal = RuleSignal::kLifeCell;
  b.cell_x = 1;  // the horizontal bar's end: alive, dead, alive, ...
  b.cell_y = 2;
  auto end = BindingSeries(doc, b);
  ASSERT_TRUE(end.ok()) << end.message();
  EXPECT_EQ(end->values, (std::vector<float>{1, 0, 1, 0, 1}));
  b.cell_x = 2;  // the centre never dies
  EXPECT_EQ(BindingSeries(doc, b)->values, (std::vector<float>{1, 1, 1, 1, 1}));
  b.cell_x = 7;
  EXPECT_EQ(BindingSeries(doc, b).status().message(), "cell 7,2 is outside the 5 x 5 board");
}

TEST(RuleDrive, TheTurtlesLastHeadingPerRewrite) {
  RulesDocument doc = DefaultRulesDocument();
  doc.plant.system.axiom = "F";
  doc.plant.system.rules = {{'F', "F+F", 1.0}};
  doc.plant.system.angle_degrees = 90.0f;
  doc.plant.system.iterations = 2;
  RuleBinding b;
  b.signal = RuleSignal::kTurtleAngle;
  auto angles = BindingSeries(doc, b);
  ASSERT_TRUE(angles.ok()) << angles.message();
  // "F" heads up +Y (0); "F+F" ends heading -X (a quarter turn left);
  // "F+F+F+F" ends three quarter turns left, heading +X.
  ASSERT_EQ(angles->values.size(), 3u);
  EXPECT_NEAR(angles->values[0], 0.0f, 1e-6f);
  EXPECT_NEAR(angles->values[1], 1.5707963f, 1e-5f);
  EXPECT_NEAR(angles->values[2], -1.5707963f, 1e-5f);
}

TEST(RulesDocument, RoundTripsExactly) {
  RulesDocument doc = DefaultRulesDocument();
  doc.life.rule = Rule("B36/S23");
  doc.life.generation = 3;
  doc.plant.system.seed = 42;
  const std::string text = WriteRulesDocument(doc);
  auto back = ReadRulesDocument(text, "p");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(*back, doc);
  EXPECT_EQ(WriteRulesDocument(*back), text);
  EXPECT_EQ(back->life.grid.Population(), 5);
}

// ---- Bakes

TEST(RuleBake, LifeBoardKeysEveryChangeAndPlaysTheBlinker) {
  LifeSettings life;
  life.grid = FromRows({".....", "..#..", "..#..", "..#..", "....."}, false);
  life.generations = 4;
  auto bake = BakeLifeBoard(life);
  ASSERT_TRUE(bake.ok()) << bake.status().message();
  EXPECT_EQ(bake->skeleton.JointCount(), 1 + 2 * 25);  // root, a post and a cell each
  EXPECT_EQ(bake->clip.duration, 1.0f);
  // The blinker's 4 changing cells (its centre never changes).
  ASSERT_EQ(bake->clip.channels.size(), 4u);
  const int top = bake->clip.FindChannel("cell_2_1.ty");
  const int left = bake->clip.FindChannel("cell_1_2.ty");
  ASSERT_GE(top, 0);
  ASSERT_GE(left, 0);
  const Curve& t = bake->clip.channels[top].curve;
  const Curve& l = bake->clip.channels[left].curve;
  EXPECT_EQ(t.KeyCount(), 9);  // the start + 2 per generation
  for (int g = 0; g <= 4; ++g) {
    const float at = g * 0.25f;
    EXPECT_FLOAT_EQ(t.Evaluate(at), g % 2 == 0 ? 0.15f : 0.0f) << g;
    EXPECT_FLOAT_EQ(l.Evaluate(at), g % 2 == 0 ? 0.0f : 0.15f) << g;
  }
  EXPECT_NEAR(t.Evaluate(0.225f), 0.075f, 1e-6f);  // halfway through the ramp
}

TEST(RuleBake, PlantGrowsFromTheRootAndRestsGrown) {
  PlantSettings plant;
  plant.system = {"F", {{'F', "F[+F]F", 1.0}}, 90.0f, 1, 1};
  plant.step = 0.5f;
  plant.seconds_per_step = 1.0f;
  auto bake = BakePlant(plant);
  ASSERT_TRUE(bake.ok()) << bake.status().message();
  EXPECT_EQ(bake->skeleton.JointCount(), 4);  // root + 3 segments
  EXPECT_EQ(bake->clip.duration, 2.0f);       // depths 0, 1, 1
  EXPECT_EQ(bake->clip.channels.size(), 6u);
  const Curve& branch_x = bake->clip.channels[2].curve;  // seg_1.tx: the '+' branch
  EXPECT_EQ(bake->clip.channels[2].target, "seg_1.tx");
  EXPECT_FLOAT_EQ(branch_x.Evaluate(1.0f), 0.0f);
  EXPECT_NEAR(branch_x.Evaluate(1.5f), -0.25f, 1e-6f);
  EXPECT_NEAR(branch_x.Evaluate(2.0f), -0.5f, 1e-6f);
  EXPECT_NEAR(bake->skeleton.dof(bake->skeleton.FindDof("seg_1.tx")).default_value, -0.5f, 1e-6f);
  plant.system.iterations = 9;
  EXPECT_EQ(BakePlant(plant).status().message(),
            "L-system: the plant would have more than 1024 segments, the limit (use fewer "
            "iterations)");
}

// The thesis's measures see what the rules made: a blinker board repeats
// with the blinker's period (2 generations = 0.5 s) and full strength, and
// its keys deviate from straight lines nowhere (D = 0: linear keys).
TEST(RuleBake, BlinkerBoardRepeatsWithItsPeriod) {
  LifeSettings life;
  life.grid = FromRows({".....", "..#..", "..#..", "..#..", "....."}, false);
  life.generations = 16;
  auto bake = BakeLifeBoard(life);
  ASSERT_TRUE(bake.ok());
  auto m = MeasureClip(bake->clip, false);
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_NEAR(m->repetition.period, 0.5, 1e-9);
  EXPECT_GT(m->repetition.strength, 0.9);
  EXPECT_NEAR(m->deviation, 0.0, 1e-6);
  EXPECT_EQ(m->control, 4 * (1 + 2 * 16) * 2);  // 4 cells, 33 keys each, 2 numbers a key
}

}  // namespace
}  // namespace kinevo::core::rules
