// Mutation: random perturbation of a genome's control points (the paper:
// "we randomly perturb the control points for each DOF").
//
// Each control point is perturbed with probability point_probability: its
// value by Gaussian noise of standard deviation value_sigma * (max - min) of
// its DOF, clamped to the DOF limits; its time by Gaussian noise of standard
// deviation time_sigma, clamped so that times stay strictly increasing (at
// least kMinTimeGap apart) inside [0, 1]. With pin_endpoints the first and
// last points keep t = 0 and t = 1 (only their values move), so the motion
// keeps covering the whole clip. Optionally a gene gains a point (inserted on
// the linear interpolant, so the shape barely changes until it is perturbed)
// or loses an interior one, within [2, max_points].
#pragma once

#include <span>

#include "core/base/random.h"
#include "evolve/genome/genome.h"

namespace kinevo::evolve {

struct MutationConfig {
  double point_probability = 0.1;   // chance that each control point is perturbed, in [0, 1]
  double value_sigma = 0.05;        // value noise, as a fraction of the DOF range (max - min)
  double time_sigma = 0.02;         // time noise, in normalised time
  bool pin_endpoints = true;        // first point stays at t = 0, last at t = 1
  double insert_probability = 0.0;  // per gene: chance to insert a control point
  double remove_probability = 0.0;  // per gene: chance to remove an interior control point
};

// Mutates one well-formed gene in place; it stays well-formed and within
// `limits`. Returns the number of control points perturbed, inserted or
// removed (0: the gene is unchanged).
int MutateGene(Gene& gene, const GeneLimits& limits, const MutationConfig& config, core::Rng& rng);

// Mutates every gene of the genome; limits[s] bounds gene s (limits.size()
// equals the gene count). Returns the total of MutateGene's counts.
int MutateGenome(Genome& genome, std::span<const GeneLimits> limits, const MutationConfig& config,
                 core::Rng& rng);

}  // namespace kinevo::evolve
