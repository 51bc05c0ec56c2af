#include "assets/demo/variant_project.h"

#include "assets/characters/humanoid.h"
#include "assets/motions/motions.h"

namespace kinevo::assets {

core::Project MakeVariantProject() {
  core::Project project;
  project.name = kVariantProjectName;
  project.scene.AddCharacter(kHumanoidName, MakeHumanoid());
  for (core::Clip& clip : HumanoidVariantClips()) project.clips.push_back(std::move(clip));
  project.timeline.start = 0.0f;
  project.timeline.end = project.clips.front().duration;
  project.timeline.frame_rate = 30.0f;
  return project;
}

}  // namespace kinevo::assets
