#include "evolve/operators/selection.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>

namespace kinevo::evolve {

Selector::Selector(const SelectionConfig& config, std::span<const double> fitness)
    : config_(config), fitness_(fitness.begin(), fitness.end()) {
  assert(config_.tournament_size >= 1);
  assert(config_.rank_pressure >= 1.0 && config_.rank_pressure <= 2.0);
  const int n = size();
  for (double& f : fitness_) {
    if (!std::isfinite(f)) f = -std::numeric_limits<double>::infinity();
  }
  probability_.assign(static_cast<size_t>(n), 0.0);
  if (n == 0) return;

  switch (config_.method) {
    case SelectionMethod::kRoulette: {
      double min_f = std::numeric_limits<double>::infinity();
      for (double f : fitness_) {
        if (std::isfinite(f)) min_f = std::min(min_f, f);
      }
      const double shift = (std::isfinite(min_f) && min_f < 0.0) ? -min_f : 0.0;
      double total = 0.0;
      for (int i = 0; i < n; ++i) {
        const double f = fitness_[static_cast<size_t>(i)];
        probability_[static_cast<size_t>(i)] = std::isfinite(f) ? f + shift : 0.0;
        total += probability_[static_cast<size_t>(i)];
      }
      if (total > 0.0) {
        for (double& p : probability_) p /= total;
      } else {
        std::fill(probability_.begin(), probability_.end(), 1.0 / n);
      }
      break;
    }
    case SelectionMethod::kTournament: {
      // r_i = 1 + how many i beats; the k draws all fall at or below r_i with
      // probability (r_i / n)^k, so i wins with (r_i^k - (r_i - 1)^k) / n^k.
      std::vector<int> order(static_cast<size_t>(n));
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](int a, int b) { return Beats(b, a); });
      const double k = config_.tournament_size;
      for (int pos = 0; pos < n; ++pos) {
        const double r = pos + 1;
        probability_[static_cast<size_t>(order[static_cast<size_t>(pos)])] =
            (std::pow(r / n, k) - std::pow((r - 1) / n, k));
      }
      break;
    }
    case SelectionMethod::kRank: {
      std::vector<int> order(static_cast<size_t>(n));
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return fitness_[static_cast<size_t>(a)] < fitness_[static_cast<size_t>(b)];
      });
      const double s = config_.rank_pressure;
      auto linear = [&](int j) {
        if (n == 1) return 1.0;
        return (2.0 - s) / n + 2.0 * j * (s - 1.0) / (static_cast<double>(n) * (n - 1));
      };
      for (int j = 0; j < n;) {
        int end = j + 1;
        while (end < n && fitness_[static_cast<size_t>(order[static_cast<size_t>(end)])] ==
                              fitness_[static_cast<size_t>(order[static_cast<size_t>(j)])]) {
          ++end;
        }
        double sum = 0.0;
        for (int q = j; q < end; ++q) sum += linear(q);
        for (int q = j; q < end; ++q) {
          probability_[static_cast<size_t>(order[static_cast<size_t>(q)])] = sum / (end - j);
        }
        j = end;
      }
      break;
    }
  }
  if (config_.method != SelectionMethod::kTournament) {
    cumulative_.resize(static_cast<size_t>(n));
    std::partial_sum(probability_.begin(), probability_.end(), cumulative_.begin());
  }
}

bool Selector::Beats(int i, int j) const {
  const double fi = fitness_[static_cast<size_t>(i)];
  const double fj = fitness_[static_cast<size_t>(j)];
  return fi > fj || (fi == fj && i < j);
}

int Selector::Draw(core::Rng& rng) const {
  const int n = size();
  assert(n > 0);
  if (config_.method == SelectionMethod::kTournament) {
    int best = static_cast<int>(rng.Below(static_cast<uint64_t>(n)));
    for (int t = 1; t < config_.tournament_size; ++t) {
      const int other = static_cast<int>(rng.Below(static_cast<uint64_t>(n)));
      if (Beats(other, best)) best = other;
    }
    return best;
  }
  // u in [0, total): the first cumulative value above u. The total is 1 up to
  // rounding, so draws beyond the last value fall to the last positive entry.
  const double u = rng.Uniform() * cumulative_.back();
  auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), u);
  int i = it == cumulative_.end() ? n - 1 : static_cast<int>(it - cumulative_.begin());
  while (i > 0 && probability_[static_cast<size_t>(i)] == 0.0) --i;
  return i;
}

double Selector::Probability(int i) const {
  return probability_[static_cast<size_t>(i)];
}

}  // namespace kinevo::evolve
