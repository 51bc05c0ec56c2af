#include "evolve/population/initial.h"

#include <algorithm>
#include <cassert>
#include <limits>
#include <set>

#include "core/base/random.h"

namespace kinevo::evolve {

namespace {

constexpr uint64_t kSaturated = std::numeric_limits<uint64_t>::max();

Genome FromDigits(const SlotChoices& choices, std::span<const uint64_t> digits) {
  Genome genome;
  genome.genes.reserve(choices.size());
  for (size_t s = 0; s < choices.size(); ++s) genome.genes.push_back(choices[s][digits[s]]);
  return genome;
}

// Streams of the seed used here (kept apart from each other).
constexpr uint64_t kSamplingStream = 1;
constexpr uint64_t kMutantStream = 2;

}  // namespace

uint64_t ProductSize(const SlotChoices& choices) {
  uint64_t size = 1;
  for (const std::vector<Gene>& slot : choices) {
    if (slot.empty()) return 0;
    const uint64_t n = slot.size();
    if (size > kSaturated / n) {
      size = kSaturated;
    } else {
      size *= n;
    }
  }
  // Once saturated, later factors keep it saturated (an empty slot would have
  // returned 0 above).
  return size;
}

Genome ProductElement(const SlotChoices& choices, uint64_t index) {
  std::vector<uint64_t> digits(choices.size(), 0);
  for (size_t s = choices.size(); s-- > 0;) {
    const uint64_t n = choices[s].size();
    assert(n > 0);
    digits[s] = index % n;
    index /= n;
  }
  assert(index == 0 && "index beyond the product");
  return FromDigits(choices, digits);
}

std::vector<Genome> CartesianProduct(const SlotChoices& choices) {
  const uint64_t size = ProductSize(choices);
  assert(size < (uint64_t{1} << 32));
  std::vector<Genome> all;
  all.reserve(static_cast<size_t>(size));
  for (uint64_t i = 0; i < size; ++i) all.push_back(ProductElement(choices, i));
  return all;
}

std::vector<Genome> InitialPopulation(const SlotChoices& choices,
                                      std::span<const GeneLimits> limits,
                                      const InitialPopulationConfig& config) {
  assert(config.size >= 1);
  assert(limits.size() == choices.size());
  const uint64_t product = ProductSize(choices);
  assert(product > 0 && "every slot needs at least one choice");
  const auto want = static_cast<uint64_t>(config.size);
  std::vector<Genome> population;
  population.reserve(static_cast<size_t>(want));

  if (product >= want && product != kSaturated) {
    // Floyd's algorithm: `want` distinct indices of [0, product), each draw
    // O(log n); sorted afterwards so the population keeps product order.
    core::Rng rng = core::Rng::Stream(config.seed, kSamplingStream);
    std::set<uint64_t> picked;
    for (uint64_t j = product - want; j < product; ++j) {
      const uint64_t t = rng.Below(j + 1);
      if (!picked.insert(t).second) picked.insert(j);
    }
    for (uint64_t index : picked) population.push_back(ProductElement(choices, index));
    return population;
  }
  if (product == kSaturated) {
    // Beyond 2^64 combinations: draw digit vectors directly; a repeat is
    // astronomically unlikely but is still rejected.
    core::Rng rng = core::Rng::Stream(config.seed, kSamplingStream);
    std::set<std::vector<uint64_t>> picked;
    while (picked.size() < want) {
      std::vector<uint64_t> digits(choices.size());
      for (size_t s = 0; s < choices.size(); ++s) digits[s] = rng.Below(choices[s].size());
      picked.insert(std::move(digits));
    }
    for (const std::vector<uint64_t>& digits : picked)
      population.push_back(FromDigits(choices, digits));
    return population;
  }
  for (uint64_t i = 0; i < product; ++i) population.push_back(ProductElement(choices, i));
  for (uint64_t j = 0; population.size() < want; ++j) {
    const Genome& source = population[static_cast<size_t>(j % product)];
    core::Rng rng = core::Rng::Stream(config.seed, kMutantStream, j);
    Genome mutant = source;
    // A mutant must differ from its source, or it would only duplicate it;
    // a few more draws of the same stream make sure (unless the mutation
    // cannot change anything, e.g. a point probability of 0).
    for (int attempt = 0; attempt < 64 && mutant == source; ++attempt) {
      MutateGenome(mutant, limits, config.mutation, rng);
    }
    population.push_back(std::move(mutant));
  }
  return population;
}

}  // namespace kinevo::evolve
