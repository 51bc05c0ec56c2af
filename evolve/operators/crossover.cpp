#include "evolve/operators/crossover.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace kinevo::evolve {

int DrawCut(int gene_count, core::Rng& rng) {
  assert(gene_count >= 2);
  return rng.UniformInt(1, gene_count - 1);
}

void SinglePointCrossover(const Genome& a, const Genome& b, int cut, Genome* child_ab,
                          Genome* child_ba) {
  assert(a.genes.size() == b.genes.size());
  assert(cut >= 0 && cut <= a.GeneCount());
  assert(child_ab != &a && child_ab != &b && child_ba != &a && child_ba != &b);
  const auto c = static_cast<std::ptrdiff_t>(cut);
  if (child_ab != nullptr) {
    child_ab->genes.assign(a.genes.begin(), a.genes.begin() + c);
    child_ab->genes.insert(child_ab->genes.end(), b.genes.begin() + c, b.genes.end());
  }
  if (child_ba != nullptr) {
    child_ba->genes.assign(b.genes.begin(), b.genes.begin() + c);
    child_ba->genes.insert(child_ba->genes.end(), a.genes.begin() + c, a.genes.end());
  }
}

float DrawCutTime(core::Rng& rng) {
  return static_cast<float>(rng.Uniform(kMinTimeGap, 1.0 - kMinTimeGap));
}

Gene CurveCrossover(const Gene& a, const Gene& b, float cut_time, int max_points) {
  Gene child;
  child.dof = a.dof;
  for (const ControlPoint& p : a.points) {
    if (p.time >= cut_time) break;
    child.points.push_back(p);
  }
  for (const ControlPoint& p : b.points) {
    if (p.time < cut_time) continue;
    if (!child.points.empty() && p.time - child.points.back().time < kMinTimeGap) continue;
    child.points.push_back(p);
  }
  if (child.points.empty()) {
    child.points = a.points.empty() ? b.points : a.points;
    return child;
  }
  max_points = std::max(2, max_points);
  while (child.PointCount() > max_points) {
    // Drop the interior point nearest the cut: the region where the two
    // parents' curves meet is where detail matters least.
    size_t worst = 1;
    float worst_distance = 2.0f;
    for (size_t i = 1; i + 1 < child.points.size(); ++i) {
      const float d = std::fabs(child.points[i].time - cut_time);
      if (d < worst_distance) {
        worst_distance = d;
        worst = i;
      }
    }
    child.points.erase(child.points.begin() + static_cast<std::ptrdiff_t>(worst));
  }
  return child;
}

}  // namespace kinevo::evolve
