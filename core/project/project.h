// Project: everything a user edits in one .kinevo file — the scene (characters,
// props, cameras), the clips, and the timeline.
#pragma once

#include <map>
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
  // Documents of the layers above core, saved with the project: name -> one
  // JSON value as compact text in nlohmann::json::dump's canonical form
  // (keys sorted), which is what loading gives back ("evolution": the
  // Evolve panel's session, "classifier": the project's trained model,
  // "mogen": a MoGen memory). Core neither parses nor validates them; the
  // layer that owns a name reads it with errors naming the file and the JSON
  // path, and edits it only through SetExtensionCommand (undoable). A name
  // is 1-64 characters of [a-z0-9_.-].
  std::map<std::string, std::string> extensions;

  int FindClip(std::string_view name) const;
  // The skeleton of the clip's character, nullptr when the character is absent.
  const Skeleton* SkeletonFor(const Clip& clip) const;
  // Scene::Validate plus every clip against its character's skeleton (a clip
  // with only environment channels may name no character), unique non-empty
  // clip names, a timeline range with end > start and rate > 0, tracks on
  // existing characters with weights in [0, 1], and strips sorted by start,
  // naming existing clips, with valid numbers (ValidateStrip). The message
  // names the offending item by index and name ("timeline track 0 'hero'
  // strip 2: clip 'walk' does not exist"), and extension names as above.
  Status Validate() const;
};

// Whether `name` may name a Project extension: 1-64 of [a-z0-9_.-].
bool IsExtensionName(std::string_view name);

// Exact equality of everything a project holds: its name, the scene (nodes,
// characters with every joint and DOF field of their skeletons, props,
// cameras), the clips, the timeline and the extensions. Floats compare with
// ==, so this is what "undo restores the project bit for bit" is tested with.
bool operator==(const Project& a, const Project& b);

}  // namespace kinevo::core
