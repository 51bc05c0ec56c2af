// The initial population: the ordered Cartesian product of the slot choices,
// sampled down or topped up with mutants.
#include "evolve/population/initial.h"

#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace kinevo::evolve {
namespace {

// A gene whose value names (slot, choice) so genomes can be read back.
Gene Choice(int slot, int choice) {
  const float v = static_cast<float>(slot * 10 + choice) * 0.01f;
  return {slot, {{0.0f, v}, {0.5f, v}, {1.0f, v}}};
}

SlotChoices Make(const std::vector<int>& counts) {
  SlotChoices choices(counts.size());
  for (size_t s = 0; s < counts.size(); ++s) {
    for (int c = 0; c < counts[s]; ++c) choices[s].push_back(Choice(static_cast<int>(s), c));
  }
  return choices;
}

// The choice index each gene of a genome came from.
std::vector<int> Digits(const Genome& g) {
  std::vector<int> d;
  for (const Gene& gene : g.genes) {
    d.push_back(static_cast<int>(gene.points[0].value * 100.0f + 0.5f) - gene.dof * 10);
  }
  return d;
}

std::vector<GeneLimits> Limits(size_t n) {
  return std::vector<GeneLimits>(n, GeneLimits{-1.0f, 1.0f, 8});
}

TEST(InitialPopulation, ProductSizeIsTheProductOfTheChoiceCounts) {
  EXPECT_EQ(ProductSize(Make({2, 1, 3})), 6u);
  EXPECT_EQ(ProductSize(Make({4, 5})), 20u);
  EXPECT_EQ(ProductSize(Make({})), 1u);
  EXPECT_EQ(ProductSize(Make({3, 0, 2})), 0u);
}

TEST(InitialPopulation, ProductSizeSaturates) {
  // 2^70 combinations do not fit in 64 bits.
  EXPECT_EQ(ProductSize(Make(std::vector<int>(70, 2))), UINT64_MAX);
}

TEST(InitialPopulation, ThreeSlotProductInLexicographicOrder) {
  // Slot 0 varies slowest, slot 2 fastest.
  const std::vector<Genome> all = CartesianProduct(Make({2, 1, 3}));
  const std::vector<std::vector<int>> expected = {{0, 0, 0}, {0, 0, 1}, {0, 0, 2},
                                                  {1, 0, 0}, {1, 0, 1}, {1, 0, 2}};
  ASSERT_EQ(all.size(), expected.size());
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(Digits(all[i]), expected[i]) << "element " << i;
    ASSERT_EQ(all[i].GeneCount(), 3);
    for (int s = 0; s < 3; ++s) EXPECT_EQ(all[i].genes[s], Choice(s, expected[i][s]));
  }
}

TEST(InitialPopulation, ProductElementDecodesMixedRadix) {
  const SlotChoices choices = Make({3, 4, 5});
  EXPECT_EQ(Digits(ProductElement(choices, 0)), (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(Digits(ProductElement(choices, 59)), (std::vector<int>{2, 3, 4}));
  // 37 = 1 * 20 + 3 * 5 + 2.
  EXPECT_EQ(Digits(ProductElement(choices, 37)), (std::vector<int>{1, 3, 2}));
}

TEST(InitialPopulation, ExactFitIsTheWholeProduct) {
  const SlotChoices choices = Make({2, 1, 3});
  const std::vector<Genome> pop = InitialPopulation(choices, Limits(3), {.size = 6, .seed = 4});
  EXPECT_EQ(pop, CartesianProduct(choices));
}

TEST(InitialPopulation, LargerProductIsSampledWithoutReplacementInOrder) {
  const SlotChoices choices = Make({4, 5, 6});  // 120 combinations
  const std::vector<Genome> pop = InitialPopulation(choices, Limits(3), {.size = 50, .seed = 9});
  ASSERT_EQ(pop.size(), 50u);
  std::set<std::vector<int>> distinct;
  std::vector<int> previous;
  for (const Genome& g : pop) {
    const std::vector<int> d = Digits(g);
    EXPECT_TRUE(distinct.insert(d).second) << "a combination was drawn twice";
    if (!previous.empty()) {
      EXPECT_LT(previous, d) << "not in product order";
    }
    previous = d;
  }
  // Deterministic for a seed, different for another.
  EXPECT_EQ(pop, InitialPopulation(choices, Limits(3), {.size = 50, .seed = 9}));
  EXPECT_NE(pop, InitialPopulation(choices, Limits(3), {.size = 50, .seed = 10}));
}

TEST(InitialPopulation, SamplingIsUniformOverCombinations) {
  // Drawing 3 of 6 combinations: each is picked with probability 1/2.
  const SlotChoices choices = Make({2, 3});
  std::vector<int> picked(6, 0);
  const int runs = 4000;
  for (int r = 0; r < runs; ++r) {
    for (const Genome& g :
         InitialPopulation(choices, Limits(2), {.size = 3, .seed = uint64_t(r)})) {
      const std::vector<int> d = Digits(g);
      ++picked[d[0] * 3 + d[1]];
    }
  }
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(picked[i] / double(runs), 0.5, 0.03) << "combination " << i;
}

TEST(InitialPopulation, HugeProductStillSamplesDistinctGenomes) {
  const SlotChoices choices = Make(std::vector<int>(70, 2));
  const std::vector<Genome> pop = InitialPopulation(choices, Limits(70), {.size = 20, .seed = 1});
  ASSERT_EQ(pop.size(), 20u);
  std::set<std::vector<int>> distinct;
  for (const Genome& g : pop) distinct.insert(Digits(g));
  EXPECT_EQ(distinct.size(), 20u);
}

TEST(InitialPopulation, SmallerProductIsToppedUpWithMutants) {
  const SlotChoices choices = Make({2, 1, 3});  // 6 combinations
  const std::vector<GeneLimits> limits = Limits(3);
  const std::vector<Genome> pop = InitialPopulation(choices, limits, {.size = 20, .seed = 3});
  ASSERT_EQ(pop.size(), 20u);
  const std::vector<Genome> all = CartesianProduct(choices);
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(pop[i], all[i]) << "the product comes first, in order";
  int changed = 0;
  for (size_t j = 6; j < 20; ++j) {
    // Mutant j - 6 comes from combination (j - 6) mod 6: same DOFs and counts.
    const Genome& source = all[(j - 6) % 6];
    ASSERT_EQ(pop[j].GeneCount(), 3);
    for (int s = 0; s < 3; ++s) EXPECT_EQ(pop[j].genes[s].dof, source.genes[s].dof);
    changed += pop[j] != source;
    EXPECT_TRUE(ValidateGenome(pop[j], limits).ok());
  }
  EXPECT_EQ(changed, 14);  // 14 mutants, each differs from its source
}

}  // namespace
}  // namespace kinevo::evolve
