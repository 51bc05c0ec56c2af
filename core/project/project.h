// Project: everything a user edits in one .kinevo file — the scene (characters,
// props, cameras), the clips, and the timeline.
#pragma once

#include <string>
#include <vector>

#include "core/clip/clip.h"
#include "core/scene/scene.h"
#include "core/timeline/timeline.h"

namespace kinevo::core {

struct Project {
  std::string name = "untitled";
  Scene scene;
  std::vector<Clip> clips;
  Timeline timeline;

  int FindClip(std::string_view name) const;
  // The skeleton of the clip's character, nullptr when the character is absent.
  const Skeleton* SkeletonFor(const Clip& clip) const;
  // Scene::Validate plus every clip against its character's skeleton, unique
  // clip names, and timeline strips naming existing clips.
  Status Validate() const;
};

bool operator==(const Project& a, const Project& b);

}  // namespace kinevo::core
