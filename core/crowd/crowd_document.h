// The crowd the animator set up, stored with the project as the extension
// document "crowd" (core::Project::extensions) and changed only through
// core::SetExtensionCommand, so undo, save and recovery cover it:
//
//   {"count": 1000, "seed": 1, "character": "hero", "clip": "walk",
//    "spawn": {"x": 0, "z": -6, "width": 16, "depth": 8},
//    "goal": {"x": 0, "z": 20}            (or "path": [{"x":..,"z":..},...],
//                                          or "follow": "anna", a path of
//                                          the "direct" document)
//    "speed": 1.3, "radius": 0.3, "neighbour_radius": 2,
//    "weights": {"separation": 2, "alignment": 0.8, "cohesion": 0.3,
//                "goal": 1, "obstacles": 3}}
//
// The obstacles are the props of the project's "direct" document.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

#include "core/base/status.h"
#include "core/crowd/boids.h"
#include "core/direct/direct_scene.h"

namespace kinevo::core {
struct Project;
}

namespace kinevo::core::crowd {

inline constexpr const char* kExtensionName = "crowd";

struct CrowdSpec {
  int count = 500;  // [0, kMaxAgents]
  uint64_t seed = 1;
  std::string character;  // the scene's character every agent looks like
  std::string clip;       // its walk, whose gait cycle every agent plays
  glm::vec2 spawn_centre{0.0f};
  glm::vec2 spawn_size{10.0f, 10.0f};  // width (x) and depth (z), metres
  // At most one of these: a goal point, a path, a directed character's path.
  std::optional<glm::vec2> goal;
  std::vector<glm::vec2> path;  // ground points (x, z), at least two
  std::string follow;
  float speed = 1.3f;             // m/s, (0, 5]
  float radius = 0.3f;            // body radius, m, (0, 2]
  float neighbour_radius = 1.5f;  // m, [radius * 2, 20]
  BoidWeights weights;

  bool operator==(const CrowdSpec&) const = default;
};

// Reads the document; errors name `source` and the JSON path ("demo.kinevo
// /extensions/crowd/count: expected an integer in [0, 10000], got 20000").
// Unknown keys are refused; a path holds at most direct::kMaxPathPoints.
Expected<CrowdSpec> ReadCrowdSpec(std::string_view text, std::string_view source);
// Compact canonical JSON; reading it back gives an equal spec.
std::string WriteCrowdSpec(const CrowdSpec& spec);

// The flock the spec describes in `project`, spawned: its target (a
// "follow" path is looked up in the project's "direct" document), the
// direct document's props as obstacles. Fails naming what is missing
// ("crowd: follow 'anna': the project directs no such character").
Expected<Flock> MakeFlock(const CrowdSpec& spec, const Project& project);

}  // namespace kinevo::core::crowd
