#include "evolve/operators/mutation.h"

#include <algorithm>
#include <cassert>

namespace kinevo::evolve {

namespace {

// Inserts a point inside a segment wide enough to hold one (>= 2 gaps), at a
// uniform time in it, on the linear interpolant.
bool InsertPoint(Gene& gene, core::Rng& rng) {
  std::vector<ControlPoint>& pts = gene.points;
  int wide = 0;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    if (pts[i + 1].time - pts[i].time > 2.0f * kMinTimeGap) ++wide;
  }
  if (wide == 0) return false;
  int pick = static_cast<int>(rng.Below(static_cast<uint64_t>(wide)));
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const float a = pts[i].time, b = pts[i + 1].time;
    if (!(b - a > 2.0f * kMinTimeGap)) continue;
    if (pick-- > 0) continue;
    const float t = static_cast<float>(rng.Uniform(a + kMinTimeGap, b - kMinTimeGap));
    const float w = (t - a) / (b - a);
    const float v = pts[i].value + w * (pts[i + 1].value - pts[i].value);
    pts.insert(pts.begin() + static_cast<std::ptrdiff_t>(i + 1), ControlPoint{t, v});
    return true;
  }
  return false;
}

}  // namespace

int MutateGene(Gene& gene, const GeneLimits& limits, const MutationConfig& config, core::Rng& rng) {
  assert(!gene.points.empty());
  int changes = 0;
  std::vector<ControlPoint>& pts = gene.points;

  if (config.remove_probability > 0.0 && rng.Bernoulli(config.remove_probability) &&
      pts.size() > 2) {
    const size_t i = 1 + static_cast<size_t>(rng.Below(pts.size() - 2));
    pts.erase(pts.begin() + static_cast<std::ptrdiff_t>(i));
    ++changes;
  }
  if (config.insert_probability > 0.0 && rng.Bernoulli(config.insert_probability) &&
      gene.PointCount() < limits.max_points) {
    if (InsertPoint(gene, rng)) ++changes;
  }

  const double value_sigma = config.value_sigma * (static_cast<double>(limits.max) - limits.min);
  const int n = gene.PointCount();
  for (int i = 0; i < n; ++i) {
    if (!rng.Bernoulli(config.point_probability)) continue;
    ControlPoint& p = pts[static_cast<size_t>(i)];
    const double dv = value_sigma * rng.Normal();
    const double dt = config.time_sigma * rng.Normal();
    p.value = std::clamp(static_cast<float>(p.value + dv), limits.min, limits.max);
    const bool pinned = config.pin_endpoints && (i == 0 || i == n - 1);
    if (!pinned && n > 1) {
      // The interval that keeps the order strict: kMinTimeGap from each
      // neighbour, and inside [0, 1]. When the neighbours are already too
      // close to allow any move the time stays put.
      const float lo = i > 0 ? pts[static_cast<size_t>(i - 1)].time + kMinTimeGap : 0.0f;
      const float hi = i + 1 < n ? pts[static_cast<size_t>(i + 1)].time - kMinTimeGap : 1.0f;
      if (lo <= hi) p.time = std::clamp(static_cast<float>(p.time + dt), lo, hi);
    }
    ++changes;
  }
  return changes;
}

int MutateGenome(Genome& genome, std::span<const GeneLimits> limits, const MutationConfig& config,
                 core::Rng& rng) {
  assert(limits.size() == genome.genes.size());
  int changes = 0;
  for (size_t s = 0; s < genome.genes.size(); ++s) {
    changes += MutateGene(genome.genes[s], limits[s], config, rng);
  }
  return changes;
}

}  // namespace kinevo::evolve
