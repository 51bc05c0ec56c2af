#include "evolve/population/examples.h"

#include <algorithm>

#include "evolve/genome/genome_clip.h"

namespace kinevo::evolve {

SlotChoices MakeSlotChoices(const core::Skeleton& skeleton, const core::Clip& base,
                            std::span<const ExampleMotion> examples,
                            std::span<const int> evolved_dofs, int max_points) {
  SlotChoices choices(evolved_dofs.size());
  for (size_t s = 0; s < evolved_dofs.size(); ++s) {
    const int dof = evolved_dofs[s];
    for (const ExampleMotion& example : examples) {
      if (example.clip == nullptr) continue;
      const std::vector<int>& marked = example.interesting_dofs;
      if (std::find(marked.begin(), marked.end(), dof) == marked.end()) continue;
      choices[s].push_back(GeneFromClip(*example.clip, skeleton, dof, max_points));
    }
    if (choices[s].empty()) choices[s].push_back(GeneFromClip(base, skeleton, dof, max_points));
  }
  return choices;
}

}  // namespace kinevo::evolve
