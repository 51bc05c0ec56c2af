// The simple and steady-state GA on a toy numeric problem: every control
// point value should reach its slot's target. Proves elitism keeps the best,
// determinism for a seed (whatever the thread count), convergence, and
// cancellation.
#include "evolve/ga/ga.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace kinevo::evolve {
namespace {

constexpr int kGenes = 6;
constexpr int kPoints = 4;

float Target(int slot) {
  return 0.3f * static_cast<float>(slot) - 0.6f;
}

// fitness = -sum over genes and points of (value - target)^2; 0 is optimal.
class ToyEvaluator : public Evaluator {
 public:
  double Evaluate(const Genome& genome, uint64_t) override {
    double e = 0.0;
    for (const Gene& g : genome.genes) {
      for (const ControlPoint& p : g.points) {
        const double d = p.value - Target(g.dof);
        e += d * d;
      }
    }
    return -e;
  }
};

EvaluatorFactory ToyFactory() {
  return [] { return std::make_unique<ToyEvaluator>(); };
}

std::vector<GeneLimits> ToyLimits() {
  return std::vector<GeneLimits>(kGenes, GeneLimits{-1.0f, 1.0f, 8});
}

std::vector<Genome> RandomPopulation(int n, uint64_t seed) {
  core::Rng rng(seed);
  std::vector<Genome> pop(static_cast<size_t>(n));
  for (Genome& g : pop) {
    for (int s = 0; s < kGenes; ++s) {
      Gene gene{s, {}};
      for (int p = 0; p < kPoints; ++p) {
        gene.points.push_back({p / float(kPoints - 1), static_cast<float>(rng.Uniform(-1.0, 1.0))});
      }
      g.genes.push_back(gene);
    }
  }
  return pop;
}

GaConfig ToyConfig() {
  GaConfig c;
  c.selection = {.method = SelectionMethod::kTournament, .tournament_size = 2};
  c.crossover_probability = 0.9;
  c.mutation.point_probability = 0.1;
  c.mutation.value_sigma = 0.05;
  c.elitism = 1;
  c.seed = 77;
  c.threads = 2;
  return c;
}

TEST(GeneticAlgorithm, InitializeRejectsAnInvalidGenome) {
  GeneticAlgorithm ga(ToyConfig(), ToyLimits(), ToyFactory());
  std::vector<Genome> pop = RandomPopulation(4, 1);
  pop[2].genes[3].points[1].value = 5.0f;
  const core::Status s = ga.Initialize(pop);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind("evolution: initial genome 2: genome gene 3 point 1: value 5", 0), 0u)
      << s.message();
  EXPECT_FALSE(ga.Initialize(RandomPopulation(1, 1)).ok());
  pop = RandomPopulation(4, 1);
  std::swap(pop[3].genes[0], pop[3].genes[1]);
  EXPECT_EQ(
      ga.Initialize(pop).message(),
      "evolution: initial genome 3: gene 0 animates DOF 1 but genome 0's gene 0 animates DOF 0");
}

TEST(GeneticAlgorithm, InitializeAssignsIdsAndEvaluates) {
  GeneticAlgorithm ga(ToyConfig(), ToyLimits(), ToyFactory());
  const std::vector<Genome> pop = RandomPopulation(10, 2);
  ASSERT_TRUE(ga.Initialize(pop).ok());
  ToyEvaluator toy;
  for (size_t i = 0; i < pop.size(); ++i) {
    EXPECT_EQ(ga.population()[i].id, i);
    EXPECT_EQ(ga.population()[i].fitness, toy.Evaluate(pop[i], i));
  }
  EXPECT_EQ(ga.generation(), 0);
}

TEST(GeneticAlgorithm, ElitismKeepsTheBest) {
  GaConfig config = ToyConfig();
  config.mutation.point_probability =
      0.5;  // disruptive, so losing the best is likely without elites
  config.mutation.value_sigma = 0.3;
  GeneticAlgorithm ga(config, ToyLimits(), ToyFactory());
  ASSERT_TRUE(ga.Initialize(RandomPopulation(30, 3)).ok());
  double best = ga.Stats().best;
  uint64_t best_id = ga.Best().id;
  int steps = 0;
  ga.Run(60, [&](const GenerationStats& s) {
    EXPECT_GE(s.best, best) << "generation " << s.generation;
    // The previous best is still in the population, unchanged.
    bool found = false;
    for (const Individual& ind : ga.population()) found |= ind.id == best_id;
    EXPECT_TRUE(found) << "generation " << s.generation;
    best = s.best;
    best_id = s.best_id;
    ++steps;
    return true;
  });
  EXPECT_EQ(steps, 60);
}

TEST(GeneticAlgorithm, WithoutElitismTheBestCanBeLost) {
  // The contrast to the test above: the same disruptive run with no elites
  // loses its best individual at some generation.
  GaConfig config = ToyConfig();
  config.mutation.point_probability = 0.5;
  config.mutation.value_sigma = 0.3;
  config.elitism = 0;
  GeneticAlgorithm ga(config, ToyLimits(), ToyFactory());
  ASSERT_TRUE(ga.Initialize(RandomPopulation(30, 3)).ok());
  double best = ga.Stats().best;
  int decreases = 0;
  ga.Run(60, [&](const GenerationStats& s) {
    decreases += s.best < best;
    best = s.best;
    return true;
  });
  EXPECT_GT(decreases, 0);
}

TEST(GeneticAlgorithm, SameSeedGivesIdenticalPopulations) {
  GaConfig config = ToyConfig();
  config.curve_crossover_probability = 0.3;
  config.mutation.insert_probability = 0.1;
  config.mutation.remove_probability = 0.1;
  auto run = [&](uint64_t seed, int threads) {
    GaConfig c = config;
    c.seed = seed;
    c.threads = threads;
    GeneticAlgorithm ga(c, ToyLimits(), ToyFactory());
    EXPECT_TRUE(ga.Initialize(RandomPopulation(24, 5)).ok());
    ga.Run(15);
    return ga.population();
  };
  const std::vector<Individual> a = run(11, 2);
  const std::vector<Individual> b = run(11, 2);
  const std::vector<Individual> serial = run(11, 1);
  const std::vector<Individual> other = run(12, 2);
  ASSERT_EQ(a.size(), b.size());
  bool differs_from_other = false;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].genome, b[i].genome) << i;
    EXPECT_EQ(a[i].fitness, b[i].fitness) << i;
    EXPECT_EQ(a[i].id, b[i].id) << i;
    EXPECT_EQ(a[i].genome, serial[i].genome) << i;
    EXPECT_EQ(a[i].fitness, serial[i].fitness) << i;
    differs_from_other |= a[i].genome != other[i].genome;
  }
  EXPECT_TRUE(differs_from_other);
}

TEST(GeneticAlgorithm, SimpleGaConvergesOnTheToyProblem) {
  GeneticAlgorithm ga(ToyConfig(), ToyLimits(), ToyFactory());
  ASSERT_TRUE(ga.Initialize(RandomPopulation(60, 8)).ok());
  const double initial = ga.Stats().best;
  EXPECT_LT(initial, -2.0);  // 24 values uniform in [-1, 1]: far from the targets
  const RunResult r = ga.Run(80);
  EXPECT_EQ(r.generations, 80);
  EXPECT_FALSE(r.cancelled);
  EXPECT_EQ(ga.generation(), 80);
  EXPECT_GT(ga.Stats().best, -0.05);
  EXPECT_GT(ga.Stats().mean, -0.5);
  // Every value of the best genome is near its target.
  for (const Gene& g : ga.Best().genome.genes) {
    for (const ControlPoint& p : g.points) EXPECT_NEAR(p.value, Target(g.dof), 0.15);
  }
}

TEST(GeneticAlgorithm, SteadyStateNeverLosesTheBestAndConverges) {
  GaConfig config = ToyConfig();
  config.variant = GaVariant::kSteadyState;
  config.replacement_fraction = 0.25;
  GeneticAlgorithm ga(config, ToyLimits(), ToyFactory());
  ASSERT_TRUE(ga.Initialize(RandomPopulation(40, 9)).ok());
  double best = ga.Stats().best;
  ga.Run(300, [&](const GenerationStats& s) {
    EXPECT_GE(s.best, best);
    EXPECT_EQ(s.evaluations, 10);  // round(0.25 * 40) children per step
    best = s.best;
    return true;
  });
  EXPECT_EQ(ga.population().size(), 40u);
  EXPECT_GT(ga.Stats().best, -0.05);
}

TEST(GeneticAlgorithm, SteadyStateReplacesTheWorst) {
  // One step with m = 5 children: the parents that left are the worst ones,
  // and each was replaced by exactly one surviving child.
  GaConfig config = ToyConfig();
  config.variant = GaVariant::kSteadyState;
  config.replacement_fraction = 0.5;
  GeneticAlgorithm ga(config, ToyLimits(), ToyFactory());
  ASSERT_TRUE(ga.Initialize(RandomPopulation(10, 4)).ok());
  const std::vector<Individual> before = ga.population();
  ga.Step();
  const std::vector<Individual>& after = ga.population();
  ASSERT_EQ(after.size(), 10u);
  double worst_survivor = 1e9, best_dropped = -1e9;
  int dropped = 0, children = 0;
  for (size_t i = 0; i < 10; ++i) {
    if (after[i].id == before[i].id) {
      worst_survivor = std::min(worst_survivor, after[i].fitness);
    } else {
      best_dropped = std::max(best_dropped, before[i].fitness);
      ++dropped;
      EXPECT_GE(after[i].id, 10u) << "a freed slot holds a child";
    }
    children += after[i].id >= 10;
  }
  EXPECT_EQ(children, dropped);
  EXPECT_LE(dropped, 5);
  EXPECT_GT(dropped, 0);
  for (const Individual& ind : after) EXPECT_GE(ind.fitness, best_dropped);
  EXPECT_GE(worst_survivor, best_dropped);
}

TEST(GeneticAlgorithm, ProgressCallbackCancels) {
  GeneticAlgorithm ga(ToyConfig(), ToyLimits(), ToyFactory());
  ASSERT_TRUE(ga.Initialize(RandomPopulation(10, 1)).ok());
  std::vector<int> seen;
  const RunResult r = ga.Run(50, [&](const GenerationStats& s) {
    seen.push_back(s.generation);
    EXPECT_LE(s.worst, s.mean);
    EXPECT_LE(s.mean, s.best);
    return s.generation < 3;
  });
  EXPECT_EQ(r.generations, 3);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(ga.generation(), 3);
}

TEST(GeneticAlgorithm, RequestCancelStopsAfterTheCurrentGeneration) {
  GeneticAlgorithm ga(ToyConfig(), ToyLimits(), ToyFactory());
  ASSERT_TRUE(ga.Initialize(RandomPopulation(10, 1)).ok());
  const RunResult r = ga.Run(50, [&](const GenerationStats& s) {
    if (s.generation == 2) ga.RequestCancel();
    return true;
  });
  EXPECT_EQ(r.generations, 2);
  EXPECT_TRUE(r.cancelled);
}

TEST(GeneticAlgorithm, IdsAreUniqueAndElitesKeepTheirs) {
  GeneticAlgorithm ga(ToyConfig(), ToyLimits(), ToyFactory());
  ASSERT_TRUE(ga.Initialize(RandomPopulation(10, 1)).ok());
  const uint64_t elite = ga.Best().id;
  ga.Step();
  EXPECT_EQ(ga.population()[0].id, elite);
  // 9 children, ids 10 .. 18 in breeding order.
  for (size_t i = 1; i < 10; ++i) EXPECT_EQ(ga.population()[i].id, 9 + i);
}

}  // namespace
}  // namespace kinevo::evolve
