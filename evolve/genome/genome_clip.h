// The bridge between genomes and core's editable motion: Gene <-> Curve and
// base clip + genome -> Clip.
//
// A gene's control points become bezier keys with auto-clamped handles (the
// curve passes through every point and never overshoots between them, so a
// gene within its DOF limits stays within them at every frame), at times
// scaled from normalised [0, 1] to [0, duration].
#pragma once

#include <span>
#include <vector>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/curve/curve.h"
#include "core/skeleton/skeleton.h"
#include "evolve/genome/genome.h"

namespace kinevo::evolve {

// The keyed curve of a gene over a clip of `duration` seconds (> 0): one
// bezier auto-clamped key per control point at time point.time * duration.
core::Curve CurveFromGene(const Gene& gene, float duration);

// The gene of DOF `dof` from a curve over [0, duration]. The gene always
// starts at t = 0 and ends at t = 1 with the curve's values there; keys
// strictly inside the clip become interior points (keys closer than
// kMinTimeGap to a kept point are dropped). A curve with more keys than
// `max_points` (motion capture has one per frame) is resampled at
// max_points evenly spaced times instead. An empty curve gives a constant
// gene at `empty_value` (the DOF's default). Key shapes (handles, easing,
// constant steps) are not kept: genes are auto-clamped beziers.
Gene GeneFromCurve(int dof, const core::Curve& curve, float duration, int max_points,
                   float empty_value);

// The gene for `dof` taken from `clip` (the DOF's default when the clip does
// not animate it).
Gene GeneFromClip(const core::Clip& clip, const core::Skeleton& skeleton, int dof, int max_points);

// One genome slot per DOF in `dofs`, each gene taken from `clip`.
Genome GenomeFromClip(const core::Clip& clip, const core::Skeleton& skeleton,
                      std::span<const int> dofs, int max_points);

// GeneLimits for each DOF in `dofs`: the DOF's [min, max] and max_points.
std::vector<GeneLimits> GeneLimitsFor(const core::Skeleton& skeleton, std::span<const int> dofs,
                                      int max_points = kDefaultMaxControlPoints);

// The clip a genome describes: a copy of `base` whose channel for each gene's
// DOF is replaced by (or, if absent, added as) CurveFromGene(gene,
// base.duration). Every other channel (DOFs not evolved, environment
// channels) comes from the base motion unchanged. Fails if a gene's DOF index
// is not a DOF of the skeleton or two genes name the same DOF.
core::Expected<core::Clip> BuildClip(const core::Clip& base, const Genome& genome,
                                     const core::Skeleton& skeleton);

}  // namespace kinevo::evolve
