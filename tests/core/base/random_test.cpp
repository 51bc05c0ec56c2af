// core::Rng: pinned first outputs (checked against SplitMix64's published
// test vector and a reference xoshiro256** written independently below),
// sane distributions, independent streams, an unbiased Below().
#include "core/base/random.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

// Vigna's reference xoshiro256** (prng.di.unimi.it/xoshiro256starstar.c),
// written as the paper states it, state words seeded by the reference
// splitmix64.c. Kept apart from Rng so a slip in one is caught by the other.
struct ReferenceXoshiro {
  std::array<uint64_t, 4> s;

  explicit ReferenceXoshiro(uint64_t seed) {
    uint64_t x = seed;
    for (uint64_t& word : s) {
      x += 0x9e3779b97f4a7c15ull;
      uint64_t z = x;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      word = z ^ (z >> 31);
    }
  }
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t next() {
    const uint64_t result = rotl(s[1] * 5, 7) * 9;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
  }
};

TEST(SplitMix64, MatchesThePublishedTestVector) {
  // Seed 1234567, the vector of the Rosetta Code SplitMix64 task.
  uint64_t state = 1234567;
  EXPECT_EQ(SplitMix64(state), 6457827717110365317ull);
  EXPECT_EQ(SplitMix64(state), 3203168211198807973ull);
  EXPECT_EQ(SplitMix64(state), 9817491932198370423ull);
  EXPECT_EQ(SplitMix64(state), 4593380528125082431ull);
  EXPECT_EQ(SplitMix64(state), 16408922859458223821ull);
}

TEST(Rng, FirstOutputsArePinned) {
  // Computed once; a change here changes every seeded result of Kinevo.
  Rng one(1);
  EXPECT_EQ(one.Next(), 0xb3f2af6d0fc710c5ull);
  EXPECT_EQ(one.Next(), 0x853b559647364ceaull);
  EXPECT_EQ(one.Next(), 0x92f89756082a4514ull);
  EXPECT_EQ(one.Next(), 0x642e1c7bc266a3a7ull);
  Rng zero(0);  // seed 0 is fine: SplitMix64 never yields an all-zero state
  EXPECT_EQ(zero.Next(), 0x99ec5f36cb75f2b4ull);
  EXPECT_EQ(zero.Next(), 0xbf6e1f784956452aull);
  Rng stream = Rng::Stream(7, 3, 2);
  EXPECT_EQ(stream.Next(), 0x5dee543b53e2c0a7ull);
  EXPECT_EQ(stream.Next(), 0xa0ffc8699e9bb8acull);
  Rng mapped(1);
  EXPECT_DOUBLE_EQ(mapped.Uniform(), 0.70292183315885048);
  EXPECT_DOUBLE_EQ(mapped.Normal(), 0.72757476687775147);
}

TEST(Rng, MatchesTheReferenceAlgorithm) {
  for (uint64_t seed : {0ull, 1ull, 42ull, 0xffffffffffffffffull}) {
    Rng rng(seed);
    ReferenceXoshiro reference(seed);
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(rng.Next(), reference.next()) << seed << " " << i;
  }
}

TEST(Rng, SameSeedSameSequenceOtherSeedOther) {
  Rng a(99), b(99), c(100);
  int equal_to_c = 0;
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.Next();
    EXPECT_EQ(x, b.Next());
    if (x == c.Next()) ++equal_to_c;
  }
  EXPECT_EQ(equal_to_c, 0);
}

TEST(Rng, UniformStaysInRangeWithMeanAndVarianceOfTheUniform) {
  Rng rng(5);
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(sum_sq / n - mean * mean, 1.0 / 12.0, 0.002);
  for (int i = 0; i < 1000; ++i) {
    const double x = rng.Uniform(-2.0, 3.0);
    ASSERT_GE(x, -2.0);
    ASSERT_LT(x, 3.0);
  }
}

TEST(Rng, NormalHasZeroMeanUnitVarianceAndGaussianTails) {
  Rng rng(6);
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0;
  int beyond_two_sigma = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    sum += x;
    sum_sq += x * x;
    if (std::abs(x) > 2.0) ++beyond_two_sigma;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum_sq / n, 1.0, 0.02);
  // P(|x| > 2) = 4.55 % for N(0, 1).
  EXPECT_NEAR(static_cast<double>(beyond_two_sigma) / n, 0.0455, 0.003);
}

TEST(Rng, BelowAndUniformIntCoverTheirRangeEvenly) {
  Rng rng(8);
  EXPECT_EQ(rng.Below(1), 0u);
  std::array<int, 7> counts{};
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const uint64_t k = rng.Below(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, n / 7, 400);
  bool saw_lo = false, saw_hi = false;
  for (int i = 0; i < 1000; ++i) {
    const int k = rng.UniformInt(-3, 3);
    ASSERT_GE(k, -3);
    ASSERT_LE(k, 3);
    saw_lo |= k == -3;
    saw_hi |= k == 3;
  }
  EXPECT_TRUE(saw_lo);
  EXPECT_TRUE(saw_hi);
}

TEST(Rng, BelowIsUnbiasedForARangeThatDoesNotDivideTwoToTheSixtyFour) {
  // n = 3 * 2^62: a plain Next() % n would put [0, 2^62) at probability 1/2;
  // unbiased it is 1/3.
  const uint64_t quarter = uint64_t{1} << 62;
  const uint64_t n = 3 * quarter;
  Rng rng(9);
  const int draws = 60000;
  int low = 0;
  for (int i = 0; i < draws; ++i) {
    const uint64_t k = rng.Below(n);
    ASSERT_LT(k, n);
    if (k < quarter) ++low;
  }
  EXPECT_NEAR(static_cast<double>(low) / draws, 1.0 / 3.0, 0.01);
}

TEST(Rng, StreamsAreReproducibleAndIndependent) {
  Rng a = Rng::Stream(11, 0, 0);
  Rng again = Rng::Stream(11, 0, 0);
  Rng b = Rng::Stream(11, 0, 1);
  Rng c = Rng::Stream(11, 1, 0);
  EXPECT_EQ(Rng::Stream(11, 0, 1).Next(), b.Next());
  EXPECT_NE(Rng::Stream(11, 0, 1).Next(), Rng::Stream(11, 1, 0).Next());
  EXPECT_NE(Rng::Stream(11, 0, 0).Next(), Rng::Stream(12, 0, 0).Next());
  // Neighbouring streams are uncorrelated: the sample correlation of 20000
  // pairs has standard deviation ~0.007.
  const int n = 20000;
  std::vector<double> x(n), y(n), z(n);
  for (int i = 0; i < n; ++i) {
    const double u = a.Uniform();
    EXPECT_EQ(u, again.Uniform());
    x[i] = u - 0.5;
    y[i] = b.Uniform() - 0.5;
    z[i] = c.Uniform() - 0.5;
  }
  auto correlation = [n](const std::vector<double>& p, const std::vector<double>& q) {
    double pq = 0.0, pp = 0.0, qq = 0.0;
    for (int i = 0; i < n; ++i) {
      pq += p[i] * q[i];
      pp += p[i] * p[i];
      qq += q[i] * q[i];
    }
    return pq / std::sqrt(pp * qq);
  };
  EXPECT_NEAR(correlation(x, y), 0.0, 0.03);
  EXPECT_NEAR(correlation(x, z), 0.0, 0.03);
  EXPECT_NEAR(correlation(y, z), 0.0, 0.03);
}

TEST(Rng, ShuffleIsASeededPermutationOfEveryOrderAlike) {
  std::vector<int> empty;
  Rng rng(3);
  rng.Shuffle(&empty);
  EXPECT_TRUE(empty.empty());
  std::vector<int> v(10);
  std::iota(v.begin(), v.end(), 0);
  std::vector<int> w = v;
  Rng r1(4), r2(4);
  r1.Shuffle(&v);
  r2.Shuffle(&w);
  EXPECT_EQ(v, w);
  std::vector<int> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(sorted[static_cast<size_t>(i)], i);
  // Each of the 6 orders of three elements comes up about equally often.
  std::array<int, 6> counts{};
  const int n = 60000;
  for (int i = 0; i < n; ++i) {
    std::vector<int> t = {0, 1, 2};
    rng.Shuffle(&t);
    ++counts[static_cast<size_t>(t[0] * 2 + (t[1] > t[2] ? 1 : 0))];
  }
  for (int c : counts) EXPECT_NEAR(c, n / 6, 400);
}

}  // namespace
}  // namespace kinevo::core
