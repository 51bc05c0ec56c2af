// Genome: what the genetic algorithm evolves (Zakaria's representation).
//
// A Gene is one DOF curve given by its control points: (normalised time in
// [0, 1], value in the DOF's unit). A Genome is the ordered list of genes,
// one per evolved DOF; DOFs that are not evolved come from a base motion
// (see genome_clip.h, which turns genes back into keyed core::Curve and
// core::Clip). Genes may carry different numbers of points, up to a maximum
// set per gene by GeneLimits.
//
// Well-formed gene: at least one point, times strictly increasing, all times
// in [0, 1]. Every operator in evolve/operators keeps genes well-formed and
// within their GeneLimits.
#pragma once

#include <span>
#include <vector>

#include "core/base/status.h"

namespace kinevo::evolve {

// The smallest spacing the operators keep between two control points, in
// normalised time. At 120 frames over a clip this is well under a frame, so
// it only forbids coincident keys (which would make the curve a step).
inline constexpr float kMinTimeGap = 1e-3f;
// The default maximum number of control points per gene.
inline constexpr int kDefaultMaxControlPoints = 16;

struct ControlPoint {
  float time = 0.0f;   // normalised time in [0, 1] (0 = clip start, 1 = clip end)
  float value = 0.0f;  // radians or metres, like the DOF
  bool operator==(const ControlPoint&) const = default;
};

struct Gene {
  int dof = -1;                      // global DOF index in the skeleton the genome animates
  std::vector<ControlPoint> points;  // strictly increasing times in [0, 1]
  int PointCount() const { return static_cast<int>(points.size()); }
  bool operator==(const Gene&) const = default;
};

struct Genome {
  std::vector<Gene> genes;  // one per evolved DOF, in slot order
  int GeneCount() const { return static_cast<int>(genes.size()); }
  bool operator==(const Genome&) const = default;
};

// The bounds the operators keep one gene slot within: values in [min, max]
// (the DOF's limits) and at most max_points control points.
struct GeneLimits {
  float min = -3.14159265f;
  float max = 3.14159265f;
  int max_points = kDefaultMaxControlPoints;
};

// Checks a gene is well-formed (see the top of this file), holds at most
// `limits.max_points` points and has every value within [limits.min,
// limits.max]. The error names the gene slot and the point.
core::Status ValidateGene(const Gene& gene, const GeneLimits& limits, int slot = 0);
// Checks every gene against limits[slot]; limits.size() must equal the gene
// count (reported as an error otherwise).
core::Status ValidateGenome(const Genome& genome, std::span<const GeneLimits> limits);

// Makes any gene well-formed and within limits, changing as little as
// possible: sorts by time, clamps times to [0, 1] and values to the limits,
// drops points closer than kMinTimeGap to their predecessor, and thins the
// gene to max_points (keeping both ends) when it holds more. With
// `pin_endpoints` the first and last points are moved to t = 0 and t = 1.
// An empty gene gets one point at the middle of the range.
void RepairGene(Gene& gene, const GeneLimits& limits, bool pin_endpoints);

// The value of the gene's piecewise-linear interpolant at normalised time u
// (held constant before the first point and after the last). The operators
// use it to place inserted points; the evolved motion itself is the bezier
// curve of genome_clip.h.
float InterpolateLinear(const Gene& gene, float u);

}  // namespace kinevo::evolve
