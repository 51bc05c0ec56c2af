// From the animator's example motions to the initial population's slot
// choices (Zakaria §3: the user supplies DOF sets D1..Dq and marks subsets
// d1..dq of their curves as interesting).
#pragma once

#include <span>
#include <vector>

#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"
#include "evolve/population/initial.h"

namespace kinevo::evolve {

struct ExampleMotion {
  const core::Clip* clip = nullptr;   // not owned; outlives the call
  std::vector<int> interesting_dofs;  // DOF indices whose curves the user marked
};

// For each evolved DOF (the genome's slots, in order), the genes of the
// curves marked interesting for that DOF in the examples, in example order;
// a DOF no example marks gets the single choice of the base clip's curve.
// Genes come from GeneFromClip (normalised time, so examples of different
// durations combine).
SlotChoices MakeSlotChoices(const core::Skeleton& skeleton, const core::Clip& base,
                            std::span<const ExampleMotion> examples,
                            std::span<const int> evolved_dofs,
                            int max_points = kDefaultMaxControlPoints);

}  // namespace kinevo::evolve
