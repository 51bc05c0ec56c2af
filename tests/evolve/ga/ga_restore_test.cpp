// The GA's resume support: a cancel requested before Run is not lost;
// Restore puts back a stored generation exactly (so a resumed session breeds
// the same next generation) and names a bad individual; a stream salt (a
// branch of the history) breeds differently; picked parents are the only
// parents.
#include <algorithm>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "core/base/random.h"
#include "evolve/ga/ga.h"

namespace kinevo::evolve {
namespace {

constexpr int kGenes = 3;

// fitness = the sum of every control point's value: higher values win.
class SumEvaluator : public Evaluator {
 public:
  double Evaluate(const Genome& genome, uint64_t) override {
    double sum = 0.0;
    for (const Gene& g : genome.genes) {
      for (const ControlPoint& p : g.points) sum += p.value;
    }
    return sum;
  }
};

EvaluatorFactory Factory() {
  return [] { return std::make_unique<SumEvaluator>(); };
}

std::vector<GeneLimits> Limits() {
  return std::vector<GeneLimits>(kGenes, GeneLimits{-1, 1, 6});
}

std::vector<Genome> Population(int n, uint64_t seed) {
  core::Rng rng(seed);
  std::vector<Genome> pop(static_cast<size_t>(n));
  for (Genome& g : pop) {
    for (int s = 0; s < kGenes; ++s) {
      Gene gene{s, {}};
      for (int p = 0; p < 3; ++p) {
        gene.points.push_back({p / 2.0f, static_cast<float>(rng.Uniform(-1.0, 1.0))});
      }
      g.genes.push_back(gene);
    }
  }
  return pop;
}

GaConfig Config() {
  GaConfig c;
  c.mutation.point_probability = 0.3;
  c.mutation.value_sigma = 0.1;
  c.elitism = 1;
  c.seed = 5;
  c.threads = 2;
  return c;
}

bool SamePopulation(const std::vector<Individual>& a, const std::vector<Individual>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].id != b[i].id || !(a[i].genome == b[i].genome) || a[i].fitness != b[i].fitness) {
      return false;
    }
  }
  return true;
}

TEST(GaResume, ACancelRequestedBeforeRunStopsThatRunAndIsConsumed) {
  GeneticAlgorithm ga(Config(), Limits(), Factory());
  ASSERT_TRUE(ga.Initialize(Population(8, 1)).ok());
  ga.RequestCancel();
  RunResult r = ga.Run(5);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.generations, 0);
  EXPECT_EQ(ga.generation(), 0);
  // Consumed: the next run goes the whole way.
  r = ga.Run(2);
  EXPECT_FALSE(r.cancelled);
  EXPECT_EQ(r.generations, 2);
  // Cleared explicitly: nothing stops the run.
  ga.RequestCancel();
  EXPECT_TRUE(ga.CancelRequested());
  ga.ClearCancel();
  EXPECT_EQ(ga.Run(1).generations, 1);
}

TEST(GaResume, RestoreContinuesBitIdentically) {
  GeneticAlgorithm a(Config(), Limits(), Factory());
  ASSERT_TRUE(a.Initialize(Population(8, 2)).ok());
  a.Run(3);
  const std::vector<Individual> saved = a.population();
  const int generation = a.generation();
  const uint64_t next_id = a.next_id();
  a.Run(2);

  GeneticAlgorithm b(Config(), Limits(), Factory());
  ASSERT_TRUE(b.Restore(saved, generation, next_id).ok());
  EXPECT_TRUE(SamePopulation(b.population(), saved));
  EXPECT_EQ(b.generation(), 3);
  b.Run(2);
  EXPECT_TRUE(SamePopulation(b.population(), a.population()));
  EXPECT_EQ(b.next_id(), a.next_id());
}

TEST(GaResume, RestoreNamesTheBadIndividualAndChangesNothing) {
  GeneticAlgorithm ga(Config(), Limits(), Factory());
  ASSERT_TRUE(ga.Initialize(Population(4, 3)).ok());
  const std::vector<Individual> before = ga.population();
  std::vector<Individual> bad = before;
  bad[2].genome.genes[1].points[0].value = 7.0f;
  core::Status st = ga.Restore(bad, 4, 10);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message().rfind("evolution: restored individual 2 (id 2): ", 0), 0u) << st.message();
  bad = before;
  bad[3].id = 1;
  EXPECT_EQ(ga.Restore(bad, 4, 10).message(), "evolution: restored population: id 1 appears twice");
  EXPECT_EQ(ga.Restore(before, 4, 3).message(),
            "evolution: restored individual 3 (id 3): the id is not below the next id 3");
  EXPECT_FALSE(ga.Restore(before, -1, 10).ok());
  EXPECT_TRUE(SamePopulation(ga.population(), before));
  EXPECT_EQ(ga.generation(), 0);
}

TEST(GaResume, AStreamSaltBreedsADifferentGeneration) {
  GeneticAlgorithm a(Config(), Limits(), Factory());
  GeneticAlgorithm b(Config(), Limits(), Factory());
  ASSERT_TRUE(a.Initialize(Population(8, 4)).ok());
  ASSERT_TRUE(b.Initialize(Population(8, 4)).ok());
  b.SetStreamSalt(1);
  a.Step();
  b.Step();
  EXPECT_FALSE(SamePopulation(a.population(), b.population()));
  // Salt 0 is the plain run.
  GeneticAlgorithm c(Config(), Limits(), Factory());
  ASSERT_TRUE(c.Initialize(Population(8, 4)).ok());
  c.SetStreamSalt(0);
  c.Step();
  EXPECT_TRUE(SamePopulation(a.population(), c.population()));
}

TEST(GaResume, PickedParentsAreTheOnlyParentsAndTheElite) {
  GaConfig config = Config();
  config.crossover_probability = 1.0;
  config.mutation.point_probability = 0.0;  // children are recombinations only
  GeneticAlgorithm ga(config, Limits(), Factory());
  ASSERT_TRUE(ga.Initialize(Population(10, 6)).ok());
  // Pick the two least fit: the elite and every gene must come from them.
  std::vector<Individual> pop = ga.population();
  std::sort(pop.begin(), pop.end(), [](auto& x, auto& y) { return x.fitness < y.fitness; });
  const std::vector<Individual> picked{pop[0], pop[1]};
  ga.SetParents({picked[0].id, picked[1].id});
  ga.Step();
  EXPECT_EQ(ga.population()[0].id, picked[1].id);  // the fitter of the picks
  for (const Individual& child : ga.population()) {
    for (int s = 0; s < kGenes; ++s) {
      const Gene& g = child.genome.genes[static_cast<size_t>(s)];
      EXPECT_TRUE(g == picked[0].genome.genes[static_cast<size_t>(s)] ||
                  g == picked[1].genome.genes[static_cast<size_t>(s)])
          << "child " << child.id << " slot " << s;
    }
  }
  // The picks last one step.
  ga.Step();
  std::set<uint64_t> ids;
  for (const Individual& i : ga.population()) ids.insert(i.id);
  EXPECT_EQ(ids.size(), 10u);
}

}  // namespace
}  // namespace kinevo::evolve
