// What an importer (glTF, BVH) hands back: characters (a name and a skeleton
// each), clips that animate them, and warnings about what the file held but
// Kinevo could not represent. The editor adds the characters to the scene and
// the clips to the project; retargeting maps a clip onto another skeleton.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

// Where the file puts a character in its scene (a glTF armature root node).
struct ImportedPlacement {
  glm::vec3 position{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
};

struct ImportedCharacter {
  std::string name;   // unique among the result's characters; clips refer to it
  Skeleton skeleton;  // validated
  // Set when the file places the character (its skeleton then is relative
  // to that place); the importing project keeps it.
  std::optional<ImportedPlacement> placement;
};

struct ImportResult {
  std::vector<ImportedCharacter> characters;
  // Each clip's `character` names one of `characters`; every clip passes
  // ValidateClip against that character's skeleton. Clip names are unique.
  std::vector<Clip> clips;
  // User-facing notes on what was skipped or approximated, each naming the
  // file and the JSON path or line ("Fox.glb /animations/0/channels/3: ...").
  std::vector<std::string> warnings;

  int FindCharacter(std::string_view name) const {
    for (size_t i = 0; i < characters.size(); ++i) {
      if (characters[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }
};

}  // namespace kinevo::core
