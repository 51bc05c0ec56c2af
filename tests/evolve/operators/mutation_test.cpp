// Mutation keeps genes inside their DOF limits, times strictly ordered in
// [0, 1], and the point count within [2, max]; its value noise has the
// configured scale.
#include "evolve/operators/mutation.h"

#include <cmath>

#include <gtest/gtest.h>

namespace kinevo::evolve {
namespace {

Gene MakeGene() {
  Gene g;
  g.dof = 3;
  g.points = {{0.0f, 0.1f}, {0.2f, 0.9f}, {0.2015f, -0.4f}, {0.7f, 0.0f}, {1.0f, 0.5f}};
  return g;
}

TEST(Mutation, TenThousandMutationsStayInBoundsAndOrdered) {
  const GeneLimits limits{-0.5f, 1.0f, 8};
  MutationConfig config;
  config.point_probability = 0.8;
  config.value_sigma = 0.3;  // large, so clamping happens often
  config.time_sigma = 0.2;
  config.insert_probability = 0.3;
  config.remove_probability = 0.3;
  Gene gene = MakeGene();
  core::Rng rng(42);
  int min_count = 100, max_count = 0, at_min = 0, at_max = 0;
  for (int i = 0; i < 10000; ++i) {
    MutateGene(gene, limits, config, rng);
    ASSERT_TRUE(ValidateGene(gene, limits).ok())
        << "after mutation " << i << ": " << ValidateGene(gene, limits).message();
    ASSERT_EQ(gene.points.front().time, 0.0f);
    ASSERT_EQ(gene.points.back().time, 1.0f);
    ASSERT_EQ(gene.dof, 3);
    for (size_t p = 1; p < gene.points.size(); ++p) {
      ASSERT_GE(gene.points[p].time - gene.points[p - 1].time, kMinTimeGap * 0.999f);
    }
    min_count = std::min(min_count, gene.PointCount());
    max_count = std::max(max_count, gene.PointCount());
    for (const ControlPoint& p : gene.points) {
      at_min += p.value == limits.min;
      at_max += p.value == limits.max;
    }
  }
  EXPECT_GE(min_count, 2);
  EXPECT_EQ(max_count, 8);  // insertion reached the maximum and never passed it
  EXPECT_GT(at_min, 0);     // the clamp was exercised on both sides
  EXPECT_GT(at_max, 0);
}

TEST(Mutation, UnpinnedEndpointsStayInsideTheUnitInterval) {
  const GeneLimits limits{-1.0f, 1.0f, 6};
  MutationConfig config;
  config.point_probability = 1.0;
  config.time_sigma = 0.5;
  config.pin_endpoints = false;
  Gene gene = MakeGene();
  core::Rng rng(7);
  bool first_moved = false;
  for (int i = 0; i < 10000; ++i) {
    MutateGene(gene, limits, config, rng);
    ASSERT_TRUE(ValidateGene(gene, limits).ok()) << ValidateGene(gene, limits).message();
    first_moved |= gene.points.front().time > 0.0f;
  }
  EXPECT_TRUE(first_moved);
}

TEST(Mutation, ValueNoiseIsScaledByTheDofRange) {
  // Range 20, sigma 0.01: the value moves by N(0, 0.2^2); far from the limits
  // nothing is clamped. With point_probability 1 every draw counts.
  const GeneLimits limits{-10.0f, 10.0f, 4};
  MutationConfig config;
  config.point_probability = 1.0;
  config.value_sigma = 0.01;
  config.time_sigma = 0.0;
  core::Rng rng(11);
  double sum = 0.0, sum2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    Gene g;
    g.points = {{0.0f, 0.0f}, {1.0f, 0.0f}};
    MutateGene(g, limits, config, rng);
    const double d = g.points[0].value;
    sum += d;
    sum2 += d * d;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(sd, 0.2, 0.2 * 0.03);
}

TEST(Mutation, ZeroProbabilityLeavesTheGeneUnchanged) {
  const GeneLimits limits{-1.0f, 1.0f, 8};
  MutationConfig config;
  config.point_probability = 0.0;
  Gene gene = MakeGene();
  const Gene before = gene;
  core::Rng rng(1);
  EXPECT_EQ(MutateGene(gene, limits, config, rng), 0);
  EXPECT_EQ(gene, before);
}

TEST(Mutation, GenomeMutationTouchesEveryGene) {
  std::vector<GeneLimits> limits(3, GeneLimits{-1.0f, 1.0f, 8});
  Genome genome;
  for (int s = 0; s < 3; ++s) genome.genes.push_back(MakeGene());
  const Genome before = genome;
  MutationConfig config;
  config.point_probability = 1.0;
  core::Rng rng(5);
  EXPECT_EQ(MutateGenome(genome, limits, config, rng), 15);
  for (int s = 0; s < 3; ++s) EXPECT_NE(genome.genes[s], before.genes[s]);
}

}  // namespace
}  // namespace kinevo::evolve
