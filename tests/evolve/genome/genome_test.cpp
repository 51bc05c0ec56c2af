// The genome representation: validation messages, repair, interpolation.
#include "evolve/genome/genome.h"

#include <gtest/gtest.h>

namespace kinevo::evolve {
namespace {

const GeneLimits kLimits{-1.0f, 2.0f, 4};

TEST(Genome, EmptyGeneIsInvalid) {
  const core::Status s = ValidateGene(Gene{0, {}}, kLimits, 3);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "genome gene 3: has no control points");
}

TEST(Genome, TooManyPointsIsInvalid) {
  const Gene g{0, {{0.0f, 0.0f}, {0.2f, 0.0f}, {0.4f, 0.0f}, {0.6f, 0.0f}, {1.0f, 0.0f}}};
  const core::Status s = ValidateGene(g, kLimits, 1);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "genome gene 1: 5 control points, at most 4 allowed");
}

TEST(Genome, UnorderedTimesAreInvalid) {
  const Gene g{0, {{0.0f, 0.0f}, {0.5f, 0.0f}, {0.5f, 1.0f}}};
  const core::Status s = ValidateGene(g, kLimits, 0);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("genome gene 0 point 2: time 0.5"), std::string::npos) << s.message();
}

TEST(Genome, TimeOutsideTheUnitIntervalIsInvalid) {
  const core::Status s = ValidateGene(Gene{0, {{-0.1f, 0.0f}, {1.0f, 0.0f}}}, kLimits, 0);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("outside [0, 1]"), std::string::npos) << s.message();
}

TEST(Genome, ValueOutsideTheLimitsIsInvalid) {
  const core::Status s = ValidateGene(Gene{0, {{0.0f, 0.0f}, {1.0f, 2.5f}}}, kLimits, 2);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("genome gene 2 point 1: value 2.5"), std::string::npos) << s.message();
}

TEST(Genome, GenomeNeedsLimitsForEverySlot) {
  Genome g;
  g.genes = {Gene{0, {{0.0f, 0.0f}}}, Gene{1, {{0.0f, 0.0f}}}};
  const std::vector<GeneLimits> one = {kLimits};
  const core::Status s = ValidateGenome(g, one);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "genome: 2 genes but limits for 1 slots");
  const std::vector<GeneLimits> two = {kLimits, kLimits};
  EXPECT_TRUE(ValidateGenome(g, two).ok());
}

TEST(Genome, RepairSortsClampsAndPins) {
  Gene g{5, {{0.7f, 3.0f}, {0.1f, -4.0f}, {0.4f, 0.5f}, {0.4005f, 0.6f}}};
  RepairGene(g, kLimits, /*pin_endpoints=*/true);
  // Sorted; 0.4005 dropped (too close to 0.4); the last one survives as the
  // pinned end; the first moves to 0; values clamped to [-1, 2].
  const Gene expected{5, {{0.0f, -1.0f}, {0.4f, 0.5f}, {1.0f, 2.0f}}};
  EXPECT_EQ(g, expected);
  EXPECT_TRUE(ValidateGene(g, kLimits).ok());
}

TEST(Genome, RepairThinsToTheMaximumKeepingBothEnds) {
  Gene g{0, {}};
  for (int i = 0; i <= 10; ++i) g.points.push_back({i / 10.0f, 0.0f});
  RepairGene(g, kLimits, true);
  ASSERT_EQ(g.PointCount(), 4);
  // j * 10 / 3 for j = 0..3: indices 0, 3, 6, 10.
  EXPECT_FLOAT_EQ(g.points[0].time, 0.0f);
  EXPECT_FLOAT_EQ(g.points[1].time, 0.3f);
  EXPECT_FLOAT_EQ(g.points[2].time, 0.6f);
  EXPECT_FLOAT_EQ(g.points[3].time, 1.0f);
}

TEST(Genome, LinearInterpolation) {
  const Gene g{0, {{0.0f, 1.0f}, {0.5f, 2.0f}, {1.0f, 0.0f}}};
  EXPECT_FLOAT_EQ(InterpolateLinear(g, 0.25f), 1.5f);
  EXPECT_FLOAT_EQ(InterpolateLinear(g, 0.75f), 1.0f);
  EXPECT_FLOAT_EQ(InterpolateLinear(g, -1.0f), 1.0f);
  EXPECT_FLOAT_EQ(InterpolateLinear(g, 2.0f), 0.0f);
}

}  // namespace
}  // namespace kinevo::evolve
