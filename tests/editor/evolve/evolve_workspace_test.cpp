// The editor's headless Evolve workspace: the setup (config both ways,
// validation naming the field, the Cartesian size = the population made,
// the first population's preview, marking curves), jobs off the UI thread
// (a waiting hook proves Poll never waits), every step and ranking edit as
// an undoable document change that the workspace follows (undo, redo,
// reopen), the grid's poses, GoTo and Keep.
#include "ui/evolve/evolve_workspace.h"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

#include "core/base/json_reader.h"
#include "core/clip/clip.h"
#include "core/project/project_io.h"
#include "learn/classifier/motion_classifier.h"
#include "ui/editor_state.h"

namespace kinevo::ui {
namespace {

const std::string kDemo = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";

EvolveWorkspaceSetup KickSetup() {
  EvolveWorkspaceSetup s;
  s.character = "walker";
  s.base_clip = "walker_kick";
  s.examples = {{"walker_kick", {"r_thigh.rx", "r_knee.rx"}},
                {"walker_jump", {"r_thigh.rx", "r_knee.rx"}},
                {"walker_walk", {"r_thigh.rx"}}};
  s.population = 9;
  s.max_points = 6;
  s.seed = 3;
  s.threads = 2;
  s.run_generations = 3;
  EvolveTermSetup height;
  height.term = "max_height";
  height.joint = "r_toe_tip";
  height.weight = 0.5;
  EvolveTermSetup hits;
  hits.term = "box_hits";
  hits.joint = "r_toe_tip";
  hits.prop = "box";
  hits.weight = 0.1;
  s.terms = {height, hits};
  s.ranking_weight = 1.0;
  return s;
}

// A gate the worker waits at (SetWorkerHookForTest) until the test opens it.
struct Gate {
  std::mutex m;
  std::condition_variable cv;
  bool open = false;
  int waiting = 0;
  void Wait() {
    std::unique_lock<std::mutex> lock(m);
    ++waiting;
    cv.notify_all();
    cv.wait(lock, [&] { return open; });
  }
  void WaitForWorker() {
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return waiting > 0; });
  }
  void Open() {
    std::lock_guard<std::mutex> lock(m);
    open = true;
    cv.notify_all();
  }
};

class EvolveWorkspaceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto p = core::LoadProject(kDemo);
    ASSERT_TRUE(p.ok()) << p.message();
    state_.SetProject(std::move(p).value(), "demo.kinevo");
    ws_.setup = KickSetup();
  }

  // Polls until no job runs and nothing is left to record.
  // Polls until no job runs and nothing is left to record. A Poll may start
  // a job (a rebuild after the document changed) that finishes before
  // Busy() is read, so a job is only known to be collected once a Poll
  // after it leaves the workspace idle.
  void Settle() {
    for (;;) {
      while (ws_.Busy()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      ws_.Poll(state_);  // records what the job left, or starts a rebuild
      if (ws_.Busy()) continue;
      ws_.Poll(state_);  // collects a rebuild that finished at once
      if (!ws_.Busy()) return;
    }
  }

  void StartSession() {
    ASSERT_TRUE(ws_.Start(state_)) << ws_.error();
    Settle();
    ASSERT_TRUE(ws_.HasSession()) << ws_.error();
  }

  std::string Document() const {
    auto it = state_.project.extensions.find("evolution");
    return it == state_.project.extensions.end() ? "" : it->second;
  }

  EditorState state_;
  EvolveWorkspace ws_;
};

TEST_F(EvolveWorkspaceTest, TheSetupIsTheCliConfigBothWays) {
  const nlohmann::json config = ws_.setup.ToConfig();
  EXPECT_EQ(config["fitness"][1]["prop"], "box");
  EXPECT_EQ(config["fitness"][2]["term"], "ranking");
  auto back = EvolveWorkspaceSetup::FromConfig(config, "c.json");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(*back, ws_.setup);
  // The CLI's reader takes it as it is.
  auto built = session::MakeEvolveSetup(state_.project, config, "c.json");
  ASSERT_TRUE(built.ok()) << built.message();
  EXPECT_NE(built->ranking, nullptr);
  EXPECT_EQ(
      EvolveWorkspaceSetup::FromConfig(nlohmann::json::parse(R"({"population": "x"})"), "c.json")
          .message(),
      "c.json /population: expected an integer, got a string");
}

TEST_F(EvolveWorkspaceTest, ValidationNamesTheField) {
  EXPECT_TRUE(ValidateEvolveSetup(state_.project, ws_.setup).empty());
  EvolveWorkspaceSetup s = ws_.setup;
  s.population = 1;
  s.elitism = 1;
  s.examples[0].dofs.push_back("r_knee.rz");
  s.terms[1].prop = "crate";
  s.terms[0].joint = "";
  const std::vector<std::string> p = ValidateEvolveSetup(state_.project, s);
  const std::vector<std::string> expected{
      "examples/0/dofs: no DOF \"r_knee.rz\" in walker",
      "population: must be >= 2",
      "elitism: must be >= 0 and smaller than the population (1)",
      "terms/0 (max_height) joint: no joint chosen",
      "terms/1 (box_hits) prop: no prop \"crate\" in the scene",
  };
  EXPECT_EQ(p, expected);
  s = ws_.setup;
  s.base_clip = "walk";  // the humanoid's
  EXPECT_EQ(
      ValidateEvolveSetup(state_.project, s),
      std::vector<std::string>{"base clip: clip \"walk\" animates \"humanoid\", not \"walker\""});
  s = ws_.setup;
  EvolveTermSetup cls;
  cls.term = "classifier";
  cls.label = "kick";
  s.terms.push_back(cls);
  EXPECT_EQ(ValidateEvolveSetup(state_.project, s),
            std::vector<std::string>{"terms/2 (classifier) model: the project has no trained "
                                     "classifier (train one in the Learn panel or with "
                                     "kinevo-cli train)"});
  ws_.setup = s;
  EXPECT_FALSE(ws_.Start(state_));
  EXPECT_NE(ws_.error().find("terms/2 (classifier) model"), std::string::npos);
}

TEST_F(EvolveWorkspaceTest, TheCartesianSizeShownIsThePopulationMade) {
  // r_thigh.rx from 3 examples x r_knee.rx from 2.
  EvolveWorkspaceSetup s = ws_.setup;
  EXPECT_EQ(CartesianSize(state_.project, s), 6u);
  s.population = 6;
  auto preview = FirstPopulationPreview(state_.project, s);
  ASSERT_TRUE(preview.ok()) << preview.message();
  ASSERT_EQ(preview->size(), 6u);
  std::set<std::pair<std::string, std::string>> combos;
  for (const PreviewCandidate& c : *preview) {
    ASSERT_EQ(c.slots.size(), 2u);
    EXPECT_EQ(c.slots[0].dof, "r_thigh.rx");
    EXPECT_FALSE(c.slots[0].mutated);
    EXPECT_FALSE(c.slots[1].mutated);
    combos.insert({c.slots[0].source, c.slots[1].source});
  }
  EXPECT_EQ(combos.size(), 6u);  // every combination once
  EXPECT_EQ((*preview)[0].slots[0].source, "walker_kick");
  EXPECT_EQ((*preview)[5].slots[0].source, "walker_walk");
  EXPECT_EQ((*preview)[5].slots[1].source, "walker_jump");
  // The session starts from exactly that population.
  ws_.setup = s;
  StartSession();
  EXPECT_EQ(ws_.CandidateCount(), 6);
  // A larger population: the product, then mutants of it in order.
  s.population = 8;
  preview = FirstPopulationPreview(state_.project, s);
  ASSERT_TRUE(preview.ok());
  ASSERT_EQ(preview->size(), 8u);
  const PreviewCandidate& mutant = (*preview)[7];  // mutant 1 of combination 1
  EXPECT_TRUE(mutant.slots[0].mutated || mutant.slots[1].mutated);
  EXPECT_EQ(mutant.slots[0].source, "walker_kick");
  EXPECT_EQ(mutant.slots[1].source, "walker_jump");
}

TEST_F(EvolveWorkspaceTest, MarkingCurvesFromTheCurveEditorsSelection) {
  EvolveWorkspaceSetup& s = ws_.setup;
  const core::Skeleton& sk = state_.project.scene.characters[1].skeleton;
  const int knee = sk.FindDof("l_knee.rx"), thigh = sk.FindDof("r_thigh.rx");
  ASSERT_TRUE(MarkInteresting(state_.project, s, "walker_run", {knee, thigh}).ok());
  ASSERT_EQ(s.examples.size(), 4u);
  EXPECT_EQ(s.examples[3].dofs, (std::vector<std::string>{"l_knee.rx", "r_thigh.rx"}));
  ASSERT_TRUE(MarkInteresting(state_.project, s, "walker_run", {thigh, thigh}).ok());
  EXPECT_EQ(s.examples[3].dofs.size(), 2u);
  ASSERT_TRUE(MarkInteresting(state_.project, s, "walker_run", {knee, thigh}, false).ok());
  EXPECT_EQ(s.examples.size(), 3u);
  EXPECT_EQ(MarkInteresting(state_.project, s, "run", {0}).message(),
            "mark interesting: clip \"run\" animates \"humanoid\", not \"walker\"");
  EXPECT_FALSE(MarkInteresting(state_.project, s, "walker_run", {9999}).ok());
}

TEST_F(EvolveWorkspaceTest, AStepRunsOffTheCallingThread) {
  Gate gate;
  ws_.SetWorkerHookForTest([&] { gate.Wait(); });
  ASSERT_TRUE(ws_.Start(state_));
  gate.WaitForWorker();  // the worker is parked before evaluating generation 0
  ws_.Poll(state_);      // returns: it does not wait for the worker
  EXPECT_TRUE(ws_.Busy());
  EXPECT_TRUE(ws_.Progress().running);
  EXPECT_EQ(ws_.Progress().what, "Starting");
  EXPECT_FALSE(ws_.HasSession());
  EXPECT_EQ(Document(), "");
  EXPECT_FALSE(ws_.NextGeneration(state_));  // one job at a time
  gate.Open();
  Settle();
  EXPECT_TRUE(ws_.HasSession());
  EXPECT_EQ(state_.undo.UndoLabel(), "Evolve: new session");
  EXPECT_NE(Document(), "");
  EXPECT_EQ(ws_.Generation(), 0);
}

TEST_F(EvolveWorkspaceTest, EveryGenerationIsOneUndoStepThatTheWorkspaceFollows) {
  StartSession();
  const std::vector<EvolveTile> gen0 = ws_.AllTiles();
  ASSERT_TRUE(ws_.RunGenerations(state_, 2));
  Settle();
  EXPECT_EQ(ws_.Generation(), 2);
  EXPECT_EQ(state_.undo.UndoLabel(), "Evolve generation 2");
  ASSERT_EQ(ws_.History().size(), 3u);
  EXPECT_TRUE(ws_.History()[2].current);
  state_.Undo();
  state_.Undo();
  ws_.Poll(state_);
  Settle();
  EXPECT_EQ(ws_.Generation(), 0);
  EXPECT_EQ(ws_.History().size(), 1u);
  const std::vector<EvolveTile> back = ws_.AllTiles();
  ASSERT_EQ(back.size(), gen0.size());
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].id, gen0[i].id);
    EXPECT_EQ(back[i].fitness, gen0[i].fitness);
  }
  state_.Redo();
  Settle();
  EXPECT_EQ(ws_.Generation(), 1);
  // Undo of the session itself: no session.
  state_.Undo();
  state_.Undo();
  Settle();
  EXPECT_FALSE(ws_.HasSession());
  EXPECT_TRUE(ws_.AllTiles().empty());
}

TEST_F(EvolveWorkspaceTest, RankingEditsAreRecordedAndMerge) {
  StartSession();
  const std::vector<EvolveTile> tiles = ws_.AllTiles();
  ASSERT_GE(tiles.size(), 4u);
  const uint64_t revision = state_.undo.revision();
  const size_t before_steps = state_.undo.size();
  ASSERT_TRUE(ws_.ThumbsUp(state_, tiles[3].id));
  ASSERT_TRUE(ws_.SetRank(state_, tiles[1].id, 1));
  ASSERT_TRUE(ws_.MoveCandidate(state_, tiles[2].id, 1));
  ASSERT_TRUE(ws_.ThumbsDown(state_, tiles[0].id));
  EXPECT_EQ(ws_.Ranking(),
            (std::vector<uint64_t>{tiles[1].id, tiles[2].id, tiles[3].id, tiles[0].id}));
  EXPECT_GT(state_.undo.revision(), revision);
  EXPECT_EQ(state_.undo.size(), before_steps + 1);  // merged into one step
  const std::vector<EvolveTile> ranked = ws_.AllTiles();
  EXPECT_EQ(ranked[1].rank, 0);
  EXPECT_EQ(ranked[1].thumbs, 1);
  EXPECT_EQ(ranked[0].thumbs, -1);
  EXPECT_EQ(ranked[5].rank, -1);
  // The ranking term's score is in the fitness: the top one gained 1.
  EXPECT_NEAR(ranked[1].fitness - tiles[1].fitness, 1.0, 1e-9);
  // The document holds it, so undo drops the whole ranking at once.
  state_.Undo();
  Settle();
  EXPECT_TRUE(ws_.Ranking().empty());
  ASSERT_TRUE(ws_.TogglePickParent(state_, tiles[4].id));
  EXPECT_TRUE(ws_.AllTiles()[4].parent_pick);
  ASSERT_TRUE(ws_.ClearRanking(state_));
}

TEST_F(EvolveWorkspaceTest, GoToIsUndoableAndSteppingFromItBranches) {
  StartSession();
  ASSERT_TRUE(ws_.RunGenerations(state_, 2));
  Settle();
  ASSERT_TRUE(ws_.GoTo(state_, 0));
  Settle();
  EXPECT_EQ(ws_.Generation(), 0);
  EXPECT_EQ(state_.undo.UndoLabel(), "Evolve: go to generation 0");
  ASSERT_TRUE(ws_.NextGeneration(state_));
  Settle();
  const std::vector<EvolveHistoryPoint> h = ws_.History();
  ASSERT_EQ(h.size(), 4u);
  EXPECT_EQ(h[3].parent, 0);
  EXPECT_EQ(h[3].branch, 1);
  state_.Undo();  // the branch's generation
  state_.Undo();  // the go-to
  Settle();
  EXPECT_EQ(ws_.Generation(), 2);
}

TEST_F(EvolveWorkspaceTest, CandidatePosesComeFromTheBakedMotion) {
  StartSession();
  std::vector<float> pose;
  ASSERT_TRUE(ws_.CandidatePose(0, 0.0f, pose));
  const core::Skeleton& sk = state_.project.scene.characters[1].skeleton;
  EXPECT_EQ(static_cast<int>(pose.size()), sk.DofCount());
  // The evolved r_thigh.rx at t = 0 is the first control point's value.
  auto doc = session::EvolutionDocumentFromText(Document(), "doc");
  ASSERT_TRUE(doc.ok());
  const std::vector<EvolveTile> tiles = ws_.AllTiles();
  const auto& pop = doc->records[0].population;
  const auto ind =
      std::find_if(pop.begin(), pop.end(), [&](auto& i) { return i.id == tiles[0].id; });
  ASSERT_NE(ind, pop.end());
  EXPECT_NEAR(pose[static_cast<size_t>(sk.FindDof("r_thigh.rx"))],
              ind->genome.genes[0].points[0].value, 1e-5f);
  // Looped over the clip's duration.
  std::vector<float> later;
  ASSERT_TRUE(ws_.CandidatePose(0, ws_.CandidateDuration() * 3.0f + 0.25f, later));
  std::vector<float> early;
  ASSERT_TRUE(ws_.CandidatePose(0, 0.25f, early));
  for (size_t k = 0; k < later.size(); ++k) EXPECT_NEAR(later[k], early[k], 1e-4f);
  EXPECT_FALSE(ws_.CandidatePose(99, 0.0f, pose));
  // Pages of the grid.
  ws_.tiles_per_page = 9;
  ws_.page = 0;
  EXPECT_EQ(ws_.Grid().size(), 9u);
}

TEST_F(EvolveWorkspaceTest, KeepMakesAClipOfKeysOneUndoStepAndOpensIt) {
  StartSession();
  const size_t clips = state_.project.clips.size();
  const EvolveTile best = ws_.AllTiles().front();
  const std::string name = ws_.Keep(state_, best.id, "kick");
  ASSERT_EQ(name, "evolved_1") << ws_.error();
  ASSERT_EQ(state_.project.clips.size(), clips + 1);
  const core::Clip& clip = state_.project.clips.back();
  EXPECT_EQ(clip.label, "kick");
  EXPECT_EQ(clip.character, "walker");
  EXPECT_EQ(state_.current_clip, static_cast<int>(clips));
  const auto ch = std::find_if(clip.channels.begin(), clip.channels.end(),
                               [](const core::Channel& c) { return c.target == "r_knee.rx"; });
  ASSERT_NE(ch, clip.channels.end());
  EXPECT_GE(ch->curve.KeyCount(), 2);
  state_.Undo();
  EXPECT_EQ(state_.project.clips.size(), clips);
  EXPECT_EQ(ws_.Keep(state_, 123456, ""), "");
  EXPECT_NE(ws_.error().find("no candidate 123456"), std::string::npos);
}

TEST_F(EvolveWorkspaceTest, TeachNeedsARankingAndProposesTheMustBeLabel) {
  EXPECT_EQ(ws_.DefaultTeachLabel(), "");
  EvolveTermSetup avoid;
  avoid.term = "classifier";
  avoid.label = "jump";
  avoid.must_not_be = true;
  EvolveTermSetup want = avoid;
  want.label = "kick";
  want.must_not_be = false;
  ws_.setup.terms.push_back(avoid);
  ws_.setup.terms.push_back(want);
  EXPECT_EQ(ws_.DefaultTeachLabel(), "kick");
  ws_.setup.terms.pop_back();
  ws_.setup.terms.pop_back();

  StartSession();
  const size_t clips = state_.project.clips.size();
  const uint64_t revision = state_.undo.revision();
  EXPECT_TRUE(ws_.Teach(state_, 3, "kick").empty());
  EXPECT_EQ(ws_.error(), "Teach: rank some candidates first");
  EXPECT_EQ(state_.project.clips.size(), clips);
  EXPECT_EQ(state_.undo.revision(), revision);
}

TEST_F(EvolveWorkspaceTest, TeachKeepsTheTopRankedAsLabelledClipsInOneUndoStep) {
  StartSession();
  const std::vector<EvolveTile> tiles = ws_.AllTiles();
  // Ranked 1st: tile 4, 2nd: tile 1, 3rd: tile 7; the others stay unranked.
  ASSERT_TRUE(ws_.SetRank(state_, tiles[4].id, 1));
  ASSERT_TRUE(ws_.SetRank(state_, tiles[1].id, 2));
  ASSERT_TRUE(ws_.SetRank(state_, tiles[7].id, 3));
  const std::vector<uint64_t> ranked = {tiles[4].id, tiles[1].id, tiles[7].id};
  ASSERT_EQ(ws_.Ranking(), ranked);

  // What Keep makes of each ranked candidate, for comparison.
  std::vector<core::Clip> expected;
  for (uint64_t id : ranked) {
    ASSERT_NE(ws_.Keep(state_, id, ""), "") << ws_.error();
    expected.push_back(state_.project.clips.back());
    state_.Undo();
  }

  const size_t clips = state_.project.clips.size();
  const int current = state_.current_clip;
  // Asking for more than are ranked teaches only the ranked ones.
  const std::vector<std::string> names = ws_.Teach(state_, 5, "kick");
  ASSERT_EQ(names.size(), 3u) << ws_.error();
  EXPECT_EQ(names, (std::vector<std::string>{"evolved_1", "evolved_2", "evolved_3"}));
  EXPECT_EQ(state_.undo.UndoLabel(), "Teach classifier: 3 clips labelled 'kick'");
  ASSERT_EQ(state_.project.clips.size(), clips + 3);
  EXPECT_EQ(state_.current_clip, current);
  for (size_t k = 0; k < 3; ++k) {
    const core::Clip& clip = state_.project.clips[clips + k];
    EXPECT_EQ(clip.name, names[k]);
    EXPECT_EQ(clip.label, "kick");
    EXPECT_EQ(clip.character, "walker");
    // Rank order: clip k is the candidate ranked k-th.
    EXPECT_EQ(clip.channels, expected[k].channels) << "clip " << k;
  }
  // The ranked candidates differ, so the order check above can fail.
  EXPECT_NE(expected[0].channels, expected[1].channels);

  // One undo step removes them all.
  state_.Undo();
  EXPECT_EQ(state_.project.clips.size(), clips);
  state_.Redo();
  ASSERT_EQ(state_.project.clips.size(), clips + 3);
  EXPECT_EQ(state_.project.clips[clips + 2].label, "kick");
  state_.Undo();

  // top_k smaller than the ranking: the best ones only.
  const std::vector<std::string> one = ws_.Teach(state_, 1, "jump");
  ASSERT_EQ(one.size(), 1u) << ws_.error();
  EXPECT_EQ(state_.undo.UndoLabel(), "Teach classifier: 1 clip labelled 'jump'");
  EXPECT_EQ(state_.project.clips.back().channels, expected[0].channels);
  EXPECT_EQ(state_.project.clips.back().label, "jump");
  state_.Undo();

  // No label, no k: refused, nothing changes.
  EXPECT_TRUE(ws_.Teach(state_, 3, "").empty());
  EXPECT_TRUE(ws_.Teach(state_, 0, "kick").empty());
  EXPECT_EQ(state_.project.clips.size(), clips);
}

TEST_F(EvolveWorkspaceTest, AProjectWithADocumentReopensWhereItWas) {
  StartSession();
  ASSERT_TRUE(ws_.NextGeneration(state_));
  Settle();
  ASSERT_TRUE(ws_.ThumbsUp(state_, ws_.AllTiles()[2].id));
  const std::vector<EvolveTile> tiles = ws_.AllTiles();
  const std::string file =
      (std::filesystem::temp_directory_path() / "evolve_workspace_reopen.kinevo").string();
  ASSERT_TRUE(state_.Save(file));

  EditorState other;
  ASSERT_TRUE(other.Open(file));
  EvolveWorkspace& ws = other.evolve();
  do {
    ws.Poll(other);
    while (ws.Busy()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ws.Poll(other);
  } while (ws.Busy());
  ASSERT_TRUE(ws.HasSession()) << ws.error();
  EXPECT_EQ(ws.Generation(), 1);
  EXPECT_EQ(ws.setup, ws_.setup);
  EXPECT_EQ(ws.Ranking(), ws_.Ranking());
  const std::vector<EvolveTile> reopened = ws.AllTiles();
  ASSERT_EQ(reopened.size(), tiles.size());
  for (size_t i = 0; i < tiles.size(); ++i) EXPECT_EQ(reopened[i].id, tiles[i].id);
  // Both continue alike.
  ASSERT_TRUE(ws.NextGeneration(other));
  ASSERT_TRUE(ws_.NextGeneration(state_));
  Settle();
  do {
    while (ws.Busy()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ws.Poll(other);
  } while (ws.Busy());
  EXPECT_EQ(other.project.extensions.at("evolution"), Document());
  std::filesystem::remove(file);
}

TEST_F(EvolveWorkspaceTest, ADamagedDocumentIsReportedWithItsPath) {
  state_.project.extensions["evolution"] = R"({"version": 1, "config": {}, "dofs": [],
    "generations": "many", "current": 0})";
  ws_.Poll(state_);
  Settle();
  EXPECT_FALSE(ws_.HasSession());
  EXPECT_EQ(ws_.error(),
            "demo.kinevo extensions/evolution /generations: expected an array, got a string");
}

TEST_F(EvolveWorkspaceTest, OpeningAnotherProjectDropsTheRunningJob) {
  StartSession();
  Gate gate;
  ws_.SetWorkerHookForTest([&] { gate.Wait(); });
  ASSERT_TRUE(ws_.RunGenerations(state_, 2));
  gate.WaitForWorker();
  auto p = core::LoadProject(kDemo);
  ASSERT_TRUE(p.ok());
  state_.SetProject(std::move(p).value(), "other.kinevo");
  ws_.Poll(state_);  // cancels; does not wait
  gate.Open();
  Settle();
  EXPECT_FALSE(ws_.HasSession());
  EXPECT_EQ(Document(), "");  // nothing of the old run was recorded into the new project
  EXPECT_FALSE(state_.undo.CanUndo());
}

// A small kick / jump classifier over the walker's legs, saved in the
// project as the Learn panel saves it.
void TrainProjectClassifier(core::Project& project) {
  const core::Skeleton& sk = project.scene.characters[1].skeleton;
  learn::ClassifierConfig config;
  config.character = "walker";
  config.section_hidden_units = 2;
  config.motion_hidden_units = 2;
  config.labels = {"kick", "jump"};
  learn::Section legs{"legs", {}};
  for (const char* d : {"l_thigh.rx", "r_thigh.rx", "r_knee.rx"})
    legs.dofs.push_back(sk.FindDof(d));
  config.sections.push_back(legs);
  std::vector<learn::LabelledMotion> examples;
  for (const std::string label : {"kick", "jump"}) {
    const int ci = project.FindClip("walker_" + label);
    auto baked = core::Bake(project.clips[static_cast<size_t>(ci)], sk);
    ASSERT_TRUE(baked.ok());
    examples.push_back({baked.value(), label, {}, label});
  }
  auto classifier = learn::MotionClassifier::Create(config);
  ASSERT_TRUE(classifier.ok());
  learn::ClassifierTrainingOptions options;
  options.network.max_epochs = 5;
  options.attempts = 1;
  options.seed = 3;
  ASSERT_TRUE(classifier->Train(examples, options).ok());
  project.extensions["classifier"] = learn::ClassifierToJson(classifier.value()).dump();
}

TEST_F(EvolveWorkspaceTest, TilesShowTheProjectClassifiersLabelsAndTheHistoryItsScore) {
  TrainProjectClassifier(state_.project);
  EvolveTermSetup cls;
  cls.term = "classifier";
  cls.label = "kick";
  cls.section = "legs";
  ws_.setup.terms.push_back(cls);
  StartSession();
  ASSERT_TRUE(ws_.NextGeneration(state_));
  Settle();
  for (const EvolveTile& t : ws_.AllTiles()) {
    EXPECT_TRUE(t.whole_label == "kick" || t.whole_label == "jump") << t.whole_label;
    ASSERT_EQ(t.section_labels.size(), 1u);
    EXPECT_EQ(t.section_labels[0].rfind("legs: ", 0), 0u);
  }
  for (const EvolveHistoryPoint& h : ws_.History()) {
    EXPECT_GE(h.class_score, 0.0);
    EXPECT_LE(h.class_score, 1.0);
  }
  // Recorded in the document too, so a reopened session plots it.
  auto doc = session::EvolutionDocumentFromText(Document(), "doc");
  ASSERT_TRUE(doc.ok());
  EXPECT_EQ(doc->records[1].class_score, ws_.History()[1].class_score);
}

TEST_F(EvolveWorkspaceTest, RunNShowsProgressAndCancelStopsBeforeTheNextGeneration) {
  StartSession();
  Gate gate;
  ws_.SetWorkerHookForTest([&] { gate.Wait(); });
  ASSERT_TRUE(ws_.RunGenerations(state_, 5));
  gate.WaitForWorker();  // parked before generation 1
  EXPECT_EQ(ws_.Progress().what, "Generation 1 of 5");
  ws_.Cancel();
  gate.Open();
  Settle();
  EXPECT_FALSE(ws_.Busy());
  EXPECT_EQ(ws_.Generation(), 0);  // cancelled before it bred anything
  EXPECT_EQ(state_.undo.UndoLabel(), "Evolve: new session");
  // The next run is not cancelled by the old request.
  ws_.SetWorkerHookForTest({});
  ASSERT_TRUE(ws_.RunGenerations(state_, 2));
  Settle();
  EXPECT_EQ(ws_.Generation(), 2);
}

TEST_F(EvolveWorkspaceTest, ASessionTheCliWroteOpensInTheWorkspace) {
  // tests/data/evolve/tiny_evolve.json is a CLI config (with "keep", and
  // without keys it leaves to the defaults).
  auto text =
      core::ReadFile(std::string(KINEVO_SOURCE_DIR) + "/tests/data/evolve/tiny_evolve.json");
  ASSERT_TRUE(text.ok());
  auto config = core::ParseJson(*text, "tiny_evolve.json");
  ASSERT_TRUE(config.ok());
  auto s = session::EvolutionSession::FromConfig(state_.project, *config, "tiny_evolve.json");
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_TRUE(s->Start().ok());
  s->Step();
  s->Step();
  state_.project.extensions["evolution"] = s->DocumentText();
  Settle();
  ASSERT_TRUE(ws_.HasSession()) << ws_.error();
  EXPECT_EQ(ws_.Generation(), 2);
  EXPECT_EQ(ws_.CandidateCount(), 6);
  EXPECT_EQ(ws_.setup.population, 6);
  EXPECT_EQ(ws_.setup.seed, 7u);
  EXPECT_EQ(ws_.setup.terms.size(), 3u);
  EXPECT_EQ(ws_.setup.terms[1].box_size, glm::vec3(0.3f, 0.2f, 0.3f));
  // It steps on as the session would.
  ASSERT_TRUE(ws_.NextGeneration(state_));
  Settle();
  s->Step();
  EXPECT_EQ(Document(), s->DocumentText());
}

}  // namespace
}  // namespace kinevo::ui
