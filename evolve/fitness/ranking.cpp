#include "evolve/fitness/ranking.h"

#include <vector>

namespace kinevo::evolve {

void RankingTerm::SetRanking(std::span<const uint64_t> best_first) {
  score_.clear();
  std::vector<uint64_t> unique;
  unique.reserve(best_first.size());
  for (uint64_t id : best_first) {
    if (score_.emplace(id, 0.0).second) unique.push_back(id);
  }
  const double n = static_cast<double>(unique.size());
  for (size_t p = 0; p < unique.size(); ++p) score_[unique[p]] = (n - static_cast<double>(p)) / n;
}

double RankingTerm::Score(uint64_t id) const {
  const auto it = score_.find(id);
  return it == score_.end() ? unranked_score_ : it->second;
}

}  // namespace kinevo::evolve
