#include "evolve/genome/genome.h"

#include <algorithm>
#include <string>

namespace kinevo::evolve {

namespace {

std::string Where(int slot, int point) {
  return "genome gene " + std::to_string(slot) + " point " + std::to_string(point);
}

}  // namespace

core::Status ValidateGene(const Gene& gene, const GeneLimits& limits, int slot) {
  if (gene.points.empty()) {
    return core::Status::Error("genome gene " + std::to_string(slot) + ": has no control points");
  }
  if (gene.PointCount() > limits.max_points) {
    return core::Status::Error("genome gene " + std::to_string(slot) + ": " +
                               std::to_string(gene.PointCount()) + " control points, at most " +
                               std::to_string(limits.max_points) + " allowed");
  }
  for (int i = 0; i < gene.PointCount(); ++i) {
    const ControlPoint& p = gene.points[i];
    if (!(p.time >= 0.0f && p.time <= 1.0f)) {
      return core::Status::Error(Where(slot, i) + ": time " + std::to_string(p.time) +
                                 " outside [0, 1]");
    }
    if (i > 0 && !(p.time > gene.points[i - 1].time)) {
      return core::Status::Error(Where(slot, i) + ": time " + std::to_string(p.time) +
                                 " not after the previous point's " +
                                 std::to_string(gene.points[i - 1].time));
    }
    if (!(p.value >= limits.min && p.value <= limits.max)) {
      return core::Status::Error(Where(slot, i) + ": value " + std::to_string(p.value) +
                                 " outside the DOF limits [" + std::to_string(limits.min) + ", " +
                                 std::to_string(limits.max) + "]");
    }
  }
  return core::Status::Ok();
}

core::Status ValidateGenome(const Genome& genome, std::span<const GeneLimits> limits) {
  if (limits.size() != genome.genes.size()) {
    return core::Status::Error("genome: " + std::to_string(genome.GeneCount()) +
                               " genes but limits for " + std::to_string(limits.size()) + " slots");
  }
  for (int s = 0; s < genome.GeneCount(); ++s) {
    core::Status status = ValidateGene(genome.genes[s], limits[s], s);
    if (!status.ok()) return status;
  }
  return core::Status::Ok();
}

void RepairGene(Gene& gene, const GeneLimits& limits, bool pin_endpoints) {
  std::vector<ControlPoint>& pts = gene.points;
  if (pts.empty()) {
    pts.push_back({0.0f, 0.5f * (limits.min + limits.max)});
  }
  for (ControlPoint& p : pts) {
    p.time = std::clamp(p.time, 0.0f, 1.0f);
    p.value = std::clamp(p.value, limits.min, limits.max);
  }
  std::stable_sort(pts.begin(), pts.end(),
                   [](const ControlPoint& a, const ControlPoint& b) { return a.time < b.time; });
  if (pin_endpoints) {
    pts.front().time = 0.0f;
    if (pts.size() > 1) pts.back().time = 1.0f;
  }
  // Drop points crowding their predecessor; the last point wins over an
  // interior one so that a pinned end stays at 1.
  std::vector<ControlPoint> kept;
  kept.reserve(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!kept.empty() && pts[i].time - kept.back().time < kMinTimeGap) {
      if (i + 1 == pts.size() && kept.size() > 1) kept.back() = pts[i];
      continue;
    }
    kept.push_back(pts[i]);
  }
  const int max_points = std::max(1, limits.max_points);
  if (static_cast<int>(kept.size()) > max_points) {
    // Keep both ends and an evenly spread selection of the interior points.
    std::vector<ControlPoint> thin;
    thin.reserve(static_cast<size_t>(max_points));
    const int n = static_cast<int>(kept.size());
    if (max_points == 1) {
      thin.push_back(kept.front());
    } else {
      for (int j = 0; j < max_points; ++j) {
        const int i = static_cast<int>((static_cast<long long>(j) * (n - 1)) / (max_points - 1));
        thin.push_back(kept[static_cast<size_t>(i)]);
      }
    }
    kept = std::move(thin);
  }
  pts = std::move(kept);
}

float InterpolateLinear(const Gene& gene, float u) {
  const std::vector<ControlPoint>& pts = gene.points;
  if (pts.empty()) return 0.0f;
  if (u <= pts.front().time) return pts.front().value;
  if (u >= pts.back().time) return pts.back().value;
  auto it = std::upper_bound(pts.begin(), pts.end(), u,
                             [](float t, const ControlPoint& p) { return t < p.time; });
  const ControlPoint& b = *it;
  const ControlPoint& a = *(it - 1);
  const float w = (u - a.time) / (b.time - a.time);
  return a.value + w * (b.value - a.value);
}

}  // namespace kinevo::evolve
