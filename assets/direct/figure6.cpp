#include "assets/direct/figure6.h"

#include <numbers>
#include <string>
#include <vector>

#include "assets/characters/humanoid.h"
#include "assets/motions/motions.h"
#include "core/direct/direct_scene.h"

namespace kinevo::assets {

namespace direct = core::direct;

core::Project MakeFigure6Project() {
  using core::Project;
  Project p;
  p.name = "figure6";
  const core::Skeleton humanoid = MakeHumanoid();
  direct::DirectScene scene;
  struct Who {
    const char* name;
    std::vector<glm::vec2> path;
    direct::Avoidance avoidance;
    int priority;
  };
  // anna and ben meet head on in the lane through the door and over the
  // barrier; cleo and dan walk up to each other, shake hands at (0, -4) and
  // go their ways (north across the lane, south), with short segments at
  // their corners so the rounded paths still pass the meeting point.
  const Who who[] = {
      {"anna", {{-7.0f, 0.0f}, {7.0f, 0.0f}}, direct::Avoidance::kBoth, 1},
      {"ben", {{7.0f, 0.35f}, {-7.0f, 0.35f}}, direct::Avoidance::kTurn, 0},
      {"cleo",
       {{-6.0f, -4.0f}, {-1.0f, -4.0f}, {-0.5f, -4.0f}, {-0.5f, -3.5f}, {-0.5f, 4.0f}},
       direct::Avoidance::kSpeed,
       1},
      {"dan",
       {{6.0f, -4.0f}, {1.0f, -4.0f}, {0.5f, -4.0f}, {0.5f, -4.5f}, {0.5f, -9.0f}},
       direct::Avoidance::kTurn,
       0},
  };
  for (const Who& w : who) {
    p.scene.AddCharacter(w.name, humanoid);
    p.clips.push_back(MakeWalk(humanoid, w.name, std::string("walk_") + w.name));
    direct::DirectedCharacter c;
    c.character = w.name;
    c.clip = std::string("walk_") + w.name;
    c.path.clear();
    for (glm::vec2 p : w.path) c.path.push_back({p, -1.0f});
    c.avoidance = w.avoidance;
    c.priority = w.priority;
    scene.characters.push_back(c);
  }
  constexpr float kAcross = std::numbers::pi_v<float> / 2.0f;  // depth along X
  scene.props.push_back(
      {"door", direct::PropKind::kDoor, {-3.5f, 0.15f}, kAcross, 1.6f, 0.25f, 1.55f});
  scene.props.push_back(
      {"barrier", direct::PropKind::kBarrier, {3.5f, 0.15f}, kAcross, 1.8f, 0.15f, 0.35f});
  scene.collaborations.push_back({"cleo", "dan", {0.0f, -4.0f}, 1.5f});
  p.extensions[direct::kExtensionName] = direct::WriteDirectScene(scene);

  using core::PropKind;
  // The door's frame: two posts and a lintel at its opening's height.
  p.scene.AddProp("door_post_south", PropKind::kDoor, {-3.5f, 0.8f, -0.7f}, {0.12f, 1.6f, 0.12f});
  p.scene.AddProp("door_post_north", PropKind::kDoor, {-3.5f, 0.8f, 1.0f}, {0.12f, 1.6f, 0.12f});
  p.scene.AddProp("door_lintel", PropKind::kDoor, {-3.5f, 1.6f, 0.15f}, {0.12f, 0.1f, 1.82f});
  p.scene.AddProp("barrier", PropKind::kBarrier, {3.5f, 0.175f, 0.15f}, {0.15f, 0.35f, 1.8f});
  p.scene.AddCamera("camera", {0.0f, 7.0f, 13.0f},
                    glm::angleAxis(-0.5f, glm::vec3(1.0f, 0.0f, 0.0f)));
  p.timeline.end = 20.0f;
  return p;
}

}  // namespace kinevo::assets
