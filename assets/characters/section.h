// Limb sections: the parts of a character that the motion classifier reads
// together (Zakaria: "the parts of a leg - the upper leg, lower leg, the foot -
// form one section"). A section's DOF spectra are concatenated into one input
// vector, so a section lists joints and the DOFs follow from the skeleton.
#pragma once

#include <string>
#include <vector>

#include "core/skeleton/skeleton.h"

namespace kinevo::assets {

struct Section {
  std::string name;  // "left_leg", "right_leg", "left_arm", "right_arm", "spine_head"
  std::vector<std::string> joints;  // joint names, parent before child
};

// Global DOF indices of every joint of the section, in DOF-index order. Joints
// the skeleton lacks are skipped (a section may be shared by characters).
std::vector<int> SectionDofs(const core::Skeleton& skeleton, const Section& section);

}  // namespace kinevo::assets
