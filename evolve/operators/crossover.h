// Crossover: making children from two parents.
//
// Single-point crossover (the paper's operator): with n genes and a cut c in
// [1, n - 1], one child takes genes [0, c) from parent A and [c, n) from
// parent B, the other the reverse. Within-curve crossover (optional) works
// inside one gene: the child's curve follows parent A's control points before
// a cut time and parent B's from it on.
#pragma once

#include "core/base/random.h"
#include "evolve/genome/genome.h"

namespace kinevo::evolve {

// A cut drawn uniformly from [1, gene_count - 1]; gene_count >= 2.
int DrawCut(int gene_count, core::Rng& rng);

// child_ab = A[0..cut) + B[cut..n), child_ba = B[0..cut) + A[cut..n). Both
// parents have the same number of genes n, and 0 <= cut <= n (0 and n give
// plain copies). Either child pointer may be null; neither may alias a parent.
void SinglePointCrossover(const Genome& a, const Genome& b, int cut, Genome* child_ab,
                          Genome* child_ba);

// A cut time drawn uniformly from (kMinTimeGap, 1 - kMinTimeGap).
float DrawCutTime(core::Rng& rng);

// The gene made of a's points with time < cut_time followed by b's points
// with time >= cut_time (the DOF index is a's). Points of b closer than
// kMinTimeGap to the last point taken from a are dropped, and when the result
// would exceed max_points the points nearest the cut are dropped first (the
// two ends are always kept). The result is well-formed and never empty: if
// one side contributes nothing, it is a copy of the other side's points.
Gene CurveCrossover(const Gene& a, const Gene& b, float cut_time, int max_points);

}  // namespace kinevo::evolve
