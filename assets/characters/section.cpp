#include "assets/characters/section.h"

#include <algorithm>

namespace kinevo::assets {

std::vector<int> SectionDofs(const core::Skeleton& skeleton, const Section& section) {
  std::vector<int> dofs;
  for (const std::string& name : section.joints) {
    const int joint = skeleton.FindJoint(name);
    if (joint < 0) continue;
    for (int d = 0; d < skeleton.DofCount(); ++d) {
      if (skeleton.dof(d).joint == joint) dofs.push_back(d);
    }
  }
  std::sort(dofs.begin(), dofs.end());
  return dofs;
}

}  // namespace kinevo::assets
