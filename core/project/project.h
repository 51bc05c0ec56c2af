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
  // Scene::Validate plus every clip against its character's skeleton (a clip
  // with only environment channels may name no character), unique non-empty
  // clip names, a timeline range with end > start and rate > 0, tracks on
  // existing characters with weights in [0, 1], and strips sorted by start,
  // naming existing clips, with valid numbers (ValidateStrip). The message
  // names the offending item by index and name ("timeline track 0 'hero'
  // strip 2: clip 'walk' does not exist").
  Status Validate() const;
};

// Exact equality of everything a project holds: its name, the scene (nodes,
// characters with every joint and DOF field of their skeletons, props,
// cameras), the clips and the timeline. Floats compare with ==, so this is
// what "undo restores the project bit for bit" is tested with.
bool operator==(const Project& a, const Project& b);

}  // namespace kinevo::core
