// Selection probabilities: the closed forms of selection.h, and the measured
// frequencies of 100,000 draws against them (within 1 percentage point).
#include "evolve/operators/selection.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace kinevo::evolve {
namespace {

constexpr int kDraws = 100000;

std::vector<double> Measure(const Selector& selector, uint64_t seed) {
  core::Rng rng(seed);
  std::vector<double> freq(static_cast<size_t>(selector.size()), 0.0);
  for (int i = 0; i < kDraws; ++i) freq[static_cast<size_t>(selector.Draw(rng))] += 1.0;
  for (double& f : freq) f /= kDraws;
  return freq;
}

void ExpectMatches(const Selector& selector, const std::vector<double>& expected) {
  ASSERT_EQ(selector.size(), static_cast<int>(expected.size()));
  double total = 0.0;
  for (int i = 0; i < selector.size(); ++i) {
    EXPECT_NEAR(selector.Probability(i), expected[static_cast<size_t>(i)], 1e-12) << "i=" << i;
    total += selector.Probability(i);
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  const std::vector<double> freq = Measure(selector, 12345);
  for (int i = 0; i < selector.size(); ++i) {
    EXPECT_NEAR(freq[static_cast<size_t>(i)], expected[static_cast<size_t>(i)], 0.01) << "i=" << i;
  }
}

TEST(Selection, RouletteIsFitnessProportional) {
  const std::vector<double> f = {1.0, 2.0, 3.0, 4.0};
  ExpectMatches(Selector({.method = SelectionMethod::kRoulette}, f), {0.1, 0.2, 0.3, 0.4});
}

TEST(Selection, RouletteShiftsNegativeFitness) {
  // min = -1, so weights 0, 1, 2, 3 over a total of 6.
  const std::vector<double> f = {-1.0, 0.0, 1.0, 2.0};
  ExpectMatches(Selector({.method = SelectionMethod::kRoulette}, f),
                {0.0, 1.0 / 6, 2.0 / 6, 3.0 / 6});
}

TEST(Selection, RouletteWithAllZeroIsUniform) {
  const std::vector<double> f = {0.0, 0.0, 0.0, 0.0, 0.0};
  ExpectMatches(Selector({.method = SelectionMethod::kRoulette}, f), {0.2, 0.2, 0.2, 0.2, 0.2});
}

TEST(Selection, RouletteNeverPicksNonFiniteFitness) {
  const std::vector<double> f = {1.0, std::numeric_limits<double>::quiet_NaN(), 3.0};
  ExpectMatches(Selector({.method = SelectionMethod::kRoulette}, f), {0.25, 0.0, 0.75});
}

TEST(Selection, TournamentOfTwo) {
  // Fitness order worst..best is index 2, 0, 3, 1: r = 2, 4, 1, 3.
  // p = (r^2 - (r-1)^2) / 16 = (2r - 1) / 16.
  const std::vector<double> f = {5.0, 9.0, -3.0, 7.0};
  ExpectMatches(Selector({.method = SelectionMethod::kTournament, .tournament_size = 2}, f),
                {3.0 / 16, 7.0 / 16, 1.0 / 16, 5.0 / 16});
}

TEST(Selection, TournamentOfThreeWithTiesGoingToTheLowerIndex) {
  // Equal fitness: index 0 beats index 1, so the order worst..best is 2, 1, 0.
  // p = (r^3 - (r-1)^3) / 27 for r = 3, 2, 1.
  const std::vector<double> f = {4.0, 4.0, 1.0};
  ExpectMatches(Selector({.method = SelectionMethod::kTournament, .tournament_size = 3}, f),
                {19.0 / 27, 7.0 / 27, 1.0 / 27});
}

TEST(Selection, LinearRanking) {
  // s = 1.5, n = 4: p_j = 0.125 + j / 12 for position j from the worst.
  const std::vector<double> f = {0.3, -2.0, 10.0, 1.0};  // positions 1, 0, 3, 2
  ExpectMatches(Selector({.method = SelectionMethod::kRank, .rank_pressure = 1.5}, f),
                {0.125 + 1.0 / 12, 0.125, 0.125 + 3.0 / 12, 0.125 + 2.0 / 12});
}

TEST(Selection, LinearRankingAveragesTies) {
  // s = 2, n = 3: p_j = 2j / 6 = 0, 1/3, 2/3; the tied pair shares (1/3 + 2/3) / 2.
  const std::vector<double> f = {1.0, 5.0, 5.0};
  ExpectMatches(Selector({.method = SelectionMethod::kRank, .rank_pressure = 2.0}, f),
                {0.0, 0.5, 0.5});
}

TEST(Selection, SingleIndividualIsAlwaysDrawn) {
  const std::vector<double> f = {-7.0};
  for (SelectionMethod m :
       {SelectionMethod::kRoulette, SelectionMethod::kTournament, SelectionMethod::kRank}) {
    Selector s({.method = m}, f);
    core::Rng rng(3);
    EXPECT_EQ(s.Draw(rng), 0);
    EXPECT_DOUBLE_EQ(s.Probability(0), 1.0);
  }
}

}  // namespace
}  // namespace kinevo::evolve
