// The initial population: the ordered Cartesian product of the curves marked
// interesting in the example motions (Zakaria, §3; DESIGN §5).
//
// choices[s] lists the genes slot s may start from (population/examples.h
// builds them from example motions). The product holds one genome per
// combination, in lexicographic order of the choice indices with the first
// slot varying slowest: for choices {a0, a1} x {b0} x {c0, c1} the order is
// (a0 b0 c0) (a0 b0 c1) (a1 b0 c0) (a1 b0 c1).
//
// Fitting the product to the population size:
//   larger: `size` distinct combinations drawn without replacement (seeded;
//     Floyd's algorithm), kept in product order;
//   smaller: every combination once, in order, then mutants — mutant j is
//     combination (j mod P) mutated with its own stream of the seed — until
//     the population is full.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "evolve/genome/genome.h"
#include "evolve/operators/mutation.h"

namespace kinevo::evolve {

using SlotChoices = std::vector<std::vector<Gene>>;

// The number of genomes in the product; saturates at UINT64_MAX. An empty
// slot makes the product empty (0); no slots at all gives 1 (the empty genome).
uint64_t ProductSize(const SlotChoices& choices);

// The product's element at `index` (< ProductSize), by mixed-radix decoding
// with the last slot as the fastest digit.
Genome ProductElement(const SlotChoices& choices, uint64_t index);

// The whole product in order; ProductSize(choices) must be small enough to
// hold in memory.
std::vector<Genome> CartesianProduct(const SlotChoices& choices);

struct InitialPopulationConfig {
  int size = 100;     // the population size, >= 1
  uint64_t seed = 1;  // drives the sampling and the mutants
  // How top-up mutants are made from product elements; a larger point
  // probability than the GA's own so that mutants differ from their source.
  MutationConfig mutation{.point_probability = 0.5};
};

// `config.size` genomes (see the top of this file). limits[s] bounds slot s
// (used by the mutants). Every slot must offer at least one choice.
std::vector<Genome> InitialPopulation(const SlotChoices& choices,
                                      std::span<const GeneLimits> limits,
                                      const InitialPopulationConfig& config);

}  // namespace kinevo::evolve
