// Single-point crossover cuts exactly at c; the cut is uniform in [1, n-1];
// within-curve crossover splices control points at a time.
#include "evolve/operators/crossover.h"

#include <vector>

#include <gtest/gtest.h>

namespace kinevo::evolve {
namespace {

// Genes tagged by parent (value) and slot (dof).
Genome Tagged(float parent, int n) {
  Genome g;
  for (int s = 0; s < n; ++s) g.genes.push_back({s, {{0.0f, parent}, {1.0f, parent + s}}});
  return g;
}

TEST(Crossover, CutGivesAPrefixOfAAndASuffixOfB) {
  const int n = 7;
  const Genome a = Tagged(1.0f, n), b = Tagged(2.0f, n);
  for (int c = 0; c <= n; ++c) {
    Genome ab, ba;
    SinglePointCrossover(a, b, c, &ab, &ba);
    ASSERT_EQ(ab.GeneCount(), n);
    ASSERT_EQ(ba.GeneCount(), n);
    for (int s = 0; s < n; ++s) {
      EXPECT_EQ(ab.genes[s], s < c ? a.genes[s] : b.genes[s]) << "c=" << c << " s=" << s;
      EXPECT_EQ(ba.genes[s], s < c ? b.genes[s] : a.genes[s]) << "c=" << c << " s=" << s;
    }
  }
}

TEST(Crossover, CutIsUniformOverOneToNMinusOne) {
  const int n = 5;
  std::vector<int> count(n + 1, 0);
  core::Rng rng(9);
  const int draws = 40000;
  for (int i = 0; i < draws; ++i) ++count[DrawCut(n, rng)];
  EXPECT_EQ(count[0], 0);
  EXPECT_EQ(count[n], 0);
  for (int c = 1; c < n; ++c) EXPECT_NEAR(count[c] / double(draws), 0.25, 0.01) << "c=" << c;
}

TEST(Crossover, TwoGenesAlwaysCutInTheMiddle) {
  core::Rng rng(1);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(DrawCut(2, rng), 1);
}

TEST(Crossover, CurveCrossoverSplicesAtTheCutTime) {
  const Gene a{4, {{0.0f, 1.0f}, {0.3f, 2.0f}, {0.6f, 3.0f}, {1.0f, 4.0f}}};
  const Gene b{9, {{0.0f, -1.0f}, {0.5f, -2.0f}, {1.0f, -3.0f}}};
  const Gene child = CurveCrossover(a, b, 0.4f, 16);
  const Gene expected{4, {{0.0f, 1.0f}, {0.3f, 2.0f}, {0.5f, -2.0f}, {1.0f, -3.0f}}};
  EXPECT_EQ(child, expected);
  EXPECT_TRUE(ValidateGene(child, {-5.0f, 5.0f, 16}).ok());
}

TEST(Crossover, CurveCrossoverDropsPointsNearTheCutToRespectTheMaximum) {
  const Gene a{0, {{0.0f, 0.0f}, {0.1f, 1.0f}, {0.35f, 2.0f}}};
  const Gene b{0, {{0.0f, 9.0f}, {0.4f, 3.0f}, {0.8f, 4.0f}, {1.0f, 5.0f}}};
  // Spliced at 0.38: 0, 0.1, 0.35, 0.4, 0.8, 1.0 (6 points); the limit of 4
  // drops 0.4 then 0.35, the two nearest the cut.
  const Gene child = CurveCrossover(a, b, 0.38f, 4);
  const Gene expected{0, {{0.0f, 0.0f}, {0.1f, 1.0f}, {0.8f, 4.0f}, {1.0f, 5.0f}}};
  EXPECT_EQ(child, expected);
}

TEST(Crossover, CurveCrossoverKeepsTimesStrictlyIncreasing) {
  core::Rng rng(3);
  const Gene a{0, {{0.0f, 0.0f}, {0.25f, 1.0f}, {0.5f, 0.0f}, {0.75f, 1.0f}, {1.0f, 0.0f}}};
  const Gene b{0, {{0.0f, 1.0f}, {0.2f, 0.0f}, {0.5004f, 1.0f}, {1.0f, 1.0f}}};
  for (int i = 0; i < 1000; ++i) {
    const float tau = DrawCutTime(rng);
    ASSERT_GT(tau, 0.0f);
    ASSERT_LT(tau, 1.0f);
    const Gene child = CurveCrossover(a, b, tau, 5);
    ASSERT_TRUE(ValidateGene(child, {-1.0f, 2.0f, 5}).ok())
        << ValidateGene(child, {-1.0f, 2.0f, 5}).message();
    ASSERT_EQ(child.points.front().time, 0.0f);
    ASSERT_EQ(child.points.back().time, 1.0f);
  }
}

}  // namespace
}  // namespace kinevo::evolve
