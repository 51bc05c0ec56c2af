// The motion classifier's sections of the bundled characters, as DOF names:
// what `kinevo-cli train` uses when a dataset gives no "sections" of its
// own, and what the bundled dataset (tests/data/learn/) lists.
//
// Each is the character's limb section (HumanoidSections / WalkerSections)
// minus the root's ground-plane DOFs — hips.tx, hips.tz and the heading
// hips.ry: where a figure stands and which way it faces say nothing about
// what it does, and they are what differs most between an in-place keyed
// cycle and a capture that walks across the room. hips.ty (height: a jump,
// a crouch) and the hips' pitch and roll stay in spine_head.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace kinevo::assets {

struct SectionDofNames {
  std::string name;               // "left_leg", ...
  std::vector<std::string> dofs;  // DOF names in DOF-index order ("l_thigh.rx", ...)
};

// For kHumanoidName and kWalkerName; empty for any other character.
std::vector<SectionDofNames> ClassifierSections(std::string_view character);

}  // namespace kinevo::assets
