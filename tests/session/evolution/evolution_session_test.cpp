// The evolution session both front ends drive: config errors that name the
// JSON path, determinism for a seed, stepping generation by generation equal
// to one run, and "keep" as one undoable command.
#include "session/evolution/evolution_session.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "core/command/command.h"
#include "core/project/project_io.h"
#include "evolve/fitness/terms.h"
#include "support/undo_redo.h"

namespace kinevo::session {
namespace {

using nlohmann::json;

const std::string kDemo = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";

// tests/data/evolve/tiny_evolve.json, smaller still: 2 DOFs, 6 genomes.
json TinyConfig() {
  return json::parse(R"({
    "character": "walker",
    "base_clip": "walker_kick",
    "examples": [
      {"clip": "walker_kick", "dofs": ["r_thigh.rx", "r_knee.rx"]},
      {"clip": "walker_jump", "dofs": ["r_thigh.rx", "r_knee.rx"]}
    ],
    "max_points": 6,
    "population": 6,
    "generations": 3,
    "selection": {"method": "tournament", "tournament_size": 2},
    "mutation": {"point_probability": 0.3, "value_sigma": 0.05},
    "elitism": 1,
    "seed": 7,
    "threads": 2,
    "keep": 2,
    "fitness": [
      {"term": "max_height", "weight": 1.0, "joint": "r_toe_tip"},
      {"term": "jerk", "weight": 0.00001}
    ]
  })");
}

class EvolutionSessionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto loaded = core::LoadProject(kDemo);
    ASSERT_TRUE(loaded.ok()) << loaded.message();
    project_ = std::move(loaded).value();
  }

  EvolveSetup Setup(const json& config) {
    auto setup = MakeEvolveSetup(project_, config, "tiny.json");
    EXPECT_TRUE(setup.ok()) << setup.message();
    return setup.ok() ? std::move(setup).value() : EvolveSetup{};
  }

  std::string SetupError(const json& config) {
    auto setup = MakeEvolveSetup(project_, config, "tiny.json");
    return setup.ok() ? "(accepted)" : setup.message();
  }

  core::Project project_;
};

// ---- Invalid configs first: each message names the file and the JSON path.

TEST_F(EvolutionSessionTest, AWronglyTypedValueNamesItsPath) {
  json c = TinyConfig();
  c["selection"]["tournament_size"] = "two";
  EXPECT_EQ(SetupError(c),
            "tiny.json /selection/tournament_size: expected an integer, got a string");
}

TEST_F(EvolutionSessionTest, ARootThatIsNotAnObjectIsRefused) {
  EXPECT_EQ(SetupError(json::array()), "tiny.json /: expected an object, got an array");
}

TEST_F(EvolutionSessionTest, AMissingMemberIsNamedAtItsObject) {
  json c = TinyConfig();
  c.erase("character");
  EXPECT_EQ(SetupError(c), "tiny.json /: missing member \"character\"");
  c = TinyConfig();
  c["examples"][0].erase("dofs");
  EXPECT_EQ(SetupError(c), "tiny.json /examples/0: missing member \"dofs\"");
}

TEST_F(EvolutionSessionTest, AnOutOfRangeValueSaysTheRangeAndTheValue) {
  json c = TinyConfig();
  c["selection"]["tournament_size"] = 1001;
  EXPECT_EQ(SetupError(c),
            "tiny.json /selection/tournament_size: expected an integer in [1, 1000], got 1001");
  c = TinyConfig();
  c["keep"] = 7;
  EXPECT_EQ(SetupError(c), "tiny.json /keep: expected an integer in [1, 6], got 7");
  c = TinyConfig();
  c["mutation"]["point_probability"] = 1.5;
  EXPECT_EQ(SetupError(c),
            "tiny.json /mutation/point_probability: expected a number in [0, 1], got 1.5");
  c = TinyConfig();
  c["seed"] = 1.5;
  EXPECT_EQ(SetupError(c), "tiny.json /seed: expected a whole number");
}

TEST_F(EvolutionSessionTest, AWronglyTypedBooleanOrPointNamesItsPath) {
  json c = TinyConfig();
  c["mutation"]["pin_endpoints"] = "yes";
  EXPECT_EQ(SetupError(c), "tiny.json /mutation/pin_endpoints: expected a boolean, got a string");
  c = TinyConfig();
  c["fitness"][0]["offset"] = json::array({0, "up", 0});
  EXPECT_EQ(SetupError(c), "tiny.json /fitness/0/offset/1: expected a number, got a string");
  c["fitness"][0]["offset"] = json::array({0, 1});
  EXPECT_EQ(SetupError(c), "tiny.json /fitness/0/offset: expected an array of 3 numbers");
}

TEST_F(EvolutionSessionTest, AnUnknownClipNamesItsPath) {
  json c = TinyConfig();
  c["examples"][1]["clip"] = "walker_moonwalk";
  EXPECT_EQ(SetupError(c),
            "tiny.json /examples/1/clip: no clip \"walker_moonwalk\" in the project");
}

TEST_F(EvolutionSessionTest, AnUnknownDofNamesItsPath) {
  json c = TinyConfig();
  c["examples"][0]["dofs"][1] = "r_knee.rz";
  EXPECT_EQ(SetupError(c), "tiny.json /examples/0/dofs/1: no DOF \"r_knee.rz\" in the character");
}

TEST_F(EvolutionSessionTest, AMisspeltKeyIsRefused) {
  json c = TinyConfig();
  c["mutation"]["value_sigm"] = 0.1;
  EXPECT_EQ(SetupError(c), "tiny.json /mutation/value_sigm: unknown key");
}

TEST_F(EvolutionSessionTest, ElitismAsLargeAsThePopulationIsRefused) {
  json c = TinyConfig();
  c["elitism"] = 6;
  EXPECT_EQ(SetupError(c), "tiny.json /elitism: must be smaller than the population (6)");
}

TEST_F(EvolutionSessionTest, AnUnknownTermNamesItsPath) {
  json c = TinyConfig();
  c["fitness"][1]["term"] = "grace";
  EXPECT_EQ(SetupError(c),
            "tiny.json /fitness/1/term: unknown term \"grace\" (max_height, target_distance, "
            "box_hits, box_avoidance, kick_duration, joint_limits, jerk, classifier, ranking)");
}

TEST_F(EvolutionSessionTest, AMissingConfigFileIsNamed) {
  auto setup = LoadEvolveSetup(project_, "/nonexistent/evolve.json");
  ASSERT_FALSE(setup.ok());
  EXPECT_NE(setup.message().find("/nonexistent/evolve.json"), std::string::npos) << setup.message();
}

TEST_F(EvolutionSessionTest, AConfigThatIsNotJsonNamesTheFileAndTheByte) {
  const std::string path = ::testing::TempDir() + "evolution_session_test_bad.json";
  {
    std::ofstream out(path);
    out << "{\"character\": }";
  }
  auto setup = LoadEvolveSetup(project_, path);
  ASSERT_FALSE(setup.ok());
  EXPECT_EQ(setup.message().rfind(path + ": not valid JSON (byte 15): ", 0), 0u) << setup.message();
}

TEST_F(EvolutionSessionTest, ValidateRefusesASetupAPanelLeftIncomplete) {
  EvolveSetup setup = Setup(TinyConfig());
  setup.initial.resize(1);
  EXPECT_EQ(EvolutionSession(setup).Validate().message(),
            "evolution setup: the initial population holds 1 genome(s), at least 2 are needed");
  setup = Setup(TinyConfig());
  setup.ga.elitism = 6;
  EXPECT_EQ(EvolutionSession(setup).Validate().message(),
            "evolution setup: elitism 6 must be >= 0 and smaller than the population (6)");
  setup = Setup(TinyConfig());
  setup.problem = nullptr;
  EvolutionSession no_problem(setup);
  EXPECT_FALSE(no_problem.Start().ok());
  EXPECT_FALSE(no_problem.started());
}

std::vector<std::pair<uint64_t, double>> Ranking(const std::vector<evolve::Individual>& sorted) {
  std::vector<std::pair<uint64_t, double>> out;
  for (const evolve::Individual& i : sorted) out.emplace_back(i.id, i.fitness);
  return out;
}

// What a panel fills: the tiny config's settings, the terms built by hand.
EvolveSettings TinySettings(const core::Project& project) {
  const core::Skeleton& walker =
      project.scene.characters[project.scene.FindCharacter("walker")].skeleton;
  const std::vector<int> dofs = {walker.FindDof("r_thigh.rx"), walker.FindDof("r_knee.rx")};
  EvolveSettings s;
  s.character = "walker";
  s.base_clip = "walker_kick";
  s.examples = {{"walker_kick", dofs}, {"walker_jump", dofs}};
  s.max_points = 6;
  s.population = 6;
  s.generations = 3;
  s.ga.selection.tournament_size = 2;
  s.ga.mutation.point_probability = 0.3;
  s.ga.mutation.value_sigma = 0.05;
  s.ga.elitism = 1;
  s.ga.seed = 7;
  s.ga.threads = 1;
  s.keep = 2;
  s.fitness.Add(
      std::make_shared<evolve::MaxHeightTerm>(evolve::EffectorPoint{walker.FindJoint("r_toe_tip")},
                                              glm::vec3(0.0f, 1.0f, 0.0f)),
      1.0);
  s.fitness.Add(std::make_shared<evolve::JerkTerm>(dofs), 0.00001);
  return s;
}

TEST_F(EvolutionSessionTest, PanelSettingsWithAWrongValueAreRefused) {
  EvolveSettings s = TinySettings(project_);
  s.base_clip = "walk";  // the humanoid's
  EXPECT_EQ(MakeEvolveSetup(project_, s).status().message(),
            "evolution settings: base clip: clip \"walk\" animates \"humanoid\", not \"walker\"");
  s = TinySettings(project_);
  s.examples[1].dofs.push_back(10);
  EXPECT_EQ(MakeEvolveSetup(project_, s).status().message(),
            "evolution settings: example \"walker_jump\": DOF 10 is not a DOF of \"walker\"");
  s = TinySettings(project_);
  s.ga.elitism = 6;
  EXPECT_EQ(MakeEvolveSetup(project_, s).status().message(),
            "evolution settings: elitism must be smaller than the population (6)");
  s = TinySettings(project_);
  s.fitness = {};
  EXPECT_EQ(MakeEvolveSetup(project_, s).status().message(), "evolution settings: no fitness term");
}

TEST_F(EvolutionSessionTest, PanelSettingsEvolveAsTheSameConfigDoes) {
  json c = TinyConfig();
  c["threads"] = 1;
  c["fitness"] = json::parse(R"([
      {"term": "max_height", "weight": 1.0, "joint": "r_toe_tip"},
      {"term": "jerk", "weight": 0.00001, "dofs": ["r_thigh.rx", "r_knee.rx"]}])");
  auto from_panel = MakeEvolveSetup(project_, TinySettings(project_));
  ASSERT_TRUE(from_panel.ok()) << from_panel.message();
  EvolutionSession panel(std::move(from_panel).value()), config(Setup(c));
  ASSERT_TRUE(panel.Start().ok());
  ASSERT_TRUE(config.Start().ok());
  EXPECT_EQ(Ranking(panel.SortedPopulation()), Ranking(config.SortedPopulation()));
  panel.Run();
  config.Run();
  EXPECT_EQ(Ranking(panel.SortedPopulation()), Ranking(config.SortedPopulation()));
}

// ---- Valid runs.

TEST_F(EvolutionSessionTest, TheSameSeedGivesTheSamePopulation) {
  EvolutionSession a(Setup(TinyConfig())), b(Setup(TinyConfig()));
  ASSERT_TRUE(a.Start().ok());
  ASSERT_TRUE(b.Start().ok());
  EXPECT_EQ(a.Run(), 3);
  EXPECT_EQ(b.Run(), 3);
  const auto sa = a.SortedPopulation(), sb = b.SortedPopulation();
  ASSERT_EQ(sa.size(), 6u);
  EXPECT_EQ(Ranking(sa), Ranking(sb));
  for (size_t i = 0; i < sa.size(); ++i) EXPECT_TRUE(sa[i].genome == sb[i].genome) << i;
}

TEST_F(EvolutionSessionTest, SteppingOneGenerationAtATimeEqualsOneRun) {
  EvolutionSession whole(Setup(TinyConfig())), stepped(Setup(TinyConfig()));
  ASSERT_TRUE(whole.Start().ok());
  ASSERT_TRUE(stepped.Start().ok());
  std::vector<double> whole_best = {whole.Stats().best};
  whole.Run([&](const evolve::GenerationStats& s) {
    whole_best.push_back(s.best);
    return true;
  });
  std::vector<double> stepped_best = {stepped.Stats().best};
  for (int g = 1; g <= 3; ++g) {
    const evolve::GenerationStats s = stepped.Step();
    EXPECT_EQ(s.generation, g);
    stepped_best.push_back(s.best);
  }
  EXPECT_EQ(whole_best, stepped_best);
  EXPECT_EQ(Ranking(whole.SortedPopulation()), Ranking(stepped.SortedPopulation()));
  // Run after all generations were stepped has nothing left to do.
  EXPECT_EQ(stepped.Run(), 0);
}

TEST_F(EvolutionSessionTest, TheSortedPopulationIsBestFirst) {
  EvolutionSession s(Setup(TinyConfig()));
  ASSERT_TRUE(s.Start().ok());
  s.Run();
  const auto sorted = s.SortedPopulation();
  for (size_t i = 1; i < sorted.size(); ++i) EXPECT_GE(sorted[i - 1].fitness, sorted[i].fitness);
  EXPECT_EQ(sorted.front().fitness, s.ga().Best().fitness);
}

TEST_F(EvolutionSessionTest, LatestIsPublishedAfterEveryGeneration) {
  EvolutionSession s(Setup(TinyConfig()));
  EXPECT_TRUE(s.Latest().best_first.empty());
  ASSERT_TRUE(s.Start().ok());
  EXPECT_EQ(s.Latest().stats.generation, 0);
  EXPECT_EQ(Ranking(s.Latest().best_first), Ranking(s.SortedPopulation()));
  s.Step();
  EXPECT_EQ(s.Latest().stats.generation, 1);
  std::vector<int> seen;
  s.Run([&](const evolve::GenerationStats& st) {
    // Published before the callback: what a panel reads is this generation.
    EXPECT_EQ(s.Latest().stats.generation, st.generation);
    EXPECT_EQ(Ranking(s.Latest().best_first), Ranking(s.SortedPopulation()));
    seen.push_back(st.generation);
    return true;
  });
  EXPECT_EQ(seen, (std::vector<int>{2, 3}));
  EXPECT_EQ(s.Latest().stats.best, s.SortedPopulation().front().fitness);
}

TEST_F(EvolutionSessionTest, ACancelledRunStopsEarly) {
  EvolutionSession s(Setup(TinyConfig()));
  ASSERT_TRUE(s.Start().ok());
  const int stepped = s.Run([](const evolve::GenerationStats& st) { return st.generation < 2; });
  EXPECT_EQ(stepped, 2);
  EXPECT_EQ(s.generation(), 2);
}

TEST_F(EvolutionSessionTest, KeepAddsClipsInOneUndoStepWithUniqueNames) {
  EvolutionSession s(Setup(TinyConfig()));
  ASSERT_TRUE(s.Start().ok());
  s.Run();
  const auto sorted = s.SortedPopulation();
  // A clip of the first kept name exists already: the new one must not replace it.
  core::Clip existing = project_.clips[0];
  existing.name = "evolved_1";
  project_.clips.push_back(existing);
  const core::Project before = project_;

  auto keep = s.KeepCommand(project_, std::span(sorted.data(), 2));
  ASSERT_TRUE(keep.ok()) << keep.message();
  EXPECT_EQ((*keep)->Label(), "Keep 2 evolved clips");
  core::UndoStack undo;
  ASSERT_TRUE(undo.Execute(project_, std::move(keep).value()).ok());
  ASSERT_EQ(project_.clips.size(), before.clips.size() + 2);
  const core::Clip& first = project_.clips[before.clips.size()];
  const core::Clip& second = project_.clips[before.clips.size() + 1];
  EXPECT_EQ(first.name, "evolved_1 (2)");
  EXPECT_EQ(second.name, "evolved_2");
  EXPECT_EQ(first.character, "walker");
  EXPECT_FLOAT_EQ(first.duration, 1.2f);
  EXPECT_TRUE(project_.Validate().ok()) << project_.Validate().message();
  EXPECT_TRUE(testing::UndoAndRedoRestore(undo, project_, before));
}

TEST_F(EvolutionSessionTest, KeepingNothingIsRefused) {
  EvolutionSession s(Setup(TinyConfig()));
  ASSERT_TRUE(s.Start().ok());
  auto keep = s.KeepCommand(project_, {});
  ASSERT_FALSE(keep.ok());
  EXPECT_EQ(keep.message(), "Keep: no candidate chosen");
}

}  // namespace
}  // namespace kinevo::session
