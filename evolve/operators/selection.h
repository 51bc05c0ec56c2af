// Selection: drawing parents from a population by fitness (higher is better).
//
//   Roulette (fitness-proportional): p_i = w_i / sum w, with w_i = f_i when
//     every fitness is >= 0 and w_i = f_i - min f otherwise (the shift makes
//     negative fitness usable; the worst individual then gets p = 0). If every
//     weight is 0 the draw is uniform.
//   Tournament of size k: k individuals drawn uniformly with replacement, the
//     fittest wins (ties go to the lower index). With r_i the position of i in
//     that order counted from the worst (1 .. n):
//       p_i = (r_i^k - (r_i - 1)^k) / n^k.
//   Rank (Baker's linear ranking, selection pressure s in [1, 2]): with
//     position j from the worst (0 .. n-1),
//       p_j = (2 - s) / n + 2 j (s - 1) / (n (n - 1)),
//     averaged over individuals of equal fitness so ties are treated alike.
//
// Non-finite fitness (NaN, +-inf from a failed evaluation) counts as worse
// than every finite one and gets weight 0 in the roulette.
#pragma once

#include <span>
#include <vector>

#include "core/base/random.h"

namespace kinevo::evolve {

enum class SelectionMethod { kRoulette, kTournament, kRank };

struct SelectionConfig {
  SelectionMethod method = SelectionMethod::kTournament;
  int tournament_size = 2;     // k >= 1
  double rank_pressure = 1.7;  // s in [1, 2]: 1 is uniform, 2 gives the worst p = 0
};

// Prepared once per generation from the fitness values, then drawn from
// many times (O(log n) per roulette or rank draw, O(k) per tournament).
class Selector {
 public:
  Selector(const SelectionConfig& config, std::span<const double> fitness);

  int size() const { return static_cast<int>(fitness_.size()); }
  // The index of one selected individual; size() > 0.
  int Draw(core::Rng& rng) const;
  // The exact probability that Draw returns i (the formulas above).
  double Probability(int i) const;

 private:
  bool Beats(int i, int j) const;  // the total order of the tournament

  SelectionConfig config_;
  std::vector<double> fitness_;      // non-finite values replaced by -inf
  std::vector<double> probability_;  // per individual
  std::vector<double> cumulative_;   // running sum of probability_ (roulette, rank)
};

}  // namespace kinevo::evolve
