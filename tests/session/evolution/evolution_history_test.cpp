// The evolution session's history: the evolution document round-trips
// exactly, a session resumed from it continues bit for bit, damaged
// documents name the JSON path, the user's ranking drives fitness and the
// next generation's parents (alone, it improves a criterion the GA is not
// given), branches differ, picks are the only parents; the config's scene
// props and the project's classifier.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "core/base/random.h"
#include "core/project/project_io.h"
#include "evolve/fitness/terms.h"
#include "session/evolution/evolution_document.h"
#include "session/evolution/evolution_session.h"

namespace kinevo::session {
namespace {

using nlohmann::json;

const std::string kDemo = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";
const std::string kSource = "demo.kinevo extensions/evolution";

json Config(bool with_ranking, bool with_height = true) {
  json c = json::parse(R"({
    "character": "walker",
    "base_clip": "walker_kick",
    "examples": [
      {"clip": "walker_kick", "dofs": ["r_thigh.rx", "r_knee.rx"]},
      {"clip": "walker_jump", "dofs": ["r_thigh.rx", "r_knee.rx"]},
      {"clip": "walker_walk", "dofs": ["r_thigh.rx"]}
    ],
    "max_points": 6,
    "population": 10,
    "generations": 4,
    "mutation": {"point_probability": 0.3, "value_sigma": 0.08},
    "elitism": 1,
    "seed": 11,
    "threads": 2,
    "fitness": []
  })");
  if (with_height) {
    c["fitness"].push_back({{"term", "jerk"}, {"weight", 1e-5}});
    c["fitness"].push_back({{"term", "max_height"}, {"weight", 0.2}, {"joint", "r_toe_tip"}});
  }
  if (with_ranking) c["fitness"].push_back({{"term", "ranking"}, {"weight", 1.0}});
  return c;
}

bool Same(const std::vector<evolve::Individual>& a, const std::vector<evolve::Individual>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].id != b[i].id || !(a[i].genome == b[i].genome)) return false;
    if (std::memcmp(&a[i].fitness, &b[i].fitness, sizeof(double)) != 0) return false;
  }
  return true;
}

class EvolutionHistoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto loaded = core::LoadProject(kDemo);
    ASSERT_TRUE(loaded.ok()) << loaded.message();
    project_ = std::move(loaded).value();
  }

  EvolutionSession Started(const json& config) {
    auto s = EvolutionSession::FromConfig(project_, config, "test.json");
    EXPECT_TRUE(s.ok()) << s.message();
    EvolutionSession session = std::move(s).value();
    EXPECT_TRUE(session.Start().ok());
    return session;
  }

  std::string DocumentError(const json& doc) {
    auto d = EvolutionDocumentFromJson(doc, kSource);
    return d.ok() ? "(accepted)" : d.message();
  }

  // The highest point of the right toe over the motion: the hidden
  // criterion of the simulated user.
  double ToeHeight(const EvolutionSession& s, const evolve::Individual& ind) {
    evolve::CandidateBaker baker(s.setup().problem);
    const evolve::MaxHeightTerm toe({s.setup().problem->skeleton().FindJoint("r_toe_tip")});
    return toe.Evaluate(baker.Bake(ind.genome, ind.id));
  }

  core::Project project_;
};

TEST_F(EvolutionHistoryTest, StartAndStepsAreRecordedAsAChain) {
  EvolutionSession s = Started(Config(false));
  ASSERT_EQ(s.document().records.size(), 1u);
  EXPECT_EQ(s.document().records[0].parent, -1);
  EXPECT_EQ(s.document().config, Config(false));
  s.Step();
  s.Step();
  const EvolutionDocument& d = s.document();
  ASSERT_EQ(d.records.size(), 3u);
  EXPECT_EQ(d.current, 2);
  EXPECT_EQ(d.records[2].parent, 1);
  EXPECT_EQ(d.records[2].generation, 2);
  EXPECT_EQ(d.records[2].branch, 0);
  EXPECT_TRUE(Same(d.records[2].population, s.ga().population()));
  EXPECT_EQ(d.records[2].next_id, s.ga().next_id());
}

TEST_F(EvolutionHistoryTest, TheDocumentRoundTripsExactly) {
  EvolutionSession s = Started(Config(true));
  s.Step();
  ASSERT_TRUE(s.SetRanking(std::vector<uint64_t>{s.ga().population()[3].id}).ok());
  EvolutionDocument doc = s.document();
  // Values that print long and a non-finite fitness survive too.
  doc.records[0].population[1].fitness = -std::numeric_limits<double>::infinity();
  doc.records[0].population[0].genome.genes[0].points[1].value = 0.1f + 1e-7f;
  const std::string text = EvolutionDocumentToText(doc);
  EXPECT_EQ(text.find('\n'), std::string::npos);  // compact
  // ... and canonical: what core's project reader keeps after a reopen
  // (nlohmann's dump of the parsed text), so save + open gives these bytes.
  EXPECT_EQ(nlohmann::json::parse(text).dump(), text);
  auto back = EvolutionDocumentFromText(text, kSource);
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_TRUE(*back == doc);
  EXPECT_EQ(EvolutionDocumentToText(*back), text);
}

TEST_F(EvolutionHistoryTest, TheCachedDocumentTextEqualsAFreshOne) {
  EvolutionSession s = Started(Config(true));
  EXPECT_EQ(s.DocumentText(), EvolutionDocumentToText(s.document()));
  s.Step();
  EXPECT_EQ(s.DocumentText(), EvolutionDocumentToText(s.document()));
  ASSERT_TRUE(s.ThumbsUp(s.ga().population()[2].id).ok());
  EXPECT_EQ(s.DocumentText(), EvolutionDocumentToText(s.document()));
  ASSERT_TRUE(s.SetParents(std::vector<uint64_t>{s.ga().population()[1].id}).ok());
  s.RecordClassScore(0.25);
  EXPECT_EQ(s.DocumentText(), EvolutionDocumentToText(s.document()));
  ASSERT_TRUE(s.GoTo(0).ok());
  ASSERT_TRUE(s.ThumbsDown(s.ga().population()[0].id).ok());
  s.Step();
  EXPECT_EQ(s.DocumentText(), EvolutionDocumentToText(s.document()));
  ASSERT_TRUE(s.Start().ok());  // a new start forgets the old records
  EXPECT_EQ(s.DocumentText(), EvolutionDocumentToText(s.document()));
}

TEST_F(EvolutionHistoryTest, AResumedSessionContinuesBitForBit) {
  EvolutionSession a = Started(Config(true));
  a.Step();
  ASSERT_TRUE(a.ThumbsUp(a.ga().population()[4].id).ok());
  ASSERT_TRUE(a.ThumbsDown(a.ga().population()[0].id).ok());
  a.Step();
  const std::string saved = EvolutionDocumentToText(a.document());
  a.Step();
  a.Step();

  auto doc = EvolutionDocumentFromText(saved, kSource);
  ASSERT_TRUE(doc.ok()) << doc.message();
  auto b = EvolutionSession::FromDocument(project_, std::move(doc).value(), kSource);
  ASSERT_TRUE(b.ok()) << b.message();
  EXPECT_EQ(b->generation(), 2);
  EXPECT_TRUE(Same(b->ga().population(), a.document().records[2].population));
  b->Step();
  b->Step();
  EXPECT_TRUE(Same(b->ga().population(), a.ga().population()));
  EXPECT_EQ(b->document().records.size(), a.document().records.size());
}

TEST_F(EvolutionHistoryTest, ResumingAnEarlierRecordBreedsWhatTheRunBredFromIt) {
  EvolutionSession a = Started(Config(false));
  a.Step();
  a.Step();
  auto b = EvolutionSession::FromDocument(project_, a.document(), kSource, /*record=*/0);
  ASSERT_TRUE(b.ok()) << b.message();
  // Record 0 has a child already: stepping from it branches, so resume
  // from its last record is the way to continue a line ...
  b->Step();
  EXPECT_EQ(b->document().records.back().branch, 1);
  EXPECT_FALSE(Same(b->ga().population(), a.document().records[1].population));
  // ... and the same record without its children continues the line.
  EvolutionDocument first = a.document();
  first.records.resize(1);
  first.current = 0;
  auto c = EvolutionSession::FromDocument(project_, first, kSource);
  ASSERT_TRUE(c.ok()) << c.message();
  c->Step();
  EXPECT_TRUE(Same(c->ga().population(), a.document().records[1].population));
}

TEST_F(EvolutionHistoryTest, GoToAndStepMakesANewBranch) {
  EvolutionSession s = Started(Config(false));
  s.Step();
  s.Step();
  ASSERT_TRUE(s.GoTo(1).ok());
  EXPECT_EQ(s.generation(), 1);
  EXPECT_TRUE(Same(s.ga().population(), s.document().records[1].population));
  s.Step();
  const EvolutionDocument& d = s.document();
  ASSERT_EQ(d.records.size(), 4u);
  EXPECT_EQ(d.records[3].parent, 1);
  EXPECT_EQ(d.records[3].branch, 1);
  EXPECT_EQ(d.records[3].generation, 2);
  // Same parent, same (empty) ranking, another stream: not a copy.
  EXPECT_FALSE(Same(d.records[3].population, d.records[2].population));
  // Stepping on the branch's tip stays on it.
  s.Step();
  EXPECT_EQ(s.document().records[4].branch, 1);
  EXPECT_FALSE(s.GoTo(9).ok());
}

TEST_F(EvolutionHistoryTest, RankingSetsFitnessAndTheNextGenerationsParents) {
  json config = Config(true, /*with_height=*/false);
  config["elitism"] = 0;
  config["crossover_probability"] = 0.0;  // children are mutated copies of one parent
  config["mutation"]["point_probability"] = 0.0;
  EvolutionSession s = Started(config);
  const std::vector<evolve::Individual> pop = s.ga().population();
  // Unranked: every fitness 0.
  for (const auto& i : pop) EXPECT_EQ(i.fitness, 0.0);
  const uint64_t best = pop[7].id, second = pop[2].id;
  ASSERT_TRUE(s.SetRanking(std::vector<uint64_t>{best, second}).ok());
  for (const auto& i : s.ga().population()) {
    EXPECT_EQ(i.fitness, i.id == best ? 1.0 : i.id == second ? 0.5 : 0.0) << i.id;
  }
  EXPECT_EQ(s.document().records[0].ranking, (std::vector<uint64_t>{best, second}));
  EXPECT_EQ(s.SortedPopulation().front().id, best);
  // Rank everyone: with tournaments of 2 the top three are drawn as
  // parents far more often than the bottom three, and a reversed ranking of
  // the same generation (same seed) breeds another next generation.
  std::vector<uint64_t> order;
  for (const auto& i : pop) order.push_back(i.id);
  std::vector<uint64_t> reversed(order.rbegin(), order.rend());
  auto copies_of = [&](const EvolutionSession& session, std::span<const uint64_t> ids) {
    int n = 0;
    for (const auto& child : session.ga().population()) {
      for (uint64_t id : ids) {
        const auto it = std::find_if(pop.begin(), pop.end(), [&](auto& p) { return p.id == id; });
        if (child.genome == it->genome) ++n;
      }
    }
    return n;
  };
  ASSERT_TRUE(s.SetRanking(order).ok());
  EvolutionSession other = Started(config);
  ASSERT_TRUE(other.SetRanking(reversed).ok());
  s.Step();
  other.Step();
  const std::span<const uint64_t> top(order.data(), 3), bottom(order.data() + 7, 3);
  EXPECT_GE(copies_of(s, top), copies_of(s, bottom) + 3);
  EXPECT_GE(copies_of(other, bottom), copies_of(other, top) + 3);
  EXPECT_FALSE(Same(s.ga().population(), other.ga().population()));
  // Errors name the candidate.
  EXPECT_EQ(s.SetRanking(std::vector<uint64_t>{999}).message(),
            "ranking: no candidate 999 in the current generation");
}

TEST_F(EvolutionHistoryTest, ThumbsUpGoesToTheTopAndThumbsDownToTheBottom) {
  EvolutionSession s = Started(Config(true));
  const auto& pop = s.ga().population();
  const uint64_t a = pop[1].id, b = pop[2].id, c = pop[3].id;
  ASSERT_TRUE(s.SetRanking(std::vector<uint64_t>{a, b}).ok());
  ASSERT_TRUE(s.ThumbsUp(c).ok());
  EXPECT_EQ(s.ranking(), (std::vector<uint64_t>{c, a, b}));
  ASSERT_TRUE(s.ThumbsDown(c).ok());
  EXPECT_EQ(s.ranking(), (std::vector<uint64_t>{a, b, c}));
}

TEST_F(EvolutionHistoryTest, RankingAloneImprovesAHiddenCriterion) {
  // The simulated user of the paper's experiment: ranks every generation by
  // the highest toe, which the GA is never given.
  EvolutionSession s = Started(Config(true, /*with_height=*/false));
  auto rank_by_toe = [&] {
    std::vector<std::pair<double, uint64_t>> by;
    for (const auto& i : s.ga().population()) by.push_back({ToeHeight(s, i), i.id});
    std::sort(by.begin(), by.end(), [](auto& x, auto& y) { return x.first > y.first; });
    std::vector<uint64_t> ids;
    for (auto& [h, id] : by) ids.push_back(id);
    EXPECT_TRUE(s.SetRanking(ids).ok());
    double mean = 0.0;
    for (auto& [h, id] : by) mean += h / static_cast<double>(by.size());
    return std::pair<double, double>{by.front().first, mean};
  };
  const auto [best0, mean0] = rank_by_toe();
  std::pair<double, double> last;
  for (int g = 0; g < 12; ++g) {
    s.Step();
    last = rank_by_toe();
  }
  EXPECT_GT(last.first, best0 + 0.05) << "best toe height " << best0 << " -> " << last.first;
  EXPECT_GT(last.second, mean0 + 0.05) << "mean toe height " << mean0 << " -> " << last.second;
}

TEST_F(EvolutionHistoryTest, PickedParentsAreRecordedAndUsedOnce) {
  json config = Config(false);
  config["mutation"]["point_probability"] = 0.0;
  config["crossover_probability"] = 1.0;
  EvolutionSession s = Started(config);
  const auto pop = s.ga().population();
  ASSERT_TRUE(s.SetParents(std::vector<uint64_t>{pop[5].id, pop[6].id}).ok());
  EXPECT_EQ(s.document().records[0].parents, (std::vector<uint64_t>{pop[5].id, pop[6].id}));
  s.Step();
  for (const auto& child : s.ga().population()) {
    for (size_t k = 0; k < child.genome.genes.size(); ++k) {
      EXPECT_TRUE(child.genome.genes[k] == pop[5].genome.genes[k] ||
                  child.genome.genes[k] == pop[6].genome.genes[k]);
    }
  }
  EXPECT_TRUE(s.parents().empty());  // the new record has no picks
  EXPECT_FALSE(s.SetParents(std::vector<uint64_t>{12345}).ok());
}

TEST_F(EvolutionHistoryTest, DamagedDocumentsNameTheJsonPath) {
  EvolutionSession s = Started(Config(false));
  s.Step();
  s.Step();
  const json good = EvolutionDocumentToJson(s.document());
  json d = good;
  d["generations"][2]["population"][5]["genes"][0] = json::array({0.0, 0.1, 0.5});
  EXPECT_EQ(DocumentError(d),
            kSource +
                " /generations/2/population/5/genes/0: expected [t0, v0, t1, v1, ...]: a "
                "non-empty even count of numbers");
  d = good;
  d["generations"][1]["population"][0]["genes"][1][2] = "x";
  EXPECT_EQ(DocumentError(d),
            kSource + " /generations/1/population/0/genes/1/2: expected a number, got a string");
  d = good;
  d["generations"][1]["population"][0]["genes"][0][2] = 0.0;  // time goes back
  EXPECT_EQ(DocumentError(d), kSource +
                                  " /generations/1/population/0/genes/0/2: control point times "
                                  "must increase");
  d = good;
  d["generations"][2]["parent"] = 2;
  EXPECT_EQ(DocumentError(d),
            kSource + " /generations/2/parent: expected an integer in [-1, 1], got 2");
  d = good;
  d["generations"][1]["population"][3]["id"] = d["generations"][1]["population"][2]["id"];
  EXPECT_NE(DocumentError(d).find("/generations/1/population/3/id: id "), std::string::npos)
      << DocumentError(d);
  d = good;
  d["generations"][0]["ranking"] = json::array({777});
  EXPECT_EQ(DocumentError(d), kSource + " /generations/0/ranking/0: no candidate has this id");
  d = good;
  d["current"] = 3;
  EXPECT_EQ(DocumentError(d), kSource + " /current: expected an integer in [-1, 2], got 3");
  d = good;
  d["generations"][0]["population"][0]["fitness"] = "lots";
  EXPECT_EQ(DocumentError(d), kSource +
                                  " /generations/0/population/0/fitness: expected a number, "
                                  "\"nan\", \"inf\" or \"-inf\", got \"lots\"");
  d = good;
  d["generations"][0]["typo"] = 1;
  EXPECT_EQ(DocumentError(d), kSource + " /generations/0/typo: unknown key");
  d = good;
  d["version"] = 2;
  EXPECT_NE(DocumentError(d).find("/version: version 2 is newer"), std::string::npos);
  EXPECT_EQ(EvolutionDocumentFromText("{\"version\": 1,", kSource).ok(), false);
}

TEST_F(EvolutionHistoryTest, RandomlyDamagedDocumentsFailCleanlyOrResume) {
  // Bytes changed at random: reading and resuming either fail with a
  // message naming the document or give a session that steps, never a crash.
  EvolutionSession s = Started(Config(true));
  s.Step();
  const std::string good = EvolutionDocumentToText(s.document());
  core::Rng rng(42);
  int refused = 0, resumed = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string text = good;
    const int edits = 1 + static_cast<int>(rng.Below(3));
    for (int e = 0; e < edits; ++e) {
      const size_t at = static_cast<size_t>(rng.Below(text.size()));
      text[at] = "0123456789-.e,[]{}\"x"[rng.Below(21)];
    }
    auto doc = EvolutionDocumentFromText(text, kSource);
    if (!doc.ok()) {
      EXPECT_EQ(doc.message().rfind(kSource, 0), 0u) << doc.message();
      ++refused;
      continue;
    }
    auto r = EvolutionSession::FromDocument(project_, std::move(doc).value(), kSource);
    if (!r.ok()) {
      EXPECT_NE(r.message().find(kSource), std::string::npos) << r.message();
      ++refused;
      continue;
    }
    r->Step();
    ++resumed;
  }
  EXPECT_GT(refused, 100);
  EXPECT_EQ(refused + resumed, 300);
}

TEST_F(EvolutionHistoryTest, HugeCountsAreRefusedBeforeAllocating) {
  EvolutionSession s = Started(Config(false));
  json d = EvolutionDocumentToJson(s.document());
  json big = json::array();
  for (size_t i = 0; i <= 2 * kMaxEvolutionPoints + 1; ++i) big.push_back(0.0);
  d["generations"][0]["population"][0]["genes"][0] = big;
  EXPECT_NE(DocumentError(d).find("/generations/0/population/0/genes/0: holds"), std::string::npos)
      << DocumentError(d);
}

TEST_F(EvolutionHistoryTest, ADocumentWhoseGenesDoNotFitTheConfigIsRefused) {
  EvolutionSession s = Started(Config(false));
  EvolutionDocument doc = s.document();
  doc.config["examples"][2]["dofs"] = json::array({"r_thigh.rx", "l_knee.rx"});
  auto r = EvolutionSession::FromDocument(project_, doc, kSource);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find(kSource), std::string::npos) << r.message();
}

TEST_F(EvolutionHistoryTest, APropIsReadFromTheSceneInTheCharactersModelSpace) {
  // The demo's walker stands at x = 1.5; the box at (0.75, 0.15, 1.2), 0.4 x 0.3 x 0.4.
  auto box = PropInModelSpace(project_, "walker", "box");
  ASSERT_TRUE(box.ok()) << box.message();
  EXPECT_NEAR(box->center.x, -0.75f, 1e-6f);
  EXPECT_NEAR(box->center.y, 0.15f, 1e-6f);
  EXPECT_NEAR(box->center.z, 1.2f, 1e-6f);
  EXPECT_NEAR(box->size.y, 0.3f, 1e-6f);
  EXPECT_EQ(PropInModelSpace(project_, "walker", "crate").message(),
            "no prop \"crate\" in the scene");
  json c = Config(false);
  c["fitness"].push_back({{"term", "box_hits"}, {"joints", {"r_toe_tip"}}, {"prop", "crate"}});
  auto setup = MakeEvolveSetup(project_, c, "test.json");
  ASSERT_FALSE(setup.ok());
  EXPECT_EQ(setup.message(), "test.json /fitness/2/prop: no prop \"crate\" in the scene");
  c["fitness"][2]["prop"] = "box";
  EXPECT_TRUE(MakeEvolveSetup(project_, c, "test.json").ok());
}

TEST_F(EvolutionHistoryTest, TheProjectClassifierMustExist) {
  json c = Config(false);
  c["fitness"].push_back({{"term", "classifier"}, {"model", "project"}, {"label", "kick"}});
  auto setup = MakeEvolveSetup(project_, c, "test.json");
  ASSERT_FALSE(setup.ok());
  EXPECT_EQ(setup.message(),
            "test.json /fitness/2/model: the project has no trained classifier (train one in "
            "the Learn panel or with kinevo-cli train)");
  project_.extensions["classifier"] = "{\"format\": 3}";
  setup = MakeEvolveSetup(project_, c, "test.json");
  ASSERT_FALSE(setup.ok());
  EXPECT_NE(setup.message().find("the project's classifier"), std::string::npos) << setup.message();
}

TEST_F(EvolutionHistoryTest, KeepWritesTheGenomesPointsAsKeys) {
  EvolutionSession s = Started(Config(false));
  s.Step();
  const evolve::Individual best = s.SortedPopulation().front();
  auto keep = s.KeepCommand(project_, std::span(&best, 1));
  ASSERT_TRUE(keep.ok()) << keep.message();
  ASSERT_TRUE(keep.value()->Apply(project_).ok());
  const core::Clip& clip = project_.clips.back();
  const core::Skeleton& sk = s.setup().problem->skeleton();
  for (const evolve::Gene& g : best.genome.genes) {
    const std::string& name = sk.Dofs()[static_cast<size_t>(g.dof)].name;
    const auto ch = std::find_if(clip.channels.begin(), clip.channels.end(),
                                 [&](const core::Channel& c) { return c.target == name; });
    ASSERT_NE(ch, clip.channels.end()) << name;
    ASSERT_EQ(ch->curve.KeyCount(), g.PointCount());
    for (int k = 0; k < g.PointCount(); ++k) {
      const evolve::ControlPoint& p = g.points[static_cast<size_t>(k)];
      EXPECT_NEAR(ch->curve.key(k).time, p.time * clip.duration, 1e-5f);
      EXPECT_EQ(ch->curve.key(k).value, p.value);
      EXPECT_NEAR(ch->curve.Evaluate(p.time * clip.duration), p.value, 1e-5f);
    }
  }
}

}  // namespace
}  // namespace kinevo::session
