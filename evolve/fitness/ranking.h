// The user's ranking as a fitness term (Zakaria §3.1.3: the user "ranking
// solutions based on visual preferences"). The evolution panel shows the
// candidates, the user orders some or all of them, and the app passes the
// order here by candidate id; with this term alone the user's taste drives
// evolution.
//
// Score of a ranked candidate at position p (0 = best) among n ranked ones:
// (n - p) / n, so the best scores 1 and the last 1/n; an unranked candidate
// (a new child the user has not seen yet) scores `unranked_score`.
#pragma once

#include <cstdint>
#include <span>
#include <unordered_map>

#include "evolve/fitness/fitness_term.h"

namespace kinevo::evolve {

class RankingTerm : public FitnessTerm {
 public:
  explicit RankingTerm(double unranked_score = 0.0) : unranked_score_(unranked_score) {}

  // Replaces the ranking; `best_first` lists candidate ids from the most to
  // the least preferred (an id listed twice keeps its first place). Not
  // thread-safe with Evaluate: call between generations, then
  // GeneticAlgorithm::Reevaluate() so fitness follows the new ranks.
  void SetRanking(std::span<const uint64_t> best_first);
  void Clear() { score_.clear(); }

  // The score of a candidate id (see the top of this file).
  double Score(uint64_t id) const;
  int RankedCount() const { return static_cast<int>(score_.size()); }

  std::string Name() const override { return "the user's ranking"; }
  double Evaluate(const Candidate& candidate) const override { return Score(candidate.id); }

 private:
  double unranked_score_;
  std::unordered_map<uint64_t, double> score_;
};

}  // namespace kinevo::evolve
