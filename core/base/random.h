// Rng: the one seeded random generator of Kinevo. Every random process
// (evolution's operators, learn's initialisation, splits and augmentation)
// draws from it; there is no second engine (STYLE: one implementation of
// seeded randomness).
//
// xoshiro256** (Blackman & Vigna) seeded through SplitMix64. It is written
// out here rather than taken from <random> because the standard
// distributions (normal_distribution in particular) and std::shuffle differ
// between library implementations, and a seed must give the same result on
// every build. Streams are cheap to create, so the GA derives one per
// (generation, genome index) from the run's seed: results then do not depend
// on which thread handles which genome.
#pragma once

#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace kinevo::core {

// One step of SplitMix64: a bijective mix of a 64-bit word.
constexpr uint64_t SplitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// GCC/Clang's 128-bit integer, for the multiply in Below(); __extension__
// keeps -Wpedantic quiet about it.
__extension__ typedef unsigned __int128 Uint128;

class Rng {
 public:
  explicit Rng(uint64_t seed) {
    uint64_t s = seed;
    for (uint64_t& word : state_) word = SplitMix64(s);
  }

  // An independent stream for (seed, a, b): e.g. (run seed, generation, genome
  // index). Distinct triples give streams that are, for practical purposes,
  // uncorrelated.
  static Rng Stream(uint64_t seed, uint64_t a, uint64_t b = 0) {
    uint64_t s = seed;
    uint64_t h = SplitMix64(s);
    s = h ^ a;
    h = SplitMix64(s);
    s = h ^ b;
    return Rng(SplitMix64(s));
  }

  // 64 uniformly random bits.
  uint64_t Next() {
    const uint64_t result = Rotl(state_[1] * 5, 7) * 9;
    const uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = Rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, 1), 53 bits of resolution.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

  // Uniform integer in [0, n), unbiased (Lemire's multiply-and-reject). n > 0.
  uint64_t Below(uint64_t n) {
    assert(n > 0);
    Uint128 m = static_cast<Uint128>(Next()) * n;
    uint64_t low = static_cast<uint64_t>(m);
    if (low < n) {
      const uint64_t threshold = (0 - n) % n;
      while (low < threshold) {
        m = static_cast<Uint128>(Next()) * n;
        low = static_cast<uint64_t>(m);
      }
    }
    return static_cast<uint64_t>(m >> 64);
  }
  // Uniform integer in [lo, hi], both included. lo <= hi.
  int UniformInt(int lo, int hi) {
    return lo + static_cast<int>(Below(static_cast<uint64_t>(static_cast<int64_t>(hi) - lo) + 1));
  }

  // true with probability p.
  bool Bernoulli(double p) { return Uniform() < p; }

  // Standard normal N(0, 1) by Marsaglia's polar method (the second deviate
  // of each pair is kept for the next call).
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * Uniform() - 1.0;
      v = 2.0 * Uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double k = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * k;
    has_spare_ = true;
    return u * k;
  }

  // Puts *v in a uniformly random order (Fisher-Yates, drawing with Below()),
  // the same order for a seed on every standard library, unlike std::shuffle.
  template <typename T>
  void Shuffle(std::vector<T>* v) {
    for (size_t i = v->size(); i > 1; --i) {
      const size_t j = static_cast<size_t>(Below(i));
      std::swap((*v)[i - 1], (*v)[j]);
    }
  }

 private:
  static constexpr uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  uint64_t state_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace kinevo::core
