// The user's ranking as a fitness term: scores by rank, and ranking alone
// drives evolution (a simulated user ranks by a preference the GA never sees).
#include "evolve/fitness/ranking.h"

#include <algorithm>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "evolve/ga/ga.h"

namespace kinevo::evolve {
namespace {

TEST(Ranking, ScoresFollowTheOrder) {
  RankingTerm ranking;
  const std::vector<uint64_t> order = {42, 7, 99, 7, 3};  // 7 listed twice keeps place 1
  ranking.SetRanking(order);
  EXPECT_EQ(ranking.RankedCount(), 4);
  EXPECT_DOUBLE_EQ(ranking.Score(42), 1.0);
  EXPECT_DOUBLE_EQ(ranking.Score(7), 0.75);
  EXPECT_DOUBLE_EQ(ranking.Score(99), 0.5);
  EXPECT_DOUBLE_EQ(ranking.Score(3), 0.25);
  EXPECT_DOUBLE_EQ(ranking.Score(1000), 0.0);
  RankingTerm generous(0.5);
  EXPECT_DOUBLE_EQ(generous.Score(1000), 0.5);
}

// The GA sees only the ranking; the simulated user prefers genomes whose
// values are near 0.8.
class RankingEvaluator : public Evaluator {
 public:
  explicit RankingEvaluator(const RankingTerm* ranking) : ranking_(ranking) {}
  double Evaluate(const Genome&, uint64_t id) override { return ranking_->Score(id); }

 private:
  const RankingTerm* ranking_;
};

double HiddenPreference(const Genome& g) {
  double e = 0.0;
  for (const Gene& gene : g.genes) {
    for (const ControlPoint& p : gene.points) e += (p.value - 0.8) * (p.value - 0.8);
  }
  return -e;
}

std::vector<uint64_t> UserRanks(const std::vector<Individual>& pop) {
  std::vector<size_t> order(pop.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return HiddenPreference(pop[a].genome) > HiddenPreference(pop[b].genome);
  });
  std::vector<uint64_t> ids;
  for (size_t i : order) ids.push_back(pop[i].id);
  return ids;
}

TEST(Ranking, RankingAloneDrivesEvolution) {
  RankingTerm ranking;
  GaConfig config;
  config.selection = {.method = SelectionMethod::kRank, .rank_pressure = 2.0};
  config.mutation.point_probability = 0.2;
  config.mutation.value_sigma = 0.05;
  config.elitism = 2;
  config.seed = 5;
  config.threads = 2;
  const std::vector<GeneLimits> limits(3, GeneLimits{-1.0f, 1.0f, 8});
  GeneticAlgorithm ga(config, limits, [&] { return std::make_unique<RankingEvaluator>(&ranking); });
  core::Rng rng(1);
  std::vector<Genome> initial(20);
  for (Genome& g : initial) {
    for (int s = 0; s < 3; ++s) {
      g.genes.push_back(
          {s, {{0.0f, float(rng.Uniform(-1, 0))}, {1.0f, float(rng.Uniform(-1, 0))}}});
    }
  }
  ASSERT_TRUE(ga.Initialize(initial).ok());
  auto best_preference = [&] {
    double best = -1e9;
    for (const Individual& ind : ga.population())
      best = std::max(best, HiddenPreference(ind.genome));
    return best;
  };
  const double start = best_preference();
  for (int generation = 0; generation < 40; ++generation) {
    // The user ranks what they see; fitness then follows the ranks exactly.
    const std::vector<uint64_t> ids = UserRanks(ga.population());
    ranking.SetRanking(ids);
    ga.Reevaluate();
    const int n = static_cast<int>(ids.size());
    for (const Individual& ind : ga.population()) {
      const int place = static_cast<int>(std::find(ids.begin(), ids.end(), ind.id) - ids.begin());
      ASSERT_DOUBLE_EQ(ind.fitness, double(n - place) / n);
    }
    ga.Step();
  }
  const double end = best_preference();
  // Values started in [-1, 0] (preference <= -6 * 0.64 = -3.84); they move
  // toward 0.8.
  EXPECT_LT(start, -3.8);
  EXPECT_GT(end, start + 3.0);
}

}  // namespace
}  // namespace kinevo::evolve
