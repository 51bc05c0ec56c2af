#include "assets/characters/classifier_sections.h"

#include <algorithm>

#include "assets/characters/humanoid.h"
#include "assets/characters/walker.h"

namespace kinevo::assets {

std::vector<SectionDofNames> ClassifierSections(std::string_view character) {
  core::Skeleton skeleton;
  std::vector<Section> sections;
  if (character == kHumanoidName) {
    skeleton = MakeHumanoid();
    sections = HumanoidSections();
  } else if (character == kWalkerName) {
    skeleton = MakeWalker();
    sections = WalkerSections();
  } else {
    return {};
  }
  static constexpr std::string_view kGroundPlane[] = {"hips.tx", "hips.tz", "hips.ry"};
  std::vector<SectionDofNames> out;
  for (const Section& section : sections) {
    SectionDofNames named{section.name, {}};
    for (int d : SectionDofs(skeleton, section)) {
      const std::string& name = skeleton.dof(d).name;
      if (std::find(std::begin(kGroundPlane), std::end(kGroundPlane), name) ==
          std::end(kGroundPlane)) {
        named.dofs.push_back(name);
      }
    }
    if (!named.dofs.empty()) out.push_back(std::move(named));
  }
  return out;
}

}  // namespace kinevo::assets
