// What the animator directs (motion fusion's decision layer, paper 002): a
// path per character on the ground, obstacles and props, and passive
// collaborations ("these two shake hands here"). Stored with the project as
// the extension document "direct" (core::Project::extensions), edited only
// through core::SetExtensionCommand, so undo, save and recovery cover it.
//
// Coordinates: metres, Y up, the ground is y = 0; a path is a polyline in
// the X-Z plane in world space. docs/DIRECTING.md gives the JSON schema.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "core/base/status.h"
#include "core/direct/mode_table.h"

namespace kinevo::core::direct {

inline constexpr const char* kExtensionName = "direct";
// Bounds that keep a bad document from allocating without limit.
inline constexpr int kMaxCharacters = 64;
inline constexpr int kMaxPathPoints = 4096;
inline constexpr int kMaxProps = 256;
inline constexpr int kMaxCollaborations = 256;
inline constexpr float kMaxCoordinate = 10000.0f;  // metres from the origin

// How a character avoids a predicted collision (the paper's three).
enum class Avoidance {
  kTurn,   // keep the speed, change the direction (step sideways off the path)
  kSpeed,  // keep the direction, change the speed (slow down, wait)
  kBoth,   // half of each
};
const char* AvoidanceName(Avoidance a);
std::optional<Avoidance> ParseAvoidance(std::string_view name);

struct PathPoint {
  glm::vec2 xz{0.0f};
  // Seconds at which the character should pass here, or < 0 for "at the
  // character's speed". Given times must increase along the path.
  float time = -1.0f;
};

struct DirectedCharacter {
  std::string character;  // a character of the project's scene
  std::string clip;       // the gait cycle to fit to the path (a walk)
  // A blend space of the project's "blend" document (core/blend): when set,
  // the gait cycle is the space's mix at (speed, 0) instead of `clip`, so a
  // faster path gets a run's stride and cadence (paper 002's gait per path
  // speed). `clip` may then be empty.
  std::string blend;
  std::vector<PathPoint> path;  // at least two points
  float speed = 1.1f;           // m/s where the path gives no times, (0, 10]
  Avoidance avoidance = Avoidance::kBoth;
  // Who gets an exclusive resource first and who yields in a collision:
  // higher goes first; ties go to the lower index.
  int priority = 0;
};

enum class PropKind { kBarrier, kDoor, kTunnel, kTrap, kBridge };
const char* PropKindName(PropKind k);
std::optional<PropKind> ParsePropKind(std::string_view name);

// A rectangle on the ground: centred at `xz`, `depth` along its local Z (the
// direction a character crosses it), `width` along its local X, turned by
// `yaw` radians about Y. A barrier's or door's `height` is its top (a door's
// opening), a trap's `depth` the gap to span.
struct DirectProp {
  std::string name;
  PropKind kind = PropKind::kBarrier;
  glm::vec2 xz{0.0f};
  float yaw = 0.0f;
  float width = 1.0f;
  float depth = 0.2f;
  float height = 0.5f;

  // Whether a ground point lies inside the rectangle grown by `margin` on
  // every side.
  bool Contains(glm::vec2 p, float margin = 0.0f) const;
};

// A passive collaboration: characters a and b shake hands at `xz` (each
// stops short of it and waits for the other), for `duration` seconds.
struct Collaboration {
  std::string a, b;  // indices into DirectScene::characters by name
  glm::vec2 xz{0.0f};
  float duration = 1.5f;
};

struct DirectScene {
  std::vector<DirectedCharacter> characters;
  std::vector<DirectProp> props;
  std::vector<Collaboration> collaborations;
  ModeTable table = ModeTable::Default();
  std::string clip_prefix = "direct_";  // output clip name: prefix + character

  int FindCharacter(std::string_view name) const;
};

// Reads the document; errors name `source` and the JSON path
// ("figure6.kinevo /extensions/direct/characters/2/path/0/x: expected a
// number, got a string"). Checks counts, ranges, unique character names,
// increasing path times and collaborations naming two distinct directed
// characters. It does not look at the project (SolveScene does).
Expected<DirectScene> ReadDirectScene(std::string_view text, std::string_view source);
// Compact canonical JSON (what SetExtensionCommand stores); reading it back
// gives an equal scene.
std::string WriteDirectScene(const DirectScene& scene);

}  // namespace kinevo::core::direct
