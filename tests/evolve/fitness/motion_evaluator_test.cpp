// The evaluation pipeline: baking a genome over the base motion matches
// core's Bake of the built clip; FK per frame; problems validate once; and
// two small evolutions on the test leg (a kick that must reach a raised box,
// and evolution driven by the user's ranking alone).
#include "evolve/fitness/motion_evaluator.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "evolve/fitness/ranking.h"
#include "evolve/fitness/terms.h"
#include "evolve/genome/genome_clip.h"
#include "evolve/population/initial.h"
#include "evolve/test_leg.h"

namespace kinevo::evolve {
namespace {

using testing::Leg;
using testing::MakeLeg;

core::Curve Keys(std::initializer_list<std::pair<float, float>> keys) {
  std::vector<core::Key> k;
  for (const auto& [t, v] : keys) k.push_back(core::MakeKey(t, v));
  return core::Curve(std::move(k));
}

// The original kick: the hip swings to -1 rad and back in 1 s; the leg also
// drifts forward; an environment channel rides along.
core::Clip Kick() {
  core::Clip clip;
  clip.name = "kick";
  clip.character = "leg";
  clip.duration = 1.0f;
  clip.frame_rate = 60.0f;
  clip.channels.push_back(
      {"hip.rx", core::ChannelKind::kDof, Keys({{0.0f, 0.0f}, {0.5f, -1.0f}, {1.0f, 0.0f}})});
  clip.channels.push_back({"hip.tz", core::ChannelKind::kDof, Keys({{0.0f, 0.0f}, {1.0f, 0.2f}})});
  clip.channels.push_back(
      {"box.height", core::ChannelKind::kEnvironment, Keys({{0.0f, 1.0f}, {1.0f, 2.0f}})});
  return clip;
}

Genome TwoGenes(const Leg& leg) {
  Genome g;
  g.genes.push_back({leg.hip_rx, {{0.0f, 0.3f}, {0.3f, -1.2f}, {0.7f, -0.4f}, {1.0f, 0.1f}}});
  g.genes.push_back({leg.knee_rx, {{0.0f, 0.0f}, {0.5f, 1.5f}, {1.0f, 0.2f}}});
  return g;
}

std::shared_ptr<const MotionProblem> Problem(const Leg& leg, WeightedSum fitness = {}) {
  auto problem = MotionProblem::Make(leg.skeleton, Kick(), std::move(fitness));
  EXPECT_TRUE(problem.ok()) << problem.message();
  return problem.value();
}

TEST(MotionEvaluator, BakeMatchesCoreBakeOfTheBuiltClip) {
  const Leg leg = MakeLeg();
  const Genome genome = TwoGenes(leg);
  CandidateBaker baker(Problem(leg));
  const Candidate& c = baker.Bake(genome, 17);
  EXPECT_EQ(c.id, 17u);
  EXPECT_EQ(c.genome, &genome);

  const core::Expected<core::Clip> clip = BuildClip(Kick(), genome, leg.skeleton);
  ASSERT_TRUE(clip.ok());
  const core::Expected<core::BakedClip> expected = core::Bake(*clip, leg.skeleton);
  ASSERT_TRUE(expected.ok());
  ASSERT_EQ(c.FrameCount(), 61);
  ASSERT_EQ(c.motion->channel_count(), expected->channel_count());
  ASSERT_EQ(c.motion->environment_names(), expected->environment_names());
  for (int f = 0; f < c.FrameCount(); ++f) {
    for (int ch = 0; ch < expected->channel_count(); ++ch) {
      EXPECT_NEAR(c.motion->at(f, ch), expected->at(f, ch), 1e-6)
          << "frame " << f << " channel " << ch;
    }
    const std::vector<glm::mat4> fk = leg.skeleton.Forward(expected->Pose(f));
    for (int j = 0; j < c.JointCount(); ++j) {
      for (int col = 0; col < 4; ++col) {
        for (int row = 0; row < 4; ++row) {
          EXPECT_NEAR(c.Global(f, j)[col][row], fk[j][col][row], 1e-5);
        }
      }
    }
  }
  // The genome's endpoint values are exactly where the clip starts and ends.
  EXPECT_FLOAT_EQ(c.Dof(0, leg.hip_rx), 0.3f);
  EXPECT_FLOAT_EQ(c.Dof(60, leg.knee_rx), 0.2f);
  EXPECT_NEAR(c.FrameTime(30), 0.5f, 1e-7);
}

TEST(MotionEvaluator, DofsNotEvolvedComeFromTheBaseMotion) {
  const Leg leg = MakeLeg();
  const auto problem = Problem(leg);
  CandidateBaker baker(problem);
  const Candidate& c = baker.Bake(TwoGenes(leg), 0);
  const core::BakedClip& base = problem->base_motion();
  for (int f = 0; f < c.FrameCount(); ++f) {
    EXPECT_EQ(c.Dof(f, leg.tz), base.at(f, leg.tz));
    EXPECT_EQ(c.Dof(f, leg.ty), 0.0f);             // default
    EXPECT_EQ(c.motion->at(f, 4), base.at(f, 4));  // box.height
  }
  EXPECT_FLOAT_EQ(c.Dof(60, leg.tz), 0.2f);
}

TEST(MotionEvaluator, RebakingLeavesNoTraceOfThePreviousGenome) {
  const Leg leg = MakeLeg();
  CandidateBaker baker(Problem(leg));
  const Genome a = TwoGenes(leg);
  Genome b;
  b.genes.push_back({leg.ty, {{0.0f, 0.5f}, {1.0f, 0.5f}}});
  const std::vector<float> first = baker.Bake(a, 1).motion->values();
  const std::vector<float> other = baker.Bake(b, 2).motion->values();
  // b does not evolve hip.rx: it is the base's again, not a's.
  EXPECT_FLOAT_EQ(baker.Bake(b, 2).Dof(0, leg.hip_rx), 0.0f);
  EXPECT_NE(first, other);
  EXPECT_EQ(baker.Bake(a, 1).motion->values(), first);
  // Nor in the joints' matrices: a's moved joints are back to the base's
  // locals, so b after a is b baked fresh, to the bit.
  baker.Bake(a, 1);
  const Candidate& after = baker.Bake(b, 2);
  CandidateBaker fresh(Problem(leg));
  const Candidate& alone = fresh.Bake(b, 2);
  for (int f = 0; f < alone.FrameCount(); ++f) {
    for (int j = 0; j < alone.JointCount(); ++j) {
      ASSERT_EQ(after.Global(f, j), alone.Global(f, j)) << "frame " << f << " joint " << j;
    }
  }
}

// The baker keeps gene samples by content and skips the columns and joints
// a genome shares with the previous one: whatever came before, every bake
// is the fresh bake of that genome, to the bit (samples and matrices).
TEST(MotionEvaluator, RememberedGenesBakeAsAFreshBaker) {
  const Leg leg = MakeLeg();
  const Genome a = TwoGenes(leg);
  Genome knee_changed = a;  // one control point differs by one float step
  knee_changed.genes[1].points[1].value = std::nextafter(1.5f, 2.0f);
  Genome swapped = a;  // the same curves on the other DOFs
  std::swap(swapped.genes[0].dof, swapped.genes[1].dof);
  Genome negative_zero = a;  // -0 equals 0 but is not the same bits
  negative_zero.genes[1].points[0].value = -0.0f;
  Genome hip_only;
  hip_only.genes.push_back(a.genes[0]);
  const std::vector<const Genome*> sequence = {
      &a, &a, &knee_changed, &a, &swapped, &hip_only, &a, &negative_zero, &knee_changed};
  CandidateBaker baker(Problem(leg));
  for (size_t i = 0; i < sequence.size(); ++i) {
    const Candidate& c = baker.Bake(*sequence[i], i);
    CandidateBaker fresh(Problem(leg));
    const Candidate& alone = fresh.Bake(*sequence[i], i);
    ASSERT_EQ(c.motion->values(), alone.motion->values()) << "bake " << i;
    for (int f = 0; f < alone.FrameCount(); ++f) {
      for (int j = 0; j < alone.JointCount(); ++j) {
        ASSERT_EQ(c.Global(f, j), alone.Global(f, j)) << "bake " << i << " frame " << f;
      }
    }
  }
  // The one-step change is seen (the tests above would pass if nothing were
  // remembered; this one fails if a changed gene were taken for a remembered one).
  CandidateBaker one(Problem(leg)), other(Problem(leg));
  EXPECT_NE(one.Bake(a, 0).motion->values(), other.Bake(knee_changed, 0).motion->values());
}

TEST(MotionEvaluator, ProblemRejectsABadClipAndABadTerm) {
  const Leg leg = MakeLeg();
  core::Clip bad = Kick();
  bad.channels.push_back({"elbow.rx", core::ChannelKind::kDof, Keys({{0.0f, 0.0f}})});
  auto problem = MotionProblem::Make(leg.skeleton, bad, {});
  ASSERT_FALSE(problem.ok());
  EXPECT_NE(problem.message().find("elbow.rx"), std::string::npos) << problem.message();

  WeightedSum fitness;
  fitness.Add(std::make_shared<KickDurationTerm>(EffectorPoint{5}, 1.0f));
  problem = MotionProblem::Make(leg.skeleton, Kick(), fitness);
  ASSERT_FALSE(problem.ok());
  EXPECT_NE(problem.message().find("fitness term 0"), std::string::npos) << problem.message();
}

TEST(MotionEvaluator, CheckGenomeNamesTheGene) {
  const Leg leg = MakeLeg();
  const auto problem = Problem(leg);
  Genome g = TwoGenes(leg);
  EXPECT_TRUE(problem->CheckGenome(g).ok());
  g.genes[1].dof = 12;
  EXPECT_EQ(problem->CheckGenome(g).message(),
            "genome gene 1: DOF index 12 is not a DOF of the skeleton");
  g.genes[1].dof = leg.hip_rx;
  EXPECT_EQ(problem->CheckGenome(g).message(),
            "genome gene 1: DOF 'hip.rx' is evolved by two genes");
}

// The paper's first experiment in miniature: from the kick, evolve kicks that
// hit a box raised far above the original kick (whose ankle peaks at 0.46 m;
// the box spans 1.2 .. 1.4 m, reachable only near the hip's -2 rad limit).
// The fitness is the number of hits alone, as in the paper.
TEST(MotionEvaluator, EvolvesAKickThatHitsARaisedBox) {
  const Leg leg = MakeLeg();
  const Box raised{{0.0f, 1.3f, 0.9f}, {0.2f, 0.2f, 0.2f}};
  WeightedSum fitness;
  auto hits = std::make_shared<BoxHitsTerm>(std::vector<EffectorPoint>{{leg.ankle}}, raised);
  fitness.Add(hits, 1.0);
  const auto problem = Problem(leg, fitness);

  const std::vector<int> dofs = {leg.hip_rx, leg.knee_rx};
  const std::vector<GeneLimits> limits = GeneLimitsFor(leg.skeleton, dofs, 8);
  const Genome original = GenomeFromClip(Kick(), leg.skeleton, dofs, 8);
  CandidateBaker baker(problem);
  EXPECT_EQ(hits->Evaluate(baker.Bake(original, 0)), 0.0);

  const SlotChoices choices = {{original.genes[0]}, {original.genes[1]}};
  InitialPopulationConfig init;
  init.size = 30;
  init.seed = 3;
  init.mutation.value_sigma = 0.05;
  GaConfig config;
  config.seed = 3;
  config.threads = 2;
  config.mutation.point_probability = 0.3;
  config.mutation.value_sigma = 0.08;
  GeneticAlgorithm ga(config, limits, MakeEvaluatorFactory(problem));
  ASSERT_TRUE(ga.Initialize(InitialPopulation(choices, limits, init)).ok());
  EXPECT_EQ(ga.Stats().best, 0.0) << "no initial kick reaches the box";
  ga.Run(30);
  const Individual& best = ga.Best();
  EXPECT_GE(best.fitness, 1.0);
  EXPECT_EQ(hits->Evaluate(baker.Bake(best.genome, best.id)), best.fitness);
  // The kept clip is an ordinary keyed clip that core bakes to the same hit.
  const core::Expected<core::Clip> clip = BuildClip(Kick(), best.genome, leg.skeleton);
  ASSERT_TRUE(clip.ok());
  const core::Expected<core::BakedClip> baked = core::Bake(*clip, leg.skeleton);
  ASSERT_TRUE(baked.ok());
  int inside_frames = 0;
  for (int f = 0; f < baked->frame_count(); ++f) {
    inside_frames += raised.Contains(glm::vec3(leg.skeleton.Forward(baked->Pose(f))[leg.ankle][3]));
  }
  EXPECT_GT(inside_frames, 0);
}

// Ranking alone, through the fitness pipeline: the simulated user prefers
// kicks that reach higher; only the ranking term is in the fitness.
TEST(MotionEvaluator, RankingTermAloneDrivesTheMotion) {
  const Leg leg = MakeLeg();
  auto ranking = std::make_shared<RankingTerm>();
  WeightedSum fitness;
  fitness.Add(ranking, 1.0);
  const auto problem = Problem(leg, fitness);
  const std::vector<int> dofs = {leg.hip_rx};
  const std::vector<GeneLimits> limits = GeneLimitsFor(leg.skeleton, dofs, 8);
  const MaxHeightTerm height(EffectorPoint{leg.ankle});
  CandidateBaker baker(problem);
  auto user_view = [&](const Individual& ind) {
    return height.Evaluate(baker.Bake(ind.genome, ind.id));
  };

  GaConfig config;
  config.seed = 4;
  config.threads = 2;
  config.selection = {.method = SelectionMethod::kRank, .rank_pressure = 2.0};
  config.mutation.point_probability = 0.3;
  config.mutation.value_sigma = 0.05;
  GeneticAlgorithm ga(config, limits, MakeEvaluatorFactory(problem));
  const Genome original = GenomeFromClip(Kick(), leg.skeleton, dofs, 8);
  ASSERT_TRUE(
      ga.Initialize(InitialPopulation({{original.genes[0]}}, limits, {.size = 16, .seed = 2}))
          .ok());
  auto best_view = [&] {
    double best = -1e9;
    for (const Individual& ind : ga.population()) best = std::max(best, user_view(ind));
    return best;
  };
  const double start = best_view();
  for (int generation = 0; generation < 20; ++generation) {
    std::vector<const Individual*> shown;
    for (const Individual& ind : ga.population()) shown.push_back(&ind);
    std::stable_sort(shown.begin(), shown.end(), [&](const Individual* a, const Individual* b) {
      return user_view(*a) > user_view(*b);
    });
    std::vector<uint64_t> ids;
    for (const Individual* ind : shown) ids.push_back(ind->id);
    ranking->SetRanking(ids);
    ga.Reevaluate();
    // Fitness is exactly the rank score: the best-ranked has fitness 1.
    EXPECT_EQ(ga.Best().id, ids.front());
    EXPECT_DOUBLE_EQ(ga.Best().fitness, 1.0);
    ga.Step();
  }
  EXPECT_GT(best_view(), start + 0.3);  // the kick reaches at least 0.3 m higher
}

}  // namespace
}  // namespace kinevo::evolve

namespace kinevo::evolve {
namespace {

// The GA's evaluator runs FK on the joints the terms read (the knee and its
// parent here, not the ankle) and scores every genome exactly as a baker
// that computes every joint.
TEST(MotionEvaluator, FkOfTheJointsReadScoresAsFullFk) {
  const testing::Leg leg = testing::MakeLeg();
  WeightedSum fitness;
  fitness.Add(std::make_shared<MaxHeightTerm>(EffectorPoint{leg.knee, {0.0f, -0.1f, 0.0f}}), 1.0);
  fitness.Add(std::make_shared<JointLimitTerm>(), 2.0);
  fitness.Add(std::make_shared<JerkTerm>(), 1e-3);
  const auto problem = Problem(leg, std::move(fitness));
  EXPECT_EQ(std::vector<int>(problem->joints_read().joints().begin(),
                             problem->joints_read().joints().end()),
            (std::vector<int>{leg.hip, leg.knee}));
  MotionEvaluator fast(problem);
  CandidateBaker full(problem, FkJoints::kAll);
  Genome genome = TwoGenes(leg);
  for (int trial = 0; trial < 5; ++trial) {
    genome.genes[0].points[1].value = -1.2f + 0.3f * static_cast<float>(trial);
    const double expected = problem->fitness().Evaluate(full.Bake(genome, 0));
    EXPECT_EQ(fast.Evaluate(genome, 0), expected) << "trial " << trial;
  }
}

}  // namespace
}  // namespace kinevo::evolve

namespace kinevo::evolve {
namespace {

// FK runs only below the joints a genome moves; the others keep the base's
// matrices. Alternating genomes that move different joints (the knee alone,
// then the hip and knee, then the knee again) must each give the FK of
// their own clip on every joint.
TEST(MotionEvaluator, JointsAboveTheMovedOnesKeepTheBaseMatrices) {
  const testing::Leg leg = testing::MakeLeg();
  const auto problem = Problem(leg);
  CandidateBaker baker(problem);
  Genome knee;
  knee.genes.push_back({leg.knee_rx, {{0.0f, 0.2f}, {0.5f, 1.1f}, {1.0f, 0.0f}}});
  const Genome both = TwoGenes(leg);
  const Genome* const order[] = {&knee, &both, &knee};
  for (const Genome* g : order) {
    const Candidate& c = baker.Bake(*g, 0);
    const core::BakedClip expected =
        core::Bake(BuildClip(Kick(), *g, leg.skeleton).value(), leg.skeleton).value();
    for (int f = 0; f < c.FrameCount(); ++f) {
      const std::vector<glm::mat4> fk = leg.skeleton.Forward(expected.Pose(f));
      for (int j = 0; j < c.JointCount(); ++j) {
        for (int col = 0; col < 4; ++col) {
          ASSERT_LE(glm::length(c.Global(f, j)[col] - fk[static_cast<size_t>(j)][col]), 1e-5f)
              << "genes " << g->GeneCount() << " frame " << f << " joint " << j;
        }
      }
    }
  }
}

}  // namespace
}  // namespace kinevo::evolve

namespace kinevo::evolve {
namespace {

// The runtime path keeps per-thread state (each evaluator's cached FK
// subset); a seeded evolution must still not depend on the thread count.
TEST(MotionEvaluator, EvolutionOnTheRuntimePathDoesNotDependOnThreads) {
  const testing::Leg leg = testing::MakeLeg();
  WeightedSum fitness;
  fitness.Add(std::make_shared<MaxHeightTerm>(EffectorPoint{leg.ankle}), 1.0);
  fitness.Add(std::make_shared<BoxAvoidanceTerm>(Box{{0.0f, 0.2f, 0.4f}, {0.3f, 0.3f, 0.3f}}), 5.0);
  fitness.Add(std::make_shared<JerkTerm>(), 1e-4);
  const auto problem = Problem(leg, std::move(fitness));
  const std::vector<int> dofs = {leg.hip_rx, leg.knee_rx};
  const std::vector<GeneLimits> limits = GeneLimitsFor(leg.skeleton, dofs, 6);
  const Genome original = GenomeFromClip(Kick(), leg.skeleton, dofs, 6);
  const SlotChoices choices = {{original.genes[0]}, {original.genes[1]}};
  auto run = [&](int threads) {
    GaConfig config;
    config.seed = 5;
    config.threads = threads;
    config.mutation.point_probability = 0.3;
    GeneticAlgorithm ga(config, limits, MakeEvaluatorFactory(problem));
    EXPECT_TRUE(ga.Initialize(InitialPopulation(choices, limits, {.size = 16, .seed = 5})).ok());
    ga.Run(6);
    std::vector<double> out;
    for (const Individual& ind : ga.population()) out.push_back(ind.fitness);
    return out;
  };
  const std::vector<double> serial = run(1);
  EXPECT_EQ(run(2), serial);
  EXPECT_EQ(run(3), serial);
}

}  // namespace
}  // namespace kinevo::evolve
